"""The ``mirror`` scheme's images across circular arcs (plugins/mirror.py; docs/schemes/mirror.md).

A fluid particle x_i whose nearest point on the circle (centre c, radius r) lies inside the
arc's angle range, at the signed distance d = s (r - |x_i - c|) (s = +1 on a
counter-clockwise arc, fluid inside; -1 on a clockwise one, fluid outside), 0 <= d < 2h, is
reflected across the arc's tangent at that point: x_g = x_i - 2 d n, n = -s (x_i - c) /
|x_i - c| the unit normal into the fluid there (the image lies on the same ray, at radius
2 r - |x_i - c|); its velocity is reflected across the same tangent, its tangential part
under free slip scaled by r_g / r_i where ``arc_slip`` = zero-stress (the image turns with
the particle about the centre: no shear stress at the wall).  The angle ranges of
consecutive pieces meeting smoothly share the boundary ray: it is given to exactly one of
them (a particle on it gets one image, not two), by signs of cross products that are exact
negatives of each other on both sides of the joint.
"""
import numpy as np
from numba import njit

from sphbc.errors import ConfigError
from sphbc.geometry import STRAIGHT

# columns of an arc row: centre, radius, orientation s, start and end points less the
# centre, the angle range's test (FULL / SMALL: sweep <= pi, both half-planes / LARGE:
# either), whether the start and the end ray belong to it
CX, CY, R, SIGN, AX, AY, BX, BY, MODE, START, END = range(11)
FULL, SMALL, LARGE = 0.0, 1.0, 2.0
ARC_IMAGE = 1  # a wall image (mirror.WALL_IMAGE)


def arc_rows(walls):
    """(rows (k, 11) for :func:`arc_images`, [Arc], [index in ``walls`` of each row's wall])
    of every arc of ``walls``.  A smooth joint (a vertex of kind STRAIGHT) belongs to the
    piece after it, unless that piece is an arc following a straight piece, whose own
    projection rule (0 <= s <= length) keeps its end."""
    rows, arcs, body = [], [], []
    for k, wall in enumerate(walls):
        pieces = wall.pieces()
        n = len(pieces)
        smooth = [kind == STRAIGHT for _, kind, _, _ in wall.vertices()]  # vertex j: j, j + 1
        for j, (a, b, arc) in enumerate(pieces):
            if arc is None:
                continue
            prev = j - 1 if j > 0 else (n - 1 if wall.closed else None)
            smooth_in = prev is not None and smooth[prev]  # vertex prev joins prev and j
            smooth_out = j < len(smooth) and smooth[j]
            start = not (smooth_in and pieces[prev][2] is None)
            mode = FULL if arc.closed else SMALL if abs(arc.sweep) <= np.pi else LARGE
            rows.append([arc.cx, arc.cy, arc.radius, 1.0 if arc.ccw else -1.0,
                         a[0] - arc.cx, a[1] - arc.cy, b[0] - arc.cx, b[1] - arc.cy, mode,
                         float(start), float(not smooth_out)])
            arcs.append(arc)
            body.append(k)
    return np.array(rows, np.float64).reshape(-1, 11), arcs, body


def check_radii(arcs, walls, body, reach):
    """Refuse a convex arc (fluid outside) of radius below reach / 2: the image of a particle
    more than 2 r off it would pass the centre and land in the fluid beyond."""
    for arc, k in zip(arcs, body):
        if not arc.ccw and arc.radius < 0.5 * reach:
            raise ConfigError(f"scheme mirror: wall {walls[k].name!r} has a convex arc of radius "
                              f"{arc.radius:g} m < h = {0.5 * reach:g} m; its images would cross "
                              "its centre -- refine dx or use adami")


@njit(cache=True, inline="always")
def in_range(row, X, Y):
    """Whether the point (X, Y) (relative to the centre) lies in the arc's angle range."""
    s = row[SIGN]
    a = s * (row[AX] * Y - row[AY] * X)  # > 0: past the start ray
    b = s * (X * row[BY] - Y * row[BX])  # > 0: before the end ray
    if a == 0.0 and row[AX] * X + row[AY] * Y > 0.0:
        return row[START] != 0.0
    if b == 0.0 and X * row[BX] + Y * row[BY] > 0.0:
        return row[END] != 0.0
    if row[MODE] == FULL:
        return True
    if row[MODE] == SMALL:
        return a > 0.0 and b > 0.0
    return a > 0.0 or b > 0.0


def arc_turn(rows, x, y, zero_stress):
    """The free-slip image's tangential-velocity factor r_g / r_i (zero stress,
    r_g = 2 r - r_i the image's radius) for points (x, y) beside the circles of ``rows`` (one
    row per point), or None (``zero_stress`` False: the tangent reflection's 1)."""
    if not zero_stress:
        return None
    rho = np.hypot(x - rows[:, CX], y - rows[:, CY])
    return (2.0 * rows[:, R] - rho) / rho


