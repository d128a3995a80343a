"""The initial fluid's places: water regions on the square lattice, and rings beside curved
walls.

A square lattice clipped at dx/2 from a circle leaves gaps of 0.5-1.2 dx next to it, and the
kernel sum of a fluid particle there is uneven round the curve.  So beside every arc (each
circle's run of arcs, :func:`sphbc.geometry.arc_lattice.arc_runs`) the lattice is taken
away out to ``RING_LAYERS`` dx from the arc, within the arc's angular span and on both
sides, and replaced by rings parallel to it at distances (k + 1/2) dx on the fluid's side,
each with round(L_k / dx) particles evenly along its length L_k, each carrying the mass of
its cell of the annulus (rho0 r_k dtheta dx): the same rows as beside a straight wall, bent,
continuing the wall's own rings (:func:`sphbc.geometry.arc_lattice.arc_rings`).  The rings
reach one layer beyond the kernel support (2h = 2.6 dx at h = 1.3 dx: four rings), so that
the first ring's sums do not see where the rings meet the lattice -- or, where another
wall is nearer than that, half way to it: the rings fill the points nearer to the arc
than to any other wall, the lattice the rest (a cylinder 6.7 dx above the floor: rings
down to 3.3 dx above it, not bent rings down to the floor, whose lowest row stood 1.2 dx
off it; concentric circles: the inner and outer rings meet half way).  A ring point is
kept where it lies in the water (a block or a region), at least dx/2 from every other wall
and from the lattice points across that seam.

Water regions (:class:`Region`) besides the rectangular blocks: circles, annuli and
polygons, each filled with its own lattice from its bounding box's corner, its hydrostatic
top its highest point.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..geometry.arc_lattice import arc_runs, ring
from ..geometry.walls import distance_to_walls, inside_polygon

RING_LAYERS = 8  # fluid rings beside a curve (module docstring)


@dataclass(frozen=True)
class Region:
    """A water region: ``shape`` "circle" (``cx``, ``cy``, ``r``), "annulus" (``cx``,
    ``cy``, inner ``r0``, outer ``r``) or "polygon" (``points``, (k, 2))."""

    shape: str
    cx: float = 0.0
    cy: float = 0.0
    r: float = 0.0
    r0: float = 0.0
    points: tuple = ()

    def bounds(self):
        """(x0, y0, x1, y1) of the region."""
        if self.shape == "polygon":
            p = np.asarray(self.points, float)
            return (*p.min(0), *p.max(0))
        return (self.cx - self.r, self.cy - self.r, self.cx + self.r, self.cy + self.r)

    def inside(self, x, y):
        """Boolean array: points strictly inside the region."""
        if self.shape == "polygon":
            return inside_polygon(x, y, np.asarray(self.points, float))
        d = np.hypot(np.asarray(x, float) - self.cx, np.asarray(y, float) - self.cy)
        return (d < self.r) & (d > self.r0) if self.shape == "annulus" else d < self.r


def region_lattice(region, dx):
    """(x, y) of the lattice points of spacing dx inside ``region``, dx/2 from its bounding
    box's lower-left corner."""
    x0, y0, x1, y1 = region.bounds()
    nx, ny = int(math.ceil((x1 - x0) / dx)), int(math.ceil((y1 - y0) / dx))
    gx, gy = np.meshgrid(x0 + (np.arange(nx) + 0.5) * dx, y0 + (np.arange(ny) + 0.5) * dx)
    keep = region.inside(gx.ravel(), gy.ravel())
    return gx.ravel()[keep], gy.ravel()[keep]


def in_blocks(x, y, blocks, regions):
    """(inside any water block or region, the hydrostatic top there: the block's y1, the
    region's highest y; NaN outside)."""
    top = np.full(np.shape(x), np.nan)
    for x0, y0, x1, y1 in blocks:
        top[np.isnan(top) & (x >= x0) & (x < x1) & (y >= y0) & (y < y1)] = y1
    for reg in regions:
        top[np.isnan(top) & reg.inside(x, y)] = reg.bounds()[3]
    return ~np.isnan(top), top


def ring_zone(x, y, arc, width):
    """Points within the angular span of ``arc`` less than ``width`` from it on the fluid's
    side, or on the solid's side (the lattice points the rings replace)."""
    signed = arc.nearest(x, y)[1]
    within = arc.closed | (arc.walked(x, y) <= abs(arc.sweep))
    return within & (signed < width)


def fluid_rings(arc, dx, layers=None):
    """(x, y, volume) of ``layers`` (default RING_LAYERS) rings on the fluid's side of
    ``arc`` at distances (k + 1/2) dx (module docstring); a ring reaching within dx/2 of the
    centre is left out."""
    xs, ys, vs = [], [], []
    for k in range(RING_LAYERS if layers is None else layers):
        d = (k + 0.5) * dx
        rho = arc.radius + d if not arc.ccw else arc.radius - d
        if rho <= 0.5 * dx:
            break
        _, x, y, vol = ring(arc, rho, dx)
        xs.append(x)
        ys.append(y)
        vs.append(vol)
    if not xs:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(vs)


def curved_fill(x, y, top, volume, walls, blocks, regions, dx):
    """The lattice (x, y, top, volume) with the rings beside every arc of ``walls`` in place
    of its points there (module docstring)."""
    for wall in walls:
        if not wall.curved:
            continue
        others = [w for w in walls if w is not wall]
        for _, arc in arc_runs(wall):
            zone = ring_zone(x, y, arc, RING_LAYERS * dx)
            if others:  # the lattice stays where another wall is as near
                zone &= arc.nearest(x, y)[2] < distance_to_walls(x, y, others)
            x, y, top, volume = x[~zone], y[~zone], top[~zone], volume[~zone]
            rx, ry, rv = fluid_rings(arc, dx)
            wet, rtop = in_blocks(rx, ry, blocks, regions)
            if others:
                near = distance_to_walls(rx, ry, others)
                wet &= (near >= 0.5 * dx * (1 - 1e-6)) & (arc.nearest(rx, ry)[2] < near)
                wet &= _clear_of(rx, ry, wet, x, y, arc, others, dx)
            x, y = np.concatenate([x, rx[wet]]), np.concatenate([y, ry[wet]])
            top = np.concatenate([top, rtop[wet]])
            volume = np.concatenate([volume, rv[wet]])
    return x, y, top, volume


def _clear_of(rx, ry, wet, x, y, arc, others, dx):
    """Per ring point: True unless it is one of ``wet`` within dx/2 of a lattice point (x, y)
    across the seam where the rings of ``arc`` meet the lattice half way to ``others``
    (only the points within 2 dx of that seam are compared)."""
    def seam(px, py):
        return np.abs(arc.nearest(px, py)[2] - distance_to_walls(px, py, others)) < 2 * dx
    ok = np.ones(rx.size, bool)
    ring = np.flatnonzero(wet & seam(rx, ry))
    lat = np.flatnonzero(seam(x, y)) if x.size else np.zeros(0, int)
    for chunk in np.array_split(ring, max(1, ring.size // 256)):
        if chunk.size and lat.size:
            d = np.hypot(rx[chunk, None] - x[None, lat], ry[chunk, None] - y[None, lat])
            ok[chunk] = d.min(axis=1) >= 0.5 * dx * (1 - 1e-6)
    return ok
