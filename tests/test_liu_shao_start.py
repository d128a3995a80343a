"""liu-shao's start-up (``startup_tstar``, ``startup_guard``): the seed repulsion is ramped
from 0 at t = 0 to full at t* = startup_tstar, in the force and in the scheme's own wall
load; with the option off the force is the seed's eq. (1) as before; and the first fluid
layer of a dam break is no longer thrown off the floor at t = 0."""
import math

import numpy as np
import pytest

from sphbc_plugins.liu_shao import f_of_q, startup_ramp
from sphbc import api, testing

START = 0.5  # t*


def prepared(case="hydrostatic", resolution=10, jitter=0.0, **scheme):
    """A liu-shao Simulation at t = 0, set up; ``jitter`` moves the fluid off the lattice
    (+- jitter dx, fixed seed) and gives it random velocities."""
    sim, _ = api.prepare(case=case, scheme="liu-shao", resolution=resolution,
                         settings={f"scheme.{k}": v for k, v in scheme.items()})
    if jitter:
        f = sim.fluid
        rng = np.random.default_rng(3)
        f.x = f.x + jitter * sim.dx * rng.uniform(-1, 1, f.n)
        f.y = f.y + jitter * sim.dx * rng.uniform(-1, 1, f.n)
        f.u = 0.3 * rng.normal(size=f.n)
        f.v = 0.3 * rng.normal(size=f.n)
    sim.hook.sphbc_boundary_setup(sim=sim)
    return sim


def forces_at(sim, t):
    """The scheme's wall accelerations (sphbc_boundary_forces alone) at stage time t."""
    sim.stage_time = t
    return testing.wall_forces(sim)


def t_ref(sim):
    return math.sqrt(sim.H / sim.g)


def test_ramp_shape():
    """Half cosine: 0 at t = 0, 1/2 halfway, exactly 1 from the end on; off when <= 0."""
    assert startup_ramp(0.0, 2.0) == 0.0
    assert startup_ramp(1.0, 2.0) == pytest.approx(0.5, abs=1e-15)
    assert startup_ramp(2.0, 2.0) == 1.0 and startup_ramp(7.0, 2.0) == 1.0
    assert startup_ramp(0.0, 0.0) == 1.0
    r = [startup_ramp(t, 2.0) for t in np.linspace(0.0, 2.0, 41)]
    assert np.all(np.diff(r) > 0.0)


def test_force_is_ramped_on_the_initial_lattice():
    """On the initial lattice (first row dx/2 off the walls) the repulsion is exactly
    ramp(t) times the unramped one: 0 at t = 0, bit for bit the full force from the end of
    the start-up on."""
    on = prepared(startup_tstar=START)
    off = prepared(startup_tstar=0.0)
    end = START * t_ref(on)
    full = forces_at(off, 0.0)
    assert np.abs(full[1]).max() > 30 * on.g  # the seed's first row: 38 g up at H/dx = 10
    for t in (0.0, 0.1 * end, 0.5 * end, 0.9 * end, end, 3.0 * end):
        ax, ay = forces_at(on, t)
        r = startup_ramp(t, end)
        if t == 0.0:
            assert not ax.any() and not ay.any()
        elif t >= end:
            assert np.array_equal(ax, full[0]) and np.array_equal(ay, full[1])
        else:
            scale = np.abs(full[1]).max()
            assert np.abs(ax - r * full[0]).max() <= 1e-12 * scale
            assert np.abs(ay - r * full[1]).max() <= 1e-12 * scale
            assert 0.0 < r < 1.0


def seed_eq1(sim, plugin):
    """Seed eq. (1) summed over the repulsive stations, written out in numpy (a tank: no
    sharp edges, so every station reaches Delta_d = dx to both sides)."""
    f, c = sim.fluid, plugin.carriers
    ax, ay = np.zeros(f.n), np.zeros(f.n)
    coef_c2 = plugin.coef * sim.c0 ** 2
    for s in range(c["x"].size):
        rx, ry = f.x - c["x"][s], f.y - c["y"][s]
        y = rx * c["nx"][s] + ry * c["ny"][s]
        x = np.abs(rx * c["tx"][s] + ry * c["ty"][s])
        fq = np.array([f_of_q(q) for q in np.maximum(y, 0.0) / (0.75 * sim.h)])
        on = (y > 0.0) & (x < sim.dx) & (fq > 0.0)
        mag = np.where(on, coef_c2 / np.where(on, y, 1.0) * (1.0 - x / sim.dx) * fq, 0.0)
        r = np.hypot(rx, ry)
        ax += mag * rx / r
        ay += mag * ry / r
    return ax, ay


