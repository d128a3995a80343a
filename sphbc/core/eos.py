"""Tait equation of state p = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma.

gamma = 7 (the core's default, ``numerics.eos_gamma``); gamma = 1 is the linear EOS
p = c0^2 (rho - rho0) (TrixiParticles' WCSPH dam break: StateEquationCole, exponent 1)."""
import numpy as np
from numba import njit

GAMMA = 7.0


@njit(cache=True)
def pressure(rho, rho0, c0, gamma=GAMMA):
    b = rho0 * c0 * c0 / gamma
    return b * ((rho / rho0) ** gamma - 1.0)


@njit(cache=True)
def density(p, rho0, c0, gamma=GAMMA):
    """Inverse of :func:`pressure`; p must exceed -B."""
    b = rho0 * c0 * c0 / gamma
    return rho0 * (1.0 + p / b) ** (1.0 / gamma)


@njit(cache=True)
def _pressure_loop(rho, rho0, c0, gamma, out):
    """:func:`pressure` of each element; for gamma = 7, (rho/rho0)^7 by three products
    instead of a pow (a pow is most of the EOS's cost; the products differ from it by a
    few ulp)."""
    b = rho0 * c0 * c0 / gamma
    if gamma == 7.0:
        for k in range(rho.shape[0]):
            r = rho[k] / rho0
            r2 = r * r
            out[k] = b * (r2 * r2 * r2 * r - 1.0)
    elif gamma == 1.0:
        for k in range(rho.shape[0]):
            out[k] = b * (rho[k] / rho0 - 1.0)
    else:
        for k in range(rho.shape[0]):
            out[k] = b * ((rho[k] / rho0) ** gamma - 1.0)
    return out


def pressure_array(rho, rho0, c0, gamma=GAMMA):
    rho = np.ascontiguousarray(rho, np.float64)
    if rho.ndim != 1:
        return pressure(rho, rho0, c0, float(gamma))
    return _pressure_loop(rho, rho0, c0, float(gamma), np.empty(rho.shape[0]))


def density_array(p, rho0, c0, gamma=GAMMA):
    return density(np.asarray(p, np.float64), rho0, c0, float(gamma))


def density_above_tension_floor(p, rho0, c0, gamma=GAMMA):
    """Density of pressure p taken >= -B/2 first: the inverse EOS of an extrapolated wall
    pressure, which a strongly one-sided extrapolation could push below -B (no density)."""
    floor = -0.5 * rho0 * c0 * c0 / gamma
    return density(np.maximum(np.asarray(p, np.float64), floor), rho0, c0, float(gamma))
