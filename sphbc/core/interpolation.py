"""Shepard and first-order MLS interpolation from fluid particles (Colagrossi & Landrini 2003).

At a point a with fluid neighbours j (volume V_j = m_j / rho_j):

* Shepard: phi_a = sum_j phi_j V_j W_aj / sum_j V_j W_aj  (reproduces constants);
* first-order MLS: phi_a = sum_j phi_j V_j W_aj (b0 + b1 x_aj + b2 y_aj), with
  b = A^-1 (1, 0, 0)^T, A = sum_j V_j W_aj [1, x_aj, y_aj]^T [1, x_aj, y_aj] and
  x_aj = x_a - x_j (reproduces linear fields).  It falls back to Shepard where
  the neighbour cloud is degenerate (det(A) / A00^3, the determinant of the
  neighbours' weighted position covariance in units of h^4, below ``min_det``:
  one particle, one row) or where the MLS weights amplify noise: their Lebesgue constant
  sum_j |V_j W_aj (b0 + b1 x_aj + b2 y_aj)| above ``max_gain`` (1 for Shepard;
  it grows when the point lies outside its neighbour cloud, as a virtual
  particle deep behind a wall does, and an unguarded extrapolation there made
  the hydrostatic tank blow up within 12 steps in our runs).

The same function serves the probes, the fluid density re-initialisation and
the virtual particles of a scheme.
"""
import numpy as np
from numba import njit, prange

from .kernels import kernel_dw, kernel_w

SHEPARD = 0
MLS = 1
METHODS = {"shepard": SHEPARD, "mls": MLS}
MLS_MIN_DET = 1e-4
MLS_MAX_GAIN = 2.0


@njit(cache=True, parallel=True)
def _interpolate(qx, qy, start, index, sx, sy, svol, fields, h, kernel_id, method,
                 add_self, min_det, max_gain, out, wsum, used_mls, wbuf):
    """The sums of :func:`interpolate`; ``wbuf`` (length start[-1] + len(qx)) keeps each
    term's V_j W_aj from the first pass for the second (query a's at start[a] + a + k)."""
    nq = qx.shape[0]
    nf = fields.shape[0]
    for a in prange(nq):
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        n_terms = start[a + 1] - start[a] + (1 if add_self else 0)
        at = start[a] + a
        for k in range(n_terms):
            j = index[start[a] + k] if k < start[a + 1] - start[a] else np.int64(a)
            rx = qx[a] - sx[j]
            ry = qy[a] - sy[j]
            w = kernel_w(np.sqrt(rx * rx + ry * ry), h, kernel_id) * svol[j]
            wbuf[at + k] = w
            a00 += w
            a01 += w * rx / h
            a02 += w * ry / h
            a11 += w * rx * rx / (h * h)
            a12 += w * rx * ry / (h * h)
            a22 += w * ry * ry / (h * h)
        wsum[a] = a00
        for f in range(nf):
            out[f, a] = 0.0
        used_mls[a] = False
        if a00 <= 0.0:
            continue
        shep = 1.0 / a00
        b0 = shep
        b1 = 0.0
        b2 = 0.0
        if method == MLS:
            c00 = a11 * a22 - a12 * a12
            c01 = a02 * a12 - a01 * a22
            c02 = a01 * a12 - a02 * a11
            det = a00 * c00 + a01 * c01 + a02 * c02
            # det(A) / a00^3 is the determinant of the neighbours' weighted covariance (in
            # units of h^4): the spread of the cloud, whatever its offset from the point
            if det / (a00 * a00 * a00) > min_det:
                b0 = c00 / det
                b1 = c01 / det
                b2 = c02 / det
                used_mls[a] = True
        gain = 0.0
        for k in range(n_terms):
            j = index[start[a] + k] if k < start[a + 1] - start[a] else np.int64(a)
            rx = qx[a] - sx[j]
            ry = qy[a] - sy[j]
            wm = wbuf[at + k] * (b0 + b1 * rx / h + b2 * ry / h)
            gain += abs(wm)
            for f in range(nf):
                out[f, a] += fields[f, j] * wm
        # relative margin: a cloud of two lattice columns extrapolated half a spacing
        # beyond them has weights 1.5, -0.5, gain 2 exactly -- round-off must not decide
        if used_mls[a] and gain > max_gain * (1.0 + 1e-9):
            used_mls[a] = False
            for f in range(nf):
                out[f, a] = 0.0
            for k in range(n_terms):
                j = index[start[a] + k] if k < start[a + 1] - start[a] else np.int64(a)
                w = wbuf[at + k] * shep
                for f in range(nf):
                    out[f, a] += fields[f, j] * w


