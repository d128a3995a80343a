"""mirror: the jitted image builder computes what the plain numpy version computes."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphbc import api


def _mirror(sim):
    return next(p for p in sim.pm.get_plugins() if type(p).__name__ == "MirrorGhosts")


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2 ** 32 - 1), slip=st.sampled_from(["free-slip", "no-slip"]),
       case=st.sampled_from(["dambreak", "hydrostatic"]), spread=st.floats(0.0, 1.0))
def test_jitted_images_equal_the_numpy_images(seed, slip, case, spread):
    """Fluid moved at random (some particles beside, at and behind the walls and in the
    corners): the same images, bit for bit and in the same order, as the numpy version."""
    sim, _ = api.prepare(case=case, scheme="mirror", resolution=8,
                         settings={"scheme.slip": slip})
    sim.hook.sphbc_boundary_setup(sim=sim)
    rng = np.random.default_rng(seed)
    f = sim.fluid
    f.x = f.x + spread * sim.h * rng.normal(size=f.n)
    f.y = f.y + spread * sim.h * rng.normal(size=f.n)
    f.u = rng.normal(size=f.n)
    f.v = rng.normal(size=f.n)
    mirror = _mirror(sim)
    mirror.sphbc_boundary_update(sim)
    got = mirror.images
    gx, gy, gu, gv, src, kind = mirror._images_numpy(sim)
    assert got.n == src.size
    for a, b in ((got.x, gx), (got.y, gy), (got.u, gu), (got.v, gv), (got.id, f.id[src]),
                 (got.kind, kind), (got.rho, f.rho[src]), (got.p, f.p[src])):
        np.testing.assert_array_equal(a, b)


def test_no_fluid_near_a_wall_gives_no_images():
    sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    sim.hook.sphbc_boundary_setup(sim=sim)
    f = sim.fluid
    f.x[:] = 0.6
    f.y[:] = 0.3
    mirror = _mirror(sim)
    mirror.sphbc_boundary_update(sim)
    assert mirror.images.n == 0 and mirror._images_numpy(sim)[4].size == 0


@pytest.mark.parametrize("continuity", ["wall", "tangential"])
def test_continuity_velocity_options_still_apply(continuity):
    sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8,
                         settings={"scheme.continuity_velocity": continuity})
    sim.hook.sphbc_boundary_setup(sim=sim)
    mirror = _mirror(sim)
    sim.fluid.u = np.linspace(-1, 1, sim.fluid.n)
    mirror.sphbc_boundary_update(sim)
    img = mirror.images
    assert img.n > 0
    if continuity == "wall":
        np.testing.assert_array_equal(img.uc, 0.0)
    else:
        src = np.searchsorted(sim.fluid.id, img.id)
        np.testing.assert_array_equal(img.uc, 0.5 * (sim.fluid.u[src] + img.u))
