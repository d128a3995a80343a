"""Reproduce the seed paper's comparisons, one command each (issue 3).

    python studies/paper_comparison.py dambreak    [--resolution 40]  # Fig. 3 and 4, every scheme
    python studies/paper_comparison.py walls       [--resolution 80]  # adami, dbc, mdbc, marrone
    python studies/paper_comparison.py obstacle    [--resolution 40]  # Fig. 5
    python studies/paper_comparison.py hydrostatic [--resolution 40]
    python studies/paper_comparison.py surge       [--resolution 40]  # Martin & Moyce front
    python studies/paper_comparison.py resolution                     # H/dx 20, 40, 80
    python studies/paper_comparison.py options     [--resolution 40] [--scheme monaghan]  # variants
    python studies/paper_comparison.py wall        [--resolution 40]  # where P1 is lost
    python studies/paper_comparison.py sensors     [--resolution 40]  # Lobovsky's 4 sensors
    python studies/paper_comparison.py sampling    [--resolution 40]  # how P1 is read

Every study runs its schemes side by side with :func:`sphbc.study.compare` (two worker
processes, one numba thread each) into ``studies/out/<study>-<resolution>/`` (netCDF,
metrics.csv/md, figures; not committed) and copies the metrics table and the figures to
the study's folder, ``studies/<folder>/`` (committed; :func:`study_folder` names it, the
folder's README.md shows them).  ``--reuse`` tabulates runs that already exist instead of
running them again.  ``python studies/readmes.py`` then refreshes the READMEs' tables.
"""
import argparse
import math
import json
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "out"
# a table's name (its first word) -> the study folder it is written to, where they differ
FOLDERS = {"walls": "dambreak"}


def study_folder(name):
    """The folder under studies/ that a table or figure named ``name`` belongs to:
    'dambreak-40' -> studies/dambreak, 'walls-80' -> studies/dambreak, 'options-adami-40'
    -> studies/options."""
    first = name.split("-", 1)[0]
    return HERE / FOLDERS.get(first, first)
SEED_SCHEMES = ["monaghan", "liu-shao", "mirror"]
WALLS_TODAY = ["adami", "dbc", "mdbc", "marrone"]  # beyond the seed: what users run today
SCHEMES = SEED_SCHEMES + WALLS_TODAY

# monaghan's open choices (Monaghan 1994 fixes none of them for this case): strength D,
# exponents p1, p2 and wall-particle spacing
MONAGHAN_VARIANTS = [
    ("default", {}),
    ("D 1 gH", {"scheme.D_over_gH": 1.0}),
    ("D 20 gH", {"scheme.D_over_gH": 20.0}),
    ("p1, p2 = 6, 4", {"scheme.p1": 6.0}),
    ("p1, p2 = 4, 2", {"scheme.p1": 4.0, "scheme.p2": 2.0}),
    ("spacing dx/8", {"scheme.spacing_over_dx": 0.125}),
]
TRIXI_NUMERICS = {"scheme.slip": "free-slip", "h_over_dx": 2.0, "alpha": 0.01, "eos_gamma": 1.0,
                  "delta_hydrostatic": False, "scheme.pressure_offset": 0.0}
