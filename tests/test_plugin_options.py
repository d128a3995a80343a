"""Scheme options that the other tests leave at their defaults, each set in a run that
differs from the default run in the way the option should change it: liu-shao's
``direction``, ``ghost_offset`` and ``wall_row_weight``; marrone's ``velocity_interpolation``;
monaghan's ``r0_over_dx`` and ``p2``; mdbc's and marrone's ``pressure_offset``.  Each run is the
still tank at H/dx 8 (dx = 0.075 m), set up and its rates evaluated once."""
import numpy as np
import pytest

from sphbc import api


def prepared(scheme, settings=None):
    sim, _ = api.prepare(case="hydrostatic", scheme=scheme, resolution=8,
                         settings=settings or {})
    return sim


def lone_particle(scheme, settings=None, x_off=0.0, height=0.5):
    """Wall acceleration (a - g) on a lone particle at rest at p = 0, ``height`` dx above
    the floor, mid tank shifted by ``x_off`` dx (no pressure, no viscosity: the scheme's
    wall force alone)."""
    sim = prepared(scheme, settings)
    f = sim.fluid
    k = int(np.argmin(np.abs(f.x - 0.6) + f.y))
    sim.fluid = f.subset(np.array([k]))
    sim.fluid.x[:] += x_off * sim.dx
    sim.fluid.y[:] = height * sim.dx
    sim.fluid.p[:] = 0.0
    sim.fluid.rho[:] = sim.rho0
    sim.hook.sphbc_boundary_setup(sim=sim)
    _, ax, ay = sim.evaluate_rates()
    return sim, ax[0], ay[0] + sim.g


def virtual_after_setup(scheme, settings=None):
    sim = prepared(scheme, settings)
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.evaluate_rates()
    return sim, sim.virtual


# ------------------------------------------------------------------ liu-shao
def test_liu_shao_normal_direction_drops_the_tangential_push():
    """direction = normal: the repulsion along the wall normal only, so a particle off a
    station is pushed straight up, by the same amount wherever it is along the floor; the
    default (radial, r_ij / |r_ij|) pushes it sideways too, and less upwards."""
    _, ax_r, ay_r = lone_particle("liu-shao", {}, x_off=0.3, height=0.4)
    _, ax_n, ay_n = lone_particle("liu-shao", {"scheme.direction": "normal"}, 0.3, 0.4)
    _, ax_n0, ay_n0 = lone_particle("liu-shao", {"scheme.direction": "normal"}, 0.0, 0.4)
    assert abs(ax_r) > 0.1 * ay_r > 0.0
    assert ax_n == 0.0 and ax_n0 == 0.0
    assert ay_n == pytest.approx(ay_n0, rel=1e-12)
    assert ay_n > 1.1 * ay_r


def _floor_rows(sim, v):
    mid = (v.x > 0.3) & (v.x < 0.9) & (v.y < 0.5 * sim.dx)
    return mid, np.unique(np.round(v.y[mid] / sim.dx, 9))


@pytest.mark.parametrize("offset", [0.25, 1.0])
def test_liu_shao_ghost_offset_moves_the_ghost_rows(offset):
    """ghost_offset: the first ghost row lies offset dx behind the wall, the next ones dx
    apart (default 0.5: -0.5, -1.5, -2.5 dx under the floor)."""
    sim, v = virtual_after_setup("liu-shao")
    _, rows = _floor_rows(sim, v)
    np.testing.assert_allclose(rows, [-2.5, -1.5, -0.5, 0.0])
    sim, v = virtual_after_setup("liu-shao", {"scheme.ghost_offset": offset})
    _, rows = _floor_rows(sim, v)
    ghosts = rows[rows < 0]
    assert ghosts.max() == pytest.approx(-offset)
    np.testing.assert_allclose(np.diff(ghosts), 1.0)
    assert ghosts.min() >= -(sim.support / sim.dx) - 1e-9


def test_liu_shao_wall_row_weight_gives_the_wall_row_mass():
    """wall_row_weight = w: the type-1 particles on a straight wall carry w rho0 dx^2 in the
    fluid sums (default 0: they repel only); the ghost rows keep theirs."""
    masses = {}
    for w in (0.0, 0.5):
        sim, v = virtual_after_setup("liu-shao", {"scheme.wall_row_weight": w})
        mid, _ = _floor_rows(sim, v)
        on = mid & (np.abs(v.y) < 1e-9)
        ghost = mid & (v.y < 0)
        unit = sim.rho0 * sim.dx ** 2
        masses[w] = (v.m[on] / unit, v.m[ghost] / unit)
    assert on.sum() > 5
    np.testing.assert_allclose(masses[0.0][0], 0.0, atol=1e-12)
    np.testing.assert_allclose(masses[0.5][0], 0.5, rtol=1e-12)
    np.testing.assert_allclose(masses[0.5][1], masses[0.0][1], rtol=1e-12)


