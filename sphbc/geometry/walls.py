"""Walls as 2-D polylines whose normals point into the fluid.

Convention: walking along a wall's points, the fluid lies on the left, so the
unit normal of a segment with unit tangent t is n = (-t_y, t_x).  A tank with
an open top runs from its top-left corner down, along the floor and up the
right wall; an obstacle's outline runs clockwise.  At a vertex the wall turns
towards the fluid (cross(t_in, t_out) > 0: a *concave* corner as seen from the
fluid, like a tank's bottom corners) or away from it (< 0: a *convex*, sharp
edge, like an obstacle's top corners).
"""
from dataclasses import dataclass

import numpy as np

from .arcs import Arc

CONCAVE, STRAIGHT, CONVEX = 1, 0, -1


@dataclass
class Wall:
    """A polyline ``points`` (k, 2) [m]; ``closed`` joins the last point to the first.

    ``velocity`` [m/s]: the wall's surface velocity, one (u, v) for every segment or one
    per segment (shape (n_segments, 2)); it must lie along each segment (a plate, a lid,
    a belt: the geometry does not change).  None: every segment at rest.

    ``motion``: a :class:`sphbc.geometry.motion.RigidMotion` that carries the whole wall
    (``points`` are then its placement at t = 0; :meth:`placed` gives it at a time), or None
    for a wall that stays where it is.

    ``arcs``: per segment None (straight) or (cx, cy, ccw): the segment is then the circular
    arc about (cx, cy) from its start point to its end point, counter-clockwise when ``ccw``
    (:class:`sphbc.geometry.arcs.Arc`; both ends the same distance from the centre).  None:
    every segment straight.  ``segments`` stay the chords; :meth:`pieces` has the arcs."""

    points: np.ndarray
    closed: bool = False
    name: str = "wall"
    velocity: np.ndarray = None
    motion: object = None
    arcs: tuple = None

    def __post_init__(self):
        self.points = np.asarray(self.points, dtype=np.float64).reshape(-1, 2)
        if len(self.points) < 2:
            raise ValueError(f"wall {self.name!r} needs at least two points")
        nseg = len(self.points) - (0 if self.closed else 1)
        self.arcs = self._arcs(nseg)
        v = np.zeros((nseg, 2)) if self.velocity is None else np.asarray(self.velocity, float)
        if v.shape == (2,):
            v = np.tile(v, (nseg, 1))
        if v.shape != (nseg, 2) or not np.all(np.isfinite(v)):
            raise ValueError(f"wall {self.name!r}: velocity must be one finite (u, v) or one "
                             f"per segment, shape ({nseg}, 2); got shape {v.shape}")
        for k, (a, b) in enumerate(self.segments):
            if self.arcs is not None and self.arcs[k] is not None and np.any(v[k] != 0.0):
                raise ValueError(f"wall {self.name!r}: segment {k} is an arc, and an arc takes "
                                 "no surface velocity (a turning circle is a rotation: motion)")
            n = frame(a, b)[1]
            if abs(v[k] @ n) > 1e-9 * max(1.0, float(np.hypot(*v[k]))):
                raise ValueError(f"wall {self.name!r}: velocity ({v[k][0]:g}, {v[k][1]:g}) of "
                                 f"segment {k} is not along it (a wall velocity must be "
                                 "tangential: the geometry does not move)")
        self.velocity = np.ascontiguousarray(v)

    def _arcs(self, nseg):
        """The ``arcs`` given, checked: a tuple of (cx, cy, ccw) or None, one per segment."""
        if self.arcs is None:
            return None
        arcs = tuple(self.arcs)
        if len(arcs) != nseg:
            raise ValueError(f"wall {self.name!r}: arcs must have one entry (None or (cx, cy, "
                             f"ccw)) per segment, {nseg}; got {len(arcs)}")
        out = []
        for k, (arc, (a, b)) in enumerate(zip(arcs, self.segments)):
            if arc is None:
                out.append(None)
                continue
            try:
                cx, cy, ccw = arc
                Arc.from_points(a, b, (float(cx), float(cy)), bool(ccw))
            except (TypeError, ValueError) as exc:
                raise ValueError(f"wall {self.name!r}: arc of segment {k}: {exc}") from None
            out.append((float(cx), float(cy), bool(ccw)))
        return tuple(out) if any(a is not None for a in out) else None

    @property
    def curved(self):
        """True when some segment is an arc."""
        return self.arcs is not None

    def pieces(self):
        """Per segment (a, b, arc): its end points and its :class:`sphbc.geometry.arcs.Arc`,
        or None where it is straight."""
        arcs = self.arcs or (None,) * len(self.segments)
        return [(a, b, None if arc is None else Arc.from_points(a, b, arc[:2], arc[2]))
                for (a, b), arc in zip(self.segments, arcs)]

    @property
    def moving(self):
        """True when some segment has a surface velocity."""
        return bool(np.any(self.velocity != 0.0))

    def placed(self, pose):
        """This wall at a :class:`sphbc.geometry.motion.Pose`: its points moved, its surface
        velocities turned with it (the same motion, so it can be placed again)."""
        x, y = pose.place(self.points[:, 0], self.points[:, 1])
        vx, vy = pose.rotate(self.velocity[:, 0], self.velocity[:, 1])
        arcs = None
        if self.arcs is not None:  # a rigid motion carries the centres; turning keeps ccw
            arcs = tuple(None if a is None else (*(float(v) for v in pose.place(a[0], a[1])),
                                                 a[2]) for a in self.arcs)
        return Wall(np.stack([x, y], 1), self.closed, self.name, np.stack([vx, vy], 1),
                    self.motion, arcs)

    @property
    def segments(self):
        """List of (start, end) point pairs."""
        pts = self.points
        pairs = [(pts[k], pts[k + 1]) for k in range(len(pts) - 1)]
        if self.closed:
            pairs.append((pts[-1], pts[0]))
        return pairs

    def vertices(self):
        """Interior vertices as (point, kind, n_in, n_out): kind CONCAVE/STRAIGHT/CONVEX and
        the normals of the segments arriving at and leaving the vertex."""
        segs = self.pieces()
        out = []
        pairs = list(zip(segs[:-1], segs[1:]))
        if self.closed:
            pairs.append((segs[-1], segs[0]))
        for (a0, a1, arc_in), (b0, b1, arc_out) in pairs:
            t_in, n_in = _end_frame(a0, a1, arc_in, at_end=True)
            t_out, n_out = _end_frame(b0, b1, arc_out, at_end=False)
            cross = t_in[0] * t_out[1] - t_in[1] * t_out[0]
            kind = CONCAVE if cross > 1e-12 else CONVEX if cross < -1e-12 else STRAIGHT
            out.append((a1.copy(), kind, n_in, n_out))
        return out


