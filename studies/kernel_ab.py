"""The fluid-sum kernel of the working tree and of another commit, timed in one process.

    python studies/kernel_ab.py REV [--scheme liu-shao] [--resolution 80] [--threads 1,2]
                                    [--rounds 20] [--refine-from H/DX]

On a shared machine whose speed drifts by tens of percent within minutes, two `sphbc
bench` runs a minute apart cannot resolve a 10-30 % change of one kernel.  This script
takes the dam break in motion at t = 0.3 s (the state `sphbc bench` caches), records the
arguments of one `fluid_rates_listed` call of the solver, and times that call alternately
with this tree's sphbc and with REV's (`git archive` into a temporary folder, imported as
a package of its own name; its pair lists are built by its own `PairLists`): the fastest
of ``--rounds`` rounds of five calls each, so that both see the same machine.  It prints
both times, their ratio and the largest difference of the three rates (relative to each
rate's largest magnitude).  REV must have `fluid_rates_listed` (the solver's listed sums).
"""
import argparse
import importlib
import inspect
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# fluid_rates_listed's arguments that come from the pair lists each revision builds
LIST_NAMES = ("order", "start", "index", "tstart", "tentry", "phases", "vorder", "vstart",
              "vindex")
RATE_NAMES = ("drho", "ax", "ay")


def import_revision(rev, folder):
    """sphbc of commit ``rev`` as the package ``sphbc_<rev>`` under ``folder``."""
    name = "sphbc_" + "".join(c if c.isalnum() else "_" for c in rev)
    archive = subprocess.run(["git", "-C", ROOT, "archive", rev, "sphbc"], capture_output=True,
                             check=False)
    if archive.returncode:
        raise SystemExit(f"kernel_ab: error: REV = {rev!r}: not a commit of this repository "
                         f"({archive.stderr.decode().strip()})")
    subprocess.run(["tar", "-x", "-C", folder], input=archive.stdout, check=True)
    os.rename(os.path.join(folder, "sphbc"), os.path.join(folder, name))
    sys.path.insert(0, folder)
    core = name + (".core" if os.path.isdir(os.path.join(folder, name, "core")) else "")
    physics = importlib.import_module(core + ".physics")
    if not (hasattr(physics, "fluid_rates_listed")
            and os.path.exists(os.path.join(folder, *core.split("."), "verlet.py"))):
        raise SystemExit(f"kernel_ab: error: REV = {rev!r} has no fluid_rates_listed "
                         "(commits that have fluid_rates_listed)")
    return physics, importlib.import_module(core + ".verlet")


def recorded_call(scheme, resolution, refine_from=None):
    """The arguments of one fluid_rates_listed call of the dam break in motion (``sphbc
    bench``'s start state; ``refine_from``: as its --refine-from)."""
    from sphbc import solver
    from sphbc.bench import DEFAULT_START, start_state
    sim = start_state("dambreak", scheme, resolution, {}, DEFAULT_START["dambreak"],
                      refine_from=refine_from)
    sim.hook.sphbc_boundary_setup(sim=sim)
    calls = []
    inner = solver.fluid_rates_listed

    def record(*args):
        calls.append(args)
        return inner(*args)

    solver.fluid_rates_listed = record
    try:
        sim.evaluate_rates()
    finally:
        solver.fluid_rates_listed = inner
    return sim, list(calls[0])


def _names(fn):
    return list(inspect.signature(fn.py_func).parameters)


def arguments_for(physics, verlet, sim, args):
    """The recorded call ``args`` (of this tree's kernel) as ``physics``' kernel takes them,
    by parameter name: the lists and buffers of ``verlet``'s own PairLists, fresh rate
    arrays; returns (arguments, the three rate arrays in them)."""
    from sphbc import physics as this
    given = dict(zip(_names(this.fluid_rates_listed), args))
    pl = verlet.PairLists(sim.pairs.support, sim.pairs.skin)
    pl.update(given["x"], given["y"], given["vx"], given["vy"])
    rates = [np.empty_like(given[k]) for k in RATE_NAMES]
    out = []
    for name in _names(physics.fluid_rates_listed):
        if name in LIST_NAMES:
            out.append(getattr(pl, name))
        elif name in RATE_NAMES:
            out.append(rates[RATE_NAMES.index(name)])
        elif name == "work":
            out.append(pl.work(given["vx"].shape[0]))
        elif name in given:
            out.append(given[name])
    return out, rates


def fastest(fn, args, calls=5):
    t0 = time.perf_counter()
    for _ in range(calls):
        fn(*args)
    return (time.perf_counter() - t0) / calls


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rev", metavar="REV", help="the commit to compare with, e.g. HEAD~1")
    parser.add_argument("--scheme", default="liu-shao")
    parser.add_argument("--resolution", type=int, default=80)
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--refine-from", type=int, default=None, metavar="H/DX",
                        help="the start state of this coarser resolution, split (sphbc bench)")
    a = parser.parse_args(argv)
    import numba
    from sphbc import physics
    from sphbc import verlet
    threads = [int(t) for t in a.threads.split(",")]
    if not all(1 <= t <= numba.config.NUMBA_NUM_THREADS for t in threads):
        raise SystemExit(f"kernel_ab: error: --threads = {a.threads}: each must be in "
                         f"[1, {numba.config.NUMBA_NUM_THREADS}]")
    with tempfile.TemporaryDirectory() as folder:
        old_physics, old_verlet = import_revision(a.rev, folder)
        sim, args = recorded_call(a.scheme, a.resolution, a.refine_from)
        runs, rates = {}, {}
        for name, module, lists in (("this tree", physics, verlet),
                                    (a.rev, old_physics, old_verlet)):
            fargs, rates[name] = arguments_for(module, lists, sim, args)
            runs[name] = (module.fluid_rates_listed, fargs)
            module.fluid_rates_listed(*fargs)  # compile, and the rates compared below
        print(f"dambreak/{a.scheme} H/dx {a.resolution}, {sim.fluid.n} fluid particles, "
              f"{sim.virtual.n} virtual; fastest of {a.rounds} rounds of 5 calls")
        new, old = rates["this tree"], rates[a.rev]
        diff = ", ".join(f"{k} {np.max(np.abs(n - o)) / np.max(np.abs(o)):.1e}"
                         for k, n, o in zip(("drho", "ax", "ay"), new, old))
        print(f"largest difference of the rates / their largest magnitude: {diff}")
        for t in threads:
            numba.set_num_threads(t)
            best = {name: float("inf") for name in runs}
            for _ in range(a.rounds):
                for name, (fn, fargs) in runs.items():
                    best[name] = min(best[name], fastest(fn, fargs))
            print(f"{t} thread(s): this tree {1e3 * best['this tree']:.3f} ms, {a.rev} "
                  f"{1e3 * best[a.rev]:.3f} ms, {best[a.rev] / best['this tree']:.2f}x")


if __name__ == "__main__":
    main()
