"""Walls that move: every scheme on the accelerated tank (H/dx 20, 40), the piston
wavemaker (d/dx 20; 40 for adami, dbc and mdbc with --piston-40), SPHERIC 6's moving square
(D/dx 20; 40 with --square-40) and SPHERIC 10's rolled tank (H/dx 10, 20), against the exact
or reference answer.

    python studies/moving.py [--workers 2] [--reuse] [--only tank|piston|square|sloshing]
                             [--piston-40] [--square-40] [--schemes adami,...] [--tables]

Writes into studies/moving/: ``tank.md`` (the RMS error of p against g + a hydrostatics
after the ramp, beside the same scheme's still-tank error -- the ``hydrostatic`` case at the
same H/dx -- and adami without its a_w term), ``piston.md`` (wave height at the gauges over
Biesel's), ``square.md`` (the drag coefficient against the reference), ``sloshing.md``
(sensor 1's peak in each roll period), each with the particles that end outside a wall and
the near-wall pressure roughness; ``headline.md``; snapshot figures and one animation.
The runs go to studies/out/moving (``--reuse``: tabulate the runs already there; a run cut
short is finished with ``sphbc run ... --resume``).
"""
import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

import study_common
from study_common import fmt as _fmt, refusal, table

HERE = Path(__file__).resolve().parent
FOLDER = HERE / "moving"
OUT = HERE / "out" / "moving"
SCHEMES = ["adami", "dbc", "mdbc", "marrone", "mirror", "liu-shao", "monaghan"]
RESOLUTIONS = {"tank": [20, 40], "piston": [20], "square": [20], "sloshing": [10, 20]}
LONG = {"piston": (40, ["adami", "dbc", "mdbc"]), "square": (40, SCHEMES)}
# the variants (at RESOLUTIONS, not the long runs): in the tank adami without its a_w
# term, liu-shao with its ghosts' hydrostatic step, the repulsive walls' strength scaled by
# (g + a) / g = 2 (their defaults are set for still water under g), and a 0.5 s ramp (ten
# periods 4 H / c0 of the column's lowest acoustic mode, which the 0.1 s ramp sets ringing,
# not two) for liu-shao and adami; the piston at the core's h = 1.3 dx and alpha = 0.02
# (h-1.3: every scheme; the case sets 1.5 and 0.01, studies/waves says why); the square's wake:
# a background pressure (in rho0 c0^2) against the voids that open where p < 0 (the shear
# study's cavity runs the same variants),
# particle shifting (Sun et al.'s A = 4) against the disorder, and with it a higher sound
# speed against the box's acoustic modes (period 2 L / c0: 2 s at the case's c0 = 10 U), and
# against the fluid's mean density creeping up as voids open (a background pressure with
# them, the density re-initialised, negative pressure kept on the walls);
# marrone with clip-wall: the fluid in tension at the square's faces no longer pulls
# itself through them (with the default clip-virtual it does, and diverges inside)
H13 = {"h_over_dx": 1.3, "alpha": 0.02}  # the piston at the core's defaults (the case: 1.5, 0.01)
VARIANTS = {"tank": {"adami": [("no-a_w", {"scheme.wall_acceleration": False}),
                               ("ramp-0.5", {"ramp_time": 0.5})],
                     "liu-shao": [("coef-0.02", {"scheme.coef": 0.02}),
                                  ("hydrostatic", {"scheme.hydrostatic": True}),
                                  ("ramp-0.5", {"ramp_time": 0.5})],
                     "monaghan": [("D-10", {"scheme.D_over_gH": 10.0})]},
            "piston": {**{s: [("h-1.3", H13)] for s in ("dbc", "mdbc", "marrone", "mirror",
                                                         "liu-shao", "monaghan")},
                       "adami": [("h-1.3", H13)]},
            "square": {"adami": [("pb-0.01", {"background_pressure": 0.01}),
                                 ("pb-0.05", {"background_pressure": 0.05}),
                                 ("shift-4", {"shifting": 4.0}),
                                 ("shift-4-c0-20", {"shifting": 4.0, "c0_factor": 20.0}),
                                 ("shift-4-c0-40", {"shifting": 4.0, "c0_factor": 40.0}),
                                 ("shift-4-c0-80", {"shifting": 4.0, "c0_factor": 80.0}),
                                 ("shift-4-c0-20-pb", {"shifting": 4.0, "c0_factor": 20.0,
                                                       "background_pressure": 0.0025}),
                                 ("reinit-shepard", {"reinit": "shepard"}),
                                 ("keep", {"negative_pressure": "keep"})],
                       "marrone": [("clip-wall", {"negative_pressure": "clip-wall"})]}}
