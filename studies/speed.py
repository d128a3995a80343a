"""Cost per particle-evaluation against particle count, 1 and 2 threads (`sphbc bench`).

    python studies/speed.py [--scheme liu-shao] [--resolutions 40,80,160,320] [--threads 1,2]
                            [--set KEY=VALUE]...

Each point is one ``sphbc bench dambreak --t-start 0`` in a fresh process (from rest, so
that H/dx 160 and 320 need no long run to reach a flow in motion; the in-motion figures
at H/dx 40 and 80 are ``sphbc bench``'s default).  Writes studies/speed/speed-<scheme>.md
and studies/speed/speed-<scheme>.png with DualSPHysics 5.4's CPU rate on the same machine
type drawn as bands (2D dam break, 21 001 particles; 1.2-1.8 M particle-evaluations/s with
2 threads, 0.95-0.99 M with 1).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FOLDER = os.path.join(HERE, "speed")  # the study's table and figure
STEPS = {40: 200, 80: 100, 160: 40, 320: 15}
DUALSPHYSICS = {2: (1.2e6, 1.8e6), 1: (0.95e6, 0.99e6)}


def bench(scheme, resolution, threads, settings):
    cmd = [sys.executable, "-m", "sphbc.cli", "bench", "dambreak", "--scheme", scheme,
           "--resolution", str(resolution), "--threads", str(threads), "--t-start", "0",
           "--steps", str(STEPS.get(resolution, 20)), "--json"]
    for s in settings:
        cmd += ["--set", s]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scheme", default="liu-shao")
    parser.add_argument("--resolutions", default="40,80,160,320")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    rows = []
    for res in map(int, args.resolutions.split(",")):
        for t in map(int, args.threads.split(",")):
            r = bench(args.scheme, res, t, args.set)
            rows.append(r)
            print(f"H/dx {res}, {t} threads: {r['fluid_particles']} particles, "
                  f"{r['particle_evaluations_per_s']:.3g} particle-evaluations/s, "
                  f"{r['ms_per_step']:.2f} ms/step", flush=True)
    os.makedirs(FOLDER, exist_ok=True)
    table = os.path.join(FOLDER, f"speed-{args.scheme}.md")
    with open(table, "w") as fh:
        fh.write(f"`python studies/speed.py --scheme {args.scheme}"
                 + "".join(f" --set {s}" for s in args.set) + "` (from rest, t = 0)\n\n")
        fh.write("| H/dx | threads | fluid | virtual | ms/step | evaluations/step | "
                 "particle-evaluations/s | ns per particle-evaluation x threads |\n")
        fh.write("|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            ns = 1e9 * r["threads"] / r["particle_evaluations_per_s"]
            fh.write(f"| {r['resolution']} | {r['threads']} | {r['fluid_particles']} | "
                     f"{r['virtual_particles']} | {r['ms_per_step']:.2f} | "
                     f"{r['evaluations_per_step']:.0f} | {r['particle_evaluations_per_s']:.3g} | "
                     f"{ns:.0f} |\n")
    print(f"wrote {table}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    for t, colour in ((1, "tab:blue"), (2, "tab:red")):
        pts = [r for r in rows if r["threads"] == t]
        if not pts:
            continue
        ax.plot([r["fluid_particles"] for r in pts],
                [r["particle_evaluations_per_s"] / 1e6 for r in pts], "o-", color=colour,
                label=f"sphbc {args.scheme}, {t} thread{'s' * (t > 1)}")
        lo, hi = DUALSPHYSICS[t]
        ax.axhspan(lo / 1e6, hi / 1e6, color=colour, alpha=0.15,
                   label=f"DualSPHysics 5.4 CPU, {t} thread{'s' * (t > 1)}")
    ax.set_xscale("log")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("million particle-evaluations / s")
    ax.set_ylim(bottom=0)
    ax.set_title("Dam break from rest, sphbc bench")
    ax.legend(fontsize=8)
    png = os.path.join(FOLDER, f"speed-{args.scheme}.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
