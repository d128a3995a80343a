"""Issue 2's measurements: hydrostatic tank, Buchner dam break (P1/P2), surge front.

    python studies/core_validation.py hydrostatic [--resolution 40]
    python studies/core_validation.py dambreak    [--resolution 40] [--schemes a,b,c]
    python studies/core_validation.py surge       [--resolution 40]

Each command runs every scheme (a local dask cluster of two processes, one numba thread
each), writes the netCDF files to studies/out/ and prints a markdown table (also appended to
studies/out/<command>-<resolution>.md).  ``surge`` with the default schemes and no ``--set``
also writes its table to studies/surge/front-<resolution>.md (the surge study's front
table).  Metrics as defined in docs/physics.md, "Measurements" (code in sphbc/analysis/metrics.py);
references through sphbc.metrics.reference_path.
"""
import argparse
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "out"
SCHEMES = ("liu-shao", "mirror", "monaghan")


REUSE = False  # --reuse: tabulate existing output files instead of running


def run_all(configs, workers=2):
    if REUSE:
        missing = [c["out"] for c in configs if not Path(c["out"]).exists()]
        if missing:
            sys.exit(f"--reuse: missing {missing[0]}")
        return [c["out"] for c in configs]
    from sphbc.fanout import fan_out  # a local dask cluster, one numba thread per run
    outcomes = fan_out(configs, [Path(c["out"]).name for c in configs],
                       workers=workers if workers > 1 else None, threads=1)
    failed = [o for o in outcomes if not o.path]
    if failed:
        sys.exit(f"{failed[0].label}: {failed[0].refused or failed[0].failed}")
    return [o.path for o in outcomes]


def hydrostatic(args):
    import xarray as xr
    from sphbc import metrics as M
    configs = [{"case": "hydrostatic", "scheme": s, "resolution": args.resolution, "dt_out": 0.05,
                "out": str(OUT / f"hydrostatic-{s}-{args.resolution}{args.tag}.nc"),
                "settings": dict(args.set)} for s in args.schemes]
    rows = ["| scheme | status | RMS p error [% rho0 g H] | lift (eta-H)/dx | stand-off min "
            "d/dx (last) | stand-off min d/dx (all) | max speed t* in [8,10] / sqrt(gH) | "
            "outside (max) | steps | wall s |", "|---" * 10 + "|"]
    for path in run_all(configs):
        ds = xr.open_dataset(path)
        rms, eta = M.hydrostatic_error(ds)
        tref = math.sqrt(ds.attrs["H"] / ds.attrs["g"])
        rows.append(f"| {ds.attrs['scheme']} | {ds.attrs['status']} | {100 * rms:.2f} | "
                    f"{(eta - ds.attrs['H']) / ds.attrs['dx']:+.2f} | "
                    f"{M.min_wall_distance(ds, -1):.2f} | {M.min_wall_distance(ds):.2f} | "
                    f"{M.max_speed(ds, 8 * tref, 10 * tref):.4f} | {M.outside_count(ds).max()} | "
                    f"{ds.attrs['steps']} | {ds.attrs['wall_time_s']:.0f} |")
    return rows


def dambreak(args):
    import xarray as xr
    from sphbc import metrics as M
    b1 = M.required_reference("buchner2002_P1.csv")
    configs = [{"case": "dambreak", "scheme": s, "resolution": args.resolution,
                "t_end": args.t_end, "out": str(OUT / f"dambreak-{s}-{args.resolution}{args.tag}.nc"),
                "settings": dict(args.set)} for s in args.schemes]
    rows = ["| scheme | status | P1 onset t* (exp 2.49) | P1 first max [2,4] (exp 0.687) | "
            "P1 RMS [2,5.6] (Marrone 0.088) | P2 max [4,7] (exp 0.236) | near-wall roughness "
            "t in [1.0,1.4] s | outside (max) | stand-off min d/dx | particles | steps | wall s | "
            "particle-steps/s |", "|---" * 13 + "|"]
    for path in run_all(configs):
        ds = xr.open_dataset(path)
        t, p1 = M.probe_series(ds, "P1")
        _, p2 = M.probe_series(ds, "P2")
        peak, tpeak = M.window_max(t, p1, 2.0, 4.0)
        p2max, tp2 = M.window_max(t, p2, 4.0, 7.0)
        n = ds.sizes["particle"]
        rows.append(f"| {ds.attrs['scheme']} | {ds.attrs['status']} | "
                    f"{M.impact_onset(t, p1):.3f} | {peak:.3f} at {tpeak:.2f} | "
                    + (f"{M.rms_against(t, p1, b1['t_nd'], b1['p_nd']):.3f} | " if t[-1] >= 5.6
                       else "- (run ended) | ")
                    + f"{p2max:.3f} at {tp2:.2f} | {M.near_wall_roughness(ds, 1.0, 1.4)[0]:.3f} | "
                    f"{M.outside_count(ds).max()} | "
                    f"{M.min_wall_distance(ds):.2f} | {n} | {ds.attrs['steps']} | "
                    f"{ds.attrs['wall_time_s']:.0f} | "
                    f"{n * ds.attrs['steps'] / ds.attrs['wall_time_s']:.3g} |")
    return rows


