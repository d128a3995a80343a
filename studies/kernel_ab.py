"""The fluid-sum kernel of the working tree and of another commit, timed in one process.

    python studies/kernel_ab.py REV [--scheme liu-shao] [--resolution 80] [--threads 1,2]
                                    [--rounds 20]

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
# positions in fluid_rates_listed's arguments (sphbc.solver.Simulation.evaluate_rates)
FLUID_LISTS = slice(7, 12)  # order, start, index, tstart, tentry
VIRTUAL_LISTS = slice(21, 24)  # vorder, vstart, vindex
RATES = slice(-4, -1)  # drho, ax, ay (then work)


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
    physics = importlib.import_module(name + ".physics")
    if not (hasattr(physics, "fluid_rates_listed")
            and os.path.exists(os.path.join(folder, name, "verlet.py"))):
        raise SystemExit(f"kernel_ab: error: REV = {rev!r} has no fluid_rates_listed "
                         "(commits that have fluid_rates_listed)")
    return physics, importlib.import_module(name + ".verlet")


def recorded_call(scheme, resolution):
    """The arguments of one fluid_rates_listed call of the dam break in motion."""
    from sphbc import solver
    from sphbc.bench import DEFAULT_START, start_state
    sim = start_state("dambreak", scheme, resolution, {}, DEFAULT_START["dambreak"])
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


def arguments_for(physics, verlet, sim, args):
    """``args`` with the lists, rate arrays and buffers of ``verlet``'s PairLists, and the
    three rate arrays in them."""
    out = list(args)
    pl = verlet.PairLists(sim.pairs.support, sim.pairs.skin)
    x, y, vx, vy = args[0], args[1], args[12], args[13]
    pl.update(x, y, vx, vy)
    out[FLUID_LISTS] = [pl.order, pl.start, pl.index, pl.tstart, pl.tentry]
    out[VIRTUAL_LISTS] = [pl.vorder, pl.vstart, pl.vindex]
    out[RATES] = [np.empty_like(a) for a in args[RATES]]
    if "work" in inspect.signature(physics.fluid_rates_listed.py_func).parameters:
        out[-1] = pl.work(vx.shape[0])
        return out, out[RATES]
    return out[:-1], out[RATES]  # a commit before the kept buffers: no work argument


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
        sim, args = recorded_call(a.scheme, a.resolution)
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
