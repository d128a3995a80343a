"""``sphbc bench``: the cost of the step, measured on a flow in motion.

The timed steps start from a state in motion (the dam break at t = 0.3 s by default: at
rest the neighbours never change and the figure flatters).  That state is reached once,
untimed, and kept as a small .npz in the cache folder (``SPHBC_CACHE_DIR``, default
``~/.cache/sphbc``), keyed by case, scheme, resolution and settings (not the integrator
or the skin), so that runs of different commits and integrators time the same particles.  The scheme's own state is rebuilt by its
``sphbc_boundary_setup`` from the loaded fluid.

Shares of the step: the fluid sums (``sphbc.physics`` rate kernel), the scheme's hooks
(timed through pluggy's hook-call monitoring), particle shifting's sums (when on) and the
rest (integration, EOS, grids, Python).  ``--bare`` also times the pair loop alone over a
prebuilt neighbour list on the same particles, so "full step / bare loop" is measured in
one run.
Speed is measured here, never asserted in the tests.
"""
import argparse
import hashlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np


DEFAULT_START = {"dambreak": 0.3, "obstacle": 0.3}
START_FRACTION = 0.1  # any other case: its flow at a tenth of its end time


def default_start(case, settings):
    """The simulated time the timed steps start at: the dam break's 0.3 s (the surge on
    its way), else a tenth of the case's end time -- a cavity's lid or a piston's paddle
    moving, a channel or a tank spinning up; ``settings``' case parameters apply."""
    if case in DEFAULT_START:
        return DEFAULT_START[case]
    from ..cases import build_case
    from ..core.numerics import NUMERICS
    from .execute import split_settings
    general, _ = split_settings(settings)
    given = {k: v for k, v in general.items() if k not in NUMERICS}
    return START_FRACTION * build_case(case, given or None).t_end
BOUNDARY_HOOKS = ("sphbc_boundary_setup", "sphbc_boundary_update", "sphbc_boundary_sources",
                  "sphbc_boundary_forces", "sphbc_boundary_integrate", "sphbc_boundary_correct")


def cache_dir():
    return os.environ.get("SPHBC_CACHE_DIR") or os.path.join(os.path.expanduser("~"), ".cache",
                                                             "sphbc")


# settings that change how the step is computed, not the flow (beyond round-off): runs that
# differ only in these start from the same cached state (the same particles, timed both ways)
NOT_IN_KEY = ("integrator", "skin", "cell_order", "precision")


def _state_path(case, scheme, resolution, settings, t_start):
    kept = sorted((k, v) for k, v in settings.items() if k not in NOT_IN_KEY)
    key = json.dumps([case, scheme, resolution, kept, t_start], default=str)
    digest = hashlib.sha256(key.encode()).hexdigest()[:16]
    return os.path.join(cache_dir(), "bench", f"{os.path.basename(str(case))}-{scheme}-"
                        f"{resolution}-{digest}.npz")


def _quiet(prepared):
    """The Simulation of ``prepare`` without its recorder (nothing is written while timing)."""
    sim, recorder = prepared
    sim.pm.unregister(recorder)
    return sim


STATE = ("x", "y", "u", "v", "rho")  # the fluid's fields a start state holds


def _set_state(sim, fields, t, max_accel):
    """Put the fluid ``fields`` (arrays of STATE) of time t into ``sim``."""
    for name, a in zip(STATE, fields):
        setattr(sim.fluid, name, np.ascontiguousarray(a))
    sim.t = float(t)
    sim.stage_time = sim.t  # moving walls placed there before the scheme's setup
    sim.max_accel = float(max_accel)
    sim._set_pressure()


def _load_state(sim, path):
    data = np.load(path)
    if data["x"].shape[0] != sim.fluid.n:
        return False
    _set_state(sim, [data[name] for name in STATE], data["t"], data["max_accel"])
    return True


def refine(x, y, u, v, rho, dx, k):
    """Each particle of spacing ``dx`` split into k x k at the centres of its square's k x k
    sub-squares, with its velocity and density: a state in motion at k times the resolution
    that is never run there from rest (H/dx 640 would take hours to reach t = 0.3 s)."""
    off = ((np.arange(k) + 0.5) / k - 0.5) * dx
    ox, oy = np.meshgrid(off, off, indexing="ij")
    ox, oy = ox.ravel(), oy.ravel()
    rep = lambda a: np.repeat(a, k * k)  # noqa: E731
    return (rep(x) + np.tile(ox, x.size), rep(y) + np.tile(oy, y.size), rep(u), rep(v),
            rep(rho))


