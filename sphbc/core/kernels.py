"""2-D smoothing kernels W(r, h) and their radial derivatives dW/dr (numba).

Both kernels have compact support 2h.  ``kernel_id`` selects one inside the
jitted loops so that a single compiled sum serves both:

* ``WENDLAND`` (0): Wendland C2, W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1)
  (Wendland 1995; Dehnen & Aly 2012).  Default, with h/dx = 1.3.
* ``CUBIC`` (1): cubic B-spline, W = 10/(7 pi h^2) (1 - 1.5q^2 + 0.75q^3) for
  q < 1, 10/(7 pi h^2) 0.25 (2 - q)^3 for 1 <= q < 2 (Monaghan & Lattanzio 1985).
"""
import math

from numba import njit

WENDLAND = 0
CUBIC = 1
KERNELS = {"wendland": WENDLAND, "cubic": CUBIC}
SUPPORT = 2.0  # support radius in units of h, both kernels


@njit(cache=True, fastmath=False)
def kernel_w(r, h, kernel_id):
    """Kernel value W(r, h)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if kernel_id == WENDLAND:
        a = 7.0 / (4.0 * math.pi * h * h)
        t = 1.0 - 0.5 * q
        return a * t * t * t * t * (2.0 * q + 1.0)
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    t = 2.0 - q
    return a * 0.25 * t * t * t


@njit(cache=True, fastmath=False)
def kernel_dw(r, h, kernel_id):
    """Radial derivative dW/dr (<= 0)."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if kernel_id == WENDLAND:
        a = 7.0 / (4.0 * math.pi * h * h)
        t = 1.0 - 0.5 * q
        # d/dq [(1 - q/2)^4 (2q + 1)] = -5 q (1 - q/2)^3
        return a * (-5.0 * q * t * t * t) / h
    a = 10.0 / (7.0 * math.pi * h * h)
    if q < 1.0:
        return a * (-3.0 * q + 2.25 * q * q) / h
    t = 2.0 - q
    return a * (-0.75 * t * t) / h


@njit(cache=True, inline="always")
def kernel_dw_over_r(r, h, kernel_id):
    """(dW/dr) / r, finite at r = 0 for both kernels' inner part: grad W = this times r_ij."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if kernel_id == WENDLAND:
        t = 1.0 - 0.5 * q
        return (-5.0 * 7.0 / (4.0 * math.pi)) / (h * h * h * h) * t * t * t
    a = 10.0 / (7.0 * math.pi) / (h * h * h * h)
    if q < 1.0:
        return a * (-3.0 + 2.25 * q)
    t = 2.0 - q
    return a * (-0.75 * t * t) / q


@njit(cache=True, inline="always")
def kernel_w_and_dw_over_r(r, h, kernel_id):
    """(:func:`kernel_w`, :func:`kernel_dw_over_r`) of one pair in one call: the same
    expressions, so the same values to the bit, with one test of the support and of the
    piece (a sum that needs both, as the shift does, pays one branch a pair)."""
    q = r / h
    if q >= 2.0:
        return 0.0, 0.0
    if kernel_id == WENDLAND:
        t = 1.0 - 0.5 * q
        w = 7.0 / (4.0 * math.pi * h * h) * t * t * t * t * (2.0 * q + 1.0)
        return w, (-5.0 * 7.0 / (4.0 * math.pi)) / (h * h * h * h) * t * t * t
    a = 10.0 / (7.0 * math.pi * h * h)
    b = 10.0 / (7.0 * math.pi) / (h * h * h * h)
    if q < 1.0:
        return a * (1.0 - 1.5 * q * q + 0.75 * q * q * q), b * (-3.0 + 2.25 * q)
    t = 2.0 - q
    return a * 0.25 * t * t * t, b * (-0.75 * t * t) / q