def surge(args):
    """Martin & Moyce: column_width = H/2, front Z = x/a against T = t sqrt(2g/a) before impact."""
    import numpy as np
    import xarray as xr
    from sphbc import metrics as M
    refs = {k: M.required_reference(f"martin_moyce1952_surge_{k}.csv")
            for k in ("a1p125in", "a2p25in")}
    configs = [{"case": "dambreak", "scheme": s, "resolution": args.resolution, "t_end": 0.6,
                "out": str(OUT / f"surge-{s}-{args.resolution}{args.tag}.nc"),
                "settings": {"column_width": 0.3, **dict(args.set)}} for s in args.schemes]
    rows = ["| scheme | status | " + " | ".join(f"Z at T={T}" for T in (1.0, 1.5, 2.0, 2.5, 3.0))
            + " | RMS Z vs a=1.125in (T<=3) | RMS Z vs a=2.25in (T<=3) |", "|---" * 9 + "|"]
    ref_row = {k: np.interp([1.0, 1.5, 2.0, 2.5, 3.0], r["T"], r["Z"]) for k, r in refs.items()}
    for path in run_all(configs):
        ds = xr.open_dataset(path)
        a = 0.3
        T = ds["probe_time"].values * math.sqrt(2 * ds.attrs["g"] / a)
        Z = ds["front_x"].values / a
        at = np.interp([1.0, 1.5, 2.0, 2.5, 3.0], T, Z)
        errs = []
        for k, r in refs.items():
            sel = (r["T"] <= 3.0)
            errs.append(float(np.sqrt(np.mean((np.interp(r["T"][sel], T, Z) - r["Z"][sel]) ** 2))))
        rows.append(f"| {ds.attrs['scheme']} | {ds.attrs['status']} | "
                    + " | ".join(f"{z:.2f}" for z in at) + f" | {errs[0]:.3f} | {errs[1]:.3f} |")
    for k, z in ref_row.items():
        rows.append(f"| Martin & Moyce {k} | | " + " | ".join(f"{v:.2f}" for v in z) + " | | |")
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=("hydrostatic", "dambreak", "surge"))
    parser.add_argument("--resolution", type=int, default=40)
    parser.add_argument("--t-end", type=float, default=None)
    parser.add_argument("--schemes", default=",".join(SCHEMES))
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--reuse", action="store_true",
                        help="tabulate the existing output files of the same command")
    args = parser.parse_args(argv)
    global REUSE
    REUSE = args.reuse
    args.tag = "".join("_" + s.replace("=", "-") for s in args.set)
    from sphbc.params import parse_value
    args.set = [(k, parse_value(v)) for k, v in (s.split("=", 1) for s in args.set)]
    args.schemes = args.schemes.split(",")
    OUT.mkdir(exist_ok=True)
    rows = {"hydrostatic": hydrostatic, "dambreak": dambreak, "surge": surge}[args.study](args)
    cmd = "python studies/core_validation.py " + " ".join(argv or sys.argv[1:])
    text = "\n".join([f"`{cmd}`", "", *rows, ""])
    print(text)
    with open(OUT / f"{args.study}-{args.resolution}.md", "a") as fh:
        fh.write(text + "\n")
    if args.study == "surge" and not args.set and args.schemes == list(SCHEMES):
        target = HERE / "surge" / f"front-{args.resolution}.md"
        target.write_text(text + "\n")
        print(f"wrote {target.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
