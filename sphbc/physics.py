"""The WCSPH rates of change of the fluid (numba), PHYSICS.md's formulas.

For fluid particle i and neighbours j (fluid or virtual), with
r_ij = r_i - r_j, grad_i W_ij = W'(r) r_ij / r and V_j = m_j / rho_j:

* continuity: drho_i/dt = sum_j m_j v_ij . grad_i W_ij + D_i;
* momentum: dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij
  + laminar term (+ gravity and wall forces, added by the caller);
* artificial viscosity (Monaghan 1992): Pi_ij = -alpha c0 mu_ij / rho_bar when
  v_ij . r_ij < 0, mu_ij = h v_ij . r_ij / (r^2 + 0.01 h^2);
* laminar viscosity (Lo & Shao 2002): sum_j m_j 4 nu (r_ij . grad_i W_ij) v_ij /
  ((rho_i + rho_j)(r^2 + 0.01 h^2));
* delta-SPH density diffusion (Molteni & Colagrossi 2009), fluid-fluid pairs only:
  D_i = delta h c0 sum_j 2 (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W_ij) / r^2 V_j,
  where, with ``delta_hydrostatic``, rho^H_ji = rho0 [(1 + rho0 g (y_i - y_j)/B)^(1/7) - 1]
  removes the hydrostatic density difference so that still water is left
  alone (Fourtakas et al. 2019, Comput. Fluids 190:346); without it rho^H = 0.
  Used to first order, rho^H_ji = rho0 g (y_i - y_j) / c0^2 (relative error
  below 1e-3 within the kernel support at c0 >= 10 sqrt(gH)).

The fluid neighbours are found inside the loop from the cell grid (no stored
lists): ``fgrid`` and ``vgrid`` are the (x0, y0, cell, ncx, ncy, cell_start,
order) tuples of :class:`sphbc.neighbours.CellGrid` for the fluid and the
virtual particles.

Fluid-fluid pair terms are antisymmetric, so they conserve linear momentum.
Virtual particles act on the fluid through the same terms but the fluid does
not act back on them.
"""
import numpy as np
from numba import njit, prange

from .kernels import kernel_dw


@njit(cache=True, inline="always")
def pair_acceleration(rx, ry, r2, uij, vij, pi_rho2, rho_i, rho_j, p_j, m_j, h, kernel_id, c0,
                      alpha, nu):
    """Momentum-equation acceleration of particle i due to neighbour j (pressure, artificial
    and laminar viscosity) and grad_i W_ij: (ax, ay, gx, gy); r_ij = (rx, ry), v_ij = (uij, vij),
    ``pi_rho2`` = p_i / rho_i^2."""
    eps = 0.01 * h * h
    r = np.sqrt(r2)
    dw = kernel_dw(r, h, kernel_id)
    gx = dw * rx / r
    gy = dw * ry / r
    vr = uij * rx + vij * ry
    visc = 0.0
    if alpha > 0.0 and vr < 0.0:
        visc = -alpha * c0 * (h * vr / (r2 + eps)) / (0.5 * (rho_i + rho_j))
    coef = m_j * (pi_rho2 + p_j / (rho_j * rho_j) + visc)
    ax = -coef * gx
    ay = -coef * gy
    if nu > 0.0:
        lam = m_j * 4.0 * nu * (rx * gx + ry * gy) / ((rho_i + rho_j) * (r2 + eps))
        ax += lam * uij
        ay += lam * vij
    return ax, ay, gx, gy


@njit(cache=True, inline="always")
def _sum_over(i, x, y, u, v, rho, pi_rho2, sx, sy, su, sv, suc, svc, srho, sp, sm, grid,
              same_set, h, kernel_id, c0, alpha, nu, delta, hydro):
    """Contributions to (drho_i, ax_i, ay_i) of the source set (sx, ...) binned in ``grid``."""
    x0, y0, cell, ncx, ncy, cstart, order = grid
    r2max = 4.0 * h * h
    dr = 0.0
    fx = 0.0
    fy = 0.0
    cx = int(np.floor((x[i] - x0) / cell))
    cy = int(np.floor((y[i] - y0) / cell))
    for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
        for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
            c = jy * ncx + jx
            for s in range(cstart[c], cstart[c + 1]):
                j = order[s]
                if same_set and j == i:
                    continue
                rx = x[i] - sx[j]
                ry = y[i] - sy[j]
                r2 = rx * rx + ry * ry
                if r2 <= 0.0 or r2 >= r2max:
                    continue
                ax_ij, ay_ij, gx, gy = pair_acceleration(
                    rx, ry, r2, u[i] - su[j], v[i] - sv[j], pi_rho2, rho[i], srho[j], sp[j],
                    sm[j], h, kernel_id, c0, alpha, nu)
                dr += sm[j] * ((u[i] - suc[j]) * gx + (v[i] - svc[j]) * gy)
                fx += ax_ij
                fy += ay_ij
                if same_set and delta > 0.0:
                    # 2 (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W) / r^2 V_j, r_ji = -r_ij
                    dr -= (delta * h * c0 * 2.0 * (srho[j] - rho[i] - hydro * (y[i] - sy[j]))
                           * (rx * gx + ry * gy) / r2 * sm[j] / srho[j])
    return dr, fx, fy


@njit(cache=True, parallel=True)
def fluid_rates(x, y, u, v, rho, p, m, fgrid, vx, vy, vu, vv, vuc, vvc, vrho, vp, vm, vgrid,
                h, kernel_id, c0, rho0, g, alpha, alpha_virtual, nu, delta, delta_hydrostatic,
                wall_pushes_only, drho, ax, ay):
    """Fill drho, ax, ay (arrays of the fluid's length) with the sums above.

    ``vuc``, ``vvc``: the virtual particles' velocity in the continuity sum
    (``vu``, ``vv`` enter the viscous terms).
    ``wall_pushes_only``: in fluid-virtual pairs the fluid particle's own pressure
    is taken as max(p_i, 0) (the caller clips the virtual p), so that a wall
    never pulls the fluid towards it.
    """
    hydro = rho0 * g / (c0 * c0) if delta_hydrostatic else 0.0
    for i in prange(x.shape[0]):
        pi_rho2 = p[i] / (rho[i] * rho[i])
        pv_rho2 = max(pi_rho2, 0.0) if wall_pushes_only else pi_rho2
        d1, fx1, fy1 = _sum_over(i, x, y, u, v, rho, pi_rho2, x, y, u, v, u, v, rho, p, m, fgrid,
                                 True, h, kernel_id, c0, alpha, nu, delta, hydro)
        d2, fx2, fy2 = _sum_over(i, x, y, u, v, rho, pv_rho2, vx, vy, vu, vv, vuc, vvc, vrho, vp, vm,
                                 vgrid, False, h, kernel_id, c0, alpha_virtual, nu, delta, hydro)
        drho[i] = d1 + d2
        ax[i] = fx1 + fx2
        ay[i] = fy1 + fy2
