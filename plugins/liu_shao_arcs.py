"""``liu-shao`` on circular arcs (:mod:`sphbc_plugins.liu_shao`; docs/schemes/liu-shao.md,
"Curved walls").

*Type 1.*  Each run of co-circular arcs (:func:`sphbc.geometry.arc_lattice.arc_runs`: a circle
drawn as four quarters is one run, without a seam) gets stations at equal steps of arc length,
Delta_d = L / round(L / dx), both ends included unless it is a full circle, each with the
circle's exact normal into the fluid, its tangent and the arc's signed curvature kappa (+1/r
fluid inside, -1/r outside; 0 marks a straight wall's station).  Seed eq. (1) is measured
from the arc (:func:`arc_frame`): its y is the signed distance to the circle, its x the arc
length along the circle from the station to the particle's foot, so the chi of neighbouring
stations still add up to one; ``direction`` = normal pushes along the circle's normal at the
particle's foot.  A run's end at a sharp edge is trimmed as a straight face's is (window 0
beyond it with ``edge_repulsion`` = face; a concave corner or open end keeps it), and at a
smooth joint (a vertex of kind STRAIGHT) both pieces' stations stop, so each side is pushed
by its own stations once.

*Type 2.*  Rings behind the arc at the ghost depths d_k = (``ghost_offset`` + k) dx, on the
circle of radius r -+ d_k, each with round(L_k / dx) ghosts at the midpoints of equal steps
and the area of its annulus cell, rho_k (|sweep| / n_k) dx, as the wall-particle schemes'
rings (:func:`sphbc.geometry.arc_lattice.ring`): mass rho0 times that area, the arc's normal
at the ghost's angle, its mirror point the reflection across the arc along that normal (the
same depth on the fluid's side), its load (the scheme's own wall pressure) shared by the two
stations beside it by the hat of arc length.
"""
import numpy as np
from numba import njit

from sphbc.errors import ConfigError
from sphbc.geometry import CONVEX, STRAIGHT
from sphbc.geometry.arc_lattice import arc_runs, ring
from sphbc.wall_particles import nearest_face_weights, rival_pieces

ARC_KEYS = ("x", "y", "nx", "ny", "tx", "ty", "back", "fwd", "body", "ds", "curv")


@njit(cache=True, inline="always")
def arc_frame(dx, dy, nx, ny, tx, ty, curv):
    """(y, x, fnx, fny) of a point at (dx, dy) from a station on a circle of signed
    curvature ``curv`` (+1/r: centre at station + r n; -1/r: at station - r n) with normal
    (nx, ny) and tangent (tx, ty): y its signed distance to the circle (> 0 in the fluid),
    x the arc length from the station to its foot (> 0 along t), (fnx, fny) the circle's
    normal into the fluid at the foot -- seed eq. (1)'s y, x and normal on the arc.  y is
    written (2 r dn - sgn (dn^2 + dt^2)) / (r + rho) so that it does not cancel for r >> dx."""
    sgn = 1.0 if curv > 0.0 else -1.0
    r = 1.0 / abs(curv)
    dn = dx * nx + dy * ny
    dt = dx * tx + dy * ty
    g = r - sgn * dn  # the point's component along the station's radius, from the centre
    rho = np.sqrt(dt * dt + g * g)
    y = (2.0 * r * dn - sgn * (dn * dn + dt * dt)) / (r + rho)
    x = r * np.arctan2(dt, g)
    if rho > 0.0:
        fnx = (g * nx - sgn * dt * tx) / rho  # -sgn (point - centre) / rho
        fny = (g * ny - sgn * dt * ty) / rho
    else:
        fnx, fny = nx, ny
    return y, x, fnx, fny


def carrier_offsets(c, px, py):
    """(y, x) of the point (px, py) from every carrier of ``c`` (a carriers dict): along
    the normal and tangent for a straight wall's station, :func:`arc_frame`'s for an arc's
    (the circle's signed distance, the arc length)."""
    dxs, dys = px - c["x"], py - c["y"]
    y = dxs * c["nx"] + dys * c["ny"]
    x = dxs * c["tx"] + dys * c["ty"]
    arc = np.flatnonzero(c["curv"] != 0.0)
    for k in arc:
        y[k], x[k], _, _ = arc_frame(dxs[k], dys[k], c["nx"][k], c["ny"][k], c["tx"][k],
                                     c["ty"][k], c["curv"][k])
    return y, x


def arc_reach(c, y_max):
    """The farthest a fluid particle pushed by an arc's carrier of ``c`` can be from it
    (within y_max of the circle, one window of arc length along it): on a circle of radius
    r the chord to radius r + y_max (a cylinder) or r - y_max at the angle ds / r; 0
    without arcs.  A convex arc reaches beyond the straight sqrt(y_max^2 + ds^2)."""
    arc = c["curv"] != 0.0
    if not arc.any():
        return 0.0
    r, ds = 1.0 / np.abs(c["curv"][arc]), c["ds"][arc]
    far = r + np.where(c["curv"][arc] < 0.0, y_max, -y_max)
    chord = np.sqrt(far * far + r * r - 2.0 * r * far * np.cos(ds / r))
    return float(max(chord.max(), np.sqrt(y_max * y_max + ds.max() ** 2)))


def smooth_arc_joints(wall):
    """Per segment of ``wall``: (its start, its end) is a smooth joint (a vertex of kind
    STRAIGHT) where an arc meets another piece -- its stations' windows stop there."""
    pieces = wall.pieces()
    nseg = len(pieces)
    ends = [[False, False] for _ in pieces]
    for j, (_, kind, _, _) in enumerate(wall.vertices()):  # joins j and j + 1
        k = (j + 1) % nseg
        if kind == STRAIGHT and (pieces[j][2] is not None or pieces[k][2] is not None):
            ends[j][1] = True
            ends[k][0] = True
    return ends


