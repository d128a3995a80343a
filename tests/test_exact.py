"""The exact solutions of the wall-flow cases (sphbc.analysis.exact): each satisfies its
equation, boundary and initial conditions, and the row profile averages as it says."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphbc.analysis import exact

L, NU = 1.0, 0.01


def test_poiseuille_starts_at_rest_holds_the_plates_and_reaches_its_steady_peak():
    F = 1e-5  # PySPH's default body force
    y = np.linspace(0.0, L, 41)
    assert np.abs(exact.poiseuille(y, 0.0, L, F, NU)).max() < 1e-8 * exact.poiseuille_peak(L, F, NU)
    late = exact.poiseuille(y, 50.0 * L ** 2 / NU, L, F, NU)
    np.testing.assert_allclose(late, F / (2 * NU) * y * (L - y), atol=1e-12)
    assert late.max() == pytest.approx(exact.poiseuille_peak(L, F, NU), rel=1e-12)
    for t in (0.01, 0.1, 1.0):
        u = exact.poiseuille(np.array([0.0, L]), t * L ** 2 / NU, L, F, NU)
        assert np.abs(u).max() < 1e-12


@pytest.mark.parametrize("flow", ["poiseuille", "couette"])
@pytest.mark.parametrize("tstar", [0.02, 0.1, 0.2])
def test_the_series_satisfy_the_diffusion_equation(flow, tstar):
    """u_t = nu u_yy (+ F for Poiseuille), by central differences at interior points."""
    F, U0 = 2.0e-3, 1.0
    t = tstar * L ** 2 / NU
    y = np.linspace(0.2, 0.8, 7)
    h, dt = 1e-3, 1e-3 * t

    def u(yy, tt):
        return (exact.poiseuille(yy, tt, L, F, NU) if flow == "poiseuille"
                else exact.couette(yy, tt, L, U0, NU))
    u_t = (u(y, t + dt) - u(y, t - dt)) / (2 * dt)
    u_yy = (u(y + h, t) - 2 * u(y, t) + u(y - h, t)) / h ** 2
    rhs = NU * u_yy + (F if flow == "poiseuille" else 0.0)
    scale = np.abs(u_t).max()
    np.testing.assert_allclose(u_t, rhs, atol=1e-4 * scale)


def test_couette_holds_its_plates_and_ends_linear():
    U0 = 1.0
    for tstar in (0.01, 0.2):
        u = exact.couette(np.array([0.0, L]), tstar * L ** 2 / NU, L, U0, NU)
        np.testing.assert_allclose(u, [0.0, U0], atol=1e-9)
    y = np.linspace(0.0, L, 11)
    np.testing.assert_allclose(exact.couette(y, 30 * L ** 2 / NU, L, U0, NU), U0 * y / L,
                               atol=1e-12)


def test_taylor_couette_holds_both_circles():
    r_i, r_o, omega = 0.5, 1.0, 2.0
    u = exact.taylor_couette(np.array([r_i, r_o]), r_i, r_o, omega)
    np.testing.assert_allclose(u, [omega * r_i, 0.0], atol=1e-12)
    # u = A r + B / r solves the steady azimuthal equation u'' + u'/r - u/r^2 = 0
    r, h = np.linspace(0.6, 0.9, 4), 1e-4
    f = lambda x: exact.taylor_couette(x, r_i, r_o, omega)  # noqa: E731
    lhs = (f(r + h) - 2 * f(r) + f(r - h)) / h ** 2 + (f(r + h) - f(r - h)) / (2 * h) / r - f(r) / r ** 2
    assert np.abs(lhs).max() < 1e-5


@given(st.lists(st.floats(0.0, 0.999), min_size=1, max_size=60))
def test_row_profile_averages_each_row(ys):
    dx = 0.1
    y = np.array(ys)
    u = 3.0 * y + 1.0
    centres, means, counts = exact.row_profile(y, u, dx)
    assert counts.sum() == y.size
    assert np.all(np.diff(centres) > 0)
    for c, m, n in zip(centres, means, counts):
        k = round((c - dx / 2) / dx)  # the row: k dx <= y < (k + 1) dx, as floor(y / dx)
        inside = np.floor(y / dx) == k
        assert inside.sum() == n and m == pytest.approx(u[inside].mean(), rel=1e-12)
        assert np.all(np.abs(y[inside] - c) <= dx / 2 * (1 + 1e-9))


def test_profile_errors_are_relative_to_the_peak():
    linf, l2 = exact.profile_errors([1.0, 2.0, 3.5], [1.0, 2.0, 3.0], peak=5.0)
    assert linf == pytest.approx(0.1) and l2 == pytest.approx(math.sqrt(0.25 / 3) / 5.0)