def wall_spec(wall):
    """The wall's shape as a run file lists it (its ``walls`` attribute): points, closed,
    name, and its arcs when it has any."""
    spec = {"points": wall.points.tolist(), "closed": wall.closed, "name": wall.name}
    if wall.curved:
        spec["arcs"] = [None if a is None else list(a) for a in wall.arcs]
    return spec


def wall_from_spec(spec):
    """The Wall of a :func:`wall_spec` (its shape: no velocity, no motion)."""
    arcs = spec.get("arcs")
    return Wall(np.asarray(spec["points"], float), closed=spec["closed"], name=spec["name"],
                arcs=None if arcs is None else tuple(None if a is None else tuple(a)
                                                     for a in arcs))


def _end_frame(a, b, arc, at_end):
    """Unit tangent and normal of the piece a -> b at its end (``at_end``) or start: the
    chord's for a straight piece, the arc's own there for an arc."""
    if arc is None:
        return frame(a, b)[:2]
    s = arc.length if at_end else 0.0
    return np.array(arc.tangent(s), float), np.array(arc.normal(s), float)


def frame(a, b):
    """Unit tangent, unit normal (into the fluid) and length of segment a -> b."""
    d = np.asarray(b, float) - np.asarray(a, float)
    length = float(np.hypot(*d))
    t = d / length
    return t, np.array([-t[1], t[0]]), length


def tank(length, height):
    """Rectangular tank with an open top; inner bottom-left corner at the origin."""
    return Wall([(0.0, height), (0.0, 0.0), (length, 0.0), (length, height)], name="tank")


def box(length, height, lid_velocity=0.0, name="box"):
    """Closed box with the fluid inside, inner bottom-left corner at the origin, outline
    counter-clockwise from it (floor, right side, lid, left side); the lid slides at
    ``lid_velocity`` [m/s] along +x."""
    velocity = np.zeros((4, 2))
    velocity[2, 0] = lid_velocity
    return Wall([(0.0, 0.0), (length, 0.0), (length, height), (0.0, height)], closed=True,
                name=name, velocity=velocity)


def channel(length, width, top_velocity=0.0):
    """Two plates spanning x in [0, length]: the floor y = 0 and the top y = ``width``,
    which slides at ``top_velocity`` [m/s] along +x (a periodic channel's walls)."""
    return [Wall([(0.0, 0.0), (length, 0.0)], name="bottom plate"),
            Wall([(length, width), (0.0, width)], name="top plate",
                 velocity=(top_velocity, 0.0))]


def rectangle(x0, y0, x1, y1, name="obstacle"):
    """Rectangular obstacle (solid inside), outline clockwise so normals point out."""
    return Wall([(x0, y0), (x0, y1), (x1, y1), (x1, y0)], closed=True, name=name)