def _run_ends(wall, segs, edge_repulsion):
    """(trim the run's start, trim its end): at a smooth joint, or a sharp edge with
    ``edge_repulsion`` = face; a concave corner or an open end keeps the window."""
    kinds = [kind for _, kind, _, _ in wall.vertices()]
    nseg = len(wall.segments)

    def trimmed(j):  # vertex j joins segments j and j + 1; None: an open end
        if j is None:
            return False
        return kinds[j] == STRAIGHT or (kinds[j] == CONVEX and edge_repulsion == "face")

    first, last = segs[0], segs[-1]
    before = first - 1 if first > 0 else (nseg - 1 if wall.closed else None)
    after = last if (last < nseg - 1 or wall.closed) else None
    return trimmed(before), trimmed(after)


def arc_stations(walls, dx, edge_repulsion):
    """(carriers, runs) of the arcs of ``walls``: the carriers (the keys of ARC_KEYS, module
    docstring) and per run (body, wall, segment indices, Arc, station arc lengths, index of
    its first carrier among these).  Refuses an arc of radius below dx."""
    cols = {k: [] for k in ARC_KEYS}
    runs, first = [], 0
    for body, wall in enumerate(walls):
        if not wall.curved:
            continue
        for segs, arc in arc_runs(wall):
            if arc.radius < dx:
                raise ConfigError(f"scheme liu-shao: wall {wall.name!r} has an arc of radius "
                                  f"{arc.radius:g} m, below dx = {dx:g} m: its ghost rings "
                                  "need a radius >= dx (refine the resolution)")
            s = arc.stations(dx, ends=True)
            ds = arc.length / max(1, int(round(arc.length / dx)))
            back, fwd = np.full(s.size, ds), np.full(s.size, ds)
            if not arc.closed:
                trim_start, trim_end = _run_ends(wall, segs, edge_repulsion)
                back[0] = 0.0 if trim_start else ds
                fwd[-1] = 0.0 if trim_end else ds
            px, py = arc.point(s)
            nx, ny = arc.normal(s)
            tx, ty = arc.tangent(s)
            for key, val in (("x", px), ("y", py), ("nx", nx), ("ny", ny), ("tx", tx),
                             ("ty", ty), ("back", back), ("fwd", fwd),
                             ("body", np.full(s.size, body, np.int64)),
                             ("ds", np.full(s.size, ds)),
                             ("curv", np.full(s.size, arc.curvature))):
                cols[key].append(np.atleast_1d(np.asarray(val)))
            runs.append((body, wall, segs, arc, s, first))
            first += s.size
    if not runs:
        return None, []
    return {k: np.ascontiguousarray(np.concatenate(v)) for k, v in cols.items()}, runs


def arc_virtual(walls, runs, station0, depths, dx, wall_row_weight, edge_ghosts, tol):
    """The virtual particles of the arc ``runs`` (:func:`arc_stations`; their carriers
    start at ``station0`` among all carriers): per station a type-1 particle (mass fraction
    ``wall_row_weight`` of its cell Delta_d dx), behind each run the ghost rings at
    ``depths`` (module docstring; ``edge_ghosts`` = nearest-face: a ghost nearer to another
    wall's piece is dropped, as behind a straight face).  A list of column dicts for
    :func:`sphbc_plugins.liu_shao_layout.virtual_layout`: x, y, nx, ny, kind (1 type 1,
    2 ghost), mx, my, weight, body, and station, station2, share: a ghost's load goes to
    the two stations beside its foot by the hat of arc length (share and 1 - share)."""
    out = []
    for body, wall, segs, arc, s, first in runs:
        station = station0 + first + np.arange(s.size)
        px, py = arc.point(s)
        nx, ny = arc.normal(s)
        ds = arc.length / max(1, int(round(arc.length / dx)))
        out.append(dict(x=px, y=py, nx=nx, ny=ny, kind=1, mx=px, my=py,
                        weight=np.full(s.size, wall_row_weight * ds / dx), station=station,
                        station2=-1, share=1.0, body=body))
        inside = not arc.ccw  # the solid inside the circle (a cylinder)
        rivals = rival_pieces(walls, wall, set(segs))
        for d in depths:
            rho = arc.radius - d if inside else arc.radius + d
            if rho <= 0.5 * dx:
                break
            th, gx, gy, area = ring(arc, rho, dx)
            ex, ey = np.cos(th), np.sin(th)
            gnx, gny = (ex, ey) if inside else (-ex, -ey)
            mirror = arc.radius + d if inside else arc.radius - d
            w = (np.ones(th.size) if edge_ghosts == "both-faces"
                 else nearest_face_weights(gx, gy, d, rivals, tol, (gnx, gny)))
            k = w > 0.0
            # the two stations beside its foot, by the hat of arc length
            along = arc.walked(gx[k], gy[k]) * arc.radius / ds
            low = np.minimum(np.floor(along).astype(np.int64), s.size - 1)
            high = (low + 1) % s.size if arc.closed else np.minimum(low + 1, s.size - 1)
            out.append(dict(x=gx[k], y=gy[k], nx=gnx[k], ny=gny[k], kind=2,
                            mx=arc.cx + mirror * ex[k], my=arc.cy + mirror * ey[k],
                            weight=w[k] * area[k] / (dx * dx), station=station[low],
                            station2=station[high], share=1.0 - (along - low), body=body))
    return out
