"""Walls that hold a shear flow: every no-slip scheme on Poiseuille and Couette channels
(Morris et al. 1997) at 10, 20 and 40 particles across and on the lid-driven cavity
(Ghia et al. 1982) at Re 100 and 1000, against the exact series and Ghia's tables.

    python studies/shear.py [--workers 2] [--reuse] [--only channels|cavity|operator|timing]
                            [--cavity-resolutions 50,100] [--adami-200]

Writes into studies/shear/: ``channels.md`` (per case, scheme and resolution: the
L-infinity and L2 error of the row-averaged particle u relative to the peak speed at
t nu / W^2 = 0.02, 0.1, 0.2 and 1 (steady), the wall shear error, the wall time),
``orders.md`` (the observed order of the steady L-infinity error from 10 to 20 and 20 to 40
across), ``cavity.md`` (Ghia RMS on both centrelines), ``operator.md`` (the viscous term's
effective viscosity per kernel, from a decaying shear wave in a doubly periodic box: why the
shear cases run the cubic spline), and the figures.  The runs go to studies/out/shear
(``--reuse``: tabulate the runs already there).  Channels run with the period 0.6 W (the
shortest the core accepts at 10 across: twice the search radius 2h + skin is 5.98 dx).
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

import study_common
from study_common import refusal, table

HERE = Path(__file__).resolve().parent
FOLDER = HERE / "shear"
OUT = HERE / "out" / "shear"
SCHEMES = ["adami", "dbc", "mdbc", "marrone", "mirror", "liu-shao", "monaghan"]
CHANNEL_RESOLUTIONS = [10, 20, 40]
TIMES = [0.02, 0.1, 0.2, 1.0]  # t nu / W^2
ORDER_TIMES = [0.1, 1.0]  # where the observed order is measured
LENGTH = 0.6  # [m] the channels' period (module docstring)
# the cavity's background pressure (in rho0 c0^2; 0 by default), at the coarsest resolution
CAVITY_VARIANTS = [("pb0.01", {"background_pressure": 0.01}),
                   ("pb0.05", {"background_pressure": 0.05})]
CAVITY_SCHEME_VARIANTS = {"dbc": [("min_density=none", {"scheme.min_density": "none"})],
                          "mdbc": [("velocity=ghost", {"scheme.velocity": "ghost"})]}
VARIANTS = {"mdbc": [("velocity=ghost", {"scheme.velocity": "ghost"})],
            "adami": [("wendland", {"kernel": "wendland"})]}


def channel_configs(case):
    out = []
    for scheme in SCHEMES:
        variants = [("", {})] + VARIANTS.get(scheme, [])
        for res in CHANNEL_RESOLUTIONS:
            for label, extra in variants:
                name = f"{case}-{scheme}{'-' + label if label else ''}-{res}"
                out.append((name, {"case": case, "scheme": scheme, "resolution": res,
                                   "settings": {"length": LENGTH, **extra},
                                   "out": str(OUT / f"{name}.nc")}))
    return out


def cavity_configs(resolutions, adami_200):
    out = []
    for re_ in (100, 1000):
        for res in resolutions:
            for scheme in SCHEMES:
                variants = [("", {})] + ((CAVITY_VARIANTS + CAVITY_SCHEME_VARIANTS.get(scheme, []))
                                         if res == min(resolutions) else [])
                for label, extra in variants:
                    name = f"cavity-Re{re_}-{scheme}{'-' + label if label else ''}-{res}"
                    out.append((name, {"case": "cavity", "scheme": scheme, "resolution": res,
                                       "settings": {"Re": float(re_), **extra},
                                       "out": str(OUT / f"{name}.nc")}))
    if adami_200:
        out.append(("cavity-Re100-adami-200", {"case": "cavity", "scheme": "adami",
                                               "resolution": 200, "settings": {"Re": 100.0},
                                               "out": str(OUT / "cavity-Re100-adami-200.nc")}))
    return out


def run_all(configs, workers, reuse):
    """Run the configs not already finished in studies/out/shear (with ``reuse``);
    {name: (path or None, status)}."""
    return study_common.run_all(configs, OUT, workers, reuse)


def scheme_of(label):
    """The scheme of a run label ("liu-shao", "mdbc-velocity=ghost" -> "mdbc")."""
    return study_common.scheme_of(label, SCHEMES)


def channel_rows(case, runs):
    """[(scheme label, resolution, {t_visc: metrics}, wall time, status)] of a case."""
    from sphbc.analysis.shear import channel_metrics
    from sphbc.io.runfile import open_run
    rows = []
    for name, (path, why) in runs.items():
        if not name.startswith(case + "-"):
            continue
        label, res = name[len(case) + 1:].rsplit("-", 1)
        if path is None:
            rows.append((label, int(res), {}, None, "refused: " + refusal(why)))
            continue
        ds = open_run(path)
        nu_t = {}
        for k in range(1, ds.sizes["time"]):
            m = channel_metrics(ds, k)
            for target in TIMES:
                if abs(m["t_visc"] - target) < 1e-6:
                    nu_t[target] = m
        rows.append((label, int(res), nu_t, float(ds.attrs["wall_time_s"]), ds.attrs["status"]))
    return sorted(rows, key=lambda r: (SCHEMES.index(scheme_of(r[0])), r[0], r[1]))


def write_channels(runs):
    lines, orders = [], []
    for case in ("poiseuille", "couette"):
        rows = channel_rows(case, runs)
        lines += [f"## {case}", "",
                  f"{case}: L-infinity / L2 of the row-averaged particle u against the series, "
                  "relative to the peak steady speed, at t nu / W^2; wall shear error at "
                  "steady state (nu du/dy from a parabola through the 3 rows by each plate, "
                  "minus the exact, over the steady wall shear); wall time of the run.", ""]
        header = ["scheme", "across"] + [f"Linf {t:g}" for t in TIMES] + \
            [f"L2 {TIMES[-1]:g}", "shear bottom", "shear top", "wall s", "status"]
        body = []
        for label, res, m, wall, status in rows:
            steady = m.get(TIMES[-1], {})
            body.append([label, str(res)] + [m.get(t, {}).get("linf", math.nan) for t in TIMES]
                        + [steady.get("l2", math.nan), steady.get("shear_bottom", math.nan),
                           steady.get("shear_top", math.nan), wall if wall else math.nan,
                           status])
        lines += table(header, body) + [""]
        by = {}
        for label, res, m, _, _ in rows:
            for t in ORDER_TIMES:
                if t in m:
                    by.setdefault(label, {}).setdefault(t, {})[res] = m[t]["linf"]
        for label, per_t in by.items():
            o = []
            for t in ORDER_TIMES:
                e = per_t.get(t, {})
                o += [math.log(e[a] / e[b]) / math.log(b / a) if a in e and b in e and e[b] > 0
                      else math.nan for a, b in ((10, 20), (20, 40))]
            orders.append([case, label] + o)
    (FOLDER / "channels.md").write_text("\n".join(["# Channels: Poiseuille and Couette", ""]
                                                  + lines))
    write_steady(runs)
    (FOLDER / "orders.md").write_text("\n".join(
        ["# Observed order of the L-infinity error", "",
         "Observed order log(e_coarse / e_fine) / log 2 of the L-infinity error at t nu / W^2 "
         "= 0.1 (the start-up) and 1 (steady).", ""]
        + table(["case", "scheme"] + [f"{a} to {b}, t {t:g}" for t in ORDER_TIMES
                                      for a, b in ((10, 20), (20, 40))], orders)) + "\n")
    return by_case_errors(runs)


def write_steady(runs):
    """steady.md: per case and scheme, the steady L-infinity at 10, 20, 40 across, the
    observed order from 20 to 40 at the start-up (t nu / W^2 = 0.1) and at steady state,
    the wall shear error and the wall time at 40 across."""
    body = []
    for case in ("poiseuille", "couette"):
        rows = channel_rows(case, runs)
        for label in dict.fromkeys(r[0] for r in rows):
            mine = {r[1]: r for r in rows if r[0] == label}
            if any(r[4].startswith("refused") for r in mine.values()):
                body.append([case, label, "refused", "", "", "", "", "", "", ""])
                continue

            def linf(res, t):
                return mine[res][2].get(t, {}).get("linf", math.nan) if res in mine \
                    else math.nan

            def order(t):
                a, b = linf(20, t), linf(40, t)
                return math.log(a / b) / math.log(2) if a > 0 and b > 0 else math.nan
            steady = mine[40][2].get(TIMES[-1], {}) if 40 in mine else {}
            shear = max(abs(steady.get("shear_bottom", math.nan)),
                        abs(steady.get("shear_top", math.nan)))
            body.append([case, label, linf(10, 1.0), linf(20, 1.0), linf(40, 1.0), order(0.1),
                         order(1.0), shear, mine[40][3] if 40 in mine else math.nan,
                         mine[40][4] if 40 in mine else ""])
    (FOLDER / "steady.md").write_text("\n".join(
        ["# Steady state and convergence", "",
         "Steady L-infinity of the row-averaged u / peak speed (t nu / W^2 = 1) at 10, 20, 40 "
         "across; observed order 20 to 40 at t nu / W^2 = 0.1 and 1; largest wall shear error "
         "/ steady wall shear and wall time [s] at 40 across.", ""]
        + table(["case", "scheme", "Linf 10", "Linf 20", "Linf 40", "order 0.1", "order 1",
                 "shear error 40", "wall s 40", "status"], body)) + "\n")


def by_case_errors(runs):
    out = {}
    for case in ("poiseuille", "couette"):
        for label, res, m, _, _ in channel_rows(case, runs):
            if TIMES[-1] in m:
                out.setdefault(case, {}).setdefault(label, {})[res] = m[TIMES[-1]]["linf"]
    return out


def plot_channels(runs, errors):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sphbc.analysis.exact import row_profile
    from sphbc.analysis.shear import channel_exact, channel_setup
    from sphbc.io.runfile import open_run
    for case in ("poiseuille", "couette"):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        ax = axes[0]
        drawn = False
        for name, (path, _) in sorted(runs.items()):
            if path is None or not name.startswith(case + "-") or not name.endswith("-40"):
                continue
            label = name[len(case) + 1:-3]
            if label not in SCHEMES:  # the variants: in the tables only
                continue
            ds = open_run(path)
            W, F, U0, nu = channel_setup(ds)
            peak = float(ds.attrs["U_ref"])
            for k in range(1, ds.sizes["time"]):
                t = float(ds.time[k])
                if not any(abs(t * nu / W ** 2 - x) < 1e-6 for x in TIMES):
                    continue
                snap = ds.isel(time=k)
                yc, um, _ = row_profile(snap.y.values, snap.u.values, float(ds.attrs["dx"]))
                ax.plot(um / peak, yc / W, ".", ms=3, color=f"C{SCHEMES.index(label)}",
                        label=label if abs(t * nu / W ** 2 - 1.0) < 1e-6 else None)
                if not drawn:
                    yy = np.linspace(0, W, 201)
                    ax.plot(channel_exact(yy, t, W, F, U0, nu) / peak, yy / W, "k-", lw=0.6)
            drawn = True
        ax.set_xlabel("u / U")
        ax.set_ylabel("y / W")
        ax.set_title(f"{case}, 40 across: rows at t nu/W^2 = 0.02, 0.1, 0.2, 1; series (lines)")
        ax.legend(fontsize=7)
        ax = axes[1]
        for label, e in errors.get(case, {}).items():
            res = sorted(e)
            ax.loglog(res, [e[r] for r in res], "o-", label=label)
        r = np.array([10, 40])
        ax.loglog(r, 0.05 * (r / 10.0) ** -1, "k--", lw=0.7, label="slope 1")
        ax.loglog(r, 0.05 * (r / 10.0) ** -2, "k:", lw=0.7, label="slope 2")
        ax.set_xlabel("particles across")
        ax.set_ylabel("steady L-infinity / U")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(FOLDER / f"{case}.png", dpi=110)
        plt.close(fig)


def write_cavity(runs):
    from sphbc.analysis.shear import cavity_metrics
    from sphbc.io.runfile import open_run
    rows = []
    for name, (path, why) in sorted(runs.items()):
        if not name.startswith("cavity-"):
            continue
        _, re_, rest = name.split("-", 2)
        scheme, res = rest.rsplit("-", 1)  # scheme: the scheme's label, variants included
        if path is None:
            rows.append([re_[2:], scheme, res, math.nan, math.nan, math.nan,
                         "refused: " + refusal(why)])
            continue
        ds = open_run(path)
        m = cavity_metrics(ds) if ds.attrs["status"] == "completed" else {}
        rows.append([re_[2:], scheme, res, m.get("ghia_u_rms", math.nan),
                     m.get("ghia_v_rms", math.nan), float(ds.attrs["wall_time_s"]),
                     ds.attrs["status"]])
    rows.sort(key=lambda r: (int(r[0]), SCHEMES.index(scheme_of(r[1])), r[1], int(r[2])))
    (FOLDER / "cavity.md").write_text("\n".join(
        ["# Lid-driven cavity against Ghia et al. (1982)", "",
         "RMS of the centreline velocity (u on x = 0.5, v on y = 0.5; probe lines of 101 "
         "points averaged over t in [24, 25] s, interpolated to Ghia's stations, lid and "
         "wall end points left out) against Ghia's Tables I and II, in units of the lid "
         "speed; wall time of the run to t = 25 s.", ""]
        + table(["Re", "scheme", "across", "u RMS", "v RMS", "wall s", "status"], rows)) + "\n")


def plot_cavity(runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from sphbc.analysis.shear import CENTRELINES, centreline, ghia_points
    from sphbc.io.runfile import open_run
    for re_ in (100, 1000):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        for (comp, (line, _)), ax in zip(CENTRELINES.items(), axes):
            points = ghia_points(comp, re_)
            if points is not None:
                ax.plot(*points, "ks", label="Ghia et al. 1982")
            for name, (path, _) in sorted(runs.items()):
                if path is None or not name.startswith(f"cavity-Re{re_}-") \
                        or name.rsplit("-", 1)[0].split("-", 2)[2] not in SCHEMES:
                    continue
                ds = open_run(path)
                if ds.attrs["status"] != "completed":
                    continue
                t_end = float(ds.probe_time.values[-1])
                ax.plot(*centreline(ds, comp, t_end - 1.0, t_end), "-", lw=0.9,
                        label=name.split("-", 2)[2])
            ax.set_xlabel("y" if comp == "u" else "x")
            ax.set_ylabel(comp)
            ax.set_title(f"cavity Re {re_}: {comp} on the {line} centreline")
            ax.legend(fontsize=6)
        fig.tight_layout()
        fig.savefig(FOLDER / f"cavity-Re{re_}.png", dpi=110)
        plt.close(fig)


def shear_wave(resolution, kernel, h_over_dx=1.3, t_end=2.0):
    """nu_eff / nu of the core's viscous term: a shear wave u = a sin(2 pi y / L) decaying
    in a doubly periodic box of side 1 m without walls (nu 0.01 m^2/s, c0 10 m/s, no alpha,
    no delta): a(t) = a(0) exp(-nu_eff k^2 t)."""
    from sphbc.cases.case import Case
    from sphbc.contract.params import resolve
    from sphbc.core.numerics import NUMERICS
    from sphbc.core.solver import Simulation

    class NoWalls:
        pass

    case = Case("shear-wave", {}, 1.0, 1.0, 1.0, [], [(0.0, 0.0, 1.0, 1.0)], {}, t_end=t_end,
                g=0.0, U_ref=1.0, periodic=((0.0, 1.0), (0.0, 1.0)))
    numerics = resolve(NUMERICS, {"alpha": 0.0, "nu": 0.01, "c0_factor": 10.0, "delta": 0.0,
                                  "kernel": kernel, "h_over_dx": h_over_dx})
    sim = Simulation(case, numerics, resolution, "none", NoWalls())
    f = sim.fluid
    k = 2 * math.pi
    f.u = 1e-3 * np.sin(k * f.y)

    def amplitude():
        return 2 * np.mean(f.u * np.sin(k * f.y))
    a0 = amplitude()
    while sim.t < t_end:
        dt = min(sim.next_dt(), t_end - sim.t)
        sim.step(dt)
        sim.t += dt
    return -math.log(amplitude() / a0) / (k * k * t_end) / 0.01


def lattice_sum(kernel, h_over_dx, eps=0.01):
    """The viscous term's second moment on the square lattice, sum_j V_j (-W'(r)/r) r^2
    r^2 / (r^2 + eps h^2) / 2 (1 in the continuum without eps)."""
    from sphbc.core.kernels import KERNELS, kernel_dw
    g = np.arange(-8, 9, dtype=float)
    X, Y = np.meshgrid(g, g)
    r = np.hypot(X.ravel(), Y.ravel())
    r = r[r > 0]
    h = h_over_dx
    dw = np.array([kernel_dw(ri, h, KERNELS[kernel]) for ri in r])
    return float(np.sum(-dw / r * r ** 2 * r ** 2 / (r ** 2 + eps * h * h)) / 2)


def write_operator():
    rows = []
    for kernel, hdx in (("wendland", 1.3), ("wendland", 1.5), ("wendland", 2.0),
                        ("cubic", 1.3)):
        rows.append([kernel, f"{hdx:g}", lattice_sum(kernel, hdx),
                     shear_wave(20, kernel, hdx), shear_wave(40, kernel, hdx)])
    (FOLDER / "operator.md").write_text("\n".join(
        ["# The viscous term's effective viscosity", "",
         "Lattice second moment of the laminar term (1 in the continuum) and nu_eff / nu of a "
         "decaying shear wave (wavelength 1 m) in a doubly periodic box, 20 and 40 across.", ""]
        + table(["kernel", "h / dx", "lattice sum", "nu_eff / nu, 20", "nu_eff / nu, 40"], rows))
        + "\n")


def write_headline():
    """headline.md (studies/RESULTS.md's shear block): per scheme, the steady L-infinity at
    40 across in both channels, Poiseuille's observed order 20 to 40, and the cavity's Ghia
    RMS (u / v) at its finest completed resolution, at Re 100 and 1000."""
    sys.path.insert(0, str(HERE))
    from readmes import parse_tables
    if not ((FOLDER / "steady.md").exists() and (FOLDER / "cavity.md").exists()):
        return
    steady = parse_tables(FOLDER / "steady.md")[0]
    cavity = parse_tables(FOLDER / "cavity.md")[0]
    h, c = steady["header"], cavity["header"]
    cell = {(r[0], r[1]): r for r in steady["rows"]}
    body = []
    for scheme in SCHEMES:
        row = [scheme]
        for case in ("poiseuille", "couette"):
            r = cell.get((case, scheme))
            row.append(r[h.index("Linf 40")] if r and r[2] != "refused" else "refused")
        r = cell.get(("poiseuille", scheme))
        row.append(r[h.index("order 1")] if r and r[2] != "refused" else "-")
        for re_ in ("100", "1000"):
            runs = [r for r in cavity["rows"] if r[0] == re_ and r[1] == scheme]
            done = [r for r in runs if r[c.index("status")] == "completed"]
            if done:
                best = max(done, key=lambda r: int(r[2]))
                row.append(f"{best[c.index('u RMS')]} / {best[c.index('v RMS')]} "
                           f"({best[2]} across)")
            elif runs:
                status = runs[-1][c.index("status")]
                row.append(status.split(" at ")[0] if status.startswith("diverged")
                           else "refused" if status.startswith("refused") else status)
            else:
                row.append("-")
        body.append(row)
    (FOLDER / "headline.md").write_text("\n".join(
        ["# Shear flows in brief", "",
         "Steady L-infinity / U at 40 across (Poiseuille, Couette), Poiseuille's observed "
         "order 20 to 40, the cavity's Ghia RMS u / v (its finest completed resolution).", ""]
        + ["| scheme | Poiseuille Linf 40 | Couette Linf 40 | Poiseuille order | cavity Re 100 "
           "| cavity Re 1000 |", "|---|---|---|---|---|---|"]
        + ["| " + " | ".join(r) + " |" for r in body]) + "\n")


def write_timing(reuse=False):
    """timing.md: the time to a solution of each scheme's channels at 40 across to steady
    state, one run at a time on one numba thread (``--only timing``; the other columns' wall
    times come from runs sharing the cores)."""
    from sphbc.runner.fanout import fan_out
    from sphbc.io.runfile import open_run
    folder = OUT / "timing"
    folder.mkdir(parents=True, exist_ok=True)
    configs = [(n, dict(c, out=str(folder / Path(c["out"]).name)))
               for case in ("poiseuille", "couette") for n, c in channel_configs(case)
               if n.endswith("-40") and scheme_of(n[len(case) + 1:-3]) != "monaghan"]
    todo = [(n, c) for n, c in configs if not (reuse and Path(c["out"]).exists())]
    fan_out([c for _, c in todo], [n for n, _ in todo], threads=1)
    rows = []
    for name, c in configs:
        ds = open_run(c["out"])
        rows.append([name.rsplit("-", 1)[0], int(ds.sizes["particle"]), int(ds.attrs["steps"]),
                     float(ds.attrs["wall_time_s"]), ds.attrs["status"]])
    (FOLDER / "timing.md").write_text("\n".join(
        ["# Time to a solution", "",
         "Channels at 40 across to t nu / W^2 = 1, one run at a time, one numba thread: "
         "particles, steps, wall time [s].", ""]
        + table(["run", "particles", "steps", "wall s", "status"], rows)) + "\n")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--only", choices=("channels", "cavity", "operator", "timing"))
    parser.add_argument("--cavity-resolutions", default="50,100")
    parser.add_argument("--adami-200", action="store_true",
                        help="also the cavity at Re 100, 200 across, with adami (about an hour)")
    args = parser.parse_args(argv)
    FOLDER.mkdir(exist_ok=True)
    if args.only in (None, "operator"):
        write_operator()
        print((FOLDER / "operator.md").read_text())
    if args.only in (None, "channels"):
        runs = run_all(channel_configs("poiseuille") + channel_configs("couette"),
                       args.workers, args.reuse)
        errors = write_channels(runs)
        plot_channels(runs, errors)
        print((FOLDER / "channels.md").read_text())
        print((FOLDER / "orders.md").read_text())
    if args.only in (None, "cavity"):
        resolutions = [int(r) for r in args.cavity_resolutions.split(",") if r]
        runs = run_all(cavity_configs(resolutions, args.adami_200), args.workers, args.reuse)
        write_cavity(runs)
        plot_cavity(runs)
        print((FOLDER / "cavity.md").read_text())
    if args.only == "timing":
        write_timing(args.reuse)
        print((FOLDER / "timing.md").read_text())
    write_headline()


if __name__ == "__main__":
    sys.exit(main())
