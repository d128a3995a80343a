"""Schemes ``dbc`` (Crespo et al. 2007) and ``mdbc`` (English et al. 2022): the wall density's
continuity integration, its floor, the ghost node's kernel-corrected interpolation and a short
still-water run of each."""
import math

import numpy as np
import pytest

from sphbc_plugins.dbc import PARAMS as DBC_PARAMS
from sphbc_plugins.dbc import DynamicBoundary
from sphbc import api
from sphbc.interpolation import corrected_interpolate
from sphbc.kernels import SUPPORT, WENDLAND
from sphbc.neighbours import CellGrid
from sphbc.particles import ParticleSet
from sphbc.registry import hookimpl


def wendland_dw(r, h):
    """dW/dr of the 2-D Wendland C2 kernel, written out independently of sphbc.kernels."""
    q = r / h
    return np.where(q < 2.0, 7.0 / (4.0 * math.pi * h * h) * (-5.0 * q * (1.0 - 0.5 * q) ** 3) / h,
                    0.0)


def brute_force_rate(bx, by, f, h):
    """sum_f m_f (0 - v_f) . grad_b W_bf over every wall-fluid pair (numpy, no neighbour list)."""
    rx = bx[:, None] - f["x"][None, :]
    ry = by[:, None] - f["y"][None, :]
    r = np.hypot(rx, ry)
    dw_r = np.divide(wendland_dw(r, h), r, out=np.zeros_like(r), where=r > 0)
    return -(f["m"] * (f["u"] * rx + f["v"] * ry) * dw_r).sum(axis=1)


class RecordingDBC(DynamicBoundary):
    """dbc that records the fluid it sees at each stage and its density after each stage."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.seen, self.after = [], []

    @hookimpl
    def sphbc_boundary_update(self, sim):
        super().sphbc_boundary_update(sim)
        f = sim.fluid
        self.seen.append({k: getattr(f, k).copy() for k in ("x", "y", "u", "v", "m")})

    @hookimpl
    def sphbc_boundary_integrate(self, sim, stage, dt):
        super().sphbc_boundary_integrate(sim, stage, dt)
        self.after.append((stage, dt, self.virtual.rho.copy(), self.virtual.p.copy()))


@pytest.fixture
def recording(registered):
    """The recording dbc, registered as ``test-dbc-rec`` with dbc's parameters."""
    registered("test-dbc-rec", RecordingDBC, params=DBC_PARAMS)


def moving_tank(min_density, velocity=None, seed=0):
    """Hydrostatic tank (H/dx 10) with the recording dbc set up, random fluid velocities
    (or ``velocity``) and wall densities 1.00-1.01 rho0; returns (sim, scheme)."""
    sim, _ = api.prepare(case="hydrostatic", scheme="test-dbc-rec", resolution=10,
                         settings={"scheme.min_density": min_density})
    scheme = sim.pm.get_plugin("scheme:test-dbc-rec")
    sim.hook.sphbc_boundary_setup(sim=sim)
    rng = np.random.default_rng(seed)
    f = sim.fluid
    if velocity is None:
        f.u = 0.3 * rng.normal(size=f.n) * math.sqrt(sim.g * sim.H)
        f.v = 0.3 * rng.normal(size=f.n) * math.sqrt(sim.g * sim.H)
    else:
        f.u = np.full(f.n, velocity[0])
        f.v = np.full(f.n, velocity[1])
    scheme.virtual.rho = sim.rho0 * (1.0 + 0.01 * rng.uniform(size=scheme.virtual.n))
    return sim, scheme


@pytest.mark.parametrize("min_density", ["none", "rho0"])
def test_dbc_density_changes_by_the_continuity_rate(recording, min_density):
    """Over one step the wall density moves from its step-start value by dt/2 (predictor)
    and dt (corrector) times the continuity rate of the fluid at that stage, as a numpy
    sum over all fluid-wall pairs gives it (to 1e-10), and p follows the Tait EOS."""
    sim, scheme = moving_tank(min_density)
    rho_start = scheme.virtual.rho.copy()
    sim.step(sim.next_dt())
    lat = scheme.lattice
    assert [a[0] for a in scheme.after] == [0, 1] and len(scheme.seen) == 2
    moved = 0
    for seen, (stage, dt, rho, p) in zip(scheme.seen, scheme.after):
        rate = brute_force_rate(lat.x, lat.y, seen, sim.h)
        expect = rho_start + dt * rate
        if min_density == "rho0":
            expect = np.maximum(expect, sim.rho0)
        np.testing.assert_allclose(rho - rho_start, expect - rho_start, rtol=1e-10, atol=1e-12)
        B = sim.rho0 * sim.c0 ** 2 / 7.0
        np.testing.assert_allclose(p, B * ((rho / sim.rho0) ** 7 - 1.0), rtol=1e-12, atol=1e-9)
        moved += np.count_nonzero(np.abs(dt * rate) > 1e-6 * sim.rho0)
    assert moved > 50  # the check is not vacuous: many wall particles saw fluid move
    assert dt == scheme.after[1][1] and scheme.after[0][1] == pytest.approx(0.5 * dt)


