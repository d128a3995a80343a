"""The fluid-fluid sums of sphbc.physics.fluid_rates: conservation and simple fields."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphbc.eos import density_array
from sphbc.kernels import CUBIC, SUPPORT, WENDLAND
from sphbc.neighbours import CellGrid
from sphbc.physics import fluid_rates

RHO0 = 1000.0
G = 9.81
C0 = 20.0 * math.sqrt(G * 0.6)
DX = 0.05
EMPTY = np.zeros(0)
EMPTY_I = np.zeros(0, np.int64)


def lattice(nx, ny, dx=DX):
    gx, gy = np.meshgrid((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx)
    return gx.ravel(), gy.ravel()


def still_column(nx, ny):
    """A lattice column of depth ny dx at rest: x, y, zeros, rho (Tait), p = rho0 g (H - y), m."""
    x, y = lattice(nx, ny)
    p = RHO0 * G * (ny * DX - y)
    return x, y, np.zeros(x.size), density_array(p, RHO0, C0), p, np.full(x.size, RHO0 * DX * DX)


def rates(x, y, u, v, rho, p, m, h, kernel_id=WENDLAND, alpha=0.0, nu=0.0, delta=0.0,
          delta_hydrostatic=False, c0=C0, g=G, central=False):
    """Call fluid_rates with fluid neighbours only (an empty virtual set)."""
    n = x.size
    drho, ax, ay = np.empty(n), np.empty(n), np.empty(n)
    fluid_rates(x, y, u, v, rho, p, m, CellGrid(x, y, SUPPORT * h).arrays,
                EMPTY, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY, EMPTY,
                CellGrid(EMPTY, EMPTY, SUPPORT * h).arrays,
                h, kernel_id, c0, RHO0, g, alpha, alpha, nu, delta, delta_hydrostatic, True,
                drho, ax, ay, -1.0, central)
    return drho, ax, ay


@st.composite
def random_fluid(draw):
    """A jittered lattice with random velocities, densities, pressures and masses."""
    nx = draw(st.integers(3, 9))
    ny = draw(st.integers(3, 9))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    jitter = draw(st.floats(0.0, 0.45))
    h_over_dx = draw(st.floats(1.0, 2.0))
    rng = np.random.default_rng(seed)
    x, y = lattice(nx, ny)
    n = x.size
    x = x + jitter * DX * rng.uniform(-1, 1, n)
    y = y + jitter * DX * rng.uniform(-1, 1, n)
    u = rng.normal(0, 1.0, n)
    v = rng.normal(0, 1.0, n)
    rho = RHO0 * (1 + rng.uniform(-0.03, 0.03, n))
    p = rng.uniform(-2e3, 2e4, n)
    m = RHO0 * DX * DX * (1 + rng.uniform(-0.2, 0.2, n))
    return x, y, u, v, rho, p, m, h_over_dx * DX


def random_virtual(rng, x, y, h, n):
    """n virtual particles around and inside the fluid block (some outside its bounding
    box) with random velocities, densities and pressures: x, y, u, v, uc, vc, rho, p, m."""
    vx = rng.uniform(x.min() - 3 * h, x.max() + 3 * h, n)
    vy = rng.uniform(y.min() - 3 * h, y.max() + 3 * h, n)
    vu, vv, vuc, vvc = (rng.normal(0, 1, n) for _ in range(4))
    vrho = RHO0 * (1 + rng.uniform(-0.03, 0.03, n))
    vp = rng.uniform(0, 2e4, n)
    return vx, vy, vu, vv, vuc, vvc, vrho, vp, np.full(n, RHO0 * DX * DX)


kernels = st.sampled_from([WENDLAND, CUBIC])


@given(fluid=random_fluid(), kernel_id=kernels, alpha=st.floats(0.01, 2.0),
       nu=st.floats(1e-6, 1e-2), delta=st.floats(0.01, 1.0), dh=st.booleans())
def test_linear_momentum_conserved(fluid, kernel_id, alpha, nu, delta, dh):
    """sum_i m_i a_i = 0 to round-off: every fluid-fluid pair term is antisymmetric."""
    x, y, u, v, rho, p, m, h = fluid
    _, ax, ay = rates(x, y, u, v, rho, p, m, h, kernel_id, alpha, nu, delta, dh)
    assert np.all(np.isfinite(ax)) and np.all(np.isfinite(ay))
    scale = np.sum(m * np.hypot(ax, ay))
    assert scale > 0
    assert abs(np.sum(m * ax)) / scale < 1e-10
    assert abs(np.sum(m * ay)) / scale < 1e-10


@given(fluid=random_fluid(), kernel_id=kernels, alpha=st.floats(0.01, 2.0))
def test_angular_momentum_conserved_without_laminar_viscosity(fluid, kernel_id, alpha):
    """Pressure and artificial-viscosity pair forces act along r_ij: no net torque."""
    x, y, u, v, rho, p, m, h = fluid
    _, ax, ay = rates(x, y, u, v, rho, p, m, h, kernel_id, alpha=alpha)
    torque = m * (x * ay - y * ax)
    scale = np.sum(m * np.hypot(x, y) * np.hypot(ax, ay))
    assert abs(torque.sum()) / scale < 1e-10


@given(fluid=random_fluid(), kernel_id=kernels, nu=st.floats(1e-6, 1e-2))
def test_central_laminar_term_conserves_angular_momentum(fluid, kernel_id, nu):
    """The monaghan-cleary laminar term acts along r_ij: no net torque; Lo & Shao's, along
    v_ij, leaves one (the same fluid, measured: far above round-off)."""
    x, y, u, v, rho, _, m, h = fluid
    p = np.zeros_like(x)
    for central in (True, False):
        _, ax, ay = rates(x, y, u, v, rho, p, m, h, kernel_id, nu=nu, central=central)
        torque = np.sum(m * (x * ay - y * ax))
        scale = np.sum(m * np.hypot(x, y) * np.hypot(ax, ay))
        assert (abs(torque) / scale < 1e-10) == central


@given(fluid=random_fluid(), kernel_id=kernels, omega=st.floats(-10.0, 10.0),
       cx=st.floats(-1.0, 1.0), cy=st.floats(-1.0, 1.0))
def test_central_laminar_term_leaves_rigid_rotation_alone(fluid, kernel_id, omega, cx, cy):
    """In rigid rotation about any point v_ij . r_ij = 0 for every pair, so the central term
    exerts no force at all (to round-off of the velocities)."""
    x, y, _, _, rho, _, m, h = fluid
    u, v = -omega * (y - cy), omega * (x - cx)
    _, ax, ay = rates(x, y, u, v, rho, np.zeros_like(x), m, h, kernel_id, nu=1e-2,
                      central=True)
    scale = 1e-2 * abs(omega) * np.sum(m) / (h * h) + 1e-300  # nu |grad v| / h per unit mass
    assert np.abs(np.hypot(ax, ay)).max() < 1e-9 * scale


@given(fluid=random_fluid(), kernel_id=kernels, alpha=st.floats(0.0, 2.0),
       nu=st.floats(0.0, 1e-2), central=st.booleans())
def test_viscous_terms_dissipate_kinetic_energy(fluid, kernel_id, alpha, nu, central):
    """With p = 0 only viscosity acts: sum_i m_i v_i . a_i <= 0."""
    x, y, u, v, rho, _, m, h = fluid
    _, ax, ay = rates(x, y, u, v, rho, np.zeros_like(x), m, h, kernel_id, alpha=alpha, nu=nu,
                      central=central)
    power = np.sum(m * (u * ax + v * ay))
    scale = np.sum(m * np.hypot(u, v) * np.hypot(ax, ay)) + 1e-300
    assert power <= 1e-12 * scale


@given(fluid=random_fluid(), kernel_id=kernels, delta=st.floats(0.01, 1.0))
def test_density_diffusion_conserves_volume_weighted_density(fluid, kernel_id, delta):
    """Still fluid, delta-SPH only (no hydrostatic term): sum_i V_i drho_i = 0."""
    x, y, _, _, rho, p, m, h = fluid
    z = np.zeros_like(x)
    drho, _, _ = rates(x, y, z, z, rho, p, m, h, kernel_id, delta=delta)
    vol = m / rho
    assert abs(np.sum(vol * drho)) < 1e-10 * np.sum(vol * np.abs(drho))


def interior(x, y, nx, ny, h, dx=DX):
    """Particles further than the kernel support from the lattice's edges."""
    margin = SUPPORT * h + 1e-9
    return ((x > margin) & (x < nx * dx - margin) & (y > margin) & (y < ny * dx - margin))


