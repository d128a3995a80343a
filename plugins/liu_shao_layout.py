"""Where ``liu-shao``'s virtual particles lie: the stations (type-1 carriers) along the wall
lines and the virtual set (type-1 rows and type-2 ghost rows, corner lattices) built on
them from the walls at t = 0, and both carried to the present walls.

The layout (the seed's two types on the stations Delta_d = dx apart, the ghost depths, the
corner and sharp-edge rules, the wall-row weights) is explained in the module docstring of
:mod:`sphbc_plugins.liu_shao` and in docs/schemes/liu-shao.md.  Every item carries ``body``,
the index of its wall in ``sim.walls``: a wall with a rigid motion (``sim.wall_motion``)
carries its items with it, positions by ``MovingWalls.place``, normals, tangents and surface
velocities by ``MovingWalls.rotate`` (:func:`placed_carriers`, :func:`placed_virtual`).
What is decided at t = 0 between two walls (a ghost dropped because another wall's face is
nearer, points of two walls merged) stays as it was decided.  :func:`wall_values` gives the
virtual particles' velocities relative to the present wall's.  Arcs: their stations follow
the straight walls' (curvature ``curv`` != 0) and their particles the straight walls'
particles (:mod:`sphbc_plugins.liu_shao_arcs`); an arc particle's rigid velocity is taken
at its foot on the arc, so that a turning circle's particles carry its surface's speed.
"""
import numpy as np
from numba import njit

from sphbc.core.periodic import images, periods
from sphbc.errors import ConfigError
from sphbc.geometry import CONCAVE, CONVEX, STRAIGHT, segment_stations, unique_points
from sphbc.wall_particles import nearest_face_weights, rival_segments
from sphbc_plugins.liu_shao_arcs import (arc_stations, arc_virtual, carrier_offsets,
                                         smooth_arc_joints)

REPULSIVE, GHOST = 1, 2


def wall_stations(sim, dx):
    """[(wall, segment_stations(wall, dx))] over ``sim.walls``, in a periodic run without
    the stations at a period's far end (x = x1 along a periodic x, or y = y1) whose image
    across the period (at x0, y0) is another station on a wall of the same normal: a wall that
    spans the period (a channel's plate, x in [x0, x1] exactly) has no ends there, its
    station at x1 is its station at x0, which the images put back (the core's for the
    virtual rows, the scheme's for the carriers).  Outside a periodic run the stations
    themselves.  An arc's segments get none here (:func:`liu_shao_arcs.arc_stations`)."""
    out = [(wall, _straight_stations(wall, dx)) for wall in sim.walls]
    ends = periods(sim.periodic)
    if not ends:
        return out
    segs = [seg for _, stations in out for seg in stations]
    px = np.concatenate([a[0] + s * t[0] for a, t, n, _, s in segs])
    py = np.concatenate([a[1] + s * t[1] for a, t, n, _, s in segs])
    pn = np.concatenate([np.tile(n, (s.size, 1)) for _, _, n, _, s in segs])
    tol = 1e-6 * dx
    drop = np.zeros(px.size, bool)
    for axis, low, length in ends:
        c = (px, py)[axis]
        for k in np.flatnonzero(c >= low + length - tol):
            ix = px[k] - (length if axis == 0 else 0.0)
            iy = py[k] - (length if axis == 1 else 0.0)
            drop[k] |= bool(np.any((np.hypot(px - ix, py - iy) < tol)
                                   & (np.hypot(*(pn - pn[k]).T) < 1e-9)))
    kept, first = [], 0
    for wall, stations in out:
        segments = []
        for a, t, n, length, s in stations:
            segments.append((a, t, n, length,
                             np.ascontiguousarray(s[~drop[first:first + s.size]])))
            first += s.size
        kept.append((wall, segments))
    return kept


def _straight_stations(wall, dx):
    """segment_stations(wall, dx), an arc's segments without stations."""
    stations = segment_stations(wall, dx)
    if not wall.curved:
        return stations
    return [(a, t, n, length, s if arc is None else np.zeros(0))
            for (a, t, n, length, s), arc in zip(stations, wall.arcs)]


def sharp_ends(wall):
    """Per segment of ``wall``: (start is a convex vertex, end is a convex vertex)."""
    segs = wall.segments
    ends = [[False, False] for _ in segs]
    for j, (_, kind, _, _) in enumerate(wall.vertices()):  # joins segments j and j + 1
        if kind == CONVEX:
            ends[j][1] = True
            ends[(j + 1) % len(segs)][0] = True
    return ends


