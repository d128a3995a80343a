"""Fixed particles filling the solid behind the walls, for the schemes that put wall
particles in the fluid sums (``adami``, ``dbc``, ``mdbc``, ``marrone``), and the rule
that shares the solid behind a sharp edge between its faces (also ``liu-shao``'s).

:func:`wall_lattice` places, for each straight wall segment of length L between two
vertices, n = round(L / dx) stations at spacing ds = L / n, the first ds/2 from the
segment's start (a segment with an open end: spacing dx counted from its vertex end), and
rows of them at depths (k + 1/2) dx, k = 0, 1, ..., while the depth is below ``depth`` (the
kernel support 2h): for a tank whose sides are multiples of dx these are the fluid's
lattice continued into the wall (the fluid starts dx/2 from every wall).  Behind an arc the
rows are rings at the same depths (:mod:`sphbc.geometry.arc_lattice`).  A concave right
angle is filled with the square lattice of its faces' rows (points (i + 1/2) dx,
(j + 1/2) dx behind both), a concave corner of any other angle with rings about its vertex
(``arc_lattice.corner_sector``).  Behind a sharp (convex) edge both faces' rows would fill
the solid twice; a particle nearer to another face than to its own is dropped,
:func:`nearest_face_weights`, as ``liu-shao`` does for its ghosts; one as near to two faces
is kept once, with a full cell (on the lattice the faces' rows meet there), as a corner
particle imaged through the edge (:func:`_merge_edge_ties`).

Each particle carries the inward unit normal of its face (the bisector at a right-angle
corner, the direction to the vertex in a corner sector), its depth behind the wall, its
volume (its cell), and its *image*: its mirror across its face (through the corner or edge
point for a corner particle), inside the fluid -- where mDBC and Marrone et al. sample the
fluid.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from .arc_lattice import arc_rings, arc_runs, corner_sector, layer_depths
from .walls import CONCAVE, frame, unique_points
from ..contract.particles import ParticleSet

FACE, CORNER = 1, 2


@dataclass
class WallLattice:
    """Wall particles as contiguous arrays: position ``x``, ``y`` [m]; inward unit normal
    ``nx``, ``ny``; ``depth`` [m] behind the wall line; image point ``ix``, ``iy`` (the
    position mirrored into the fluid); ``volume`` [m^2] (ds dx times the mass fraction);
    ``kind`` FACE or CORNER; ``u``, ``v`` [m/s] the wall's surface velocity there (its
    segment's; a corner particle carries the mean of its two segments'); ``body`` the index
    of its wall in the list it was made from (``sim.walls``).  A lattice of moving walls is
    made at t = 0 and carried with them by :func:`placed`."""

    x: np.ndarray
    y: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    depth: np.ndarray
    ix: np.ndarray
    iy: np.ndarray
    volume: np.ndarray
    kind: np.ndarray
    u: np.ndarray
    v: np.ndarray
    body: np.ndarray = None

    @property
    def n(self):
        return self.x.shape[0]


def placed(lattice, sim, acceleration=True):
    """(lattice, ax, ay): ``lattice`` (made from the walls at t = 0) carried to the stage
    time with its walls' rigid motion (``sim.wall_motion``): positions, normals and images
    moved; u, v the surface velocity turned plus the rigid velocity at the particle's foot
    on the wall (the midpoint of it and its image), so that the particles of a turning wall
    carry its surface's speed, not the slower one at their depth (a no-slip wall then drives
    the fluid at the wall's speed: Taylor-Couette); the rigid acceleration (ax, ay) at each
    particle (None, None unless ``acceleration``).  Without moving walls: ``lattice`` itself
    and ax = ay = None."""
    m = sim.wall_motion
    if m is None:
        return lattice, None, None
    b = lattice.body
    x, y = m.place(b, lattice.x, lattice.y)
    nx, ny = m.rotate(b, lattice.nx, lattice.ny)
    ix, iy = m.place(b, lattice.ix, lattice.iy)
    su, sv = m.rotate(b, lattice.u, lattice.v)
    ru, rv = m.velocity(b, 0.5 * (x + ix), 0.5 * (y + iy))
    ax, ay = m.acceleration(b, x, y) if acceleration else (None, None)
    return WallLattice(x, y, nx, ny, lattice.depth, ix, iy, lattice.volume, lattice.kind,
                       su + ru, sv + rv, b), ax, ay


def rival_segments(walls, wall):
    """Per segment of ``wall``: :func:`rival_pieces` of that segment alone."""
    concave = _concave_joints(wall)
    pieces = [(other, other.pieces()) for other in walls]
    return [rival_pieces(walls, wall, {k}, concave, pieces) for k in range(len(wall.segments))]


def _concave_joints(wall):
    """The (j, j + 1) segment pairs of ``wall`` that meet at a concave vertex."""
    nseg = len(wall.segments)
    return [(j, (j + 1) % nseg) for j, (_, kind, _, _) in enumerate(wall.vertices())
            if kind == CONCAVE]


def rival_pieces(walls, wall, own, concave=None, pieces=None):
    """The pieces (a, b, arc) of all walls that may be nearer to particles behind the
    segments ``own`` (indices into ``wall.segments``) than those are: every other segment
    except those meeting one of them at a concave corner, whose solid the corner's own
    particles fill (arc None where the piece is straight)."""
    near = set(own)
    for j, k in _concave_joints(wall) if concave is None else concave:
        if j in own:
            near.add(k)
        if k in own:
            near.add(j)
    pieces = [(other, other.pieces()) for other in walls] if pieces is None else pieces
    return [piece for other, ps in pieces for m, piece in enumerate(ps)
            if not (other is wall and m in near)]


def nearest_face_weights(px, py, depth, rivals, tol, normal=None):
    """Mass fraction of particles at (px, py), ``depth`` behind their own face: 0 where a
    rival piece (a, b, arc) -- behind a sharp edge, or through a solid thinner than the
    support -- is nearer than their own, 0.5 where as near, else 1 -- so each point of a
    solid is filled once.  With their face's inward ``normal`` (nx, ny), a rival counts only
    where the particle is behind it or it faces away from that normal: a wall standing on
    another (a paddle on a floor that runs on behind it) keeps its particles beside the
    other's line, in its own solid, instead of leaving a hole there."""
    w = np.ones(np.size(px))
    for a, b, arc in rivals:
        if arc is not None:
            s, signed, dist = arc.nearest(px, py)
            rnx, rny = arc.normal(s)
        else:
            t, n, length = frame(a, b)
            along = np.clip((px - a[0]) * t[0] + (py - a[1]) * t[1], 0.0, length)
            dist = np.hypot(px - a[0] - along * t[0], py - a[1] - along * t[1])
            signed = (px - a[0]) * n[0] + (py - a[1]) * n[1]
            rnx, rny = n
        counts = np.ones(np.size(px), bool)
        if normal is not None:
            counts = (signed < tol) | (rnx * normal[0] + rny * normal[1] < -1e-9)
        w[counts & (dist < depth - tol)] = 0.0
        tie = counts & (np.abs(dist - depth) <= tol)
        w[tie] = np.minimum(w[tie], 0.5)
    return w