# the options study: one change at a time from the defaults, per scheme: (label, settings)
OPTIONS = {"liu-shao": [
    ("default", {}),
    ("delta off", {"delta": 0.0}),
    ("MLS", {"scheme.interpolation": "mls"}),
    ("no-slip", {"scheme.slip": "no-slip"}),
    ("full-cell wall row", {"scheme.wall_row_weight": 1.0, "scheme.ghost_offset": 1.0}),
    ("trapezoid wall row", {"scheme.wall_row_weight": 0.5, "scheme.ghost_offset": 1.0}),
    ("normal force", {"scheme.direction": "normal"}),
    ("coef 0.001", {"scheme.coef": 0.001}),
    ("coef 0.0001", {"scheme.coef": 0.0001}),
], "monaghan": MONAGHAN_VARIANTS + [
    # the core's divergence guard relaxed (not a scheme option): what the variants do when
    # the first impact's transient compression is not allowed to stop them
    (("guard 20 %" if label == "default" else f"{label}, guard 20 %"),
     {**settings, "max_density_change": 0.2}) for label, settings in MONAGHAN_VARIANTS] + [
    # a stiffer fluid (not a scheme option either): the first impact's compression is a
    # water hammer of order u/c0, so it should shrink as c0 grows
    ("c0 25 sqrt(gH)", {"c0_factor": 25.0}),
    ("c0 30 sqrt(gH)", {"c0_factor": 30.0})] + [
    # a dissipative wall (scheme option, Monaghan & Kajtar 2009): the r^-12 wall returns a
    # particle elastically, the wall viscosity brakes its approach along the normal
    ("wall viscosity 0.4", {"scheme.wall_alpha": 0.4}),
    ("wall viscosity 1", {"scheme.wall_alpha": 1.0})],
    # adami: TrixiParticles' pressure offset against penetration, and TrixiParticles' WCSPH
    # numerics (validation run's meta block: free slip, h = 2 dx, alpha 0.01, linear EOS,
    # Molteni-Colagrossi diffusion without the hydrostatic correction), the code-to-code check
    "adami": [
    ("pressure offset 0 (the paper's wall)", {"scheme.pressure_offset": 0.0}),
    ("pressure offset 0.02", {"scheme.pressure_offset": 0.02}),
    ("default (pressure offset 0.1)", {}),
    ("TrixiParticles numerics", TRIXI_NUMERICS),
    ("TrixiParticles numerics, offset 0.02", {**TRIXI_NUMERICS, "scheme.pressure_offset": 0.02}),
    ("TrixiParticles numerics, offset 0.1", {**TRIXI_NUMERICS, "scheme.pressure_offset": 0.1}),
]}


WORKERS = 2


def _runs(case, schemes, out_dir, reuse, **config):
    """{scheme: path} and {scheme: refusal}: run what is missing (or everything)."""
    from sphbc.study import run_schemes
    from sphbc.cases import case_label
    existing = {s: str(out_dir / f"{case_label(case)}-{s}.nc") for s in schemes}
    done = {s: p for s, p in existing.items() if reuse and Path(p).exists()}
    todo = [s for s in schemes if s not in done]
    paths, refused = run_schemes(case, todo, out_dir, workers=WORKERS if WORKERS > 1 else None,
                                 threads=1, **config) \
        if todo else ({}, {})
    paths.update(done)
    return {s: paths[s] for s in schemes if s in paths}, refused


def _tabulate(paths, refused, out_dir, name, times):
    """Combine, write metrics and figures, copy them to the study's folder."""
    from sphbc.study import summarise
    _, _, pngs = summarise(paths, refused, out_dir, times)
    folder = study_folder(name)
    folder.mkdir(exist_ok=True)
    shutil.copy(out_dir / "metrics.md", folder / f"{name}.md")
    print((out_dir / "metrics.md").read_text())
    for png in pngs:
        target = folder / f"{name}-{Path(png).name.split('-', 1)[1]}"
        shutil.copy(png, target)
        print(f"figure: {target.relative_to(HERE.parent)}")


def _write_table(name, lines, refused):
    """Write a study's markdown ``lines`` (and the schemes that refused) to its folder."""
    lines = lines + [f"\n{s}: refused ({why})" for s, why in refused.items()]
    folder = study_folder(name)
    folder.mkdir(exist_ok=True)
    target = folder / name
    target.write_text("\n".join(lines) + "\n")
    print(target.read_text())


def _run_configs(configs):
    """Run configs on a local dask cluster of WORKERS processes, one numba thread each
    (``sphbc.fanout``; each run writes its own file); stop on a run that failed."""
    from sphbc.fanout import fan_out
    for outcome in fan_out(configs, [Path(c["out"]).name for c in configs],
                           workers=WORKERS if WORKERS > 1 else None, threads=1):
        if not outcome.path:
            sys.exit(f"{outcome.label}: {outcome.refused or outcome.failed}")


def _reference(name):
    """A reference curve (sphbc/reference or SPHBC_REFERENCE_DIR) as {column: array}."""
    from sphbc.metrics import required_reference
    return required_reference(name)


def study_compare(args, case, schemes, times, t_end=None, settings=None, dt_out=0.01):
    name = f"{args.study}-{args.resolution}"
    out_dir = OUT / name
    paths, refused = _runs(case, schemes, out_dir, args.reuse, resolution=args.resolution,
                           t_end=t_end, dt_out=dt_out, settings=settings or {})
    _tabulate(paths, refused, out_dir, name, times)