def carrier_columns(stations, dx, edge_repulsion):
    """The type-1 carriers, one per station: position x, y, normal nx, ny, tangent tx, ty,
    the tangential window (-back, fwd) of seed eq. (1) (dx each side; 0 beyond a sharp edge
    with ``edge_repulsion`` = face; and at a smooth joint with an arc), spacing ds = dx,
    ``body`` (the wall's index) and curvature ``curv`` = 0; then the arcs' carriers
    (:func:`liu_shao_arcs.arc_stations`)."""
    cols = {k: [] for k in ("x", "y", "nx", "ny", "tx", "ty", "back", "fwd", "body")}
    for body, (wall, wall_segments) in enumerate(stations):
        edges = sharp_ends(wall)
        joints = smooth_arc_joints(wall) if wall.curved else None
        for seg, (a, t, n, length, s) in enumerate(wall_segments):
            back, fwd = np.full(s.size, dx), np.full(s.size, dx)
            if joints is not None and s.size:  # an arc's stations push beyond the joint
                if joints[seg][0] and s[0] < 1e-6 * dx:
                    back[0] = 0.0
                if joints[seg][1] and s[-1] > length - 1e-6 * dx:
                    fwd[-1] = 0.0
            if edge_repulsion == "face":  # no push from beyond a sharp edge
                start_is_edge, end_is_edge = edges[seg]
                # stations run from the segment's start to its end; an edge is an
                # interior vertex (a wall's open end, a period's end, is none), and a
                # station left to the images at a period's end is no station here
                if start_is_edge and s.size and s[0] < 1e-6 * dx:
                    back[0] = 0.0
                if end_is_edge and s.size and s[-1] > length - 1e-6 * dx:
                    fwd[-1] = 0.0
            for key, val in (("x", a[0] + s * t[0]), ("y", a[1] + s * t[1]),
                             ("nx", np.full(s.size, n[0])), ("ny", np.full(s.size, n[1])),
                             ("tx", np.full(s.size, t[0])), ("ty", np.full(s.size, t[1])),
                             ("back", back), ("fwd", fwd),
                             ("body", np.full(s.size, body, np.int64))):
                cols[key].append(val)
    carriers = {k: np.ascontiguousarray(np.concatenate(v)) for k, v in cols.items()}
    carriers["ds"] = np.full(carriers["x"].size, dx)
    carriers["curv"] = np.zeros(carriers["x"].size)
    arcs, _ = arc_stations([wall for wall, _ in stations], dx, edge_repulsion)
    if arcs is not None:
        carriers = {k: np.ascontiguousarray(np.concatenate([v, arcs[k].astype(v.dtype)]))
                    for k, v in carriers.items()}
    return carriers