def save_state(sim, path):
    """Keep the fluid of ``sim`` at its time as the start state ``path`` (:func:`_load_state`
    reads it), in id order, as a run without cell_order keeps it."""
    from ..io.recorder import in_id_order
    f, by_id = sim.fluid, in_id_order(sim.fluid)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp.npz"
    np.savez(tmp, t=sim.t, max_accel=sim.max_accel,
             **{name: by_id(getattr(f, name)) for name in STATE})
    os.replace(tmp, path)


def start_state(case, scheme, resolution, settings, t_start, fresh=False, say=print,
                refine_from=None):
    """A Simulation at t_start: from the cache, else run there (untimed) and cache it; with
    ``refine_from`` (an H/dx that divides ``resolution``), that resolution's state split by
    :func:`refine`."""
    from .execute import prepare
    from ..errors import ConfigError
    if refine_from:
        if refine_from < 1 or resolution % refine_from or resolution == refine_from:
            raise ConfigError(f"--refine-from = {refine_from}: must be an H/dx below "
                              f"{resolution} that divides it")
        coarse = start_state(case, scheme, refine_from, settings, t_start, fresh, say)
        f, k = coarse.fluid, resolution // refine_from
        sim = _quiet(prepare(case, scheme, resolution, settings=settings))
        if sim.fluid.n != f.n * k * k:
            raise ConfigError(f"--refine-from = {refine_from}: {case}'s fluid at H/dx "
                              f"{resolution} ({sim.fluid.n} particles) is not that of H/dx "
                              f"{refine_from} split {k} x {k} ({f.n * k * k})")
        _set_state(sim, refine(f.x, f.y, f.u, f.v, f.rho, coarse.dx, k), coarse.t,
                   coarse.max_accel)
        say(f"start state: H/dx {refine_from}'s at t = {coarse.t:.6g} s split {k} x {k}")
        return sim
    if t_start <= 0:
        return _quiet(prepare(case, scheme, resolution, settings=settings))
    path = _state_path(case, scheme, resolution, settings, t_start)
    sim = _quiet(prepare(case, scheme, resolution, settings=settings))
    if not fresh and os.path.exists(path) and _load_state(sim, path):
        say(f"start state t = {t_start} s read from {path}")
        return sim
    sim, _ = prepare(case, scheme, resolution, settings=settings)
    say(f"reaching t = {t_start} s untimed (kept in {path}) ...")
    sim.run(t_start, t_start)
    if sim.status != "completed":
        raise SystemExit(f"sphbc: error: the run to the start time {t_start} s {sim.status}")
    save_state(sim, path)
    fresh_sim = _quiet(prepare(case, scheme, resolution, settings=settings))
    _load_state(fresh_sim, path)
    return fresh_sim


class HookTimer:
    """Wall time spent in the boundary hooks (pluggy hook-call monitoring)."""

    def __init__(self, pm):
        self.total = 0.0
        self._t0 = {}
        pm.add_hookcall_monitoring(self.before, self.after)

    def before(self, name, impls, kwargs):
        if name in BOUNDARY_HOOKS:
            self._t0[name] = time.perf_counter()

    def after(self, outcome, name, impls, kwargs):
        if name in self._t0:
            self.total += time.perf_counter() - self._t0.pop(name)


class SumTimer:
    """Wraps a function that the solver calls (the rate kernel, the shifting's sums),
    adding its wall time."""

    def __init__(self, module, attr):
        self.module, self.attr = module, attr
        self.inner = getattr(module, attr)
        self.total = 0.0
        setattr(module, attr, self)

    def __call__(self, *args, **kwargs):
        t0 = time.perf_counter()
        out = self.inner(*args, **kwargs)
        self.total += time.perf_counter() - t0
        return out

    def restore(self):
        setattr(self.module, self.attr, self.inner)


def _rate_kernel_name(solver):
    """The rate kernel's name in sphbc.solver (so that older commits can be timed too)."""
    return "fluid_rates_listed" if hasattr(solver, "fluid_rates_listed") else "fluid_rates"