def study_options(args):
    """One scheme (``--scheme``, default liu-shao) with one option changed at a time, on the
    dam break; table ``options-<scheme>-<resolution>.md``."""
    scheme = args.scheme
    name = f"options-{scheme}-{args.resolution}"
    out_dir = OUT / name
    options = OPTIONS[scheme]
    paths = {label: out_dir / f"dambreak-{scheme}-{_slug(label)}.nc" for label, _ in options}
    todo = [{"case": "dambreak", "scheme": scheme, "resolution": args.resolution,
             "settings": settings, "threads": 1, "out": str(paths[label])}
            for label, settings in options if not (args.reuse and paths[label].exists())]
    _run_configs(todo)
    import xarray as xr
    from sphbc.study import run_metrics, write_table
    rows = [{"variant": label, "settings": json.dumps(settings),
             **run_metrics(xr.open_dataset(paths[label]))} for label, settings in options]
    out_dir.mkdir(parents=True, exist_ok=True)
    write_table(rows, out_dir)
    study_folder(name).mkdir(exist_ok=True)
    shutil.copy(out_dir / "metrics.md", study_folder(name) / f"{name}.md")
    print((out_dir / "metrics.md").read_text())


def _slug(label):
    """A variant label as a file-name part: 'p1, p2 = 6, 4' -> 'p1_p2_6_4'."""
    return "_".join("".join(c if c.isalnum() or c in ".-" else " " for c in label).split())


BUCHNER_P1 = "buchner2002_P1.csv"
WALL_HEIGHTS = (0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.20, 0.24, 0.30)
WINDOWS = ((2.5, 3.4), (3.4, 5.6))  # t*: the impact, and the run-up that follows


