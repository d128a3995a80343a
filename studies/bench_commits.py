"""`sphbc bench` of two commits, interleaved: round after round, each commit's own code (a
git worktree each, as studies/compare_commits.py makes them) times the same step, so that
both see the same machine while its speed drifts.

    python studies/bench_commits.py OLD NEW [--rounds 5] [-- BENCH ARGUMENTS]

e.g. `python studies/bench_commits.py 9bafa4a HEAD -- dambreak --scheme liu-shao
--resolution 40 --threads 1`.  Prints each round's ms per step and, per commit, the
fastest and the median round, and their ratio NEW / OLD.
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path

from compare_commits import CLI, checkout


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    own, bench = (argv[:argv.index("--")], argv[argv.index("--") + 1:]) if "--" in argv \
        else (argv, ["dambreak", "--resolution", "40", "--threads", "1"])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--numba-threads", type=int, default=1,
                        help="threads numba starts (bench's --threads at most this)")
    args = parser.parse_args(own)
    cache = Path(tempfile.mkdtemp(prefix="sphbc-bench-"))
    times = {args.old: [], args.new: []}
    with ExitStack() as stack:
        trees = {c: stack.enter_context(checkout(c, cache / c, args.numba_threads))
                 for c in times}
        for r in range(args.rounds + 1):  # round 0 warms the numba caches, not counted
            for commit, (tree, env) in trees.items():
                done = subprocess.run([sys.executable, "-c", CLI, "bench", *bench, "--json"],
                                      cwd=tree, env=env, capture_output=True, text=True)
                if done.returncode:
                    raise SystemExit(f"{commit}: bench failed: {done.stderr[-500:]}")
                ms = json.loads(done.stdout.strip().splitlines()[-1])["ms_per_step"]
                if r:
                    times[commit].append(ms)
                print(f"round {r}{' (warm-up)' if not r else ''} {commit[:10]}: "
                      f"{ms:.3f} ms/step", flush=True)
    fastest = {c: min(v) for c, v in times.items()}
    median = {c: statistics.median(v) for c, v in times.items()}
    for c in times:
        print(f"{c[:10]}: fastest {fastest[c]:.3f}, median {median[c]:.3f} ms/step")
    print(f"new/old: fastest {fastest[args.new] / fastest[args.old]:.3f}, median "
          f"{median[args.new] / median[args.old]:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