# the variants of the long runs (--square-40: adami's shifted square at three c0, marrone with
# clip-wall)
LONG_VARIANTS = {"piston": {},
                 "square": {"adami": [("shift-4", {"shifting": 4.0}),
                                      ("shift-4-c0-20", {"shifting": 4.0,
                                                         "c0_factor": 20.0}),
                                      ("shift-4-c0-40", {"shifting": 4.0,
                                                         "c0_factor": 40.0})],
                            "marrone": [("clip-wall", {"negative_pressure": "clip-wall"})]}}
CASE = {"tank": "accelerated-tank", "piston": "piston", "square": "moving-square",
        "sloshing": "sloshing"}


def configs(kind, long_runs=False):
    """[(name, config)] of one case: every scheme at the case's resolutions, its variants,
    the long runs when asked; the accelerated tank's still-tank companions too."""
    out = []
    res_of = {s: list(RESOLUTIONS[kind]) for s in SCHEMES}
    if long_runs and kind in LONG:
        res, schemes = LONG[kind]
        for s in schemes:
            res_of[s].append(res)
    for scheme in SCHEMES:
        for res in res_of[scheme]:
            variants = (VARIANTS if res in RESOLUTIONS[kind] else LONG_VARIANTS).get(
                kind, {}).get(scheme, [])
            for label, extra in [("", {})] + variants:
                name = f"{kind}-{scheme}{'-' + label if label else ''}-{res}"
                out.append((name, {"case": CASE[kind], "scheme": scheme, "resolution": res,
                                   "settings": dict(extra), "out": str(OUT / f"{name}.nc")}))
            if kind == "tank":
                name = f"still-{scheme}-{res}"
                out.append((name, {"case": "hydrostatic", "scheme": scheme, "resolution": res,
                                   "out": str(OUT / f"{name}.nc")}))
    return out


def run_all(todo_configs, workers, reuse, schemes=None):
    """Run the configs (of ``schemes``, default all) not finished in studies/out/moving
    (with ``reuse``; one cut short goes on from its checkpoint); {name: (path or None,
    refusal)} of every config with a file."""
    # the costliest first (particles x steps ~ resolution^2 x c0), so the longest run does
    # not start last on a worker of its own
    todo_configs = sorted(todo_configs, key=lambda nc: -nc[1]["resolution"] ** 2 * nc[1].get(
        "settings", {}).get("c0_factor", 10.0))
    return study_common.run_all(todo_configs, OUT, workers, reuse, schemes, resume=True)


def scheme_of(label):
    """The scheme of a run label ("adami-no-a_w" -> "adami")."""
    return study_common.scheme_of(label, SCHEMES)


def split(name):
    """("tank-adami-no-a_w-40") -> ("adami-no-a_w", 40)."""
    label, res = name.split("-", 1)[1].rsplit("-", 1)
    return label, int(res)


def common(ds, t0, t1):
    """(most particles outside a wall in any snapshot, the deepest of them [dx], near-wall
    roughness over [t0, t1], wall time [s], status)."""
    from sphbc.analysis.metrics import deepest_behind, near_wall_roughness, outside_count
    rough = near_wall_roughness(ds, t0, t1)[0] if ds.sizes["time"] > 1 else math.nan
    dx = float(ds.attrs["dx"])
    return (int(outside_count(ds).max()), deepest_behind(ds) / dx, rough,
            float(ds.attrs["wall_time_s"]), ds.attrs["status"])


def refused_row(label, res, why, width):
    """A refused run's row, its reason short."""
    return [label, res] + ["-"] * (width - 3) + ["refused: " + refusal(why)]


def collect(runs, kind, measure, header):
    """The rows of one case's table: per run of ``kind``, [label, resolution] + what
    ``measure(ds, label, res, runs)`` gives (its window first: the common columns are taken
    over it), or the refusal; sorted by scheme."""
    from sphbc.io.runfile import open_run
    rows = []
    for name, (path, why) in runs.items():
        if not name.startswith(kind + "-"):
            continue
        label, res = split(name)
        if path is None:
            rows.append(refused_row(label, res, why, len(header)))
            continue
        ds = open_run(path)
        (t0, t1), cells = measure(ds, label, res, runs)
        if ds.attrs["status"] != "completed":  # a run cut short: no measure of a window
            cells = [math.nan] * len(cells)
        rows.append([label, res, *cells, *common(ds, t0, t1)])
    return sorted(rows, key=lambda r: (SCHEMES.index(scheme_of(r[0])), r[0], r[1]))


