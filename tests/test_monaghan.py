"""monaghan's optional wall viscosity (``scheme.wall_alpha``, Monaghan & Kajtar 2009):
it brakes only a normal approach, it makes the r^-12 wall inelastic, and it is off by
default."""
import math

import numpy as np
import pytest

from sphbc_plugins.monaghan import (PARAMS, lj_force, viscous_force, wall_particle_loads,
                              wall_particle_normals)
from sphbc import metrics
from sphbc.geometry import tank
from sphbc.kernels import WENDLAND, kernel_dw

DX = 0.01
H_SPH = 1.3 * DX
C0 = 20.0 * math.sqrt(9.81 * 0.6)
RHO0 = 1000.0
SPACING = DX / 4
M_WALL = RHO0 * DX * SPACING


def test_wall_viscosity_is_off_by_default():
    assert PARAMS["wall_alpha"].default == 0.0


def test_viscous_force_brakes_only_a_normal_approach():
    """Floor wall particle at the origin, normal +y, fluid particle at r_ab = (0.3, 0.4) dx."""
    rx, ry = 0.3 * DX, 0.4 * DX
    args = (0.0, 1.0, RHO0, M_WALL, 0.5, C0, H_SPH, WENDLAND)
    fx, fy = viscous_force(rx, ry, 0.0, -1.0, *args)  # approaching the wall
    r2 = rx * rx + ry * ry
    r = math.sqrt(r2)
    vr = -1.0 * ry  # (v_a . n) n . r_ab
    pi_ab = -0.5 * C0 * H_SPH * vr / (r2 + 0.01 * H_SPH ** 2) / RHO0
    expected = -M_WALL * pi_ab * kernel_dw(r, H_SPH, WENDLAND) / r
    assert fx == pytest.approx(expected * rx, rel=1e-12)
    assert fy == pytest.approx(expected * ry, rel=1e-12)
    assert fy > 0.0  # pushes the particle back into the fluid
    assert viscous_force(rx, ry, 0.0, 1.0, *args) == (0.0, 0.0)  # receding
    assert viscous_force(rx, ry, -3.0, 0.0, *args) == (0.0, 0.0)  # sliding: free slip
    assert viscous_force(rx, ry, 2.0, 1.0, *args) == (0.0, 0.0)  # sliding off the wall


def test_wall_particle_normals_bisect_the_corners():
    walls = [tank(1.2, 1.0)]
    wx = np.array([0.0, 0.5, 0.0, 1.2, 1.2])
    wy = np.array([0.0, 0.0, 0.5, 0.0, 0.7])
    nx, ny = wall_particle_normals(wx, wy, walls, 1e-9)
    s = math.sqrt(0.5)
    np.testing.assert_allclose(nx, [s, 0.0, 1.0, -s, -1.0], atol=1e-12)
    np.testing.assert_allclose(ny, [s, 1.0, 0.0, s, 0.0], atol=1e-12)


def bounce(alpha, v_in):
    """Restitution |v_out| / v_in of a lone particle thrown at a straight wall of wall
    particles (spacing dx/4, repulsion defaults), integrated with a small explicit step."""
    wx = np.arange(-40, 41) * SPACING
    r0, strength = DX / 2, 5.0 * 9.81 * 0.6
    x, y, u, v = 0.13 * DX, 0.5 * DX, 0.0, -v_in
    dt = 0.25 * H_SPH / (C0 + v_in) / 20
    for _ in range(100000):
        ax = ay = 0.0
        for xb in wx:
            fx, fy = lj_force(x - xb, y, r0, strength, 12.0, 4.0)
            gx, gy = viscous_force(x - xb, y, u, v, 0.0, 1.0, RHO0, M_WALL, alpha, C0,
                                   H_SPH, WENDLAND)
            ax += fx + gx
            ay += fy + gy
        u, v = u + dt * ax, v + dt * ay
        x, y = x + dt * u, y + dt * v
        if v > 0.0 and y > r0:  # out of the repulsion's range, moving away
            return v / v_in
    raise AssertionError("the particle did not come back")


def test_wall_viscosity_makes_the_wall_inelastic():
    """Monaghan's r^-12 wall returns a particle elastically; the wall viscosity takes
    energy out of the approach, more with a larger alpha (measured at 1 m/s: 0.999,
    0.908, 0.675 for alpha 0, 0.1, 0.4)."""
    e = [bounce(alpha, 1.0) for alpha in (0.0, 0.1, 0.4)]
    assert e[0] > 0.99
    assert e[0] > e[1] > e[2]
    assert e[2] < 0.8


def test_still_tank_settles_with_the_wall_viscosity(run_case):
    """With the defaults monaghan's still tank does not settle (0.180 sqrt(gH) at H/dx 10,
    a strict xfail in test_schemes.py).  With scheme.wall_alpha = 0.4 it does (measured
    0.015 sqrt(gH) over t* [8, 10]), and no particle leaves the tank."""
    _, ds = run_case(case="hydrostatic", scheme="monaghan", resolution=10, dt_out=0.05,
                     settings={"scheme.wall_alpha": 0.4})
    assert ds.attrs["status"] == "completed"
    t_ref = math.sqrt(0.6 / 9.81)
    speed = metrics.max_speed(ds, 8 * t_ref, 10 * t_ref)
    assert speed < 0.05, f"max speed {speed:.3f} sqrt(gH) over t* in [8, 10]"
    assert metrics.outside_count(ds).max() == 0


def test_wall_load_includes_the_wall_viscosity():
    """The scheme's own wall pressure counts every force its wall exerts: a particle
    approaching beyond the repulsion's range r0 (inside the kernel support) loads the
    wall only through the viscosity."""
    x, y = np.array([0.1 * DX]), np.array([0.9 * DX])
    u, v = np.array([0.5]), np.array([-2.0])
    rho, m = np.array([RHO0]), np.array([RHO0 * DX * DX])
    start, index = np.array([0, 1]), np.array([0])
    wall = (np.array([0.0]), np.array([0.0]), np.array([0.0]), np.array([1.0]))

    def load(alpha):
        return wall_particle_loads(start, index, *wall, x, y, u, v, rho, m, DX / 2,
                                   5.0 * 9.81 * 0.6, 12.0, 4.0, M_WALL, alpha, C0, H_SPH,
                                   WENDLAND, 0.0, 1.0)[0]

    assert load(0.0) == 0.0
    fx, fy = viscous_force(x[0], y[0], u[0], v[0], 0.0, 1.0, RHO0, M_WALL, 0.4, C0, H_SPH,
                           WENDLAND)
    assert fy > 0.0
    assert load(0.4) == pytest.approx(m[0] * fy, rel=1e-12)