def _stations(wall, seg, length, dx):
    """Stations along segment ``seg`` of ``wall`` and their spacing: a segment between two
    vertices (or a lone open one) gets round(L / dx) stations spaced L / round(L / dx), the
    first half a spacing from its start; a segment with one open end is spaced exactly dx
    from its vertex end (the lattice of a fluid that starts dx/2 from that corner), the
    last station before the open end."""
    last = len(wall.segments) - 1
    start_is_vertex = wall.closed or seg > 0
    end_is_vertex = wall.closed or seg < last
    if start_is_vertex == end_is_vertex:
        count = max(1, int(round(length / dx)))
        return (np.arange(count) + 0.5) * (length / count), length / count
    s = (np.arange(int(np.ceil(length / dx))) + 0.5) * dx
    s = s[s < length]
    return (s if start_is_vertex else (length - s)[::-1]), dx


def wall_lattice(walls, dx, depth, scheme="this scheme"):
    """The wall particles of ``walls`` (module docstring) filling ``depth`` behind them.
    Raises ConfigError naming ``scheme`` for an arc of radius below dx."""
    depths = layer_depths(dx, depth)
    tol = 1e-6 * dx
    cols = {k: [] for k in WallLattice.__dataclass_fields__}

    def add(px, py, n, d, ix, iy, vol, kind, vel):
        size = np.size(px)
        for key, val in (("x", px), ("y", py), ("nx", n[0]), ("ny", n[1]), ("depth", d),
                         ("ix", ix), ("iy", iy), ("volume", vol), ("kind", kind),
                         ("u", vel[0]), ("v", vel[1]), ("body", body)):
            dtype = {"kind": np.int8, "body": np.int64}.get(key, np.float64)
            cols[key].append(np.broadcast_to(np.asarray(val, dtype), (size,)))

    for body, wall in enumerate(walls):
        nseg = len(wall.segments)
        for j, (point, kind, n_in, n_out) in enumerate(wall.vertices()):
            vel = 0.5 * (wall.velocity[j] + wall.velocity[(j + 1) % nseg])
            if kind != CONCAVE:
                continue
            if abs(float(np.dot(n_in, n_out))) > 1e-9:  # not a right angle: a sector
                x, y, nx, ny, d, ix, iy, vol = corner_sector(point, n_in, n_out, dx, depth)
                add(x, y, (nx, ny), d, ix, iy, vol, CORNER, vel)
                continue
            bis = (n_in + n_out) / np.linalg.norm(n_in + n_out)
            for di in depths:
                for dj in depths:
                    px = point[0] - di * n_in[0] - dj * n_out[0]
                    py = point[1] - di * n_in[1] - dj * n_out[1]
                    add(px, py, bis, np.hypot(di, dj), 2 * point[0] - px, 2 * point[1] - py,
                        dx * dx, CORNER, vel)
        rivals = rival_segments(walls, wall)
        runs = arc_runs(wall) if wall.curved else []
        for segs, arc in runs:  # one circle's run of arcs: the rivals of all of it
            if arc.radius < dx:
                raise ConfigError(f"scheme {scheme}: wall {wall.name!r} has an arc of radius "
                                  f"{arc.radius:g} m, below dx = {dx:g} m: its rings of wall "
                                  "particles need a radius >= dx (refine the resolution)")
            group = rival_pieces(walls, wall, set(segs))
            x, y, nx, ny, d, ix, iy, vol = arc_rings(arc, dx, depth)
            k = nearest_face_weights(x, y, d, group, tol, (nx, ny)) > 0.0
            add(x[k], y[k], (nx[k], ny[k]), d[k], ix[k], iy[k], vol[k], FACE, (0.0, 0.0))
        curved = {k for segs, _ in runs for k in segs}
        for seg, (a, b) in enumerate(wall.segments):
            if seg in curved:
                continue
            t, n, length = frame(a, b)
            s, ds = _stations(wall, seg, length, dx)
            for d in depths:
                px = a[0] + s * t[0] - d * n[0]
                py = a[1] + s * t[1] - d * n[1]
                k = nearest_face_weights(px, py, d, rivals[seg], tol, n) > 0.0
                add(px[k], py[k], n, d, px[k] + 2 * d * n[0], py[k] + 2 * d * n[1],
                    ds * dx, FACE, wall.velocity[seg])
    if not cols["x"]:
        z = np.zeros(0)
        return WallLattice(z, z, z, z, z, z, z, z, np.zeros(0, np.int8), z, z,
                           np.zeros(0, np.int64))
    allc = {k: np.concatenate(v) for k, v in cols.items()}
    _merge_edge_ties(allc, tol)
    keep = unique_points(allc["x"], allc["y"], tol)
    return WallLattice(**{k: np.ascontiguousarray(v[keep]) for k, v in allc.items()})