def test_option_off_is_the_seed_force():
    """startup_tstar = 0: the seed's force at every stage time, t = 0 included (jittered
    fluid, some of it closer than dx/2 to the walls), and the same bits as the ramped
    scheme's after its start-up."""
    off = prepared(jitter=0.3, startup_tstar=0.0)
    on = prepared(jitter=0.3, startup_tstar=START)
    ref = seed_eq1(off, off.pm.get_plugin("scheme:liu-shao"))
    scale = np.abs(ref[1]).max()
    assert scale > 30 * off.g
    after = forces_at(on, 2.0 * START * t_ref(on))
    for t in (0.0, 0.01, 1.0):
        ax, ay = forces_at(off, t)
        assert np.abs(ax - ref[0]).max() <= 1e-12 * scale
        assert np.abs(ay - ref[1]).max() <= 1e-12 * scale
        assert np.array_equal(ax, after[0]) and np.array_equal(ay, after[1])


def test_guard_keeps_the_force_closer_than_the_initial_distance():
    """At t = 0 with the default guard a particle a quarter dx above a floor station feels
    the seed force's excess over its value at dx/2 (so fluid thrown at a wall during the
    start-up is still stopped); startup_guard = none ramps all of it."""
    for guard, expect_zero in (("wall-distance", False), ("none", True)):
        sim = prepared(startup_tstar=START, startup_guard=guard)
        f = sim.fluid
        k = int(np.argmin(np.abs(f.x - 0.6) + f.y))  # bottom row, mid tank
        sim.fluid = f.subset(np.array([k]))
        sim.fluid.x[:] = 0.6  # on a station (stations every dx from the corner)
        sim.fluid.y[:] = 0.25 * sim.dx
        ax, ay = forces_at(sim, 0.0)
        coef_c2 = 0.01 * sim.c0 ** 2
        seed = coef_c2 * f_of_q(0.25 / (0.75 * 1.3)) / (0.25 * sim.dx)
        at_start = coef_c2 * f_of_q(0.5 / (0.75 * 1.3)) / (0.5 * sim.dx)
        assert ax[0] == pytest.approx(0.0, abs=1e-9 * seed)
        if expect_zero:
            assert ay[0] == 0.0
        else:
            assert ay[0] == pytest.approx(seed - at_start, rel=1e-12)
            assert ay[0] > 0.0


def test_wall_load_follows_the_ramp():
    """The scheme's own wall load (probe_p_scheme) carries the ramped repulsion: at t = 0 on
    the initial lattice it is the ghosts' part alone (the coef = 0 scheme's load), halfway
    the ghosts' part plus half the repulsion's, and the unramped load after the start-up."""
    px, py = np.array([0.6, 0.9, 1.2, 0.0]), np.array([0.0, 0.0, 0.2, 0.3])
    on = prepared(startup_tstar=START)
    off = prepared(startup_tstar=0.0)
    ghosts = prepared(startup_tstar=0.0, coef=0.0)
    end = START * t_ref(on)

    def load(sim, t):
        sim.t = t
        return sim.hook.sphbc_wall_pressure(sim=sim, px=px, py=py)

    full, ghost = load(off, 0.0), load(ghosts, 0.0)
    assert np.all(full - ghost > 0.1 * np.abs(full))  # the repulsion carries a real part
    tol = 1e-10 * np.abs(full).max()
    assert np.abs(load(on, 0.0) - ghost).max() <= tol
    assert np.abs(load(on, 0.5 * end) - (ghost + 0.5 * (full - ghost))).max() <= tol
    assert np.array_equal(load(on, end), full)


def first_layer_lift(startup_tstar, steps=60):
    """Dam break at H/dx = 10 for ``steps`` steps: the largest upward speed / sqrt(gH) of
    the particles that start in the row next to the floor."""
    sim, _ = api.prepare(case="dambreak", scheme="liu-shao", resolution=10,
                         settings={"scheme.startup_tstar": startup_tstar})
    sim.output_times = [0.0]
    sim.t_end = 1.0
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.hook.sphbc_run_start(sim=sim)
    first = np.flatnonzero(sim.fluid.y < sim.dx)
    ids = sim.fluid.id[first]
    worst = 0.0
    for _ in range(steps):
        assert testing.advance(sim) is None
        f = sim.fluid
        rows = np.isin(f.id, ids)
        worst = max(worst, float(f.v[rows].max()))
    return worst / math.sqrt(sim.g * sim.H), sim.t * math.sqrt(sim.g / sim.H)


def test_first_layer_starts_at_rest():
    """With the start-up the first layer's upward speed stays small during the first
    steps; without it the seed's force (38 g up on the first row at H/dx = 10) throws it
    off the floor."""
    with_start, tstar = first_layer_lift(START)
    without, _ = first_layer_lift(0.0)
    assert tstar > 0.05
    assert with_start < 0.1, f"first layer rises at {with_start:.3g} sqrt(gH) by t* {tstar:.3g}"
    assert without > 0.5, f"first layer rises at only {without:.3g} sqrt(gH) without the start-up"
