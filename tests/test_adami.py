"""adami: Adami, Hu & Adams (2012) eq. 27 wall pressure, velocities, its own wall pressure."""
import numpy as np
import pytest

from sphbc_plugins.adami import adami_values
from sphbc import api
from sphbc.kernels import kernel_w


def _prepared(slip="no-slip", seed=0):
    """The still tank at H/dx 10 with a disturbed fluid state, the scheme set up."""
    sim, _ = api.prepare(case="hydrostatic", scheme="adami", resolution=10,
                         settings={"scheme.slip": slip})
    rng = np.random.default_rng(seed)
    f = sim.fluid
    f.x = f.x + 0.2 * sim.dx * rng.uniform(-1, 1, f.n)
    f.y = f.y + 0.2 * sim.dx * rng.uniform(-1, 1, f.n)
    f.u = rng.normal(0, 0.3, f.n)
    f.v = rng.normal(0, 0.3, f.n)
    f.p = f.p + 200.0 * rng.normal(0, 1, f.n)
    f.rho = f.rho + rng.normal(0, 1, f.n)
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.evaluate_rates()  # fluid grid, update, sources
    return sim


def test_eq27_against_a_sum_over_every_fluid_particle():
    """The wall particles' p and velocity are eq. 27 and eq. 22 summed over every fluid
    particle (brute force, numpy): p_w = (sum p_f W + g . sum rho_f (x_w - x_f) W) / sum W
    + the default pressure offset 0.1 rho0 g H, with g = (0, -g), v_w = -sum v_f W / sum W;
    no fluid in the support: p = 0 (no offset either)."""
    sim = _prepared()
    f, vs = sim.fluid, sim.virtual
    offset = 0.1 * sim.rho0 * sim.g * sim.H
    for k in range(vs.n):
        r = np.hypot(vs.x[k] - f.x, vs.y[k] - f.y)
        w = np.array([kernel_w(v, sim.h, sim.kernel_id) for v in r])
        if w.sum() == 0.0:
            assert vs.p[k] == 0.0
            continue
        p = (np.sum(f.p * w) - sim.g * np.sum(f.rho * (vs.y[k] - f.y) * w)) / w.sum()
        assert vs.p[k] == pytest.approx(p + offset, rel=1e-12, abs=1e-9)
        assert vs.u[k] == pytest.approx(-np.sum(f.u * w) / w.sum(), rel=1e-12, abs=1e-12)
        assert vs.v[k] == pytest.approx(-np.sum(f.v * w) / w.sum(), rel=1e-12, abs=1e-12)
    assert vs.alpha_factor == 1.0
    np.testing.assert_array_equal(vs.uc, 0.0)  # continuity sees the wall's own velocity
    # its own wall pressure: eq. 27 at the probe points themselves (no offset: the load
    # the fluid puts on the wall)
    px, py = np.array([0.3, 0.61, 1.2]), np.array([0.0, 0.0, 0.2])
    own = sim.hook.sphbc_wall_pressure(sim=sim, px=px, py=py)
    for k in range(px.size):
        w = np.array([kernel_w(v, sim.h, sim.kernel_id)
                      for v in np.hypot(px[k] - f.x, py[k] - f.y)])
        p = (np.sum(f.p * w) - sim.g * np.sum(f.rho * (py[k] - f.y) * w)) / w.sum()
        assert own[k] == pytest.approx(p, rel=1e-12)


def test_free_slip_drops_the_wall_viscosity():
    """free-slip: no artificial viscosity in fluid-wall pairs, the wall carries v~ itself."""
    sim = _prepared("free-slip")
    vs = sim.virtual
    assert vs.alpha_factor == 0.0
    _, u, v, wsum = adami_values(sim, vs.x, vs.y)
    np.testing.assert_array_equal(vs.u, u)
    np.testing.assert_array_equal(vs.v, v)


def test_wall_continues_the_hydrostatic_gradient():
    """In the initial still tank the floor's wall particles carry rho0 g (H - y_w), more than
    the fluid above them (within 1 % of rho0 g H, away from the corners): the body-force
    term has the right sign.  Without it they would read the fluid's mean pressure."""
    sim, _ = api.prepare(case="hydrostatic", scheme="adami", resolution=10,
                         settings={"scheme.pressure_offset": 0.0})
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.evaluate_rates()
    vs = sim.virtual
    wet = adami_values(sim, vs.x, vs.y)[3] > 0.0  # the deepest row is beyond the support
    floor = wet & (vs.y < 0) & (vs.x > 3 * sim.dx) & (vs.x < 1.2 - 3 * sim.dx)
    scale = sim.rho0 * sim.g * sim.H
    err = (vs.p[floor] - sim.rho0 * sim.g * (sim.H - vs.y[floor])) / scale
    assert np.abs(err).max() < 0.01, np.abs(err).max()


@pytest.mark.parametrize("offset", [0.0, 0.1, 0.37])
def test_the_pressure_offset_is_added_where_fluid_is_in_the_support(offset):
    """scheme.pressure_offset: p_w = eq. 27 + offset rho0 g H at every wall particle with
    fluid in its support, 0 elsewhere; the density follows the offset pressure."""
    sim, _ = api.prepare(case="hydrostatic", scheme="adami", resolution=10,
                         settings={"scheme.pressure_offset": offset})
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.evaluate_rates()
    vs = sim.virtual
    p, _, _, wsum = adami_values(sim, vs.x, vs.y)
    wet = wsum > 0.0
    assert wet.any() and (~wet).any()
    np.testing.assert_allclose(vs.p[wet], p[wet] + offset * sim.rho0 * sim.g * sim.H,
                               rtol=1e-13)
    np.testing.assert_array_equal(vs.p[~wet], 0.0)
    from sphbc.eos import density_array
    np.testing.assert_allclose(vs.rho, density_array(vs.p, sim.rho0, sim.c0), rtol=1e-13)