def interpolate(qx, qy, neighbours, source, fields, h, kernel_id, method=SHEPARD,
                add_self=False, min_det=MLS_MIN_DET, max_gain=MLS_MAX_GAIN):
    """Interpolate source fields at query points.

    ``neighbours``: CSR of the query points among ``source`` (radius 2h);
    ``fields``: sequence of 1-D arrays over the source particles.  Returns
    (values (n_fields, n_query), kernel sum sum_j V_j W_aj (n_query,), used_mls
    (n_query,) bool: MLS used, not the Shepard fallback).  Points with no
    neighbour get 0 and kernel sum 0.
    ``add_self`` includes source i in the sum of query i (query set = source set).
    """
    qx = np.ascontiguousarray(qx, np.float64)
    qy = np.ascontiguousarray(qy, np.float64)
    nq = qx.shape[0]
    fields = np.ascontiguousarray(np.atleast_2d(np.asarray(fields, np.float64)))
    out = np.zeros((fields.shape[0], nq))
    wsum = np.zeros(nq)
    used = np.zeros(nq, np.bool_)
    if nq:
        _interpolate(qx, qy, neighbours.start, neighbours.index, source.x, source.y,
                     source.m / source.rho, fields, float(h), int(kernel_id), int(method),
                     bool(add_self), float(min_det), float(max_gain), out, wsum, used,
                     np.empty(neighbours.start[-1] + nq))
    return out, wsum, used


@njit(cache=True, parallel=True)
def _corrected_gradient(qx, qy, start, index, sx, sy, svol, field, h, kernel_id, out):
    """First-order kernel-corrected value and gradient of ``field`` at query points (the
    ghost-node interpolation of mDBC, English et al. 2022; Liu & Liu 2006's corrected
    particle method).  For query point g with source neighbours f (CSR ``start``,
    ``index``; volumes ``svol``), x_fg = x_f - x_g and W_x, W_y the gradient of W with
    respect to the query position, grad_g W_fg = W'(r) (x_g - x_f) / r, it solves

        A [phi_g, dphi/dx, dphi/dy]^T = sum_f phi_f V_f [W, W_x, W_y]^T,
        A = sum_f V_f [[W, x_fg W, y_fg W], [W_x, x_fg W_x, y_fg W_x],
                       [W_y, x_fg W_y, y_fg W_y]],

    which a field linear in x, y satisfies exactly (phi_f = phi_g + x_fg . grad phi).  Out
    rows: 0 phi_g, 1 dphi/dx, 2 dphi/dy (by Cramer's rule; 0 where det A = 0), 3 det A
    (dimensionless in 2D: about 1 inside the fluid, smaller where the support is cut),
    4 the Shepard value sum phi V W / sum V W (0 without neighbours), 5 sum V W."""
    for a in prange(qx.shape[0]):
        a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
        b0 = b1 = b2 = 0.0
        for k in range(start[a], start[a + 1]):
            j = index[k]
            rx = sx[j] - qx[a]  # x_fg
            ry = sy[j] - qy[a]
            r = np.sqrt(rx * rx + ry * ry)
            vw = kernel_w(r, h, kernel_id) * svol[j]
            vwx = vwy = 0.0
            if r > 0.0:
                dw = kernel_dw(r, h, kernel_id) * svol[j] / r
                vwx = -dw * rx  # V dW/dx_g: W'(r) (x_g - x_f) / r
                vwy = -dw * ry
            a00 += vw
            a01 += rx * vw
            a02 += ry * vw
            a10 += vwx
            a11 += rx * vwx
            a12 += ry * vwx
            a20 += vwy
            a21 += rx * vwy
            a22 += ry * vwy
            b0 += field[j] * vw
            b1 += field[j] * vwx
            b2 += field[j] * vwy
        c00 = a11 * a22 - a12 * a21
        c01 = a12 * a20 - a10 * a22
        c02 = a10 * a21 - a11 * a20
        det = a00 * c00 + a01 * c01 + a02 * c02
        out[3, a] = det
        out[5, a] = a00
        out[4, a] = b0 / a00 if a00 > 0.0 else 0.0
        if det != 0.0:
            # Cramer's rule: replace column k of A by b
            out[0, a] = (b0 * c00 + a01 * (a12 * b2 - b1 * a22) + a02 * (b1 * a21 - a11 * b2)) / det
            out[1, a] = (a00 * (b1 * a22 - a12 * b2) + b0 * c01 + a02 * (a10 * b2 - b1 * a20)) / det
            out[2, a] = (a00 * (a11 * b2 - b1 * a21) + a01 * (b1 * a20 - a10 * b2) + b0 * c02) / det
        else:
            out[0, a] = out[1, a] = out[2, a] = 0.0


def corrected_interpolate(qx, qy, neighbours, source, field, h, kernel_id, min_det=1e-3):
    """Kernel-corrected (first-order) value and gradient of ``field`` (1-D, over the
    source particles) at query points, :func:`_corrected_gradient`; where |det A| <
    ``min_det`` (1e-3 as DualSPHysics' mDBC) the Shepard value and a zero gradient.
    Returns (value, grad_x, grad_y, det, kernel sum sum V W, corrected (bool)); points
    without neighbours get 0, kernel sum 0 and corrected False."""
    qx = np.ascontiguousarray(qx, np.float64)
    qy = np.ascontiguousarray(qy, np.float64)
    out = np.zeros((6, qx.shape[0]))
    if qx.shape[0]:
        _corrected_gradient(qx, qy, neighbours.start, neighbours.index, source.x, source.y,
                            np.ascontiguousarray(source.m / source.rho),
                            np.ascontiguousarray(field, np.float64), float(h), int(kernel_id),
                            out)
    ok = (np.abs(out[3]) >= min_det) & (out[5] > 0.0)
    value = np.where(ok, out[0], out[4])
    return (value, np.where(ok, out[1], 0.0), np.where(ok, out[2], 0.0), out[3].copy(),
            out[5].copy(), ok)