def study_wall(args):
    """Where the dam-break P1 deficit comes from: P1 sampled 0-3 dx inside the fluid (and the
    scheme's own wall load), the wall pressure against height during the impact, the fluid
    pressure against distance from the wall at P1's height (the near-wall layers), and the
    incoming layer's depth against Ritter's shallow-water solution."""
    import numpy as np
    import xarray as xr
    from sphbc import metrics as M
    from sphbc.cases import DAMBREAK, G, RHO0
    depth, wall_x = DAMBREAK["H"].default, DAMBREAK["tank_length"].default
    gate_x = DAMBREAK["column_width"].default
    res = args.resolution
    dx = depth / res
    probes = {f"P1+{k}dx": (wall_x - k * dx, 0.16) for k in (1, 2, 3)}
    probes.update({f"W{y:.2f}": (wall_x, y) for y in WALL_HEIGHTS})
    out_dir = OUT / f"wall-{res}"
    paths, refused = _runs("dambreak", SCHEMES, out_dir, args.reuse, resolution=res,
                           dt_out=0.02, probes=probes)
    ref = M.required_reference(BUCHNER_P1)
    tr, pr = ref["t_nd"], ref["p_nd"]
    runs = {s: xr.open_dataset(p) for s, p in paths.items()}

    def window_mean(t, p, t0, t1):
        sel = (t >= t0) & (t < t1)
        return float(np.nanmean(p[sel])) if sel.any() else float("nan")

    lines = [f"# Where P1 is lost (dam break, H/dx {res})", "",
             "Command: `python studies/paper_comparison.py wall --resolution "
             f"{res}`.  Raw probe p* = p/(rho0 g H) against t* = t sqrt(g/H).", ""]
    lines += ["## P1 sampled k dx inside the fluid (same height 0.160 m)", "",
              "| scheme | status | sample | RMS vs Buchner t* [2, 5.6] | "
              + " | ".join(f"mean bias t* [{a}, {b}]" for a, b in WINDOWS) + " |",
              "|---|---|---|---|" + "---|" * len(WINDOWS)]
    for s, ds in runs.items():
        samples = [(f"{k} dx", name, "probe_p") for k, name in
                   enumerate(["P1"] + [f"P1+{k}dx" for k in (1, 2, 3)])]
        if "probe_p_scheme" in ds:
            samples.append(("wall load (own)", "P1", "probe_p_scheme"))
        for label, name, var in samples:
            t, p = M.probe_series(ds, name, var=var)
            rms = M.rms_against(t, p, tr, pr)
            bias = [window_mean(tr, np.interp(tr, t, p, right=np.nan) - pr, a, b)
                    for a, b in WINDOWS]
            lines.append(f"| {s} | {ds.attrs['status']} | {label} | {rms:.3f} | "
                         + " | ".join(f"{v:+.3f}" for v in bias) + " |")
    lines += ["", "## Wall pressure against height during the impact (mean p* over the window)",
              "", "Buchner's P1 (y = 0.160 m) over the same windows is the last row.", ""]
    impact = ((2.5, 2.7), (2.7, 2.9), (2.9, 3.1), (3.1, 3.4))
    for s, ds in runs.items():
        own = "probe_p_scheme" in ds
        heads = [f"t* [{a}, {b}]" for a, b in impact]
        heads += [f"own t* [{a}, {b}]" for a, b in impact] if own else []
        lines += [f"**{s}**" + (" (probe, then the scheme's own wall load)" if own else ""), "",
                  "| y [m] | " + " | ".join(heads) + " |", "|---|" + "---|" * len(heads)]
        for y in WALL_HEIGHTS:
            cells = []
            for var in ("probe_p", "probe_p_scheme") if own else ("probe_p",):
                t, p = M.probe_series(ds, f"W{y:.2f}", var=var)
                cells += [f"{window_mean(t, p, a, b):.2f}" for a, b in impact]
            lines.append(f"| {y:.2f} | " + " | ".join(cells) + " |")
        ref_cells = [f"{window_mean(tr, pr, a, b):.2f}" for a, b in impact]
        lines.append("| Buchner P1 | " + " | ".join(ref_cells * (2 if own else 1)) + " |")
        lines.append("")
    lines += ["## Fluid pressure against distance from the wall at P1's height", "",
              "Mean p* of the fluid particles with 0.13 < y < 0.19 m, by distance d from the "
              "right wall, over the snapshots in t = [1.0, 1.4] s (t* 4.0-5.7).", "",
              "| scheme | " + " | ".join(f"d/dx [{k}, {k + 1})" for k in range(6)) + " |",
              "|---|" + "---|" * 6]
    rho_g_h = RHO0 * G * depth
    for s, ds in runs.items():
        snaps = ds.sel(time=slice(1.0, 1.4))
        d = (wall_x - snaps.x.values) / dx
        y, p = snaps.y.values, snaps.p.values / rho_g_h
        band = (y > 0.13) & (y < 0.19)
        cells = []
        for k in range(6):
            sel = band & (d >= k) & (d < k + 1)
            cells.append(f"{np.nanmean(p[sel]):.2f}" if sel.any() else "--")
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    lines += ["", "## The incoming layer against the shallow-water (Ritter 1892) solution", "",
              "Depth = fluid volume per unit length (particle count x dx^2 over 0.1 m bins); "
              "Ritter: h = (2 sqrt(gH) - (x - 1.2 m)/t)^2 / (9 g) ahead of the gate, valid until "
              "the wave reflected from the left wall arrives (t* 2 at the gate).", ""]
    c = math.sqrt(G * depth)
    bins = np.arange(1.6, 3.21, 0.2)
    for t_star in (1.5, 2.0, 2.4):
        lines += [f"**t* = {t_star}**", "",
                  "| x [m] | " + " | ".join(f"{x:.1f}" for x in bins) + " |",
                  "|---|" + "---|" * len(bins)]
        for s, ds in runs.items():
            snap = ds.sel(time=t_star * math.sqrt(depth / G), method="nearest")
            t = float(snap.time)
            x = snap.x.values
            cells = [f"{np.sum(np.abs(x - xb) < 0.05) * dx * dx / 0.1:.3f}" for xb in bins]
            lines.append(f"| {s} (t = {t:.2f} s) | " + " | ".join(cells) + " |")
        t = t_star * math.sqrt(depth / G)
        ritter = [max(2 * c - (xb - gate_x) / t, 0.0) ** 2 / (9 * G) for xb in bins]
        lines.append(f"| Ritter (t = {t:.3f} s) | " + " | ".join(f"{h:.3f}" for h in ritter)
                     + " |")
        lines.append("")
    _write_table(f"wall-{res}.md", lines, refused)