def virtual_layout(sim, stations, carriers, ghost_offset, wall_row_weight, edge_ghosts):
    """The virtual set at t = 0 from the ``stations`` (:func:`wall_stations`) and their
    ``carriers``: a dict of x, y, unit normal nx, ny, kind (REPULSIVE, GHOST), corner, the
    mirror point mx, my, the mass fraction weight, the surface velocity wu, wv and body
    per particle, with ``members``, ``member_bounds``: each station's virtual particles
    (its row; a corner-filling ghost belongs to the corner's station on each of the two
    walls) as ``members[member_bounds[k]:member_bounds[k + 1]]``, each with its share of
    that station's load (1 but behind an arc), ``shares``; ``arc`` marks the arcs'
    particles (:func:`liu_shao_arcs.arc_virtual`)."""
    dx, depth_max = sim.dx, sim.support
    c = carriers
    cols = {k: [] for k in ("x", "y", "nx", "ny", "kind", "corner", "mx", "my", "weight",
                            "station", "wu", "wv", "body")}

    def add(px, py, n, kind, corner, mx, my, body, weight=1.0, station=-1, vel=(0.0, 0.0)):
        cols["x"].append(np.atleast_1d(px))
        cols["y"].append(np.atleast_1d(py))
        cols["mx"].append(np.atleast_1d(mx))
        cols["my"].append(np.atleast_1d(my))
        size = cols["x"][-1].size
        cols["nx"].append(np.full(size, n[0]))
        cols["ny"].append(np.full(size, n[1]))
        cols["kind"].append(np.full(size, kind, np.int8))
        cols["corner"].append(np.full(size, corner))
        cols["weight"].append(np.broadcast_to(weight, (size,)).astype(float))
        cols["station"].append(np.broadcast_to(station, (size,)).astype(np.int64))
        cols["body"].append(np.full(size, body, np.int64))
        for key, w in (("wu", vel[0]), ("wv", vel[1])):  # the wall's surface velocity
            cols[key].append(np.broadcast_to(w, (size,)).astype(float))

    depths = []
    d = ghost_offset * dx
    while d <= depth_max + 1e-9 * dx:
        depths.append(d)
        d += dx
    corner_tol = 1e-6 * dx
    vertex_points = []
    corner_points = []  # concave corners; the k-th one's filling ghosts carry station -2 - k
    first_station = 0  # index into the carriers of the segment's first station
    # quadrature weights of the wall row (docs/schemes/liu-shao.md, lattice consistency)
    w_line = wall_row_weight
    w_concave, w_convex = 1.0 - (1.0 - w_line) ** 2, w_line ** 2
    for body, (wall, wall_segments) in enumerate(stations):
        nseg = len(wall.segments)
        joints = smooth_arc_joints(wall) if wall.curved else None
        for j, (point, kind, n_in, n_out) in enumerate(wall.vertices()):
            if kind == CONVEX:
                continue  # sharp edges: the two faces' rows share the solid (edge weights)
            if kind == STRAIGHT and joints is not None and joints[j][1]:
                continue  # a smooth joint with an arc: no corner
            # vertex j joins segments j and j + 1: a corner particle's v_w is their mean
            vel = 0.5 * (wall.velocity[j] + wall.velocity[(j + 1) % nseg])
            if kind == CONCAVE:
                if abs(float(np.dot(n_in, n_out))) > 1e-9:
                    raise ConfigError(f"scheme liu-shao: corner at ({point[0]:g}, {point[1]:g}) "
                                      "is not a right angle; only right-angle corners are filled")
                corner_points.append(point)
                for di in depths:
                    for dj in depths:
                        add(point[0] - di * n_in[0] - dj * n_out[0],
                            point[1] - di * n_in[1] - dj * n_out[1], n_in + n_out, GHOST, True,
                            point[0] + di * n_in[0] + dj * n_out[0],
                            point[1] + di * n_in[1] + dj * n_out[1], body,
                            station=-1 - len(corner_points), vel=vel)
            vertex_points.append((point, kind, vel))
        rivals = rival_segments(sim.walls, wall)
        for seg, (a, t, n, length, s) in enumerate(wall_segments):
            bx, by = a[0] + s * t[0], a[1] + s * t[1]
            at_vertex = np.zeros(s.size, bool)
            weight = np.full(s.size, w_line)
            seg_vel = wall.velocity[seg]
            wu, wv = np.full(s.size, seg_vel[0]), np.full(s.size, seg_vel[1])
            for vp, kind, vel in vertex_points:
                here = np.hypot(bx - vp[0], by - vp[1]) < corner_tol
                at_vertex |= here
                weight[here] = w_concave if kind == CONCAVE else w_convex if kind == CONVEX \
                    else w_line
                wu[here], wv[here] = vel  # a corner particle: the vertex's mean v_w
            station = first_station + np.arange(s.size)
            first_station += s.size
            add(bx, by, n, REPULSIVE, at_vertex, bx, by, body, weight, station, vel=(wu, wv))
            for d in depths:
                gx, gy = bx - d * n[0], by - d * n[1]
                # ghosts behind a sharp edge: each solid point filled once (nearest-face,
                # sphbc.wall_particles.nearest_face_weights), or both faces' rows
                w = (np.ones(np.size(gx)) if edge_ghosts == "both-faces"
                     else nearest_face_weights(gx, gy, d, rivals[seg], corner_tol, n))
                k = w > 0.0
                add(gx[k], gy[k], n, GHOST, np.zeros(k.sum(), bool), bx[k] + d * n[0],
                    by[k] + d * n[1], body, w[k], station=station[k], vel=seg_vel)
    cols["arc"] = [np.zeros(v.size, bool) for v in cols["x"]]
    cols["station2"] = [np.full(v.size, -1, np.int64) for v in cols["x"]]
    cols["share"] = [np.ones(v.size) for v in cols["x"]]
    arcs, runs = arc_stations(sim.walls, dx, "face")
    if runs:
        for part in arc_virtual(sim.walls, runs, c["x"].size - arcs["x"].size, depths, dx,
                                wall_row_weight, edge_ghosts, corner_tol):
            size = part["x"].size
            part.update(corner=np.zeros(size, bool), wu=np.zeros(size), wv=np.zeros(size),
                        arc=np.ones(size, bool))
            for key in cols:
                cols[key].append(np.broadcast_to(part[key], (size,)).astype(cols[key][0].dtype))
    allc = {k: np.concatenate(v) for k, v in cols.items()}
    keep = unique_points(allc["x"], allc["y"], 1e-6 * dx)
    out = {k: v[keep] for k, v in allc.items()}
    norm = np.hypot(out["nx"], out["ny"])
    out["nx"], out["ny"] = out["nx"] / norm, out["ny"] / norm
    # the virtual particles of each station: its row (type 1 only when it has mass);
    # a corner-filling ghost belongs to the corner's station on each of the two walls
    # (an arc's ghost is shared by the two stations beside it: ``share``, ``station2``)
    station_of = out["station"]
    massive = (out["kind"] == GHOST) | (out["weight"] > 0.0)
    row = np.flatnonzero((station_of >= 0) & massive)
    pairs = [(row, station_of[row], out["share"][row])]
    row2 = np.flatnonzero((out["station2"] >= 0) & massive)
    if row2.size:
        pairs.append((row2, out["station2"][row2], 1.0 - out["share"][row2]))
    for k, point in enumerate(corner_points):
        fill = np.flatnonzero(station_of == -2 - k)
        for st in np.flatnonzero(np.hypot(c["x"] - point[0], c["y"] - point[1]) < corner_tol):
            pairs.append((fill, np.full(fill.size, st), np.ones(fill.size)))
    member = np.concatenate([v for v, _, _ in pairs])
    owner = np.concatenate([st for _, st, _ in pairs])
    order = np.argsort(owner, kind="stable")
    members = np.ascontiguousarray(member[order])
    shares = np.ascontiguousarray(np.concatenate([w for _, _, w in pairs])[order])
    member_bounds = np.searchsorted(owner[order], np.arange(c["x"].size + 1))
    return out, members, member_bounds, shares