@pytest.mark.parametrize("kernel_id", [WENDLAND, CUBIC])
def test_uniform_still_fluid_interior_at_rest(kernel_id):
    """Uniform lattice, uniform p and rho, no motion: interior a = 0 and drho = 0."""
    nx = ny = 12
    h = 1.3 * DX
    x, y = lattice(nx, ny)
    n = x.size
    z = np.zeros(n)
    p = np.full(n, 5000.0)
    rho = density_array(p, RHO0, C0)
    m = np.full(n, RHO0 * DX * DX)
    drho, ax, ay = rates(x, y, z, z, rho, p, m, h, kernel_id, alpha=0.1, nu=1e-3, delta=0.1,
                         delta_hydrostatic=True, g=0.0)
    inner = interior(x, y, nx, ny, h)
    assert inner.sum() >= 16
    scale = 2 * p[0] / rho[0] / DX  # magnitude of one pair's pressure term
    assert np.abs(ax[inner]).max() < 1e-10 * scale
    assert np.abs(ay[inner]).max() < 1e-10 * scale
    assert np.abs(drho[inner]).max() < 1e-10 * rho[0] * C0 / DX
    # the truncated support at the edges does push outwards (p > 0)
    left = x < 0.5 * DX + 1e-9
    assert np.all(ax[left] < 0)


