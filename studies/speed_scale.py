"""Cost per particle-evaluation of the dam break in motion from 10 k to 800 k particles,
1 and 2 threads, two commits (or two settings) interleaved point by point (`sphbc bench`).

    python studies/speed_scale.py OLD NEW [--scheme dbc] [--resolutions 80,160,320,640]
                                  [--threads 1,2] [--rounds 2] [--refine-from 160]
                                  [--set-new KEY=VALUE]... [--name STEM]

Every point is `sphbc bench dambreak` from t = 0.3 s, in a fresh process of each commit's
own code (a git worktree each, as studies/bench_commits.py makes them), OLD then NEW in
every round: the fastest round of each is kept, so that both see the machine as it is then.
Above H/dx ``--refine-from`` the start state is that resolution's at t = 0.3 s with every
particle split k x k (`sphbc bench --refine-from`; H/dx 640 from rest to t = 0.3 s would
take hours), written once into a private cache folder under the key each commit's bench
reads, so that both time the same particles.  ``--set-new`` settings go to NEW's runs only
(NEW may be OLD with another setting: ``HEAD HEAD --set-new cell_order=true``).  Writes
studies/speed/<STEM>.md (default scale-<scheme>; and .png: the cost against particle
count).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from compare_commits import CLI, checkout  # noqa: E402

FOLDER = HERE / "speed"
T_START = 0.3
STEPS = {80: 60, 160: 30, 320: 12, 640: 4}


def refined_states(scheme, resolutions, refine_from, cache):
    """Write into ``cache`` the start state of each resolution above ``refine_from`` (that
    resolution's state split), under the key sphbc bench reads it by."""
    from sphbc.runner.bench import _state_path, save_state, start_state
    os.environ["SPHBC_CACHE_DIR"] = str(cache)
    for res in resolutions:
        if res <= refine_from:
            continue
        sim = start_state("dambreak", scheme, res, {}, T_START, refine_from=refine_from,
                          say=lambda s: print(s, flush=True))
        save_state(sim, _state_path("dambreak", scheme, res, {}, T_START))


def bench(tree, env, scheme, res, threads, settings):
    cmd = [sys.executable, "-c", CLI, "bench", "dambreak", "--scheme", scheme, "--resolution",
           str(res), "--threads", str(threads), "--steps", str(STEPS.get(res, 10)),
           "--repeat", "2", "--t-start", str(T_START), "--json"]
    for s in settings:
        cmd += ["--set", s]
    done = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"bench failed in {tree}: {done.stderr[-800:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def ns_per(r):
    """ns per particle-evaluation, times the threads (one core's cost)."""
    return 1e9 * r["threads"] / r["particle_evaluations_per_s"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--scheme", default="dbc")
    parser.add_argument("--resolutions", default="80,160,320,640")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--refine-from", type=int, default=160)
    parser.add_argument("--set-new", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--name", default=None,
                        help="the table's and figure's file name (default scale-<scheme>)")
    args = parser.parse_args(argv)
    resolutions = [int(r) for r in args.resolutions.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    work = Path(tempfile.mkdtemp(prefix="sphbc-scale-"))
    cache = work / "cache"
    (cache / "bench").mkdir(parents=True)
    own = Path(os.environ.get("SPHBC_CACHE_DIR") or Path.home() / ".cache" / "sphbc")
    for f in (own / "bench").glob(f"dambreak-{args.scheme}-*.npz"):
        shutil.copy(f, cache / "bench" / f.name)
    refined_states(args.scheme, resolutions, args.refine_from, cache)
    labels = {"old": args.old, "new": args.new + "".join(f" {s}" for s in args.set_new)}
    best = {}
    with ExitStack() as stack:
        trees = {}
        for key, commit in (("old", args.old), ("new", args.new)):
            tree, env = stack.enter_context(checkout(commit, work / f"numba-{key}",
                                                     max(threads)))
            trees[key] = (tree, dict(env, SPHBC_CACHE_DIR=str(cache)))
        for res in resolutions:
            for t in threads:
                for r in range(args.rounds):
                    for key in ("old", "new"):
                        tree, env = trees[key]
                        out = bench(tree, env, args.scheme, res, t,
                                    args.set_new if key == "new" else [])
                        if (res, t, key) not in best or out["ms_per_step"] < \
                                best[res, t, key]["ms_per_step"]:
                            best[res, t, key] = out
                        print(f"H/dx {res}, {t} thread(s), round {r}, {key}: "
                              f"{out['ms_per_step']:.2f} ms/step, {ns_per(out):.0f} ns",
                              flush=True)
    shutil.rmtree(work, ignore_errors=True)
    write(args, resolutions, threads, best, labels)


def write(args, resolutions, threads, best, labels):
    FOLDER.mkdir(exist_ok=True)
    stem = args.name or f"scale-{args.scheme}"
    name = FOLDER / f"{stem}.md"
    base = {(t, k): ns_per(best[resolutions[0], t, k]) for t in threads for k in ("old", "new")}
    lines = [f"# Cost per particle-evaluation in motion, {args.scheme}", "",
             f"`python studies/speed_scale.py {args.old} {args.new} --scheme {args.scheme}"
             + "".join(f" --set-new {s}" for s in args.set_new)
             + (f" --name {args.name}" if args.name else "")
             + f"` (above H/dx {args.refine_from} the start state is its state split); "
             f"old: {labels['old']}, new: {labels['new']}; the fastest of {args.rounds} "
             "interleaved rounds; ns per particle-evaluation times the threads, and over "
             f"H/dx {resolutions[0]}'s.", "",
             "| H/dx | threads | fluid | ms/step old | ms/step new | ns old | ns new | "
             f"old / H/dx {resolutions[0]} | new / H/dx {resolutions[0]} | new / old |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for res in resolutions:
        for t in threads:
            o, n = best[res, t, "old"], best[res, t, "new"]
            lines.append(f"| {res} | {t} | {o['fluid_particles']} | {o['ms_per_step']:.2f} | "
                         f"{n['ms_per_step']:.2f} | {ns_per(o):.0f} | {ns_per(n):.0f} | "
                         f"{ns_per(o) / base[t, 'old']:.3f} | {ns_per(n) / base[t, 'new']:.3f} "
                         f"| {n['ms_per_step'] / o['ms_per_step']:.3f} |")
    lines += ["", "Two-thread speed-up of the step (ms/step with 1 thread over 2):", "",
              "| H/dx | old | new |", "|---|---|---|"]
    if 1 in threads and 2 in threads:
        for res in resolutions:
            lines.append(f"| {res} | " + " | ".join(
                f"{best[res, 1, k]['ms_per_step'] / best[res, 2, k]['ms_per_step']:.3f}"
                for k in ("old", "new")) + " |")
    name.write_text("\n".join(lines) + "\n")
    print(name.read_text())
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    for t, colour in ((1, "tab:blue"), (2, "tab:red")):
        if t not in threads:
            continue
        for key, style in (("old", "o--"), ("new", "s-")):
            pts = [best[res, t, key] for res in resolutions]
            ax.plot([p["fluid_particles"] for p in pts], [ns_per(p) for p in pts], style,
                    color=colour, label=f"{labels[key]}, {t} thread{'s' * (t > 1)}")
    ax.set_xscale("log")
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("ns per particle-evaluation x threads")
    ax.set_ylim(bottom=0)
    ax.set_title(f"Dam break in motion (t = {T_START} s), {args.scheme}, sphbc bench")
    ax.legend(fontsize=7)
    fig.savefig(FOLDER / f"{stem}.png", dpi=120)


if __name__ == "__main__":
    sys.exit(main())