def imaged_carriers(c, sim, reach):
    """(carriers with their images, the station each of them is): in a periodic run the
    carriers' images across the period (every column copied from its source, x, y shifted)
    within their ``reach`` plus the lists' 2h + skin of an end (the fluid goes up to about
    a skin past an end between wraps); else ``c`` itself and its own indices."""
    src, ix, iy = images(c["x"], c["y"], sim.periodic, reach + sim.pairs.radius)
    source = np.concatenate([np.arange(c["x"].size), src])
    if not src.size:
        return c, source
    out = {k: np.ascontiguousarray(np.concatenate([v, v[src]])) for k, v in c.items()}
    out["x"] = np.ascontiguousarray(np.concatenate([c["x"], ix]))
    out["y"] = np.ascontiguousarray(np.concatenate([c["y"], iy]))
    return out, source


def probe_stations(c, source, members, member_bounds, shares, px, py, dx):
    """Per probe (px, py): the stations of the carriers ``c`` (``source``: the station an
    image is) within their spacing along the wall line (or circle) it lies on (none off
    the walls), their hat weights, and their virtual particles and shares
    (:func:`virtual_layout`) as one array with each station's start in it."""
    found = []
    for x, y in zip(px, py):
        normal, along = carrier_offsets(c, x, y)  # an arc's: from its circle
        along = np.abs(along)
        near = np.flatnonzero((np.abs(normal) < 1e-6 * dx) & (along < c["ds"]))
        weight = 1.0 - along[near] / c["ds"][near]
        near = source[near]  # the station an image is
        first, last = member_bounds[near], member_bounds[near + 1]
        found.append((near, weight,
                      np.concatenate([members[a:b] for a, b in zip(first, last)]
                                     or [np.zeros(0, np.int64)]),
                      np.concatenate([shares[a:b] for a, b in zip(first, last)] or [np.zeros(0)]),
                      np.concatenate([[0], np.cumsum(last - first)])))
    return found