def _advance(sim, steps):
    """The run loop's body without snapshot landing: K steps of the adaptive dt."""
    for _ in range(steps):
        dt = sim.next_dt()
        sim.step(dt)
        sim.t += dt
        reason = sim.check_state()
        if reason:
            raise SystemExit(f"sphbc: error: diverged ({reason}) at t = {sim.t:.6g} s while timing")
        sim.hook.sphbc_step_end(sim=sim)


def mean_neighbours(sim):
    """Mean fluid and virtual neighbours (within the support 2h) of a fluid particle."""
    from ..core.neighbours import CellGrid
    f, vs = sim.fluid, sim.virtual
    nf = CellGrid(f.x, f.y, sim.support).query(f.x, f.y, exclude_self=True)
    nv = CellGrid(vs.x, vs.y, sim.support).query(f.x, f.y)
    return nf.index.size / max(f.n, 1), nv.index.size / max(f.n, 1)


def bare_rate(sim, repeat=20):
    """Particle-evaluations/s of the bare pair loop on the fluid-fluid pairs of sim."""
    from .bench_loop import bare_loop
    from ..core.neighbours import CellGrid
    f = sim.fluid
    nb = CellGrid(f.x, f.y, sim.support).query(f.x, f.y, exclude_self=True)
    out = [np.empty(f.n) for _ in range(3)]
    args = (f.x, f.y, f.u, f.v, f.rho, f.p, f.m, nb.start, nb.index, sim.h, sim.c0,
            sim.numerics["alpha"], *out)
    bare_loop(*args)
    t0 = time.perf_counter()
    for _ in range(repeat):
        bare_loop(*args)
    return f.n * repeat / (time.perf_counter() - t0)


def thread_scaling(sim, steps, rounds=6):
    """The step's and the bare pair loop's speed-up from 1 to 2 threads, measured in one
    process, 1 and 2 threads alternating block by block (a shared machine's speed drifts
    by tens of percent within minutes; both thread counts see each drift): the fastest
    block of each, and their ratio, for the step (``steps`` steps a block) and the bare
    loop.  Needs NUMBA_NUM_THREADS >= 2; leaves numba at 2 threads."""
    import numba
    best = {("step", 1): float("inf"), ("step", 2): float("inf"),
            ("bare", 1): 0.0, ("bare", 2): 0.0}
    for _ in range(rounds):
        for t in (1, 2):
            numba.set_num_threads(t)
            t0 = time.perf_counter()
            _advance(sim, steps)
            best["step", t] = min(best["step", t], (time.perf_counter() - t0) / steps)
            best["bare", t] = max(best["bare", t], bare_rate(sim, repeat=5))
    return {"step_ms_1_thread": 1e3 * best["step", 1], "step_ms_2_threads": 1e3 * best["step", 2],
            "step_speedup_2_threads": best["step", 1] / best["step", 2],
            "bare_speedup_2_threads": best["bare", 2] / best["bare", 1]}


def _rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def first_step_time(case, scheme, resolution, cold):
    """Seconds from launching a fresh ``python`` to the end of its first step; with
    ``cold`` in an empty numba cache (every function compiled)."""
    env = dict(os.environ)
    tmp = None
    if cold:
        tmp = tempfile.mkdtemp(prefix="sphbc-cold-")
        env["NUMBA_CACHE_DIR"] = tmp
    code = ("import time, sys; t0 = float(sys.argv[1])\n"
            "from sphbc.api import prepare\n"
            f"sim, _ = prepare({case!r}, {scheme!r}, {resolution})\n"
            "sim.hook.sphbc_boundary_setup(sim=sim); sim.step(sim.next_dt())\n"
            "print(time.time() - t0)")
    out = subprocess.run([sys.executable, "-c", code, repr(time.time())], env=env,
                         capture_output=True, text=True, check=True)
    if tmp:
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)
    return float(out.stdout.strip().splitlines()[-1])


