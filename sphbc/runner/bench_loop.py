"""The bare pair loop that ``sphbc bench --bare`` times: continuity and momentum over a
prebuilt neighbour list, nothing else, as the floor a full step is compared with."""
import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def bare_loop(x, y, u, v, rho, p, m, start, index, h, c0, alpha, drho, ax, ay):
    """Continuity and momentum (pressure + artificial viscosity, Wendland) over a
    prebuilt neighbour list: the pair loop alone, for the full-step / bare-loop ratio."""
    a = 7.0 / (4.0 * np.pi * h * h)
    eps = 0.01 * h * h
    for i in prange(x.shape[0]):
        dr = 0.0
        fx = 0.0
        fy = 0.0
        pi = p[i] / (rho[i] * rho[i])
        for k in range(start[i], start[i + 1]):
            j = index[k]
            rx = x[i] - x[j]
            ry = y[i] - y[j]
            r2 = rx * rx + ry * ry
            r = np.sqrt(r2)
            q = r / h
            t = 1.0 - 0.5 * q
            dw = a * (-5.0 * q * t * t * t) / h
            gx = dw * rx / r
            gy = dw * ry / r
            uij = u[i] - u[j]
            vij = v[i] - v[j]
            vr = uij * rx + vij * ry
            visc = 0.0
            if vr < 0.0:
                visc = -alpha * c0 * h * vr / (r2 + eps) / (0.5 * (rho[i] + rho[j]))
            coef = m[j] * (pi + p[j] / (rho[j] * rho[j]) + visc)
            fx -= coef * gx
            fy -= coef * gy
            dr += m[j] * (uij * gx + vij * gy)
        drho[i] = dr
        ax[i] = fx
        ay[i] = fy