def _merge_edge_ties(allc, tol):
    """A point as near to two faces meeting at a sharp edge (both faces' rows hold it) is
    kept once, as a CORNER particle: normal the faces' bisector, image its reflection
    through the edge vertex (the lines' intersection), depth its distance from the vertex
    -- the same for either face, so a mirrored geometry gets the mirrored particle.  Ties
    of more faces, or of opposite ones (the mid-plane of a thin solid), keep the first."""
    keys = np.round(np.stack([allc["x"], allc["y"]], 1) / tol).astype(np.int64)
    _, first, which, count = np.unique(keys, axis=0, return_index=True, return_inverse=True,
                                       return_counts=True)
    which = which.ravel()
    for group in np.flatnonzero(count == 2):
        a, b = np.flatnonzero(which == group)
        n1 = np.array([allc["nx"][a], allc["ny"][a]])
        n2 = np.array([allc["nx"][b], allc["ny"][b]])
        bis = n1 + n2
        if np.linalg.norm(bis) < 1e-6:
            continue
        x = np.array([allc["x"][a], allc["y"][a]])
        vertex = np.linalg.solve(np.array([n1, n2]),
                                 [n1 @ x + allc["depth"][a], n2 @ x + allc["depth"][b]])
        k = first[group]
        allc["nx"][k], allc["ny"][k] = bis / np.linalg.norm(bis)
        allc["ix"][k], allc["iy"][k] = 2 * vertex - x
        allc["depth"][k] = np.linalg.norm(x - vertex)
        allc["kind"][k] = CORNER
        for key in ("u", "v"):
            allc[key][k] = 0.5 * (allc[key][a] + allc[key][b])


