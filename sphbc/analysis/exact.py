"""Exact solutions of the wall-flow cases (channels between plates, Taylor-Couette), the
references their runs are measured against, and the row-averaged profile compared with
them.

* :func:`poiseuille`: the channel between plates at y = 0 and y = L, driven from rest by a
  body force F per unit mass along x (Morris, Fox & Zhu 1997, J. Comput. Phys.
  136:214): u = F/(2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3)
  sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2).
* :func:`couette`: the same channel, the upper plate set moving at U0 from rest (Morris
  et al. 1997): u = U0 y / L + sum_{n>=1} 2 U0 / (n pi) (-1)^n sin(n pi y / L)
  exp(-n^2 pi^2 nu t / L^2).
* :func:`taylor_couette`: the steady flow between an inner circle of radius r_i turning
  at angular speed omega and a fixed outer one of radius r_o: u_theta = A r + B / r.

Series are summed until the next term, relative to the first, falls below ``tol`` (at
t = 0 the Couette series converges only as 1/n and is cut at 200 000 terms: its sum is
then the steady profile's negative away from the moving plate).
"""
import math

import numpy as np


def _terms(tol, decay, order):
    """How many terms keep the remainder below ``tol`` (relative): terms fall off as
    exp(-decay k^2) / k^order."""
    for k in range(1, 200000):
        if math.exp(-decay * k * k) / k ** order < tol:
            return k
    return 200000


def poiseuille(y, t, L, F, nu, tol=1e-10):
    """u(y, t) of body-force driven Poiseuille flow from rest (Morris et al. 1997)."""
    y = np.asarray(y, float)
    u = F / (2.0 * nu) * y * (L - y)
    decay = math.pi ** 2 * nu * t / L ** 2
    n_max = _terms(tol, decay, 3)
    for n in range(n_max):
        k = 2 * n + 1
        u -= (4.0 * F * L ** 2 / (nu * math.pi ** 3 * k ** 3) * np.sin(k * math.pi * y / L)
              * math.exp(-k * k * decay))
    return u


def poiseuille_peak(L, F, nu):
    """The steady centreline speed F L^2 / (8 nu)."""
    return F * L ** 2 / (8.0 * nu)


def couette(y, t, L, U0, nu, tol=1e-10):
    """u(y, t) of Couette flow started from rest by the upper plate (Morris et al. 1997)."""
    y = np.asarray(y, float)
    u = U0 * y / L
    decay = math.pi ** 2 * nu * t / L ** 2
    for n in range(1, _terms(tol, decay, 1) + 1):
        u += (2.0 * U0 / (n * math.pi) * (-1) ** n * np.sin(n * math.pi * y / L)
              * math.exp(-n * n * decay))
    return u


def taylor_couette(r, r_i, r_o, omega):
    """u_theta(r) of steady Taylor-Couette flow, inner circle turning, outer fixed."""
    r = np.asarray(r, float)
    a = -omega * r_i ** 2 / (r_o ** 2 - r_i ** 2)
    b = omega * r_i ** 2 * r_o ** 2 / (r_o ** 2 - r_i ** 2)
    return a * r + b / r


def row_profile(y, u, dx, y0=0.0):
    """The particles' ``u`` averaged over rows of height ``dx`` (row k holds
    y0 + k dx <= y < y0 + (k+1) dx): (row centres, mean u, particles per row), the empty
    rows left out.  The profile a channel's particle velocities are compared with, rather
    than probe readings, which a Shepard probe beside a wall biases."""
    y, u = np.asarray(y, float), np.asarray(u, float)
    rows = np.floor((y - y0) / dx).astype(np.int64)
    keys, inverse, counts = np.unique(rows, return_inverse=True, return_counts=True)
    means = np.bincount(inverse, weights=u) / counts
    return y0 + (keys + 0.5) * dx, means, counts


def profile_errors(u, exact, peak):
    """(L-infinity, L2) of ``u - exact`` over the rows, relative to the speed ``peak``."""
    d = np.asarray(u, float) - np.asarray(exact, float)
    return float(np.max(np.abs(d)) / peak), float(np.sqrt(np.mean(d ** 2)) / peak)
