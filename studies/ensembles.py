"""Ensembles of the dam break (issue 21): which differences between schemes are beyond the
run-to-run spread?

    python studies/ensembles.py --resolution 40 [--members 8] [--workers 2] [--reuse]

Runs ``sphbc compare dambreak --ensemble M --workers W --resolution N`` into
studies/out/ensemble-N (``--reuse``: tabulates the runs already there), then writes
studies/ensembles/ensemble-N.md -- each metric's mean, standard deviation and range over the
completed members, and for each pair of schemes whether the ranges of P1's RMS, first
maximum and the near-wall roughness overlap -- and studies/ensembles/ensemble-N-probes.png,
P1 of member 0 with the band [min, max] over the members (the seed's three and adami).
"""
import argparse
import csv
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
FOLDER = HERE / "ensembles"  # the study's tables and figures
METRICS = [("P1_rms_2_5.6", "P1 RMS Buchner"), ("P1_rms_trixiparticles", "P1 RMS TrixiParticles"),
           ("P1_first_max", "P1 first max"), ("roughness_1.0_1.4s", "roughness"),
           ("P1_onset_tstar", "P1 onset t*"), ("outside_max", "outside"),
           ("standoff_min_dx", "stand-off / dx")]
COMPARED = ("P1_rms_2_5.6", "P1_rms_trixiparticles", "P1_first_max", "roughness_1.0_1.4s")
FIGURE_SCHEMES = ("monaghan", "liu-shao", "mirror", "adami")


def _float(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def stats_markdown(stats, intro, label="scheme"):
    """The statistics rows (:func:`sphbc.ensemble.statistics`) as markdown: each metric's
    mean +- std [min, max], then for each pair whether the members' ranges overlap."""
    from sphbc.ensemble import overlaps
    lines = [intro, "",
             f"| {label} | completed / diverged | " + " | ".join(n for _, n in METRICS) + " |",
             "|---|---|" + "---|" * len(METRICS)]
    for s in stats:
        cells = []
        for key, _ in METRICS:
            mean, std = s.get(f"{key}_mean", math.nan), s.get(f"{key}_std", math.nan)
            lo, hi = s.get(f"{key}_min", math.nan), s.get(f"{key}_max", math.nan)
            cells.append("-" if math.isnan(mean) else
                         f"{mean:.3g} +- {std:.2g} [{lo:.3g}, {hi:.3g}]")
        lines.append(f"| {s['scheme']} | {int(s['completed'])} / {int(s['diverged'])} | "
                     + " | ".join(cells) + " |")
    lines += ["", f"Pairs of {label}s: do the members' ranges overlap (\"apart\": the difference "
              "is beyond the spread)?", "",
              f"| {label}s | " + " | ".join(n for k, n in METRICS if k in COMPARED) + " |",
              "|---|" + "---|" * len(COMPARED)]
    verdicts = {}
    for a, b, metric, verdict in overlaps(stats, list(COMPARED)):
        verdicts.setdefault((a, b), {})[metric] = verdict
    for (a, b), v in verdicts.items():
        lines.append(f"| {a} / {b} | " + " | ".join(v[m] for m in COMPARED) + " |")
    return "\n".join(lines) + "\n"


def table(out_dir, resolution):
    with open(out_dir / "metrics.csv") as fh:
        stats = [{k: (v if k == "scheme" else _float(v)) for k, v in r.items()}
                 for r in csv.DictReader(fh)]
    intro = (f"Dam break, H/dx {resolution}, {int(stats[0]['members'])} members per scheme "
             "(initial positions moved by up to 0.05 dx; member 0 unperturbed): mean +- "
             "standard deviation [min, max] over the completed members.")
    target = FOLDER / f"ensemble-{resolution}.md"
    target.write_text(stats_markdown(stats, intro))
    print(target.read_text())


def figure(out_dir, resolution):
    import numpy as np
    import xarray as xr
    from matplotlib.figure import Figure
    from sphbc import metrics as M
    ds = xr.open_dataset(out_dir / "study.nc")
    g, H, rho0 = float(ds.attrs["g"]), float(ds.attrs["H"]), float(ds.attrs["rho0"])
    tstar = ds["probe_time"].values * math.sqrt(g / H)
    fig = Figure(figsize=(9, 4))
    ax = fig.subplots()
    for name in FIGURE_SCHEMES:
        if name not in ds["scheme"].values:
            continue
        p = ds["probe_p"].sel(scheme=name, probe="P1").values / (rho0 * g * H)
        line, = ax.plot(tstar, p[0], lw=0.7, label=f"{name} (member 0)")
        with np.errstate(all="ignore"):
            ax.fill_between(tstar, np.nanmin(p, axis=0), np.nanmax(p, axis=0),
                            color=line.get_color(), alpha=0.25, lw=0)
    for ref, style, label in (("buchner2002_P1.csv", dict(ls="", marker=".", ms=3, color="k"),
                               "Buchner 2002 (exp.)"),
                              (M.TRIXIPARTICLES_P1.get(resolution),
                               dict(lw=0.9, color="k", ls="--"),
                               f"TrixiParticles WCSPH, H/dx {resolution}")):
        path = M.reference_path(ref) if ref else None
        if path is not None:
            r = M.read_reference(path)
            ax.plot(r["t_nd"], r["p_nd"], label=label, **style)
    ax.set_xlim(2.0, 7.0)
    ax.set_ylim(-0.5, 2.0)
    ax.set_xlabel("t sqrt(g/H)")
    ax.set_ylabel("P1: p / (rho0 g H)")
    ax.set_title(f"P1, H/dx {resolution}: member 0 and the band [min, max] over "
                 f"{ds.sizes['member']} members (axis clipped)", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    target = FOLDER / f"ensemble-{resolution}-probes.png"
    fig.savefig(target, dpi=110)
    print(f"figure: {target.relative_to(HERE.parent)}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=40)
    parser.add_argument("--members", type=int, default=8)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    args = parser.parse_args(argv)
    out_dir = HERE / "out" / f"ensemble-{args.resolution}"
    if not (args.reuse and (out_dir / "metrics.csv").exists()):
        from sphbc import load_schemes
        from sphbc.study import compare
        compare("dambreak", sorted(load_schemes()), out_dir, workers=args.workers,
                ensemble=args.members, resolution=args.resolution)
    FOLDER.mkdir(exist_ok=True)
    table(out_dir, args.resolution)
    figure(out_dir, args.resolution)


if __name__ == "__main__":
    main()