def _circle(cx, cy, radius, ccw, name):
    """A full circle as a closed wall of four quarter arcs from angle 0."""
    if not (np.isfinite(radius) and radius > 0.0):
        raise ValueError(f"{name}: radius = {radius!r}: must be a finite number > 0")
    angles = (0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi)
    pts = [(cx + radius * np.cos(a), cy + radius * np.sin(a)) for a in angles]
    if not ccw:
        pts = pts[:1] + pts[:0:-1]
    return Wall(pts, closed=True, name=name, arcs=((cx, cy, ccw),) * 4)


def cylinder(cx, cy, radius, name="cylinder"):
    """A solid circular cylinder (fluid outside), walked clockwise from angle 0."""
    return _circle(float(cx), float(cy), float(radius), False, name)


def round_tank(cx, cy, radius, name="round tank"):
    """A circular container (fluid inside), walked counter-clockwise from angle 0."""
    return _circle(float(cx), float(cy), float(radius), True, name)


def sample_walls(walls, spacing):
    """Points (x, y) along every wall at a spacing close to ``spacing``: each segment of
    length L (an arc: of arc length L) gets round(L / spacing) equal intervals, both ends
    included, vertices once."""
    xs, ys = [], []
    for wall in walls:
        for a, b, arc in wall.pieces():
            if arc is not None:  # equal steps of arc length
                px, py = arc.point(arc.stations(spacing))
                xs.append(np.atleast_1d(px))
                ys.append(np.atleast_1d(py))
                continue
            t, _, length = frame(a, b)
            s = np.linspace(0.0, length, max(1, int(round(length / spacing))) + 1)
            xs.append(a[0] + s * t[0])
            ys.append(a[1] + s * t[1])
    x, y = np.concatenate(xs), np.concatenate(ys)
    keep = unique_points(x, y, 1e-6 * spacing)
    return np.ascontiguousarray(x[keep]), np.ascontiguousarray(y[keep])


def segment_stations(wall, spacing):
    """Per segment of ``wall``: (a, t, n, length, s) with stations s along it spaced exactly
    ``spacing``, counted from the segment's end that is a vertex (its start if both are, an
    open end only if neither is), the far end appended when it is not on the grid.

    Counting from the corners keeps stations on the lattice of a fluid that starts
    spacing/2 from the walls (a tank of any size), which stretched spacings do not.
    """
    segs = wall.segments
    out = []
    for k, (a, b) in enumerate(segs):
        t, n, length = frame(a, b)
        start_is_vertex = wall.closed or k > 0
        end_is_vertex = wall.closed or k < len(segs) - 1
        grid = np.arange(0.0, length + 1e-9 * spacing, spacing)
        if abs(grid[-1] - length) > 1e-6 * spacing:
            grid = np.append(grid, length)
        s = grid if (start_is_vertex or not end_is_vertex) else (length - grid)[::-1]
        out.append((a, t, n, length, np.ascontiguousarray(s)))
    return out


def unique_points(x, y, tol):
    """Indices of the points of (x, y) with duplicates (closer than ``tol``) removed."""
    keys = np.round(np.stack([x, y], 1) / tol).astype(np.int64)
    _, first = np.unique(keys, axis=0, return_index=True)
    return np.sort(first)


def piece_foot(x, y, a, b, arc):
    """(foot x, foot y, distance) of the points (x, y) on one wall piece (a, b, arc)
    (:meth:`Wall.pieces`): the nearest point of the segment, or of the arc (exactly)."""
    if arc is not None:
        s, _, d = arc.nearest(x, y)
        fx, fy = arc.point(s)
        return fx, fy, d
    t, _, length = frame(a, b)
    s = np.clip((x - a[0]) * t[0] + (y - a[1]) * t[1], 0.0, length)
    fx, fy = a[0] + s * t[0], a[1] + s * t[1]
    return fx, fy, np.hypot(x - fx, y - fy)


