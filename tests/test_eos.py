"""Tait equation of state and its inverse."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphbc.eos import GAMMA, density_array, pressure_array

RHO0 = 1000.0
G = 9.81
H = 0.6
C0 = 20.0 * math.sqrt(G * H)
B = RHO0 * C0 ** 2 / GAMMA


def test_reference_state():
    """rho0 <-> p = 0; the gauge pressure of the hydrostatic column has the Tait density."""
    assert pressure_array(np.array([RHO0]), RHO0, C0)[0] == 0.0
    assert density_array(np.array([0.0]), RHO0, C0)[0] == RHO0
    p = RHO0 * G * H
    rho = RHO0 * (1 + p / B) ** (1 / GAMMA)
    assert density_array(np.array([p]), RHO0, C0)[0] == pytest.approx(rho, rel=1e-14)
    assert pressure_array(np.array([1.01 * RHO0]), RHO0, C0)[0] == pytest.approx(
        B * (1.01 ** 7 - 1), rel=1e-14)


@given(frac=st.lists(st.floats(min_value=-0.5, max_value=1.0), min_size=1, max_size=20),
       c0_factor=st.floats(min_value=0.5, max_value=60.0))
def test_round_trip_pressure_density_pressure(frac, c0_factor):
    """p -> rho -> p is the identity for p from -0.5 B up to 10 rho0 g H (scaled range)."""
    c0 = c0_factor * math.sqrt(G * H)
    b = RHO0 * c0 ** 2 / GAMMA
    top = 10.0 * RHO0 * G * H
    # frac < 0 spans [-0.5 B, 0), frac >= 0 spans [0, 10 rho0 g H]
    p = np.array([f * b if f < 0 else f * top for f in frac])
    rho = density_array(p, RHO0, c0)
    assert np.all(np.isfinite(rho)) and np.all(rho > 0)
    assert np.all(np.diff(rho[np.argsort(p)]) >= 0), "density must grow with pressure"
    back = pressure_array(rho, RHO0, c0)
    np.testing.assert_allclose(back, p, rtol=1e-10, atol=1e-10 * b)


@given(ratio=st.lists(st.floats(min_value=0.9, max_value=1.1), min_size=1, max_size=20))
def test_round_trip_density_pressure_density(ratio):
    """rho -> p -> rho is the identity over +-10 % of rho0 (the solver's allowed range)."""
    rho = RHO0 * np.array(ratio)
    back = density_array(pressure_array(rho, RHO0, C0), RHO0, C0)
    np.testing.assert_allclose(back, rho, rtol=1e-12)


def test_arrays_keep_shape_and_accept_lists():
    """The array wrappers accept lists and return float64 arrays of the input's shape."""
    p = pressure_array([RHO0, RHO0, RHO0], RHO0, C0)
    assert p.dtype == np.float64 and p.shape == (3,)
    r = density_array(np.zeros((2, 3)), RHO0, C0)
    assert r.shape == (2, 3) and np.all(r == RHO0)


@given(rho=st.lists(st.floats(min_value=900.0, max_value=1100.0), min_size=1, max_size=20),
       gamma=st.sampled_from([1.0, 3.0, 7.0]))
def test_every_exponent_is_the_tait_formula_and_inverts(rho, gamma):
    """numerics.eos_gamma: the fast paths (gamma 7 by products, 1 linear) and the general
    pow give B ((rho/rho0)^gamma - 1) with B = rho0 c0^2 / gamma, and the inverse inverts."""
    rho = np.array(rho)
    b = RHO0 * C0 ** 2 / gamma
    p = pressure_array(rho, RHO0, C0, gamma)
    np.testing.assert_allclose(p, b * ((rho / RHO0) ** gamma - 1.0), rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(density_array(p, RHO0, C0, gamma), rho, rtol=1e-12)
    if gamma == 1.0:  # the linear EOS, p = c0^2 (rho - rho0)
        np.testing.assert_allclose(p, C0 ** 2 * (rho - RHO0), rtol=1e-12, atol=1e-9)


def test_a_run_uses_the_exponent_it_is_given():
    from sphbc.api import prepare
    sim, _ = prepare(case="hydrostatic", scheme="mirror", resolution=8,
                     settings={"eos_gamma": 1.0})
    f = sim.fluid
    # the initial column: hydrostatic p, density from the linear inverse
    np.testing.assert_allclose(f.rho, RHO0 + f.p / sim.c0 ** 2, rtol=1e-13)
    sim._set_pressure()
    np.testing.assert_allclose(f.p, sim.c0 ** 2 * (f.rho - RHO0), rtol=1e-12, atol=1e-9)