@pytest.mark.parametrize("kernel_id", [WENDLAND, CUBIC])
def test_hydrostatic_pressure_gradient_balances_gravity(kernel_id):
    """p = rho0 g (H - y) on a lattice: the pressure term gives a_y = +g in the interior."""
    nx, ny = 14, 14
    h = 1.3 * DX
    x, y, z, rho, p, m = still_column(nx, ny)
    _, ax, ay = rates(x, y, z, z, rho, p, m, h, kernel_id)
    inner = interior(x, y, nx, ny, h)
    # lattice discretisation error at h/dx = 1.3 is a few per cent (Wendland: ~3.5 %)
    np.testing.assert_allclose(ay[inner], G, rtol=0.05)
    assert np.abs(ax[inner]).max() < 1e-9 * G


@pytest.mark.parametrize("kernel_id", [WENDLAND, CUBIC])
def test_continuity_of_uniform_expansion(kernel_id):
    """v = eps (x, y) on a uniform lattice: drho/dt = -rho div v = -2 eps rho (interior)."""
    nx = ny = 14
    h = 1.3 * DX
    x, y = lattice(nx, ny)
    eps = 0.3
    rho = np.full(x.size, RHO0)
    m = np.full(x.size, RHO0 * DX * DX)
    drho, _, _ = rates(x, y, eps * x, eps * y, rho, np.zeros(x.size), m, h, kernel_id)
    inner = interior(x, y, nx, ny, h)
    np.testing.assert_allclose(drho[inner], -2 * eps * RHO0, rtol=0.05)


def test_hydrostatic_correction_of_density_diffusion():
    """With delta_hydrostatic the delta-SPH term leaves a still hydrostatic column
    (nearly) alone; without it, it diffuses the hydrostatic density gradient where the
    kernel is truncated (free surface, bottom and sides)."""
    nx, ny = 12, 16
    h = 1.3 * DX
    x, y, z, rho, p, m = still_column(nx, ny)
    d_off, _, _ = rates(x, y, z, z, rho, p, m, h, delta=0.1, delta_hydrostatic=False)
    d_on, _, _ = rates(x, y, z, z, rho, p, m, h, delta=0.1, delta_hydrostatic=True)
    top = y > ny * DX - DX
    assert np.all(d_off[top] > 0), "denser water below diffuses up: top rows gain density"
    assert np.abs(d_on).max() < 0.05 * np.abs(d_off).max()