def write_page(kind, title, caption, header, rows):
    (FOLDER / f"{kind}.md").write_text("\n".join(
        [f"# {title}", "", caption, ""] + table(header, rows)) + "\n")
    return rows


COMMON = ["outside", "deepest / dx", "roughness", "wall s", "status"]


def tank_measure(ds, label, res, runs):
    from sphbc.analysis.metrics import hydrostatic_error
    from sphbc.analysis.moving import (accelerated_tank_error, accelerated_tank_split,
                                       frame_motion)
    from sphbc.io.runfile import open_run
    motion = frame_motion(ds)
    t0, t1 = motion.start + motion.y.ramp_time, float(ds["time"].values[-1])
    try:
        err = accelerated_tank_error(ds)[0]
        steady, ringing = accelerated_tank_split(ds)
    except ValueError:
        err = steady = ringing = math.nan
    k = int(np.searchsorted(ds["time"].values, motion.start - 1e-9))
    before = hydrostatic_error(ds, min(k, ds.sizes["time"] - 1))[0]
    still = math.nan
    still_path = runs.get(f"still-{scheme_of(label)}-{res}", (None,))[0]
    if still_path is not None:  # the still tank over the same window of time
        sd = open_run(still_path)
        ks = np.flatnonzero((sd["time"].values >= t0 - 1e-9) & (sd["time"].values <= t1 + 1e-9))
        still = math.sqrt(np.mean([hydrostatic_error(sd, int(k))[0] ** 2 for k in ks]))
    return (t0, t1), [err, still, 100 * (err - still), steady, ringing, before]


def write_tank(runs):
    header = ["scheme", "H/dx", "error g+a", "still error", "diff pp", "steady", "ringing",
              "before start"] + COMMON
    return write_page(
        "tank", "Accelerated tank: hydrostatics with g + a",
        "RMS over the fluid and the snapshots after the ramp of (p - rho0 (g + a)(eta - y')) "
        "/ (rho0 (g + a) H), y' above the moving floor; the same scheme's still-tank error "
        "over the same window of time (the hydrostatic case at the same H/dx, over rho0 g H) "
        "and the difference in percentage points; the error split into its steady part (the "
        "RMS of each particle's residual averaged over the window) and its ringing (the RMS "
        "about those averages: the column's acoustic modes set going by the ramp); this "
        "run's own error before the start; most "
        "particles outside a wall in any snapshot and the deepest of them behind it (in dx); "
        "near-wall roughness after the ramp (over "
        "rho0 g H); wall time.", header, collect(runs, "tank", tank_measure, header))


def piston_measure(ds, label, res, runs):
    from sphbc.analysis.moving import piston_metrics
    from sphbc.cases.moving import wave_period
    try:
        m = piston_metrics(ds)
        g1, g2 = (m[k][0] for k in sorted(m))
    except (ValueError, KeyError):
        g1 = g2 = math.nan
    p = json.loads(ds.attrs["case_params"])
    T = wave_period(float(ds.attrs["H"]), p["kd"])
    start = p["start_tstar"] * math.sqrt(float(ds.attrs["H"]) / float(ds.attrs["g"]))
    return (start + 3 * T, start + 7 * T), [g1, g2]


def write_piston(runs):
    header = ["scheme", "d/dx", "H / H_Biesel 2d", "H / H_Biesel 3d"] + COMMON
    return write_page(
        "piston", "Piston wavemaker against Biesel",
        "Mean crest-to-trough height over periods 4-7 at the gauges 2 d and 3 d from the "
        "paddle, over the target 0.1 d that set the stroke (Biesel's transfer function); most "
        "particles outside a wall in any snapshot and the deepest of them behind it (in dx); "
        "near-wall roughness over periods 4-7 (over "
        "rho0 g d); wall time.", header, collect(runs, "piston", piston_measure, header))


def square_measure(ds, label, res, runs):
    from sphbc.analysis.moving import square_drag
    try:
        d = square_drag(ds)
        t = ds["time"].values
        rho = ds["rho"].values[(t >= 1.2) & (t <= 8.0)]  # snapshots in the window
        creep = 100 * (float(np.nanmean(rho)) / float(ds.attrs["rho0"]) - 1.0)
        late = square_drag(ds, 2.5, 8.0)  # after the start-up's acoustic reflection
        late_ratio = late.get("surface_mean", math.nan) / late["ref_mean"]
        return (1.2, 8.0), [d["rms_over_mean"], d["mean"],
                            d.get("surface_rms_over_mean", math.nan),
                            d.get("surface_mean", math.nan),
                            late.get("surface_rms_over_mean", math.nan), late_ratio,
                            d["ref_mean"],
                            d["viscous_mean"], d["ref_viscous_mean"], d["peak_hz"],
                            float(ds.attrs["c0"]), creep]
    except (ValueError, KeyError):
        return (1.2, 8.0), [math.nan] * 12