# Lobovsky et al. (2014) ran the same geometry at H = 0.3 m (tank 1.61 m, column 0.6 x 0.3 m)
# with sensors 3, 15, 30 and 80 mm above the floor; Froude scaling to H = 0.6 m doubles the
# heights, and the 4th lands on Buchner's P1 (y/H = 0.267).  De Courcy et al. (2024) ran
# incompressible delta-SPH with probes at the same scaled heights.
SENSORS = (("S1", 0.006), ("S2", 0.030), ("S3", 0.060), ("S4", 0.160))
# windows of the time-mean tables: arrival, impact, run-up, fall, after
MEAN_WINDOWS = ((2.5, 2.8), (2.8, 3.2), (3.2, 3.6), (3.6, 4.5), (4.5, 5.6))


def study_sensors(args):
    """The dam-break wall pressure at Lobovsky's four sensor heights (Froude-scaled), against
    his experiment, De Courcy's delta-SPH, TrixiParticles' WCSPH and EDAC results and (at S4 =
    P1's height) Buchner's experiment and Marrone's delta-SPH."""
    import xarray as xr
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sphbc import metrics as M
    from sphbc.cases import DAMBREAK
    wall_x, depth = DAMBREAK["tank_length"].default, DAMBREAK["H"].default
    res = args.resolution
    probes = {name: (wall_x, y) for name, y in SENSORS}
    out_dir = OUT / f"sensors-{res}"
    paths, refused = _runs("dambreak", SCHEMES, out_dir, args.reuse, resolution=res,
                           dt_out=0.02, probes=probes)
    runs = {s: xr.open_dataset(p) for s, p in paths.items()}
    refs, other_sph = {}, {}  # RMS columns; rows only
    for k, (name, _) in enumerate(SENSORS, start=1):
        refs[name] = {"Lobovsky 2014 (exp.)": _reference(f"lobovsky2014_H300_sensor{k}.csv"),
                      "De Courcy 2024 (SPH)": _reference(f"decourcy2024_SPH_P{k}.csv")}
        # TrixiParticles' own validation results at De Courcy's sensor heights
        other_sph[name] = {f"TrixiParticles {m} H/dx {n} (SPH)":
                           _reference(f"trixiparticles_{m}_H{n}_{name}.csv")
                           for m in ("WCSPH", "EDAC") for n in (40, 80)}
    refs["S4"]["Buchner 2002 (exp.)"] = _reference("buchner2002_P1.csv")
    marrone = _reference("marrone2011_deltaSPH_P1.csv")  # the curve the issue's P1 target is from
    for n in (40, 80):
        other_sph["S4"][f"Marrone 2011 delta-SPH H/dx {n} (SPH)"] = {
            "t_nd": marrone["t_nd"], "p_nd": marrone[f"p_H_dx{n}"]}
    # code to code: TrixiParticles' WCSPH and EDAC at this run's H/dx (or at 40 in the figure)
    trixi_res = res if res in (40, 80) else None
    same_res = {name: {m: other_sph[name][f"TrixiParticles {m} H/dx {trixi_res} (SPH)"]
                       for m in ("WCSPH", "EDAC")} for name, _ in SENSORS} if trixi_res else {}
    code_rows = {}

    def row(label, t, p, ref):
        first_max, at = M.window_max(t, p, 2.0, 4.0)
        rms = [M.rms_against(t, p, r["t_nd"], r["p_nd"]) for r in ref.values()]
        return (f"| {label} | {M.impact_onset(t, p):.3f} | {first_max:.3f} at {at:.2f} | "
                + " | ".join(f"{v:.3f}" for v in rms) + " |")

    def means(label, t, p):
        return (f"| {label} | " + " | ".join(f"{M.time_mean(t, p, a, b):.2f}"
                                             for a, b in MEAN_WINDOWS) + " |")

    lines = [f"# The wall pressure at Lobovsky's sensor heights (dam break, H/dx {res})", "",
             f"Command: `python studies/paper_comparison.py sensors --resolution {res} "
             f"--schemes {','.join(SCHEMES)}`.  "
             "Raw p* = p/(rho0 g H) against t* = t sqrt(g/H); onset = first p* > 0.1; first "
             "maximum over t* [2, 4]; RMS over the reference's points in t* [2, 5.6].  "
             "Lobovsky's curves are one representative event (his peak event 5).  "
             "Time means: every signal linearly interpolated and averaged over the window "
             "(`sphbc.metrics.time_mean`), so a digitised curve's point density does not "
             "weight it.", ""]
    ref_style = {"Lobovsky 2014 (exp.)": dict(color="0.55", lw=0.7),
                 "De Courcy 2024 (SPH)": dict(color="tab:blue", lw=1.4),
                 "Buchner 2002 (exp.)": dict(color="black", lw=1.4)}
    trixi_label = f"TrixiParticles WCSPH H/dx {trixi_res or 40} (SPH)"
    fig, axes = plt.subplots(len(SENSORS), max(len(runs), 1), sharex=True, sharey="row",
                             figsize=(4.2 * max(len(runs), 1), 2.4 * len(SENSORS)),
                             squeeze=False)
    for row_k, (name, y) in enumerate(SENSORS):
        ref, others = refs[name], other_sph[name]
        lines += [f"## {name}: y = {y:.3f} m (y/H = {y / depth:.3f})", "",
                  "| signal | onset t* | first max | "
                  + " | ".join(f"RMS vs {label}" for label in ref) + " |",
                  "|---|---|---|" + "---|" * len(ref)]
        lines += [row(label, r["t_nd"], r["p_nd"], ref) for label, r in {**ref, **others}.items()]
        mean_lines = [means(label, r["t_nd"], r["p_nd"]) for label, r in {**ref, **others}.items()]
        for col, (s, ds) in enumerate(runs.items()):
            ax = axes[row_k, col]
            for label, r in ref.items():
                ax.plot(r["t_nd"], r["p_nd"], label=label, **ref_style[label])
            ax.plot(others[trixi_label]["t_nd"], others[trixi_label]["p_nd"], color="tab:green",
                    lw=1.0, label=trixi_label)
            for var, what, color in (("probe_p", "probe", "tab:red"),
                                     ("probe_p_scheme", "own wall load", "tab:purple")):
                if var not in ds:
                    continue
                t, p = M.probe_series(ds, name, var=var)
                label = f"{s} {what} ({ds.attrs['status']})"
                lines.append(row(label, t, p, ref))
                mean_lines.append(means(f"{s} {what}", t, p))
                if same_res:
                    done = ds.attrs["status"] == "completed"  # else it stops before t* 2
                    code_rows.setdefault(label, []).append(" / ".join(
                        f"{M.rms_against(t, p, r['t_nd'], r['p_nd']):.3f}" if done else "-"
                        for r in same_res[name].values()))
                ax.plot(t, p, color=color, lw=0.8, label=f"{s} {what}")
            ax.set_xlim(2.0, 6.0)
            ax.set_ylim(-0.5, 2.5 if row_k < len(SENSORS) - 1 else 1.5)
            if row_k == 0:
                ax.set_title(s)
            if col == 0:
                ax.set_ylabel(f"{name} p* (y = {y:.3f} m)")
            if row_k == len(SENSORS) - 1:
                ax.set_xlabel("t* = t sqrt(g/H)")
                ax.legend(fontsize=6, loc="upper left")
        lines += ["", f"Time-mean p* at {name}:", "",
                  "| signal | " + " | ".join(f"t* [{a}, {b})" for a, b in MEAN_WINDOWS) + " |",
                  "|---|" + "---|" * len(MEAN_WINDOWS)] + mean_lines + [""]
    if same_res:
        spread = [M.rms_against(r["EDAC"]["t_nd"], r["EDAC"]["p_nd"], r["WCSPH"]["t_nd"],
                                r["WCSPH"]["p_nd"]) for r in same_res.values()]
        lines += [f"## Code to code: against TrixiParticles at the same resolution (H/dx {res})",
                  "", "RMS over t* [2, 5.6] at TrixiParticles' samples (every 0.01 t*), "
                  "against its WCSPH / EDAC result.  The last row is how far its two "
                  "formulations are from each other.", "",
                  "| signal | " + " | ".join(name for name, _ in SENSORS) + " |",
                  "|---|" + "---|" * len(SENSORS)]
        lines += [f"| {label} | " + " | ".join(cells) + " |" for label, cells in code_rows.items()]
        lines += ["| TrixiParticles EDAC vs WCSPH | " + " | ".join(f"{v:.3f}" for v in spread)
                  + " |", ""]
    # the surge front before the impact, against TrixiParticles' largest fluid x
    levels = (2.0, 2.5, 3.0, 3.1, 3.2)
    fronts = {}
    for m in ("WCSPH", "EDAC"):
        for n in (40, 80):
            r = _reference(f"trixiparticles_{m}_H{n}_front.csv")
            fronts[f"TrixiParticles {m} H/dx {n} (SPH)"] = (r["t_nd"], r["x_m"])
    for s, ds in runs.items():
        tstar = ds["probe_time"].values * math.sqrt(float(ds.attrs["g"]) / float(ds.attrs["H"]))
        fronts[f"{s} front_x ({ds.attrs['status']})"] = (tstar, ds["front_x"].values)
    lines += ["## Surge front: t* at which it reaches x", "",
              "Ours: `front_x` (largest x of the fluid with y < 3 dx, every probe_dt); "
              "TrixiParticles: the largest x of all its fluid particles (every 0.01 t*).  "
              "Linear interpolation between samples (`sphbc.metrics.crossing_time`).", "",
              "| front | " + " | ".join(f"x = {x} m" for x in levels) + " |",
              "|---|" + "---|" * len(levels)]
    lines += [f"| {label} | " + " | ".join(f"{M.crossing_time(t, x, level):.3f}"
                                           for level in levels) + " |"
              for label, (t, x) in fronts.items()]
    lines.append("")
    fig.tight_layout()
    study_folder("sensors").mkdir(exist_ok=True)
    png = study_folder("sensors") / f"sensors-{res}.png"
    fig.savefig(png, dpi=100)
    _write_table(f"sensors-{res}.md", lines, refused)
    print(f"figure: {png.relative_to(HERE.parent)}")