def arc_feet(v):
    """(indices, x, y) of the arcs' particles of the virtual set ``v`` and their feet on
    the arc (the midpoint of each and its mirror point), or None without arcs."""
    k = np.flatnonzero(v["arc"])
    if not k.size:
        return None
    return k, 0.5 * (v["x"][k] + v["mx"][k]), 0.5 * (v["y"][k] + v["my"][k])


def placed_carriers(carriers, sim):
    """The carriers at the present walls (``sim.wall_motion``'s time): positions placed,
    normals and tangents turned with their walls; the windows and spacings as they are.
    Without moving walls ``carriers`` itself."""
    m = sim.wall_motion
    if m is None:
        return carriers
    b = carriers["body"]
    now = dict(carriers)
    now["x"], now["y"] = m.place(b, carriers["x"], carriers["y"])
    now["nx"], now["ny"] = m.rotate(b, carriers["nx"], carriers["ny"])
    now["tx"], now["ty"] = m.rotate(b, carriers["tx"], carriers["ty"])
    return now


def placed_virtual(scheme, sim):
    """(x, y, nx, ny, qx, qy, wall u, wall v, rigid u, rigid v, (ax, ay)) of the virtual set
    of ``scheme`` (a :class:`sphbc_plugins.liu_shao.LiuShao` after setup) at the present
    walls: positions and sample points placed, normals turned, the wall's full velocity
    at each particle (its surface velocity turned plus the rigid velocity there: at its
    foot for an arc's, :func:`arc_feet`), the rigid velocity alone (what a corner's free
    slip is relative to) and the rigid acceleration.  Without moving walls the setup's
    arrays, a zero rigid velocity and no acceleration."""
    s, m = scheme, sim.wall_motion
    if m is None:
        return (s.vx, s.vy, s.vnx, s.vny, s.qx, s.qy, s.wall_u, s.wall_v, s.rigid_zero,
                s.rigid_zero, None)
    b = s.vbody
    x, y = m.place(b, s.vx, s.vy)
    nx, ny = m.rotate(b, s.vnx, s.vny)
    qx, qy = (x, y) if s.qx is s.vx else m.place(b, s.qx, s.qy)
    su, sv = m.rotate(b, s.wall_u, s.wall_v)
    ru, rv = m.velocity(b, x, y)
    if s.arc_feet is not None:  # a turning circle: its surface's speed
        k, fx, fy = s.arc_feet
        ru, rv = np.array(ru, float), np.array(rv, float)
        ru[k], rv[k] = m.velocity(b[k], *m.place(b[k], fx, fy))
    accel = m.acceleration(b, x, y)
    c = np.ascontiguousarray
    return (c(x), c(y), c(nx), c(ny), c(qx), c(qy), c(su + ru), c(sv + rv), c(ru), c(rv),
            accel)


@njit(cache=True)
def wall_values(rho, wsum, rho0, u, v, nx, ny, corner, free_slip, gu, gv, uw, vw, ru, rv):
    """rho0 where no fluid is in reach (kernel sum ``wsum`` 0); the velocity (gu, gv) from
    the fluid's Shepard average (u, v) relative to the wall's velocity (uw, vw) there (its
    surface velocity plus a moving wall's rigid velocity): free slip reverses its part along
    the normal (nx, ny), v - 2 ((v - v_w) . n) n (a corner particle: 2 v_r - v, the
    reflection across both walls relative to the rigid velocity (ru, rv), from which the
    walls' tangential velocities drop out; -(v - 2 v_r): -v's bits at a still wall); no
    slip the whole of it, 2 v_w - v, written -(v - 2 v_w): -v's bits where v_w = 0."""
    for k in range(rho.shape[0]):
        if wsum[k] <= 0.0:
            rho[k] = rho0
        if free_slip and not corner[k]:
            un = (u[k] - uw[k]) * nx[k] + (v[k] - vw[k]) * ny[k]
            gu[k] = u[k] - 2.0 * un * nx[k]
            gv[k] = v[k] - 2.0 * un * ny[k]
        elif free_slip:
            gu[k] = -(u[k] - 2.0 * ru[k])
            gv[k] = -(v[k] - 2.0 * rv[k])
        else:
            gu[k] = -(u[k] - 2.0 * uw[k])
            gv[k] = -(v[k] - 2.0 * vw[k])