def write_square(runs):
    header = ["scheme", "D/dx", "Cd RMS / mean", "Cd mean", "surface Cd RMS / mean",
              "surface Cd mean", "surface RMS / mean after 2.5 s",
              "surface / reference after 2.5 s", "reference mean",
              "Cd_v mean", "reference Cd_v", "noise peak Hz", "c0", "mean rho %"] + COMMON
    return write_page(
        "square", "Moving square (SPHERIC 6, Re 100): drag against the reference",
        "Cd = -F_x / (0.5 rho0 U^2 D) from the loads on the square (pressure and viscous "
        "parts); its RMS difference from the reference (Cd_p + Cd_v) over t in [1.2, 8] s over "
        "the reference's mean there; the same with the pressure part from the surface "
        "(the probed pressure integrated over the leading face less the trailing face, "
        "sphbc.analysis.moving.surface_drag; the viscous part from the loads); the means; "
        "over t in [2.5, 8] s (after the start-up's sound wave has come back from the box's "
        "far end) the surface RMS over the reference's mean and the surface mean over the "
        "reference's; the viscous part's "
        "means; the frequency of the largest peak of the spectrum of the loads' Cd less "
        "the reference over [1.2, 8] s (a "
        "closed box rings at multiples of c0 / (2 L), L = 10 m) and the run's c0 [m/s]; "
        "the fluid's mean density over the window's snapshots, rho / rho0 - 1 in %; "
        "most particles outside a wall in any snapshot and the deepest (in dx); "
        "near-wall roughness (over rho0 U^2); wall time.", header,
        collect(runs, "square", square_measure, header))


def sloshing_measure(ds, label, res, runs):
    from sphbc.analysis.moving import first_impact, sloshing_peaks
    T = json.loads(ds.attrs["case_params"])["period"]
    peak, period = first_impact(ds)
    return (T, float(ds["probe_time"].values[-1])), \
        [peak / 100.0, period] + [p / 100.0 for p in sloshing_peaks(ds)]


def write_sloshing(runs):
    header = ["scheme", "H/dx", "first impact", "its period", "peak 2", "peak 3", "peak 4",
              "peak 5"] + COMMON
    return write_page(
        "sloshing", "Rolled tank (SPHERIC 10 geometry): sensor 1",
        "Largest pressure [mbar] at sensor 1 (left wall, still-water level, riding with the "
        "tank; the core's Shepard probe) in roll periods 2 to 5 (period 1 is the ramp); the "
        "first impact peak: the first of them above 2 rho0 g H (18.2 mbar), and its period; "
        "most particles outside a wall and the deepest (in dx); near-wall roughness after "
        "the ramp (over rho0 g H); "
        "wall time.", header, collect(runs, "sloshing", sloshing_measure, header))


# ------------------------------------------------------------------------ figures
def figures(runs, kind):
    from sphbc.analysis.moving_plots import animation, drag_figure, snapshots_figure
    from sphbc.io.runfile import open_run
    res = RESOLUTIONS[kind][0]
    chosen = {s: open_run(runs[f"{kind}-{s}-{res}"][0]) for s in SCHEMES
              if runs.get(f"{kind}-{s}-{res}", (None,))[0] is not None}
    if not chosen:
        return
    when = {"tank": 2.0, "piston": 9.0, "square": 6.0, "sloshing": 4.0}[kind]
    box = {"piston": (0.0, 3.0, -0.05, 0.75), "square": (0.0, 10.0, 0.0, 5.0)}.get(kind)
    vmax = {"tank": 2.0, "piston": 1.2, "square": 1.0, "sloshing": 2.0}[kind]
    snapshots_figure(chosen, when, FOLDER / f"{kind}.png", vmax=vmax, box=box,
                     size=3.0 if kind == "sloshing" else 2.0)
    if kind == "square" and "adami" in chosen:
        animation(chosen["adami"], FOLDER / "square-adami.gif", vmax=vmax, box=box)
        # adami's runs at the finest resolution run (D/dx 40 with --square-40), so that
        # each line can be read
        adami = {n: path for n, (path, _) in runs.items()
                 if n.startswith("square-adami") and "pb-" not in n and path is not None}
        finest = max(split(n)[1] for n in adami)
        done = {n[len("square-"):]: open_run(path) for n, path in adami.items()
                if split(n)[1] == finest}
        drag_figure({n: ds for n, ds in done.items() if ds.attrs["status"] == "completed"},
                    FOLDER / "square-drag.png")


