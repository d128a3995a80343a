"""Rewrite the generated tables of the study pages from the studies' own tables.

    python studies/readmes.py           # rewrite every block that is out of date
    python studies/readmes.py --check   # exit 1 (and name them) if any is out of date

Each study folder, ``studies/<study>/``, holds the tables its script wrote (``*.md`` other
than README.md) and a README.md whose tables sit between ``<!-- generated: NAME -->`` and
``<!-- end: NAME -->``; :data:`BLOCKS` says, for each, which table file, rows and columns it
shows and how each cell is printed.  studies/RESULTS.md's headline table is generated the
same way from the dam-break and hydrostatic folders.  Run it after a study script; the text
around the blocks is written by hand, and tests/test_study_pages.py checks that every number
in it is in one of its folder's tables.
"""
import argparse
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def parse_tables(path):
    """The pipe tables of a markdown file: [{"title", "header", "rows"}], where title is the
    nearest heading above the table and the nearest bold line or paragraph, joined."""
    tables, heading, title, lines = [], "", "", Path(path).read_text().splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("|") and k + 1 < len(lines) and lines[k + 1].startswith("|---"):
            header = _cells(line)
            rows = []
            k += 2
            while k < len(lines) and lines[k].startswith("|"):
                rows.append(_cells(lines[k]))
                k += 1
            tables.append({"title": heading + " | " + title, "header": header, "rows": rows})
            continue
        if line.startswith("#"):
            heading = title = line.lstrip("#").strip()
        elif line.strip():
            title = line.strip()
        k += 1
    return tables


def _cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def fmt(cell, how):
    """A table cell printed as ``how`` says: None as it stands, an int n rounded to n
    decimals, "%" a fraction as a percentage with two decimals, "status" a run's status
    shortened ("diverged: density at t=0.602984" -> "stops at 0.603 s")."""
    if how is None:
        return cell
    if how == "status":
        m = re.match(r"diverged: density at t=([\d.]+)", cell)
        if m:
            return f"stops at {float(m.group(1)):.3f} s"
        return cell.split(":")[0]
    value = _number(cell)
    if value is None or value != value:  # text, or nan
        return "-" if cell in ("", "nan") or value is not None else cell
    if how == "%":
        return f"{100 * value:.2f} %"
    return f"{value:.{how}f}"


def select(file, cols, rows=None, table=0):
    """Columns ``cols`` [(column, label, how)] of the rows of table ``table`` (an index, or
    a text its title contains) of ``file`` whose first cell is in ``rows`` (None: every row),
    in that order."""
    def render(folder):
        tables = parse_tables(folder / file)
        t = tables[table] if isinstance(table, int) else \
            next(t for t in tables if table in t["title"])
        index = {name: k for k, name in enumerate(t["header"])}
        body = t["rows"] if rows is None else \
            [next(r for r in t["rows"] if r[0] == name) for name in rows]
        out = ["| " + " | ".join(label for _, label, _ in cols) + " |",
               "|" + "---|" * len(cols)]
        for r in body:
            stopped = "status" in index and r[index["status"]].startswith("diverged")
            out.append("| " + " | ".join(
                "-" if stopped and c.startswith(AFTER_THE_IMPACT) else
                fmt(r[index[c]] if index[c] < len(r) else "", how) for c, _, how in cols) + " |")
        return out
    return render


def verbatim(file, table=0, rows=None):
    """Table ``table`` of ``file`` as it stands (only the rows whose first cell is in
    ``rows``, when given)."""
    def render(folder):
        tables = parse_tables(folder / file)
        t = tables[table] if isinstance(table, int) else \
            next(t for t in tables if table in t["title"])
        return ["| " + " | ".join(t["header"]) + " |", "|" + "---|" * len(t["header"])] + \
            ["| " + " | ".join(r) + " |" for r in t["rows"] if rows is None or r[0] in rows]
    return render


# metrics of a run that stopped at the first impact are not measured ("-"; the metrics
# files print 0 for a first maximum never reached)
AFTER_THE_IMPACT = ("P1_", "P2_", "roughness")
P1 = [("scheme", "scheme", None), ("status", "status", "status"),
      ("P1_onset_tstar", "P1 onset t*", 3), ("P1_first_max", "first max", 3),
      ("P1_rms_2_5.6", "RMS Buchner", 3), ("P1_rms_lobovsky", "RMS Lobovsky", 3),
      ("P1_rms_trixiparticles", "RMS TrixiParticles", 3), ("P2_max_4_7", "P2 max", 3),
      ("roughness_1.0_1.4s", "roughness", 3), ("standoff_min_dx", "stand-off / dx", 3),
      ("outside_max", "outside", None)]
OWN = [("scheme", "scheme", None), ("P1_own_onset_tstar", "own load: onset t*", 3),
       ("P1_own_first_max", "first max", 3), ("P1_own_rms_2_5.6", "RMS Buchner", 3),
       ("P1_own_rms_lobovsky", "RMS Lobovsky", 3),
       ("P1_own_rms_trixiparticles", "RMS TrixiParticles", 3)]