def bench(case="dambreak", scheme="liu-shao", resolution=80, steps=100, threads=None,
          settings=None, t_start=None, bare=False, startup=False, cold=False, fresh=False,
          say=print, repeat=3, refine_from=None, scaling=False):
    """Time ``repeat`` blocks of ``steps`` steps in motion, one after the other; return the
    figures of the fastest block as a dict (``block_walls_s``: every block's wall time)."""
    import numba
    from ..core import solver
    from ..errors import ConfigError
    if threads:
        if not 1 <= int(threads) <= numba.config.NUMBA_NUM_THREADS:
            raise ConfigError(f"--threads = {threads}: must be in [1, "
                              f"{numba.config.NUMBA_NUM_THREADS}]")
        numba.set_num_threads(int(threads))
    settings = dict(settings or {})
    if t_start is None:
        t_start = default_start(case, settings)
    rss0 = _rss_mb()
    sim = start_state(case, scheme, resolution, settings, t_start, fresh=fresh, say=say,
                      refine_from=refine_from)
    sim.hook.sphbc_boundary_setup(sim=sim)
    _advance(sim, 2)  # compile anything left, settle the scheme's state
    hooks = HookTimer(sim.pm)
    sums = SumTimer(solver, _rate_kernel_name(solver))
    shift = SumTimer(solver, "shift_sums")
    blocks = []  # (wall, sums, hooks, evaluations, steps, rebuilds, t0_sim, shift) per block
    try:
        for _ in range(repeat):
            ev0, st0, t_sim0 = sim.evaluations, sim.step_count, sim.t
            rb0 = sim.pairs.rebuilds
            sums.total = hooks.total = shift.total = 0.0
            t0 = time.perf_counter()
            _advance(sim, steps)
            blocks.append((time.perf_counter() - t0, sums.total, hooks.total,
                           sim.evaluations - ev0, sim.step_count - st0,
                           sim.pairs.rebuilds - rb0, sim.t - t_sim0, shift.total))
    finally:
        sums.restore()
        shift.restore()
    # the fastest block: the machine's other load only ever slows a block down
    wall, sum_t, hook_t, ev, st, rebuilt, simulated, shift_t = min(blocks)
    n = sim.fluid.n
    nf, nv = mean_neighbours(sim)
    res = {
        "case": case, "scheme": scheme, "resolution": resolution, "t_start": t_start,
        "t": sim.t, "steps": st, "fluid_particles": n, "virtual_particles": sim.virtual.n,
        "mean_fluid_neighbours": round(nf, 2), "mean_virtual_neighbours": round(nv, 2),
        "evaluations_per_step": ev / st,
        "list_rebuilds_per_step": rebuilt / st,
        "ms_per_step": 1e3 * wall / st,
        "particle_evaluations_per_s": n * ev / wall,
        "particle_steps_per_s": n * st / wall,
        "simulated_s_per_wall_s": None,  # set below
        "share_fluid_sums": sum_t / wall,
        "share_scheme_hooks": hook_t / wall,
        "share_shifting": shift_t / wall,
        "share_other": 1.0 - (sum_t + hook_t + shift_t) / wall,
        "peak_rss_mb": round(_rss_mb(), 1),
        "bytes_per_particle": round((_rss_mb() - rss0) * 2 ** 20 / max(n + sim.virtual.n, 1)),
        "threads": numba.get_num_threads(), "threading_layer": numba.threading_layer(),
        "integrator": sim.numerics["integrator"], "wall_s": wall,
        "refined_from": refine_from,
    }
    res["simulated_s_per_wall_s"] = simulated / wall
    res["repeat"] = repeat
    res["block_walls_s"] = [round(b[0], 4) for b in blocks]
    if bare:
        res["bare_loop_particle_evaluations_per_s"] = bare_rate(sim)
        res["full_over_bare"] = res["particle_evaluations_per_s"] / res["bare_loop_particle_evaluations_per_s"]
    if scaling:
        if numba.config.NUMBA_NUM_THREADS < 2:
            raise ConfigError("--scaling: needs two numba threads (NUMBA_NUM_THREADS >= 2)")
        res.update(thread_scaling(sim, steps))
    if startup:
        res["warm_start_s"] = first_step_time(case, scheme, resolution, cold=False)
        if cold:
            res["cold_start_s"] = first_step_time(case, scheme, resolution, cold=True)
    return res