def at_rest(lattice, rho0, continuity_at_rest=True, alpha_factor=1.0):
    """The wall particles of ``lattice`` as the virtual set of a wall-particle scheme, before
    its first update: at rest, rho0, p = 0, mass rho0 times their volume; with
    ``continuity_at_rest`` the continuity sum sees the wall's own velocity 0 (uc = vc = 0)."""
    z = np.zeros(lattice.n)
    still = z if continuity_at_rest else None
    return ParticleSet(lattice.x, lattice.y, z, z, np.full(lattice.n, rho0), z,
                       rho0 * lattice.volume, kind=lattice.kind, uc=still, vc=still,
                       alpha_factor=alpha_factor)


def hydrostatic_step(sim, x, y, xs, ys, accel=None):
    """rho0 (g - a_w) . (x - x_s) from the sample points (xs, ys) to the points (x, y), g the
    vector ``sim.body_acceleration``, a_w = ``accel`` ((ax, ay) at the points; None: 0):
    rho0 g (ys - y) under gravity alone, in those bits."""
    bx, by = sim.body_acceleration
    if accel is not None:
        gx, gy = bx - accel[0], by - accel[1]
        return sim.rho0 * (-gy * (ys - y) + gx * (x - xs))
    dp = sim.rho0 * -by * (ys - y)
    if bx:
        dp = dp + sim.rho0 * bx * (x - xs)
    return dp


def pressure_offset_param(default=0.0):
    """The ``pressure_offset`` parameter of a pressure-only wall (adami, mdbc, marrone)."""
    from ..contract.params import Param
    return Param(default, "added to the wall particles' pressure wherever fluid is in their "
                 "support, in units of rho0 U_ref^2 (rho0 g H under gravity), so that the wall pushes fluid whose own "
                 "pressure is <= 0 (TrixiParticles' AdamiPressureExtrapolation "
                 "pressure_offset, 'to prevent penetration'; not in the schemes' papers)",
                 low=0.0, high=1.0)


def offset_pressure(p, wet, offset, sim):
    """``p`` + offset rho0 U_ref^2 (rho0 g H under gravity) where ``wet`` (wall particles with fluid in their support):
    TrixiParticles' pressure offset against penetration (``pressure_offset_param``)."""
    if not offset:
        return p
    return np.where(wet, p + sim.energy_scale(offset * sim.rho0), p)
