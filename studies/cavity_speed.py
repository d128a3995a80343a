"""The Re 1000 cavity's time to a solution (issue 36): faster settings against the
run-to-run spread of its Ghia RMS.

    python studies/cavity_speed.py [--workers 2] [--reuse] [--resume] [--only NAME[,NAME]]
                                   [--bench] [--tables]

The case is `sphbc run cavity --set Re=1000` with mdbc walls, particle shifting
(``shifting = 4``, Sun et al. 2017) and ``negative_pressure = clip-wall``: of the core's
plain step only dbc and liu-shao reach t U / L = 25 at Re 1000 (studies/shear), far from
Ghia.  With shifting mdbc reaches it close to Ghia, but with the core's default
``clip-virtual`` a fluid particle in tension beside the lid's upstream corner is pulled
through the lid by the wall particles and some ensemble members stop on the density
guard; ``clip-wall`` (a wall never pulls) keeps them.  Each setting in SETTINGS runs

* at 50 across as an ensemble (``sphbc compare --ensemble 4``: member 0 unperturbed, the
  others' initial positions moved by up to 0.05 dx), its Ghia RMS against the reference
  setting's spread; one run at a time on each core (``--workers``);
* at 100 and 200 across (RUNS) once, unperturbed, timed to t U / L = 25: the reference
  with one thread (beside another run), the fast setting at 200 across with both and
  nothing else running.

Runs go to studies/out/speed-cavity/<setting>-<resolution>; writes studies/speed/cavity.md
and cavity-Re1000.png.  ``--only`` runs the named jobs (``leapfrog-50``, ``pc-200``) and
rewrites the tables from what is there; ``--bench`` also times the step of pc and FAST
(``sphbc bench``), its shares of the fluid sums, the scheme's hooks and the shifting.
"""
import argparse
import math
from pathlib import Path

import study_common

HERE = Path(__file__).resolve().parent
OUT = HERE / "out" / "speed-cavity"
TARGET = HERE / "speed" / "cavity.md"
SCHEME = "mdbc"
CASE_SETTINGS = {"Re": 1000.0, "shifting": 4.0, "negative_pressure": "clip-wall"}
# name: the settings over the case's (the first is the reference)
SETTINGS = {"pc": {},
            "leapfrog": {"integrator": "leapfrog"},
            "fast": {"integrator": "leapfrog", "precision": "mixed", "cell_order": True}}
SETTINGS["fast-cfl0.4"] = {**SETTINGS["fast"], "cfl": 0.4}
SETTINGS["fast-c0-7"] = {**SETTINGS["fast"], "c0_factor": 7.0}
SETTINGS["fast-cfl0.4-c0-7"] = {**SETTINGS["fast-cfl0.4"], "c0_factor": 7.0}
MEMBERS = 4
FAST = "fast-cfl0.4-c0-7"  # the fastest setting no worse than pc's spread at 50 across
# single unperturbed runs: (setting, across, threads)
RUNS = (("pc", 100, 1), (FAST, 100, 1), ("pc", 200, 1), (FAST, 200, 2))
METRICS = ("ghia_u_rms", "ghia_v_rms")


def jobs():
    """[(name, setting, resolution, members, threads)]."""
    out = [(f"{s}-50", s, 50, MEMBERS, 1) for s in SETTINGS]
    return out + [(f"{s}-{r}", s, r, 1, t) for s, r, t in RUNS]


def run(names, workers, reuse, resume=False):
    from sphbc.runner.study import compare
    for name, setting, res, members, threads in jobs():
        if names is not None and name not in names:
            continue
        folder = OUT / name
        if reuse and (folder / "metrics.csv").exists():
            continue
        config = {"resolution": res, "threads": threads,
                  "settings": {**CASE_SETTINGS, **SETTINGS[setting]}}
        if members > 1:
            config["ensemble"] = members
        if resume:
            config["resume"] = True
        compare("cavity", [SCHEME], folder, workers=workers if members > 1 else None,
                **config)


def _runs(folder):
    """The metrics rows of a job's run files, member 0 first."""
    import xarray as xr
    from sphbc.analysis.shear import cavity_metrics
    out = []
    for path in sorted(folder.glob("cavity-*.nc")):
        with xr.open_dataset(path) as ds:
            a = dict(ds.attrs)
            if a.get("status") != "completed":
                out.append({"status": a.get("status")})
                continue
            row = {**cavity_metrics(ds), "status": "completed",
                   "steps": int(a["steps"]), "evaluations": int(a["rate_evaluations"]),
                   "wall": float(a["wall_time_s"]), "threads": int(a["threads"])}
        out.append(row)
    return out


def _stat(stats, metric, key):
    """A metric's ``key`` ("mean", "std", "min", "max") in a statistics row; NaN if absent."""
    return stats.get(f"{metric}_{key}", math.nan)


BENCH_ACROSS = 100


def run_bench():
    """``sphbc bench cavity`` (the flow at t U / L = 2.5, the fastest of 3 blocks of 50
    steps, one thread) for pc and FAST at BENCH_ACROSS, each kept as OUT/bench-<setting>.json."""
    import json
    from sphbc.runner.bench import bench
    OUT.mkdir(parents=True, exist_ok=True)
    for setting in ("pc", FAST):
        res = bench("cavity", SCHEME, BENCH_ACROSS, steps=50, threads=1,
                    settings={**CASE_SETTINGS, **SETTINGS[setting]}, say=lambda *a: None)
        (OUT / f"bench-{setting}.json").write_text(json.dumps(res))