def distance_to_walls(x, y, walls):
    """Distance [m] from each point to the nearest wall segment (an arc: exactly)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    best = np.full(x.shape, np.inf)
    for wall in walls:
        for a, b, arc in wall.pieces():
            best = np.minimum(best, piece_foot(x, y, a, b, arc)[2].reshape(x.shape))
    return best


def nearest_segments(x, y, walls):
    """For each point, the wall segment nearest to it: (inward unit normals (n, 2), signed
    distance along that normal from the segment's line: < 0 on the solid side).  On an arc,
    the normal at the nearest point and the signed distance to the circle there."""
    x = np.atleast_1d(np.asarray(x, float))
    y = np.atleast_1d(np.asarray(y, float))
    best = np.full(x.shape, np.inf)
    normals = np.zeros((x.size, 2))
    side = np.zeros(x.shape)
    for wall in walls:
        for a, b, arc in wall.pieces():
            if arc is not None:
                s, signed, d = arc.nearest(x, y)
                n = np.stack(arc.normal(s), 1)  # the normal at each point's nearest point
            else:
                t, n, length = frame(a, b)
                s = np.clip((x - a[0]) * t[0] + (y - a[1]) * t[1], 0.0, length)
                d = np.hypot(x - (a[0] + s * t[0]), y - (a[1] + s * t[1]))
                signed = (x - a[0]) * n[0] + (y - a[1]) * n[1]
            closer = d < best - 1e-12
            best = np.where(closer, d, best)
            normals[closer] = n[closer] if n.ndim == 2 else n
            side = np.where(closer, signed, side)
    return normals, side


def nearest_normals(x, y, walls):
    """Inward unit normal of the wall segment nearest to each point, shape (n, 2)."""
    return nearest_segments(x, y, walls)[0]


def tank_with_floor_obstacles(length, height, outlines):
    """The open tank with obstacles standing on its floor spliced into its polyline.

    Each outline is an open polyline from a floor point (x_a, 0) to another (x_b, 0),
    x_a < x_b, strictly inside the floor; the tank's wall then runs along the floor,
    over each obstacle (left to right) and on, so the vertices where an obstacle meets
    the floor are concave corners and its edges convex ones, as seen from the fluid.
    """
    points = [(0.0, height), (0.0, 0.0)]
    for outline in sorted(outlines, key=lambda o: o[0][0]):
        points.extend((float(px), float(py)) for px, py in outline)
    points += [(length, 0.0), (length, height)]
    name = "tank" if not outlines else "tank with obstacle" + ("s" if len(outlines) > 1 else "")
    return Wall(points, name=name)


def inside_polygon(x, y, polygon):
    """Boolean array (shape of x): points strictly inside the closed ``polygon`` (k, 2)
    by the even-odd rule."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    poly = np.asarray(polygon, float)
    inside = np.zeros(x.shape, bool)
    for (ax, ay), (bx, by) in zip(poly, np.roll(poly, -1, axis=0)):
        if ay == by:
            continue
        crosses = (ay > y) != (by > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
        inside ^= crosses & (x < x_cross)
    return inside


def inside_obstacles(x, y, outlines, margin=0.0):
    """Points inside any obstacle outline or closer than ``margin`` to one."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    out = np.zeros(x.shape, bool)
    for poly in outlines:
        out |= inside_polygon(x, y, poly)
        if margin > 0.0:
            wall = Wall(poly, closed=True)
            out |= distance_to_walls(x, y, [wall]) < margin
    return out


def self_crossing(points, closed):
    """The first pair (i, j) of segments of the polyline ``points`` that cross or touch
    other than at a shared vertex (None when it is simple): a wall must not cut through
    itself.  O(n^2) over the segments."""
    pts = np.asarray(points, float)
    segs = [(pts[k], pts[k + 1]) for k in range(len(pts) - 1)]
    if closed:
        segs.append((pts[-1], pts[0]))
    n = len(segs)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    for i in range(n):
        for j in range(i + 1, n):
            adjacent = j == i + 1 or (closed and i == 0 and j == n - 1)
            (a, b), (c, d) = segs[i], segs[j]
            d1, d2 = cross(c, d, a), cross(c, d, b)
            d3, d4 = cross(a, b, c), cross(a, b, d)
            if adjacent:  # they share a vertex: only a fold back onto each other counts
                shared = b if (j == i + 1) else a
                other_i = a if (j == i + 1) else b
                other_j = d if (j == i + 1) else c
                u, v = other_i - shared, other_j - shared
                if abs(u[0] * v[1] - u[1] * v[0]) <= 1e-12 * (u @ u + v @ v) and u @ v > 0:
                    return i, j
                continue
            if ((d1 > 0) != (d2 > 0) or d1 == 0 or d2 == 0) and \
                    ((d3 > 0) != (d4 > 0) or d3 == 0 or d4 == 0):
                if _on_or_between(a, b, c, d, d1, d2, d3, d4):
                    return i, j
    return None


def _on_or_between(a, b, c, d, d1, d2, d3, d4):
    """Whether segments ab and cd meet, given the four orientation values (collinear
    pieces meet only where their extents overlap)."""
    if d1 == d2 == d3 == d4 == 0:  # collinear: overlap of their projections
        t = b - a
        s = sorted([0.0, float(t @ t)])
        u, v = float((c - a) @ t), float((d - a) @ t)
        return max(min(u, v), s[0]) <= min(max(u, v), s[1])
    return True