# how P1 is read (the flow is the same in every variant; only the probe changes): the
# issue's point probe with the simulation's kernel, negative pressure clipped, a kernel twice
# as wide, and both -- TrixiParticles' dam-break sensor (validation/dam_break_2d/sensors.jl)
SAMPLING_VARIANTS = [
    ("point, h (default)", {}),
    ("clipped", {"probe_clip": True}),
    ("2h", {"probe_h_factor": 2.0}),
    ("2h, clipped (TrixiParticles)", {"probe_h_factor": 2.0, "probe_clip": True}),
]


def study_sampling(args):
    """The dam-break P1 read four ways (``SAMPLING_VARIANTS``) from runs that differ only in
    their probe settings: onset, first maximum and RMS against Buchner, Lobovsky's sensor 4
    and TrixiParticles' WCSPH and EDAC (same H/dx), and time means per window."""
    import xarray as xr
    from sphbc import metrics as M
    res = args.resolution
    out_dir = OUT / f"sampling-{res}"
    variants = [v for v in SAMPLING_VARIANTS
                if not args.variants or v[0] in args.variants.split(";")]
    paths = {(s, label): out_dir / f"dambreak-{s}-{_slug(label)}.nc"
             for s in SCHEMES for label, _ in variants}
    # the default snapshot interval, so that the step sequence (snapshots shorten the step to
    # land on them) and hence the flow is the dam-break study's
    todo = [{"case": "dambreak", "scheme": s, "resolution": res, "settings": settings,
             "threads": 1, "out": str(paths[s, label])}
            for s in SCHEMES for label, settings in variants
            if not (args.reuse and paths[s, label].exists())]
    out_dir.mkdir(parents=True, exist_ok=True)
    _run_configs(todo)
    refs = {"Buchner": _reference("buchner2002_P1.csv"),
            "Lobovsky S4": _reference("lobovsky2014_H300_sensor4.csv")}
    if res in (40, 80):
        refs.update({f"TrixiParticles {m}": _reference(f"trixiparticles_{m}_H{res}_S4.csv")
                     for m in ("WCSPH", "EDAC")})
    heads = ["onset t*", "first max [2, 4]"] + [f"RMS vs {k}" for k in refs] + [
        f"mean t* [{a}, {b})" for a, b in MEAN_WINDOWS]
    lines = [f"# How P1 is read (dam break, H/dx {res})", "",
             f"Command: `python studies/paper_comparison.py sampling --resolution {res}`.  "
             "Each scheme is run once per probe variant; the variants change only the probe "
             "(`probe_h_factor`, `probe_clip`), not the flow.  Raw p* = p/(rho0 g H) at "
             "(3.22, 0.160) m against t* = t sqrt(g/H); onset = first p* > 0.1; RMS over the "
             "reference's points in t* [2, 5.6]; time means as in the sensors study.  "
             "TrixiParticles' sensor: Shepard mean of fluid pressure, smoothing length twice the "
             "simulation's, negative pressure clipped, over an 8.4 mm wall segment (a point here).",
             "", "| signal | status | " + " | ".join(heads) + " |",
             "|---|---|" + "---|" * len(heads)]

    def cells(t, p):
        out = [f"{M.impact_onset(t, p):.3f}", f"{M.window_max(t, p, 2.0, 4.0)[0]:.3f}"]
        out += [f"{M.rms_against(t, p, r['t_nd'], r['p_nd']):.3f}" if t[-1] >= 5.6 else "--"
                for r in refs.values()]
        return out + [f"{M.time_mean(t, p, a, b):.2f}" for a, b in MEAN_WINDOWS]

    for name, r in refs.items():
        lines.append(f"| {name} | reference | " + " | ".join(cells(r["t_nd"], r["p_nd"])) + " |")
    for (s, label), path in paths.items():
        ds = xr.open_dataset(path)
        t, p = M.probe_series(ds, "P1")
        lines.append(f"| {s}, {label} | {ds.attrs['status']} | " + " | ".join(cells(t, p))
                     + " |")
    _write_table(f"sampling-{res}.md", lines, {})


