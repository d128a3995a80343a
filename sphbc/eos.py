"""Tait equation of state p = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma, gamma = 7."""
import numpy as np
from numba import njit

GAMMA = 7.0


@njit(cache=True)
def pressure(rho, rho0, c0):
    b = rho0 * c0 * c0 / GAMMA
    return b * ((rho / rho0) ** GAMMA - 1.0)


@njit(cache=True)
def density(p, rho0, c0):
    """Inverse of :func:`pressure`; p must exceed -B."""
    b = rho0 * c0 * c0 / GAMMA
    return rho0 * (1.0 + p / b) ** (1.0 / GAMMA)


@njit(cache=True)
def _pressure_loop(rho, rho0, c0, out):
    """:func:`pressure` of each element, (rho/rho0)^7 by three products instead of a pow
    (a pow is most of the EOS's cost; the products differ from it by a few ulp)."""
    b = rho0 * c0 * c0 / GAMMA
    for k in range(rho.shape[0]):
        r = rho[k] / rho0
        r2 = r * r
        out[k] = b * (r2 * r2 * r2 * r - 1.0)
    return out


def pressure_array(rho, rho0, c0):
    rho = np.ascontiguousarray(rho, np.float64)
    if rho.ndim != 1:
        return pressure(rho, rho0, c0)
    return _pressure_loop(rho, rho0, c0, np.empty(rho.shape[0]))


def density_array(p, rho0, c0):
    return density(np.asarray(p, np.float64), rho0, c0)


def density_above_tension_floor(p, rho0, c0):
    """Density of pressure p taken >= -B/2 first: the inverse EOS of an extrapolated wall
    pressure, which a strongly one-sided extrapolation could push below -B (no density)."""
    floor = -0.5 * rho0 * c0 * c0 / GAMMA
    return density(np.maximum(np.asarray(p, np.float64), floor), rho0, c0)
