"""Wall particles behind circular arcs and in concave corners of any angle, the curved
counterparts of :func:`sphbc.geometry.wall_particles.wall_lattice`'s rows.

*Rings* (:func:`arc_rings`): row k lies at depth d_k = (k + 1/2) dx behind the arc
(``layer_depths``), on the circle of radius rho_k = r - d_k behind a clockwise arc (the
solid inside: a cylinder) or r + d_k behind a counter-clockwise one (the solid outside: a
round tank); a ring that would reach within dx/2 of the centre is left out.  Along its own
arc length L_k = rho_k |sweep| a ring holds n_k = max(1, round(L_k / dx)) particles at the
midpoints of equal steps, each with the volume rho_k (|sweep| / n_k) dx -- the area of its
cell of the annulus between rho_k -+ dx/2, so the rings fill the solid's annulus exactly.
Each particle carries the arc's normal into the fluid at its angle, its depth, and its
image: the point at the same depth on the fluid's side along that normal (the mirror across
the arc).  Consecutive arcs of one circle are first merged into one (:func:`arc_runs`), so a
circle drawn as four quarters gets evenly spaced rings; a full circle's run starts at its
top (angle pi/2) whichever point the wall is walked from, so that its rings -- and the
stations and rings of liu-shao and of the fluid's fill, which take the same runs -- are the
mirror images of themselves across the circle's vertical diameter, as a left-right
reflection of the problem needs.

*Corner sectors* (:func:`corner_sector`): behind a concave vertex where the wall turns by
phi (not a right angle: those keep the square lattice of the faces' rows), the solid between
the two faces' rows is the sector of angle phi about the vertex; it is filled the same way,
with rings of radius (k + 1/2) dx about the vertex, each particle's normal pointing at the
vertex, its depth its distance from it and its image its reflection through it.
"""
import math

import numpy as np

from .arcs import Arc, TWO_PI


def layer_depths(dx, depth):
    """Row depths (k + 1/2) dx below ``depth``."""
    d = (np.arange(int(np.ceil(depth / dx)) + 1) + 0.5) * dx
    return d[d < depth - 1e-9 * dx]


def arc_runs(wall):
    """[(segment indices, Arc)] of ``wall``: each maximal run of consecutive arc segments on
    one circle (centre, radius and orientation the same) as one arc; on a closed wall a run
    may wrap from the last segment to the first."""
    runs = []
    for k, (a, b, arc) in enumerate(wall.pieces()):
        if arc is None:
            continue
        if runs and runs[-1][0][-1] == k - 1 and _same_circle(runs[-1][1], arc):
            segs, prev = runs[-1]
            runs[-1] = (segs + [k], Arc(prev.cx, prev.cy, prev.radius, prev.theta0,
                                        prev.sweep + arc.sweep))
        else:
            runs.append(([k], arc))
    nseg = len(wall.segments)
    if (wall.closed and len(runs) > 1 and runs[0][0][0] == 0 and runs[-1][0][-1] == nseg - 1
            and _same_circle(runs[0][1], runs[-1][1])):
        (s0, a0), (s1, a1) = runs[0], runs.pop()
        runs[0] = (s1 + s0, Arc(a1.cx, a1.cy, a1.radius, a1.theta0, a1.sweep + a0.sweep))
    return [(segs, _closed_if_full(arc)) for segs, arc in runs]


def _same_circle(p, q):
    tol = 1e-9 * max(p.radius, q.radius)
    return (p.ccw == q.ccw and abs(p.radius - q.radius) <= tol
            and math.hypot(p.cx - q.cx, p.cy - q.cy) <= tol)


def _closed_if_full(arc):
    if abs(abs(arc.sweep) - TWO_PI) < 1e-9:  # from the top: module docstring
        return Arc(arc.cx, arc.cy, arc.radius, 0.5 * math.pi, math.copysign(TWO_PI, arc.sweep))
    return arc


def ring(arc, rho, dx):
    """(angles, x, y, volume) of one ring concentric with ``arc`` at radius ``rho`` over the
    arc's span: n = max(1, round(rho |sweep| / dx)) particles at the midpoints of equal
    steps, each with its annulus cell's area rho (|sweep| / n) dx."""
    span = abs(arc.sweep)
    n = max(1, int(round(rho * span / dx)))
    th = arc.angle((np.arange(n) + 0.5) * (arc.length / n))  # the arc's own arc length
    return th, arc.cx + rho * np.cos(th), arc.cy + rho * np.sin(th), \
        np.full(n, rho * span / n * dx)


def arc_rings(arc, dx, depth):
    """(x, y, nx, ny, depth, ix, iy, volume) arrays of the rings behind ``arc`` down to
    ``depth`` (the kernel support 2h), module docstring."""
    cols = [[] for _ in range(8)]
    inside = not arc.ccw  # the solid lies inside the circle
    for d in layer_depths(dx, depth):
        rho = arc.radius - d if inside else arc.radius + d
        if rho <= 0.5 * dx:
            break
        th, x, y, vol = ring(arc, rho, dx)
        ex, ey = np.cos(th), np.sin(th)
        mirror = arc.radius + d if inside else arc.radius - d
        sign = -1.0 if inside else 1.0  # the normal into the fluid: out of a cylinder
        for col, val in zip(cols, (x, y, -sign * ex, -sign * ey, np.full(th.size, d),
                                   arc.cx + mirror * ex, arc.cy + mirror * ey, vol)):
            col.append(np.asarray(val, float))
    return tuple(np.concatenate(c) if c else np.zeros(0) for c in cols)


def corner_sector(point, n_in, n_out, dx, depth):
    """(x, y, nx, ny, depth, ix, iy, volume) arrays filling the sector behind the concave
    vertex ``point`` between the directions -``n_in`` and -``n_out`` (the inward normals of
    the faces arriving and leaving), module docstring: the rings of the arc of radius
    ``depth`` about the vertex over that sector."""
    turn = math.atan2(n_in[0] * n_out[1] - n_in[1] * n_out[0], float(np.dot(n_in, n_out)))
    start = math.atan2(-n_in[1], -n_in[0])
    sector = Arc(float(point[0]), float(point[1]), depth, start, turn)
    cols = [[] for _ in range(8)]
    for r in layer_depths(dx, depth):
        th, px, py, vol = ring(sector, r, dx)
        ex, ey = np.cos(th), np.sin(th)
        for col, val in zip(cols, (px, py, -ex, -ey, np.full(th.size, r), 2 * point[0] - px,
                                   2 * point[1] - py, vol)):
            col.append(np.asarray(val, float))
    return tuple(np.concatenate(c) if c else np.zeros(0) for c in cols)
