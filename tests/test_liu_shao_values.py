"""liu-shao's virtual values: the jitted post-processing of the interpolated fields
(:func:`wall_values`) gives the plain numpy expressions' bits, for both slip rules, at
corner particles and where no fluid is in reach."""
import numpy as np
import pytest

from sphbc import api
from sphbc.interpolation import SHEPARD, interpolate
from sphbc_plugins.liu_shao import LiuShao


def _plain(sim, scheme):
    """rho, u, v of the virtual particles by the numpy expressions of the seed's rules."""
    f = sim.fluid
    nb = sim.fluid_grid.query(scheme.qx, scheme.qy)
    vals, wsum, _ = interpolate(scheme.qx, scheme.qy, nb, f, [f.rho, f.p, f.u, f.v], sim.h,
                                sim.kernel_id, SHEPARD)
    rho, u, v = vals[0].copy(), vals[2], vals[3]
    rho[wsum <= 0.0] = sim.rho0
    if scheme.slip == "free-slip":
        un = u * scheme.vnx + v * scheme.vny
        gu, gv = u - 2.0 * un * scheme.vnx, v - 2.0 * un * scheme.vny
        gu[scheme.vcorner] = -u[scheme.vcorner]
        gv[scheme.vcorner] = -v[scheme.vcorner]
    else:
        gu, gv = -u, -v
    return rho, gu, gv, wsum


@pytest.mark.parametrize("slip", ["free-slip", "no-slip"])
def test_wall_values_are_the_plain_expressions(slip):
    sim, _ = api.prepare(case="dambreak", scheme="liu-shao", resolution=10,
                         settings={"scheme.slip": slip})
    rng = np.random.default_rng(7)
    f = sim.fluid
    f.u = rng.normal(size=f.n)
    f.v = rng.normal(size=f.n)
    sim.hook.sphbc_boundary_setup(sim=sim)
    scheme = next(p for p in sim.pm.get_plugins() if isinstance(p, LiuShao))
    sim.hook.sphbc_boundary_update(sim=sim)
    vs = sim.hook.sphbc_boundary_sources(sim=sim)
    rho, gu, gv, wsum = _plain(sim, scheme)
    assert (wsum <= 0.0).any() and (wsum > 0.0).any() and scheme.vcorner.any()
    for got, want in ((vs.rho, rho), (vs.u, gu), (vs.v, gv)):
        assert np.array_equal(got, want)