def test_dbc_floor_keeps_rho0(recording):
    """Fluid moving away from the floor lowers the floor particles' density: with
    min_density = rho0 they stop at rho0, unclamped they fall below it."""
    lows = {}
    for min_density in ("rho0", "none"):
        sim, scheme = moving_tank(min_density, velocity=(0.0, 0.5))
        scheme.virtual.rho = np.full(scheme.virtual.n, sim.rho0)
        sim.step(sim.next_dt())
        lows[min_density] = scheme.virtual.rho.min()
        assert (scheme.rate < 0).sum() > 10
    assert lows["rho0"] == 1000.0
    assert lows["none"] < 1000.0 - 1e-6


# ------------------------------------------------------------------ mDBC interpolation
DX = 0.02


def half_plane(jitter, seed):
    """A jittered lattice filling 0 < y < 8 dx, 0 < x < 16 dx, with varying volumes."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid((np.arange(16) + 0.5) * DX, (np.arange(8) + 0.5) * DX)
    x = gx.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    y = gy.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    rho = 1000.0 * (1.0 + 0.02 * rng.uniform(-1, 1, x.size))
    z = np.zeros(x.size)
    return ParticleSet(x, y, z, z.copy(), rho, z.copy(), 1000.0 * DX * DX * np.ones(x.size))


@pytest.mark.parametrize("jitter,seed", [(0.0, 0), (0.3, 1), (0.3, 2)])
def test_corrected_interpolation_reproduces_linear_fields(jitter, seed):
    """At points inside the fluid, also within dx/4 to 2.5 dx of its edge where the support
    is one-sided (mDBC's ghost nodes), the 3 x 3 kernel-corrected system returns a linear
    field's value and gradient to round-off."""
    src = half_plane(jitter, seed)
    h = 1.3 * DX
    rng = np.random.default_rng(seed + 10)
    qx = rng.uniform(4 * DX, 12 * DX, 40)
    qy = np.concatenate([rng.uniform(0.25 * DX, 2.5 * DX, 20), rng.uniform(3 * DX, 5 * DX, 20)])
    nb = CellGrid(src.x, src.y, SUPPORT * h).query(qx, qy)
    a, b, c = 1000.0, 37.0, -981.0
    field = a + b * src.x + c * src.y
    val, gx, gy, det, wsum, ok = corrected_interpolate(qx, qy, nb, src, field, h, WENDLAND)
    assert ok.all() and (wsum > 0).all() and (np.abs(det) >= 1e-3).all()
    np.testing.assert_allclose(val, a + b * qx + c * qy, rtol=1e-12)
    np.testing.assert_allclose(gx, b, rtol=1e-8)
    np.testing.assert_allclose(gy, c, rtol=1e-8)


def test_corrected_interpolation_shepard_fallback():
    """Below the determinant threshold the wrapper gives Shepard (a constant exactly, zero
    gradient); with no neighbour 0 and kernel sum 0."""
    src = half_plane(0.3, 3)
    h = 1.3 * DX
    qx, qy = np.array([0.1, 0.15, 5.0]), np.array([0.3 * DX, 2 * DX, 5.0])
    nb = CellGrid(src.x, src.y, SUPPORT * h).query(qx, qy)
    val, gx, gy, _, wsum, ok = corrected_interpolate(qx, qy, nb, src, np.full(src.n, 1234.5),
                                                     h, WENDLAND, min_det=1e30)
    assert not ok.any()
    np.testing.assert_allclose(val[:2], 1234.5, rtol=1e-13)
    assert (gx == 0).all() and (gy == 0).all()
    assert val[2] == 0.0 and wsum[2] == 0.0 and wsum[:2].min() > 0


def test_mdbc_wall_density_continues_a_linear_field():
    """With the fluid's density linear in x, y, mdbc's wall particles whose ghost node used the
    corrected interpolation carry that linear field at their own position (the extrapolation
    rho_g + (x_b - x_g) . grad rho has the right sign), corners included."""
    sim, _ = api.prepare(case="hydrostatic", scheme="mdbc", resolution=10)
    scheme = sim.pm.get_plugin("scheme:mdbc")
    sim.hook.sphbc_boundary_setup(sim=sim)
    f = sim.fluid
    grad = (3.0 / sim.H, -7.0 / sim.H)  # kg/m^3 per m
    f.rho = 1000.0 + grad[0] * f.x + grad[1] * f.y
    sim.fluid_grid = CellGrid(f.x, f.y, sim.support)
    sim.hook.sphbc_boundary_update(sim=sim)
    vs, lat = scheme.virtual, scheme.lattice
    exact = 1000.0 + grad[0] * lat.x + grad[1] * lat.y
    ok = scheme.corrected
    assert ok.sum() > 0.5 * lat.n and (ok & (lat.kind == 2)).any()
    np.testing.assert_allclose(vs.rho[ok], exact[ok], rtol=1e-12)


# ------------------------------------------------------------------ still water
@pytest.mark.parametrize("scheme", ["dbc", "mdbc"])
def test_still_water_stays_in_tank(scheme):
    """0.3 s of the hydrostatic tank (H/dx = 10): completes, nothing leaves the tank, the
    walls carry pressure."""
    sim, _ = api.prepare(case="hydrostatic", scheme=scheme, resolution=10)
    assert sim.run(0.3, 0.1) == "completed"
    f = sim.fluid
    L = sim.case.tank_length
    assert f.y.min() > 0.0 and f.x.min() > 0.0 and f.x.max() < L
    assert sim.virtual.p.max() > 0.5 * sim.rho0 * sim.g * sim.H