def write_headline(tank, piston, square, sloshing):
    """headline.md (studies/RESULTS.md's block): per scheme, each case's measure at its
    finest completed resolution (that resolution in brackets), else how its runs ended."""
    def pick(rows, scheme, col, res=None):
        mine = [r for r in rows if r[0] == scheme and (res is None or r[1] == res)]
        done = [r for r in mine if r[-1] == "completed"]
        if done:
            r = max(done, key=lambda r: r[1])
            return f"{_fmt(r[col])} ({r[1]})"
        if not mine:
            return "-"
        status = str(max(mine, key=lambda r: r[1])[-1])
        return "refused" if status.startswith("refused") else status.split(" at ")[0]
    body = [[s, pick(tank, s, 4, 40), pick(piston, s, 2), pick(square, s, 2),
             pick(sloshing, s, 2)] for s in SCHEMES]
    (FOLDER / "headline.md").write_text("\n".join(
        ["# Moving walls in brief", "",
         "Accelerated tank: error against g + a minus the still-tank error [pp] at H/dx 40; "
         "piston: wave height over Biesel's at 2 d; moving square: Cd RMS over the reference "
         "mean; rolled tank: sensor 1's first impact peak [mbar]; each at its finest "
         "completed resolution (in brackets).", ""]
        + table(["scheme", "tank diff pp", "piston H/H_B", "square Cd RMS", "sloshing peak"],
                body)) + "\n")


WRITERS = {"tank": write_tank, "piston": write_piston, "square": write_square,
           "sloshing": write_sloshing}  # each case kind's table


def rows_from_page(kind):
    """The rows of ``kind``'s table as its page prints them (numbers read back as numbers,
    "-" as NaN): what the headline needs of a case whose runs are not here."""
    from readmes import parse_tables

    def value(cell):
        try:
            return math.nan if cell == "-" else float(cell)
        except ValueError:
            return cell
    return [[cells[0], int(cells[1])] + [value(c) for c in cells[2:]]
            for cells in parse_tables(FOLDER / f"{kind}.md")[0]["rows"]]


def tables_only(only=None):
    """Rewrite the tables and figures from the runs in studies/out/moving (the long runs
    included), running nothing: every case's, or ``only`` that one's, the others' rows read
    back from their pages for the headline."""
    rows = {}
    for kind in ("tank", "piston", "square", "sloshing"):
        if only not in (None, kind):
            rows[kind] = rows_from_page(kind)
            continue
        runs = run_all(configs(kind, True), None, True, set())
        rows[kind] = WRITERS[kind](runs)
        figures(runs, kind)
    write_headline(rows["tank"], rows["piston"], rows["square"], rows["sloshing"])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--only", choices=("tank", "piston", "square", "sloshing"))
    parser.add_argument("--piston-40", action="store_true",
                        help="also the piston at d/dx 40 for adami, dbc, mdbc (about an hour "
                        "each on two cores)")
    parser.add_argument("--square-40", action="store_true",
                        help="also the moving square at D/dx 40")
    parser.add_argument("--schemes", default=",".join(SCHEMES),
                        help="only these schemes' runs (comma separated; the tables list "
                        "every run in studies/out/moving)")
    parser.add_argument("--tables", action="store_true",
                        help="rewrite the tables and figures from the runs there, running "
                        "nothing (with --only, that case's; the headline reads the others' "
                        "pages)")
    args = parser.parse_args(argv)
    FOLDER.mkdir(exist_ok=True)
    if args.tables:
        return tables_only(args.only)
    kinds = [args.only] if args.only else ["tank", "piston", "square", "sloshing"]
    rows = {}
    for kind in kinds:
        long_runs = {"piston": args.piston_40, "square": args.square_40}.get(kind, False)
        runs = run_all(configs(kind, long_runs), args.workers, args.reuse,
                       set(args.schemes.split(",")))
        rows[kind] = WRITERS[kind](runs)
        figures(runs, kind)
        print((FOLDER / f"{kind}.md").read_text())
    if not args.only:
        write_headline(rows["tank"], rows["piston"], rows["square"], rows["sloshing"])


if __name__ == "__main__":
    sys.exit(main())