@njit(cache=True)
def arc_images(x, y, u, v, arcs, reach, no_slip, zero_stress, first):
    """The images across the arcs (module docstring): (x, y, u, v, source index, kind, wall),
    arc by arc, particles in index order; ``wall`` is ``first`` + the row of ``arcs``.  The
    velocity is reflected across the tangent as across a still segment (an arc has no
    surface velocity; a moving wall's is applied after, as for segments), its tangential
    part under free slip times r_g / r_i where ``zero_stress`` (:func:`arc_turn`)."""
    n, na = x.shape[0], arcs.shape[0]
    hit = np.zeros((na, n), np.bool_)
    dist = np.empty((na, n))
    count = 0
    for k in range(na):
        row = arcs[k]
        for i in range(n):
            X, Y = x[i] - row[CX], y[i] - row[CY]
            rho = np.sqrt(X * X + Y * Y)
            d = row[SIGN] * (row[R] - rho)
            if rho > 0.0 and d >= 0.0 and d < reach and in_range(row, X, Y):
                hit[k, i] = True
                dist[k, i] = d
                count += 1
    gx, gy = np.empty(count), np.empty(count)
    gu, gv = np.empty(count), np.empty(count)
    src, kind = np.empty(count, np.int64), np.empty(count, np.int8)
    wall = np.empty(count, np.int64)
    j = 0
    for k in range(na):
        cx, cy, s = arcs[k, CX], arcs[k, CY], arcs[k, SIGN]
        for i in range(n):
            if not hit[k, i]:
                continue
            X, Y = x[i] - cx, y[i] - cy
            rho = np.sqrt(X * X + Y * Y)
            nx, ny = -s * X / rho, -s * Y / rho
            d = dist[k, i]
            src[j] = i
            wall[j] = first + k
            gx[j] = x[i] - 2.0 * d * nx
            gy[j] = y[i] - 2.0 * d * ny
            un = u[i] * nx + v[i] * ny
            ut, vt = u[i] - un * nx, v[i] - un * ny
            if no_slip:
                ut, vt = -ut, -vt
            elif zero_stress:
                turn = (2.0 * arcs[k, R] - rho) / rho
                ut, vt = turn * ut, turn * vt
            gu[j] = ut - un * nx
            gv[j] = vt - un * ny
            kind[j] = ARC_IMAGE
            j += 1
    return gx, gy, gu, gv, src, kind, wall


def arc_normals(rows, x, y):
    """Unit normals into the fluid at the nearest points of the circles of ``rows`` (one row
    per point) to the points (x, y)."""
    X, Y = x - rows[:, CX], y - rows[:, CY]
    rho = np.hypot(X, Y)
    return -rows[:, SIGN] * X / rho, -rows[:, SIGN] * Y / rho


def reflect_behind_arcs(scheme, f, reach, poses, first):
    """``reflect_crossing`` across the arcs: a particle behind an arc (-reach < d < 0) whose
    angle lies in its range widened by reach of arc length at each end (so that a crossing at
    a joint meets both pieces) is moved to its image, x <- x - 2 d n, with the image's
    velocity relative to the wall's at the foot x - d n (``poses``: each wall's Pose at the
    step's end, or None for still walls).  Returns the number reflected."""
    done = 0
    for k, (arc, row) in enumerate(zip(scheme.arc_list, scheme._arcs)):
        X, Y = f.x - row[CX], f.y - row[CY]
        rho = np.hypot(X, Y)
        d = row[SIGN] * (row[R] - rho)
        span, widen = abs(arc.sweep), reach / arc.radius
        walked = arc.walked(f.x, f.y)
        near = arc.closed | (walked <= span + widen) | (walked >= 2.0 * np.pi - widen)
        sel = np.nonzero((rho > 0.0) & (d < 0.0) & (d > -reach) & near)[0]
        if not sel.size:
            continue
        done += sel.size
        ds = d[sel]
        nx, ny = -row[SIGN] * X[sel] / rho[sel], -row[SIGN] * Y[sel] / rho[sel]
        w = (0.0, 0.0)
        pose = None if poses is None else poses[scheme._body[first + k]]
        if pose is not None and not pose.still:  # the rigid velocity at the foot
            w = pose.velocity(f.x[sel] - ds * nx, f.y[sel] - ds * ny)
        f.x[sel] -= 2.0 * ds * nx
        f.y[sel] -= 2.0 * ds * ny
        turn = (2.0 * row[R] - rho[sel]) / rho[sel] if scheme.arc_turn else None
        f.u[sel], f.v[sel] = scheme._reflected_velocity(f.u[sel], f.v[sel], (nx, ny), w,
                                                        scheme.crossing_restitution, turn)
    return done