def all_pairs_rates(fl, vs, h, kernel_id, alpha, alpha_virtual, nu, delta, hydro,
                    wall_pushes_only, central=False):
    """The module docstring's sums over every pair (no neighbour search), in numpy."""
    from sphbc.kernels import kernel_dw
    x, y, u, v, rho, p, m = fl
    vx, vy, vu, vv, vuc, vvc, vrho, vp, vm = vs
    n = x.size
    drho, ax, ay = np.zeros(n), np.zeros(n), np.zeros(n)
    eps = 0.01 * h * h
    sources = [((x, y, u, v, u, v, rho, p, m), True, alpha),
               ((vx, vy, vu, vv, vuc, vvc, vrho, vp, vm), False, alpha_virtual)]
    for i in range(n):
        pi = p[i] / rho[i] ** 2
        for (sx, sy, su, sv, suc, svc, srho, sp, sm), fluid, a in sources:
            if not fluid and wall_pushes_only:
                pi = max(pi, 0.0)
            for j in range(sx.size):
                rx, ry = x[i] - sx[j], y[i] - sy[j]
                r2 = rx * rx + ry * ry
                if (fluid and j == i) or r2 <= 0.0 or r2 >= (SUPPORT * h) ** 2:
                    continue
                r = math.sqrt(r2)
                gx, gy = kernel_dw(r, h, kernel_id) * rx / r, kernel_dw(r, h, kernel_id) * ry / r
                uij, vij = u[i] - su[j], v[i] - sv[j]
                vr = uij * rx + vij * ry
                visc = (-a * C0 * h * vr / (r2 + eps) / (0.5 * (rho[i] + srho[j]))
                        if a > 0 and vr < 0 else 0.0)
                coef = sm[j] * (pi + sp[j] / srho[j] ** 2 + visc)
                if central:  # Monaghan 2005's form, along r_ij
                    lam = sm[j] * 16 * nu * vr / ((rho[i] + srho[j]) * (r2 + eps))
                    ax[i] += -coef * gx + lam * gx
                    ay[i] += -coef * gy + lam * gy
                else:
                    lam = sm[j] * 4 * nu * (rx * gx + ry * gy) / ((rho[i] + srho[j]) * (r2 + eps))
                    ax[i] += -coef * gx + lam * uij
                    ay[i] += -coef * gy + lam * vij
                drho[i] += sm[j] * ((u[i] - suc[j]) * gx + (v[i] - svc[j]) * gy)
                if fluid:
                    drho[i] -= (delta * h * C0 * 2 * (srho[j] - rho[i] - hydro * (y[i] - sy[j]))
                                * (rx * gx + ry * gy) / r2 * sm[j] / srho[j])
    return drho, ax, ay


@given(fluid=random_fluid(), kernel_id=kernels, alpha=st.floats(0.0, 2.0),
       virtual_alpha=st.floats(0.0, 2.0), nu=st.sampled_from([0.0, 1e-3]),
       delta=st.sampled_from([0.0, 0.1]), hydrostatic=st.booleans(),
       wall_pushes_only=st.booleans(), n_virtual=st.integers(0, 40), seed=st.integers(0, 2 ** 31),
       central=st.booleans())
def test_rates_equal_all_pairs_sums(fluid, kernel_id, alpha, virtual_alpha, nu, delta,
                                    hydrostatic, wall_pushes_only, n_virtual, seed, central):
    """The cell-list sums, fluid and virtual neighbours both, equal the formulas summed over
    every pair: no neighbour missed, none counted twice, each term as documented."""
    x, y, u, v, rho, p, m, h = fluid
    rng = np.random.default_rng(seed)
    vx, vy, vu, vv, vuc, vvc, vrho, vp, vm = random_virtual(rng, x, y, h, n_virtual)
    hydro = RHO0 * G / C0 ** 2 if hydrostatic else 0.0
    n = x.size
    drho, ax, ay = np.empty(n), np.empty(n), np.empty(n)
    fluid_rates(x, y, u, v, rho, p, m, CellGrid(x, y, SUPPORT * h).arrays,
                vx, vy, vu, vv, vuc, vvc, vrho, vp, vm, CellGrid(vx, vy, SUPPORT * h).arrays,
                h, kernel_id, C0, RHO0, G, alpha, virtual_alpha, nu, delta, hydrostatic,
                wall_pushes_only, drho, ax, ay, -1.0, central)
    want = all_pairs_rates((x, y, u, v, rho, p, m), (vx, vy, vu, vv, vuc, vvc, vrho, vp, vm),
                           h, kernel_id, alpha, virtual_alpha, nu, delta, hydro,
                           wall_pushes_only, central)
    for got, ref in zip((drho, ax, ay), want):
        scale = np.abs(ref).max() + 1e-300
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * scale)