RES = [("scheme", "scheme", None), ("status", "status", "status"),
       ("P1_onset_tstar", "P1 onset t*", 3), ("P1_first_max", "first max", 3),
       ("P1_rms_2_5.6", "RMS Buchner", 3), ("P1_rms_trixiparticles", "RMS TrixiParticles", 3),
       ("roughness_1.0_1.4s", "roughness", 3), ("steps", "steps", None),
       ("wall_time_s", "wall s", 0)]
HYDRO = [("scheme", "scheme", None), ("status", "status", "status"),
         ("hydrostatic_rms", "RMS p error", "%"), ("lift_dx", "lift (eta-H)/dx", 2),
         ("standoff_min_dx", "stand-off / dx", 2),
         ("max_speed_last_fifth", "max speed / sqrt(gH)", 3), ("outside_max", "outside", None)]
OBSTACLE = [("scheme", "scheme", None), ("status", "status", "status"),
            ("roughness_1.0_1.4s", "roughness", 3), ("P1_onset_tstar", "P1 onset t*", 3),
            ("standoff_min_dx", "stand-off / dx", 3), ("outside_max", "outside", None)]
OPTION = [("variant", "variant", None), ("status", "status", "status"),
          ("P1_onset_tstar", "P1 onset t*", 3), ("P1_first_max", "first max", 3),
          ("P1_rms_2_5.6", "RMS Buchner", 3), ("roughness_1.0_1.4s", "roughness", 3),
          ("standoff_min_dx", "stand-off / dx", 3), ("steps", "steps", None)]
OPTION_T = OPTION[:5] + [("P1_rms_trixiparticles", "RMS TrixiParticles", 3)] + OPTION[5:7] + \
    [("outside_max", "outside", None)]
SAMPLING = ["signal", "onset t*", "first max [2, 4]", "RMS vs Buchner",
            "RMS vs TrixiParticles WCSPH", "RMS vs TrixiParticles EDAC", "mean t* [2.8, 3.2)"]

# folder -> {block: render(folder) -> markdown lines}
BLOCKS = {
    "dambreak": {
        "p1-40": select("dambreak-40.md", P1),
        "own-40": select("dambreak-40.md", OWN, rows=["monaghan", "liu-shao", "adami"]),
        "p1-80": lambda folder: select("dambreak-80.md", P1)(folder)
        + select("walls-80.md", P1)(folder)[2:],
        "resolution": lambda folder: _resolution(folder),
    },
    "hydrostatic": {"table": select("hydrostatic-40.md", HYDRO)},
    "obstacle": {"table": lambda folder: select("obstacle-40.md", OBSTACLE)(folder)
                 + select("obstacle-walls-40.md", OBSTACLE)(folder)[2:]},
    "surge": {"front": verbatim("front-40.md")},
    "options": {
        "liu-shao": select("options-liu-shao-40.md", OPTION),
        "monaghan-40": select("options-monaghan-40.md", OPTION_T),
        "monaghan-80": select("options-monaghan-80.md", OPTION_T),
        "adami": select("options-adami-40.md", OPTION_T),
    },
    "wall": {
        "inside": verbatim("wall-40.md", "P1 sampled k dx inside"),
        "layers": verbatim("wall-40.md", "Fluid pressure against distance"),
    },
    "sensors": {
        "s4-40": verbatim("sensors-40.md", "S4:"),
        "code-40": verbatim("sensors-40.md", "Code to code"),
        "code-80": verbatim("sensors-80.md", "Code to code"),
    },
    "sampling": {
        "40": lambda folder: _columns(folder / "sampling-40.md", SAMPLING),
        "80": lambda folder: _columns(folder / "sampling-80.md", SAMPLING),
    },
    "ensembles": {"40": verbatim("ensemble-40.md", 0),
                  "pairs-40": verbatim("ensemble-40.md", 1, rows=[
                      "liu-shao / monaghan", "liu-shao / mirror", "mirror / monaghan",
                      "adami / liu-shao", "adami / mirror", "dbc / mirror"])},
    "integrators": {"members": verbatim("integrators-80.md", 0),
                    "pairs": verbatim("integrators-80.md", 1)},
    "speed": {"table": verbatim("speed-liu-shao.md"), "scale": verbatim("scale-dbc-cellorder.md", 0),
              "scale_threads": verbatim("scale-dbc-cellorder.md", 1),
              "solutions": verbatim("solutions.md"), "mixed": verbatim("scale-dbc-mixed.md", 0),
              "mixed_threads": verbatim("scale-dbc-mixed.md", 1), "precision": verbatim("precision.md"),
              "cavity_spread": verbatim("cavity.md", 0), "cavity_runs": verbatim("cavity.md", 1),
              "cavity_bench": verbatim("cavity.md", 2)},
    "shear": {"steady": verbatim("steady.md"), "orders": verbatim("orders.md"),
              "operator": verbatim("operator.md"), "cavity": verbatim("cavity.md"),
              "timing": verbatim("timing.md")},
    "moving": {"tank": verbatim("tank.md"), "piston": verbatim("piston.md"),
               "square": verbatim("square.md"), "sloshing": verbatim("sloshing.md")},
    "curved": {"cylinder": verbatim("cylinder.md", 0), "orders": verbatim("cylinder.md", 1),
               "couette": verbatim("couette.md", 0), "couette_orders": verbatim("couette.md", 1),
               "couette_stress": verbatim("couette.md", 2),
               "start": verbatim("start.md"), "array": verbatim("array.md"),
               "dambreak": verbatim("dambreak.md", 0), "dambreak_traces": verbatim("dambreak.md", 1),
               "dambreak_outside": verbatim("dambreak.md", 2)},
    "waves": {"standing": verbatim("standing.md"), "piston": verbatim("piston.md")},
}