def bench_rows():
    import json
    rows = []
    for setting in ("pc", FAST):
        path = OUT / f"bench-{setting}.json"
        if path.exists():
            r = json.loads(path.read_text())
            rows.append([setting, r["resolution"], r["threads"], r["ms_per_step"],
                         r["evaluations_per_step"], r["list_rebuilds_per_step"],
                         *(100 * r[k] for k in ("share_fluid_sums", "share_scheme_hooks",
                                                "share_shifting", "share_other"))])
    return rows


def table():
    from sphbc.analysis.ensemble import statistics
    from study_common import fmt
    ref = None
    spread_rows, run_rows = [], []
    for name, setting, res, members, _ in jobs():
        runs = _runs(OUT / name)
        if members > 1:
            stats = statistics([dict(r, scheme=SCHEME) for r in runs]
                               or [{"scheme": SCHEME}])[0]
            if ref is None:
                ref = stats  # the first setting's: pc's
            cells = [setting, res, f"{stats['completed']} / {members}"]
            inside, no_worse = [], []
            for m in METRICS:
                mean, std, lo, hi = (_stat(stats, m, k) for k in ("mean", "std", "min", "max"))
                inside.append(_stat(ref, m, "min") <= mean <= _stat(ref, m, "max"))
                no_worse.append(mean <= _stat(ref, m, "max"))
                cells += [f"{fmt(mean)} +- {fmt(std, 2)} [{fmt(lo)}, {fmt(hi)}]",
                          fmt((mean - _stat(ref, m, "mean")) / _stat(ref, m, "std"), 3)]
            verdict = (lambda ok: "-" if not stats["completed"] else
                       ("yes" if all(ok) else "no"))
            cells += [verdict(inside), verdict(no_worse), fmt(_stat(stats, "wall", "mean"))]
            spread_rows.append(cells)
        for r in runs:
            if members > 1 and r is not runs[0]:
                continue  # the timing columns: the unperturbed member
            run_rows.append([setting, res, r.get("status"),
                             *(r.get(m, math.nan) for m in METRICS),
                             r.get("steps", "-"), r.get("evaluations", "-"),
                             r.get("wall", math.nan), r.get("threads", "-")])
    lines = ["# The Re 1000 cavity: faster settings against the spread", "",
             "`python studies/cavity_speed.py`: mdbc walls, particle shifting (A = 4), "
             "Ghia's centreline RMS over t U / L in [24, 25] (of the lid speed).", "",
             "Ensembles at 50 across (member 0 unperturbed, the others moved by up to "
             "0.05 dx): mean +- standard deviation [min, max] over the completed members; "
             "\"shift / std\": the mean less the reference setting's (pc's) over its "
             "standard deviation; \"inside\": both means within pc's range [min, max]; "
             "\"no worse\": both at most pc's max; wall: the members' mean, one thread "
             "each, beside another run.", "",
             *study_common.table(["setting", "across", "completed", "ghia u", "u shift / std",
                                  "ghia v", "v shift / std", "inside", "no worse",
                                  "wall [s]"], spread_rows),
             "", "Each setting's unperturbed run, timed to t U / L = 25:", "",
             *study_common.table(["setting", "across", "status", "ghia u", "ghia v",
                                  "steps", "evaluations", "wall [s]", "threads"],
                                 run_rows),
             "", "The step in motion (`python studies/cavity_speed.py --bench`: sphbc bench "
             "from the flow at t U / L = 2.5, the fastest of 3 blocks of 50 steps), its "
             "shares in %:", "",
             *study_common.table(["setting", "across", "threads", "ms/step",
                                  "evaluations/step", "list rebuilds/step", "fluid sums",
                                  "scheme hooks", "shifting", "other"], bench_rows())]
    TARGET.parent.mkdir(exist_ok=True)
    TARGET.write_text("\n".join(lines) + "\n")
    print(TARGET.read_text())


def plot():
    """speed/cavity-Re1000.png: the unperturbed runs' centreline velocities (mean over the
    last unit of t U / L) of pc and FAST at each resolution, against Ghia's."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr
    from sphbc.analysis.shear import CENTRELINES, centreline, ghia_points
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for (comp, (line, _)), ax in zip(CENTRELINES.items(), axes):
        points = ghia_points(comp, 1000)
        if points is not None:
            ax.plot(*points, "ks", ms=4, label="Ghia et al. 1982")
        for name, setting, res, _, _ in jobs():
            paths = sorted((OUT / name).glob("cavity-*.nc"))
            if setting not in ("pc", FAST) or not paths:
                continue
            with xr.open_dataset(paths[0]) as ds:
                if ds.attrs.get("status") != "completed":
                    continue
                t_end = float(ds.probe_time.values[-1])
                ax.plot(*centreline(ds, comp, t_end - 1.0, t_end),
                        "-" if setting == "pc" else "--", lw=0.9, label=f"{setting}, {res}")
        ax.set_xlabel("y / L" if comp == "u" else "x / L")
        ax.set_ylabel(f"{comp} / U")
        ax.set_title(f"mdbc, Re 1000: {comp} on the {line} centreline")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(TARGET.with_name("cavity-Re1000.png"), dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--only", help="comma-separated job names (" +
                        ", ".join(j[0] for j in jobs()) + ")")
    parser.add_argument("--resume", action="store_true",
                        help="go on with the runs cut short, from their checkpoints")
    parser.add_argument("--bench", action="store_true",
                        help="also time the step of pc and the fast setting (sphbc bench)")
    parser.add_argument("--tables", action="store_true", help="rewrite the table only")
    args = parser.parse_args(argv)
    if not args.tables:
        run(set(args.only.split(",")) if args.only else None, args.workers, args.reuse,
            args.resume)
        if args.bench:
            run_bench()
    table()
    plot()


if __name__ == "__main__":
    main()