def report(res):
    """Human-readable lines of a bench result."""
    lines = [
        f"{res['case']}/{res['scheme']} H/dx {res['resolution']}, the fastest of "
        f"{res['repeat']} blocks of {res['steps']} steps from t = {res['t_start']} s "
        f"({res['integrator']}), {res['threads']} threads "
        f"({res['threading_layer']})" + (f"; the start state H/dx {res['refined_from']}'s "
                                         "split" if res.get("refined_from") else ""),
        f"particles: {res['fluid_particles']} fluid, {res['virtual_particles']} virtual; mean "
        f"neighbours {res['mean_fluid_neighbours']} fluid + {res['mean_virtual_neighbours']} virtual",
        f"per step: {res['evaluations_per_step']:.2f} rate evaluations, "
        f"{res['list_rebuilds_per_step']:.2f} list rebuilds, {res['ms_per_step']:.2f} ms",
        f"particle-evaluations/s {res['particle_evaluations_per_s']:.3g}, particle-steps/s "
        f"{res['particle_steps_per_s']:.3g}",
        f"share of the step: fluid sums {100 * res['share_fluid_sums']:.0f} %, scheme hooks "
        f"{100 * res['share_scheme_hooks']:.0f} %, "
        + (f"shifting {100 * res['share_shifting']:.0f} %, " if res.get("share_shifting") else "")
        + f"other {100 * res['share_other']:.0f} %",
        f"peak memory {res['peak_rss_mb']:.0f} MB, {res['bytes_per_particle']} bytes/particle "
        "above the interpreter",
    ]
    if "bare_loop_particle_evaluations_per_s" in res:
        lines.append(f"bare pair loop {res['bare_loop_particle_evaluations_per_s']:.3g} "
                     f"particle-evaluations/s; full step / bare loop {res['full_over_bare']:.2f}")
    if "step_speedup_2_threads" in res:
        lines.append(f"1 -> 2 threads, alternating: step {res['step_ms_1_thread']:.2f} -> "
                     f"{res['step_ms_2_threads']:.2f} ms ({res['step_speedup_2_threads']:.2f}x), "
                     f"bare pair loop {res['bare_speedup_2_threads']:.2f}x")
    if "warm_start_s" in res:
        lines.append(f"process start to first step: warm cache {res['warm_start_s']:.1f} s"
                     + (f", cold cache {res['cold_start_s']:.1f} s" if "cold_start_s" in res else ""))
    return lines


def add_arguments(parser):
    parser.add_argument("case", nargs="?", default="dambreak")
    parser.add_argument("--scheme", default="liu-shao")
    parser.add_argument("--resolution", type=int, default=80, help="H/dx (default 80)")
    parser.add_argument("--steps", type=int, default=100, help="steps per timed block "
                        "(default 100)")
    parser.add_argument("--repeat", type=int, default=3, help="timed blocks, one after the "
                        "other; the fastest is reported (default 3)")
    parser.add_argument("--threads", type=int, default=None, help="numba threads")
    parser.add_argument("--t-start", type=float, default=None,
                        help="simulated time of the timed steps' start (dam break: 0.3 s; "
                        "other cases: a tenth of their end time)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--bare", action="store_true",
                        help="also time the bare pair loop over a prebuilt list")
    parser.add_argument("--scaling", action="store_true",
                        help="also the step's and the bare loop's 2-thread speed-up, 1 and 2 "
                        "threads alternating in this process")
    parser.add_argument("--startup", action="store_true",
                        help="also time process start to first step (warm cache)")
    parser.add_argument("--cold", action="store_true",
                        help="with --startup: also with an empty numba cache")
    parser.add_argument("--fresh", action="store_true", help="recompute the cached start state")
    parser.add_argument("--refine-from", type=int, default=None, metavar="H/DX",
                        help="start from this coarser resolution's state, each particle split "
                        "into k x k (k = resolution / this)")
    parser.add_argument("--json", action="store_true", help="print one JSON object last")


def main(args):
    """Entry from the CLI (``args`` parsed by :func:`add_arguments`)."""
    from ..errors import ConfigError
    from ..contract.params import parse_value
    if args.steps < 1:
        raise ConfigError(f"--steps = {args.steps}: must be an integer >= 1")
    if args.repeat < 1:
        raise ConfigError(f"--repeat = {args.repeat}: must be an integer >= 1")
    settings = {}
    for s in args.set:
        if "=" not in s:
            raise ConfigError(f"--set {s!r}: expected KEY=VALUE")
        k, v = s.split("=", 1)
        settings[k.strip()] = parse_value(v)
    res = bench(args.case, args.scheme, args.resolution, args.steps, args.threads, settings,
                args.t_start, args.bare, args.startup, args.cold, args.fresh,
                say=lambda s: print(s, file=sys.stderr), repeat=args.repeat,
                refine_from=args.refine_from, scaling=args.scaling)
    for line in report(res):
        print(line)
    if args.json:
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    p = argparse.ArgumentParser(prog="python -m sphbc.bench", description=__doc__.splitlines()[0])
    add_arguments(p)
    sys.exit(main(p.parse_args()))