def _resolution(folder):
    """The seed's three at H/dx 20, 40 and 80 (dambreak-N.md), one table."""
    out = []
    for res in (20, 40, 80):
        lines = select(f"dambreak-{res}.md", RES, rows=["monaghan", "liu-shao", "mirror"])(folder)
        head = ["| H/dx " + lines[0], "|---" + lines[1]]
        out = (out or head) + [f"| {res} " + line for line in lines[2:]]
    return out


def _columns(path, names, table=0):
    """The columns ``names`` (by header) of a table, cells as they stand."""
    t = parse_tables(path)[table]
    index = [t["header"].index(n) for n in names]
    return ["| " + " | ".join(names) + " |", "|" + "---|" * len(names)] + \
        ["| " + " | ".join(r[k] for k in index) + " |" for r in t["rows"]]


def headline(_):
    """RESULTS.md's headline: P1 against TrixiParticles at H/dx 40 and 80, the still tank's
    error at H/dx 40, from the dam-break and hydrostatic folders (adami at H/dx 40 from the
    options study, the only table with its default pressure offset)."""
    def rows(path, key):
        t = parse_tables(path)[0]
        k, s = t["header"].index(key), t["header"].index("status")
        first = t["header"][0]
        return {r[0]: (r[k], r[s]) for r in t["rows"]} if first == "scheme" else \
            {r[t["header"].index("scheme")] + ":" + r[0]: (r[k], r[s]) for r in t["rows"]}

    def p1(cell):
        value, status = cell
        return fmt(status, "status") if status.startswith("diverged") else fmt(value, 3)

    key = "P1_rms_trixiparticles"
    at40 = rows(HERE / "dambreak" / "dambreak-40.md", key)
    at80 = {**rows(HERE / "dambreak" / "dambreak-80.md", key),
            **rows(HERE / "dambreak" / "walls-80.md", key)}
    adami = rows(HERE / "options" / "options-adami-40.md", key)
    hydro = rows(HERE / "hydrostatic" / "hydrostatic-40.md", "hydrostatic_rms")
    out = ["| scheme | P1 RMS vs TrixiParticles, H/dx 40 | H/dx 80 | still tank RMS p error, "
           "H/dx 40 |", "|---|---|---|---|"]
    for s in at40:
        p40 = p1(adami["adami:default (pressure offset 0.1)"]) + " (pressure offset 0.1); " \
            + p1(at40[s]) + " (offset 0)" if s == "adami" else p1(at40[s])
        p80 = p1(at80[s]) + (" (offset 0)" if s == "adami" else "")
        out.append(f"| {s} | {p40} | {p80} | {fmt(hydro[s][0], '%')} |")
    return out


PAGES = [(HERE / folder / "README.md", blocks) for folder, blocks in BLOCKS.items()] + \
    [(HERE / "RESULTS.md", {"headline": headline, "shear": verbatim("shear/headline.md"),
                            "moving": verbatim("moving/headline.md")})]


def refresh(path, blocks):
    """The page's text with its generated blocks rewritten."""
    text = path.read_text()
    for name, render in blocks.items():
        pattern = re.compile(rf"(<!-- generated: {re.escape(name)} -->\n).*?"
                             rf"(<!-- end: {re.escape(name)} -->)", re.S)
        if not pattern.search(text):
            raise SystemExit(f"{path}: no block '{name}'")
        body = "\n".join(render(path.parent)) + "\n"
        text = pattern.sub(lambda m: m.group(1) + body + m.group(2), text)
    return text


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 if a page is out of date")
    args = parser.parse_args(argv)
    stale = []
    for path, blocks in PAGES:
        text = refresh(path, blocks)
        if text != path.read_text():
            stale.append(str(path.relative_to(HERE.parent)))
            if not args.check:
                path.write_text(text)
    for name in stale:
        print(("out of date: " if args.check else "rewrote ") + name)
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    sys.exit(main())
