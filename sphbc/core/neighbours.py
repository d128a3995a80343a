"""Cell-linked-list neighbour search (numba).

``CellGrid`` bins a *source* point set into square cells of side ``radius``;
``query`` returns, for every *query* point, the indices of the source points
within ``radius`` as a compressed row list (CSR): the neighbours of query
point i are ``index[start[i]:start[i + 1]]``.  The same two calls serve the
fluid-fluid, fluid-virtual and virtual-fluid sets and the probes.
"""
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit, prange


@dataclass
class Neighbours:
    """CSR neighbour lists of query points among source points."""

    start: np.ndarray  # int64, len n_query + 1
    index: np.ndarray  # int64, source indices

    def of(self, i):
        return self.index[self.start[i]:self.start[i + 1]]


@njit(cache=True)
def _bin(x, y, x0, y0, cell, ncx, ncy):
    n = x.shape[0]
    ncell = ncx * ncy
    cell_of = np.empty(n, np.int64)
    count = np.zeros(ncell + 1, np.int64)
    for k in range(n):
        cx = int((x[k] - x0) / cell)
        cy = int((y[k] - y0) / cell)
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
        c = cy * ncx + cx
        cell_of[k] = c
        count[c + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    order = np.empty(n, np.int64)
    fill = count[:-1].copy()
    for k in range(n):
        c = cell_of[k]
        order[fill[c]] = k
        fill[c] += 1
    return count, order


@njit(cache=True, inline="always")
def row_runs(i, qx, qy, x0, y0, cell, ncx, ncy):
    """The cells around query point i: rows jy_lo <= jy < jy_hi, columns jx_lo to jx_hi
    inclusive (jx_lo > jx_hi when the point lies beyond the grid's columns)."""
    cx = int(np.floor((qx[i] - x0) / cell))
    cy = int(np.floor((qy[i] - y0) / cell))
    return max(cy - 1, 0), min(cy + 2, ncy), max(cx - 1, 0), min(cx + 1, ncx - 1)


ALL, NOT_SELF, AFTER = 0, 1, 2  # scan_cells' ``skip``: none, source id i, positions <= i


@njit(cache=True, inline="always")
def _run(i, jy, jx_lo, jx_hi, ncx, cell_start, skip):
    """The positions [lo, hi) of the sources in row jy's cells jx_lo..jx_hi; with AFTER
    only those after query i's own position (hi <= lo when none is)."""
    lo = cell_start[jy * ncx + jx_lo]
    if skip == AFTER:
        lo = max(lo, i + 1)
    return lo, cell_start[jy * ncx + jx_hi + 1]


@njit(cache=True, parallel=True)
def scan_cells(qx, qy, sx, sy, x0, y0, cell, ncx, ncy, cell_start, order, radius, skip,
               positions):
    """CSR list of the sources within ``radius`` of each query point.  ``sx``, ``sy``: the
    sources in cell order, so the three cells of a row are one contiguous run; entries are
    their ids ``order[s]``, or their positions s in cell order with ``positions``.
    ``skip``: ALL keeps every source, NOT_SELF drops source id i from query i, AFTER keeps
    positions s > i only (queries in the same cell order: each pair once).  Each query
    writes its hits into its own slot of a scratch array sized by its candidates (the
    points in its 3 x 3 cells; with AFTER those after it, whose runs the scan starts at
    i + 1), then the hits are packed."""
    nq = qx.shape[0]
    r2max = radius * radius
    slot = np.zeros(nq + 1, np.int64)
    for i in prange(nq):
        jy_lo, jy_hi, jx_lo, jx_hi = row_runs(i, qx, qy, x0, y0, cell, ncx, ncy)
        if jx_lo <= jx_hi:
            for jy in range(jy_lo, jy_hi):
                lo, hi = _run(i, jy, jx_lo, jx_hi, ncx, cell_start, skip)
                slot[i + 1] += max(hi - lo, 0)
    for i in range(nq):
        slot[i + 1] += slot[i]
    scratch = np.empty(slot[nq], np.int64)
    start = np.zeros(nq + 1, np.int64)
    for i in prange(nq):
        jy_lo, jy_hi, jx_lo, jx_hi = row_runs(i, qx, qy, x0, y0, cell, ncx, ncy)
        found = 0
        if jx_lo <= jx_hi:
            for jy in range(jy_lo, jy_hi):
                lo, hi = _run(i, jy, jx_lo, jx_hi, ncx, cell_start, skip)
                for s in range(lo, hi):
                    j = order[s]
                    if skip == NOT_SELF and j == i:
                        continue
                    dx = qx[i] - sx[s]
                    dy = qy[i] - sy[s]
                    if dx * dx + dy * dy < r2max:
                        scratch[slot[i] + found] = s if positions else j
                        found += 1
        start[i + 1] = found
    for i in range(nq):
        start[i + 1] += start[i]
    index = np.empty(start[nq], np.int64)
    for i in prange(nq):
        n = start[i + 1] - start[i]
        index[start[i]:start[i + 1]] = scratch[slot[i]:slot[i] + n]
    return start, index


class CellGrid:
    """Source points binned in cells of side ``radius``."""

    def __init__(self, x, y, radius):
        self.x = np.ascontiguousarray(x, dtype=np.float64)
        self.y = np.ascontiguousarray(y, dtype=np.float64)
        self.radius = float(radius)
        if self.x.size:
            self.x0 = float(self.x.min()) - radius
            self.y0 = float(self.y.min()) - radius
            self.ncx = int((self.x.max() - self.x0) / radius) + 2
            self.ncy = int((self.y.max() - self.y0) / radius) + 2
        else:
            self.x0 = self.y0 = 0.0
            self.ncx = self.ncy = 1

    @cached_property
    def _binned(self):
        """(cell_start, order), binned at first use."""
        return _bin(self.x, self.y, self.x0, self.y0, self.radius, self.ncx, self.ncy)

    @property
    def cell_start(self):
        """Start of each cell's run in ``order`` (CSR over cells, len ncx * ncy + 1)."""
        return self._binned[0]

    @property
    def order(self):
        """The source indices in cell order."""
        return self._binned[1]

    @cached_property
    def _sorted_xy(self):
        """The sources in cell order (a query reads them contiguously), made at the first
        query: the virtual grid of a step only feeds the fluid sums, which gather their own."""
        return self.x[self.order], self.y[self.order]

    @property
    def arrays(self):
        """(x0, y0, cell, ncx, ncy, cell_start, order): the grid for jitted loops."""
        return (self.x0, self.y0, self.radius, self.ncx, self.ncy, self.cell_start, self.order)

    def query(self, qx, qy, exclude_self=False):
        """Neighbours (strictly closer than ``radius``) of each query point.

        ``exclude_self`` drops source index i from query i (use it when the
        query set is the source set).
        """
        qx = np.ascontiguousarray(qx, dtype=np.float64)
        qy = np.ascontiguousarray(qy, dtype=np.float64)
        sx, sy = self._sorted_xy
        start, index = scan_cells(qx, qy, sx, sy, self.x0, self.y0, self.radius, self.ncx,
                                  self.ncy, self.cell_start, self.order, self.radius,
                                  NOT_SELF if exclude_self else ALL, False)
        return Neighbours(start, index)


def find_neighbours(qx, qy, sx, sy, radius, exclude_self=False):
    """CSR neighbours of query points among source points within ``radius``."""
    return CellGrid(sx, sy, radius).query(qx, qy, exclude_self)