def study_resolution(args):
    for res in (int(r) for r in args.resolutions.split(",")):
        args.resolution = res
        args.study = "dambreak"  # the same runs as the dam-break study at that resolution
        study_compare(args, "dambreak", SCHEMES, [0.7, 1.0, 1.6])


def main(argv=None):
    global WORKERS, SCHEMES
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=("dambreak", "walls", "obstacle", "hydrostatic", "surge",
                                          "resolution", "options", "wall", "sensors",
                                          "sampling"))
    parser.add_argument("--resolution", type=int, default=40)
    parser.add_argument("--workers", type=int, default=2,
                        help="runs on a local dask cluster of this many processes (1: serially)")
    parser.add_argument("--resolutions", default="20,40,80",
                        help="resolution study: the H/dx values")
    parser.add_argument("--scheme", default="liu-shao", choices=sorted(OPTIONS),
                        help="options study: the scheme whose variants are run")
    parser.add_argument("--schemes", default=None,
                        help="comma-separated schemes to run side by side (default: all seven; "
                        "walls: " + ",".join(WALLS_TODAY) + "; resolution, wall, sensors, sampling: the "
                        "seed's three)")
    parser.add_argument("--variants", default="",
                        help="sampling study: ';'-separated variant labels (default: all)")
    parser.add_argument("--reuse", action="store_true",
                        help="tabulate existing runs of the same study instead of rerunning")
    args = parser.parse_args(argv)
    WORKERS = args.workers
    default = WALLS_TODAY if args.study == "walls" else SEED_SCHEMES if args.study in (
        "resolution", "wall", "sensors", "sampling", "options") else SCHEMES
    SCHEMES = args.schemes.split(",") if args.schemes else default
    if args.study in ("dambreak", "walls"):
        study_compare(args, "dambreak", SCHEMES, [0.7, 1.0, 1.6])
    elif args.study == "obstacle":
        study_compare(args, "dambreak-obstacle", SCHEMES, [0.8, 1.31, 1.67])
    elif args.study == "hydrostatic":
        study_compare(args, "hydrostatic", SCHEMES, [0.5, 2.45], dt_out=0.05)
    elif args.study == "surge":
        study_compare(args, "dambreak", SCHEMES, [0.2, 0.4, 0.6], t_end=0.6,
                      settings={"column_width": 0.3})
    elif args.study == "resolution":
        study_resolution(args)
    elif args.study == "wall":
        study_wall(args)
    elif args.study == "sensors":
        study_sensors(args)
    elif args.study == "sampling":
        study_sampling(args)
    else:
        study_options(args)
    print("command: python studies/paper_comparison.py " + " ".join(argv or sys.argv[1:]))


if __name__ == "__main__":
    main()
