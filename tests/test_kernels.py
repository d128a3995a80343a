"""The two smoothing kernels: normalisation, compact support, derivative."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from sphbc.kernels import CUBIC, KERNELS, SUPPORT, WENDLAND, kernel_dw, kernel_w
from sphbc.core.kernels import kernel_dw_over_r, kernel_w_and_dw_over_r

KERNEL_IDS = [pytest.param(WENDLAND, id="wendland"), pytest.param(CUBIC, id="cubic")]
h_values = st.floats(min_value=1e-3, max_value=10.0, allow_nan=False, allow_infinity=False)


@njit(cache=False)
def _plane_integral(h, kernel_id, n):
    """Midpoint rule of W over the square [-2h, 2h]^2 with n x n cells."""
    side = 2.0 * SUPPORT * h
    d = side / n
    total = 0.0
    for i in range(n):
        x = -SUPPORT * h + (i + 0.5) * d
        for j in range(n):
            y = -SUPPORT * h + (j + 0.5) * d
            total += kernel_w(math.sqrt(x * x + y * y), h, kernel_id)
    return total * d * d


@njit(cache=False)
def _radial_integral(h, kernel_id, n):
    """Composite Simpson rule of 2 pi r W(r) over [0, 2h] with n (even) intervals."""
    b = SUPPORT * h
    d = b / n
    total = 0.0
    for k in range(n + 1):
        r = k * d
        w = 1.0 if (k == 0 or k == n) else (4.0 if k % 2 else 2.0)
        total += w * 2.0 * math.pi * r * kernel_w(r, h, kernel_id)
    return total * d / 3.0


def test_kernel_table():
    """The public names map to the ids the jitted loops switch on; support is 2h."""
    assert KERNELS == {"wendland": WENDLAND, "cubic": CUBIC}
    assert WENDLAND != CUBIC
    assert SUPPORT == 2.0


@njit(cache=False)
def _lattice_sum(h, kernel_id, d, ox, oy):
    """d^2 sum of W over the lattice ((i + ox) d, (j + oy) d): the plane integral of W by a
    grid whose spacing and offset are independent of h."""
    n = int(SUPPORT * h / d) + 2
    total = 0.0
    for i in range(-n, n + 1):
        x = (i + ox) * d
        for j in range(-n, n + 1):
            y = (j + oy) * d
            total += kernel_w(math.sqrt(x * x + y * y), h, kernel_id)
    return total * d * d


@pytest.mark.parametrize("kid", KERNEL_IDS)
@given(h=h_values, cells_per_h=st.floats(50.0, 150.0), ox=st.floats(0.0, 1.0),
       oy=st.floats(0.0, 1.0))
def test_integral_over_plane_is_one(kid, h, cells_per_h, ox, oy):
    """A lattice sum of W over the plane gives 1 (to 1e-3) for any h, with a lattice whose
    spacing (h / 50 to h / 150) and offset from the kernel's centre vary on their own (a
    grid scaled with h computes the same number for every h)."""
    assert _lattice_sum(h, kid, h / cells_per_h, ox, oy) == pytest.approx(1.0, abs=1e-3)
    assert _plane_integral(h, kid, 400) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_radial_integral_is_one_precisely(kid):
    """The radial integral 2 pi int r W dr is 1 to round-off (catches a wrong constant)."""
    for h in (0.013, 1.0, 3.7):
        assert _radial_integral(h, kid, 20000) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("kid", KERNEL_IDS)
@given(h=h_values, factor=st.floats(min_value=2.0, max_value=1e3))
def test_zero_outside_support(kid, h, factor):
    """W = 0 and dW/dr = 0 for r >= 2h (r = 2h exactly included)."""
    for r in (SUPPORT * h, factor * h):
        assert kernel_w(r, h, kid) == 0.0
        assert kernel_dw(r, h, kid) == 0.0


@pytest.mark.parametrize("kid", KERNEL_IDS)
@given(h=h_values, q=st.floats(min_value=0.0, max_value=1.999))
def test_positive_and_decreasing_inside_support(kid, h, q):
    """Inside the support W > 0 and dW/dr <= 0; dW/dr = 0 at r = 0."""
    assert kernel_w(q * h, h, kid) > 0.0
    assert kernel_dw(q * h, h, kid) <= 0.0
    assert kernel_dw(0.0, h, kid) == 0.0


@pytest.mark.parametrize("kid", KERNEL_IDS)
@given(h=h_values, q=st.floats(min_value=0.01, max_value=1.99))
def test_derivative_matches_finite_difference(kid, h, q):
    """dW/dr equals a central difference of W (relative to the kernel's scale)."""
    r = q * h
    eps = 1e-6 * h
    fd = (kernel_w(r + eps, h, kid) - kernel_w(r - eps, h, kid)) / (2.0 * eps)
    scale = kernel_w(0.0, h, kid) / h  # typical |dW/dr|
    assert kernel_dw(r, h, kid) == pytest.approx(fd, abs=1e-6 * scale)


@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_continuous_at_support_edge(kid):
    """W and dW/dr tend to 0 as r -> 2h from inside (no jump at the support edge)."""
    h = 1.0
    r = np.array([2.0 - 1e-4, 2.0 - 1e-6])
    for rr in r:
        assert 0.0 < kernel_w(rr, h, kid) < 1e-6
        assert -1e-3 < kernel_dw(rr, h, kid) <= 0.0


@njit(cache=True)
def _both(r, h, kernel_id):
    w, f = kernel_w_and_dw_over_r(r, h, kernel_id)
    return w, f, kernel_w(r, h, kernel_id), kernel_dw_over_r(r, h, kernel_id)


@pytest.mark.parametrize("kid", [WENDLAND, CUBIC])
@settings(deadline=None)
@given(h=h_values, q=st.floats(min_value=1e-6, max_value=2.5))
def test_w_and_dw_over_r_in_one_call_are_the_two_calls_to_the_bit(kid, h, q):
    """kernel_w_and_dw_over_r (the shift's pair term) returns exactly kernel_w and
    kernel_dw_over_r, inside the support, on both pieces of the cubic and beyond 2h."""
    w, f, w_ref, f_ref = _both(q * h, h, kid)
    assert w == w_ref and f == f_ref