# ------------------------------------------------------------------ marrone
def test_marrone_velocity_interpolation_shepard_misses_a_linear_field():
    """velocity_interpolation: the node velocity from the fluid by MLS (default) reproduces
    a linear shear u = s y at the nodes' images next to the floor; Shepard's is biased
    towards the deeper fluid there.  The pressure (always MLS) is the same either way."""
    got = {}
    for method in ("mls", "shepard"):
        sim = prepared("marrone", {"scheme.velocity_interpolation": method})
        s = 1.0 / sim.H
        sim.fluid.u[:] = s * sim.fluid.y
        sim.hook.sphbc_boundary_setup(sim=sim)
        sim.evaluate_rates()
        got[method] = (sim.virtual.u.copy(), sim.virtual.p.copy(), sim, s)
    sim, s = got["mls"][2], got["mls"][3]
    v = sim.virtual
    floor = (v.y < 0) & (v.x > 0.3) & (v.x < 0.9)  # free slip: ghost u = node u on the floor
    image_y = -v.y[floor]  # the floor's ghost images (the nodes) mirror them
    err_mls = np.abs(got["mls"][0][floor] - s * image_y).max()
    err_shepard = np.abs(got["shepard"][0][floor] - s * image_y).max()
    assert err_mls < 1e-6 * s * sim.H
    assert err_shepard > 0.05 * s * sim.dx
    np.testing.assert_array_equal(got["mls"][1], got["shepard"][1])


# ------------------------------------------------------------------ monaghan
def monaghan_expected(sim, x, y, r0_over_dx=0.5, p2=4.0, p1=12.0, spacing=0.25, D=5.0):
    """Monaghan's force per unit mass summed over the floor's wall particles (every
    spacing dx from x = 0), written out here: D g H [(r0/r)^p1 - (r0/r)^p2] r / r^2."""
    wx = np.arange(0.0, 1.2 + 1e-9, spacing * sim.dx)
    rx, ry = x - wx, y
    r = np.hypot(rx, ry)
    r0 = r0_over_dx * sim.dx
    near = r < r0
    f = D * sim.g * sim.H * ((r0 / r[near]) ** p1 - (r0 / r[near]) ** p2) / r[near] ** 2
    return float(np.sum(f * ry))


@pytest.mark.parametrize("settings, kw", [({}, {}),
                                          ({"scheme.r0_over_dx": 0.4}, {"r0_over_dx": 0.4}),
                                          ({"scheme.p2": 6.0}, {"p2": 6.0})])
def test_monaghan_range_and_attractive_exponent(settings, kw):
    """r0_over_dx sets the repulsion's range and p2 its attractive exponent: a lone particle
    0.3 dx above the floor feels Monaghan's force summed over the wall particles in reach
    with the values set; at 0.45 dx it is out of reach of r0 = 0.4 dx."""
    sim, ax, ay = lone_particle("monaghan", settings, height=0.3)
    expected = monaghan_expected(sim, sim.fluid.x[0], sim.fluid.y[0], **kw)
    assert ay == pytest.approx(expected, rel=1e-9)
    default = monaghan_expected(sim, sim.fluid.x[0], sim.fluid.y[0])
    if kw:
        assert abs(ay - default) > 0.02 * default  # differs from the default run's
    _, _, ay_far = lone_particle("monaghan", settings, height=0.45)
    assert (ay_far == 0.0) == (kw.get("r0_over_dx") == 0.4)


# ------------------------------------------------------------------ pressure offset
@pytest.mark.parametrize("scheme", ["mdbc", "marrone"])
def test_pressure_offset_raises_the_wet_wall_pressure(scheme):
    """pressure_offset = 0.1: the wall particles with fluid in their support carry 0.1
    rho0 g H more pressure than in the default run (offset 0), the dry ones the same."""
    sim0, v0 = virtual_after_setup(scheme)
    sim1, v1 = virtual_after_setup(scheme, {"scheme.pressure_offset": 0.1})
    dp = (v1.p - v0.p) / (sim0.rho0 * sim0.g * sim0.H)
    wet = np.abs(dp - 0.1) < 1e-9
    dry = np.abs(dp) < 1e-12
    assert (wet | dry).all()
    assert wet.sum() > 0.5 * v0.n and dry.any()
