"""``mirror`` -- ghost particles by mirroring the fluid across the walls.

Libersky, Petschek, Carney, Hipp & Allahdadi (1993), J. Comput. Phys. 109:67-75.  Theory and
the reasons for each default: docs/schemes/mirror.md; the core's equations: docs/physics.md.

Before every force evaluation each fluid particle i within 2h of a straight wall segment
(through a, unit normal n into the fluid, the particle's projection inside it) gets an image

    x_g = x_i - 2 ((x_i - a) . n) n,   rho_g = rho_i,  p_g = p_i,  m_g = m_i,

with velocity relative to the wall's velocity v_W at the foot x_f = (x_i + x_g) / 2: free slip
v_g = v_i - 2 ((v_i - v_W) . n) n (Libersky's symmetry condition) or no slip v_g = 2 v_W - v_i.
On a circular arc the same across the tangent at the nearest point, where it lies in the arc's
range: x_g = x_i - 2 d n, d the signed distance to the circle, n its normal there
(:mod:`sphbc_plugins.mirror_arcs`; a smooth joint needs no corner image).
At a tank corner c (concave as seen from the fluid) a particle within 2h of both walls also
gets the point image x_g = 2 c - x_i with v_g = 2 V(c) - v_i (free slip: reflected across both
walls, their v_w drop out) or 2 v_W(c) - v_i (no slip).  v_W = V(x_f) + v_w: V the wall's rigid
velocity (0 when still), v_w the segment's surface velocity (a lid, a belt; at a corner the mean
of its two segments').  ``slip`` = case: the case's condition, else free slip.  Equal pressure
on both sides imposes dp/dn = 0 at the wall.  A sharp (convex) edge has no image: refused.

**Moving walls**: segments and arcs rebuilt from ``sim.walls`` at each stage time (V varying
along a rotating one; the still wall's sums in its frame, tests/test_mirror_moving.py; the
crossing reflection at the step's end).  Loads: each image tagged with its wall.

Choices the paper leaves open, with the defaults:

* ``continuity_velocity`` = image: the images' velocity in every sum (Libersky); wall (v_W;
  Adami et al. 2012) or tangential (midway to the image) in the continuity sum only.
* ``viscosity_factor`` = 20: alpha between a fluid particle and its images is multiplied by
  this (DualSPHysics' ViscoBoundFactor, Dominguez et al. 2022, Comput. Part. Mech. 9:867);
  under free slip it brakes the approach and adds no tangential friction.
* ``reflect_crossing`` = true: after each step a particle found behind a wall (segment or
  arc) is replaced by its image, x <- x - 2 d n, v <- its image velocity; the count is the
  output attribute ``mirror_reflections``.  ``crossing_restitution`` e = 1: it leaves with -e
  times the normal velocity it crossed with (e < 1 an inelastic wall collision, as in
  Kruisbrink et al. 2018, J. Appl. Math. Phys. 6:1860).
* ``arc_slip`` = zero-stress: under free slip an arc's image has u_t r_g / r_i (zero shear
  stress on a curve); tangent keeps u_t, a stress -mu u_theta / r on a sliding layer (docs).
"""
import numpy as np
from numba import njit

from sphbc.core.periodic import wrap
from sphbc.errors import ConfigError
from sphbc.geometry import CONVEX, frame
from sphbc.geometry.motion import Pose
from sphbc.params import Param, takes
from sphbc.particles import ParticleSet
from sphbc.registry import hookimpl
from sphbc_plugins.mirror_arcs import (arc_images, arc_normals, arc_rows, arc_turn,
                                       check_radii, reflect_behind_arcs)

WALL_IMAGE, CORNER_IMAGE = 1, 2
PAPER_SLIP = "free-slip"  # Libersky et al.'s symmetry condition, where the case sets none


@njit(cache=True)
def mirror_images(x, y, u, v, segs, corners, reach, no_slip):
    """The images of :meth:`MirrorGhosts.sphbc_boundary_update` in one pass per wall:
    (x, y, u, v, source index, kind, wall), wall by wall in order, particles in index order
    -- the same values, in the same order, as the numpy version (``_images_numpy``); ``wall``
    is the row of ``segs`` (k) or of ``corners`` (len(segs) + c) the image was made across.
    Columns 7, 8 of ``segs`` and 6, 7 of ``corners`` are the surface velocity v_w there; the
    velocity is reflected relative to it (v_w added back only where it is not 0, so that a
    still wall's images keep their bits).  On moving walls the plugin then reflects the
    velocities again relative to the full wall velocity at each image's foot
    (:meth:`MirrorGhosts._relative_to_moving_wall`)."""
    n, ns, nc = x.shape[0], segs.shape[0], corners.shape[0]
    hit = np.zeros((ns + nc, n), np.bool_)
    dist = np.empty((ns, n))
    count = 0
    for k in range(ns):
        ax, ay, tx, ty = segs[k, 0], segs[k, 1], segs[k, 2], segs[k, 3]
        nx, ny, length = segs[k, 4], segs[k, 5], segs[k, 6]
        for i in range(n):
            d = (x[i] - ax) * nx + (y[i] - ay) * ny
            s = (x[i] - ax) * tx + (y[i] - ay) * ty
            if d >= 0.0 and d < reach and s >= 0.0 and s <= length:
                hit[k, i] = True
                dist[k, i] = d
                count += 1
    for c in range(nc):
        cx, cy, n1x, n1y = corners[c, 0], corners[c, 1], corners[c, 2], corners[c, 3]
        n2x, n2y = corners[c, 4], corners[c, 5]
        for i in range(n):
            d1 = (x[i] - cx) * n1x + (y[i] - cy) * n1y
            d2 = (x[i] - cx) * n2x + (y[i] - cy) * n2y
            if d1 >= 0.0 and d1 < reach and d2 >= 0.0 and d2 < reach:
                hit[ns + c, i] = True
                count += 1
    gx, gy = np.empty(count), np.empty(count)
    gu, gv = np.empty(count), np.empty(count)
    src, kind = np.empty(count, np.int64), np.empty(count, np.int8)
    wall = np.empty(count, np.int64)
    j = 0
    for k in range(ns):
        nx, ny = segs[k, 4], segs[k, 5]
        uw, vw = segs[k, 7], segs[k, 8]
        moving = uw != 0.0 or vw != 0.0
        for i in range(n):
            if not hit[k, i]:
                continue
            d = dist[k, i]
            src[j] = i
            wall[j] = k
            gx[j] = x[i] - 2.0 * d * nx
            gy[j] = y[i] - 2.0 * d * ny
            ru, rv = u[i] - uw, v[i] - vw  # relative to the wall surface
            un = ru * nx + rv * ny
            ut, vt = ru - un * nx, rv - un * ny
            if no_slip:
                ut, vt = -ut, -vt
            gu[j] = ut - un * nx  # the image: restitution 1
            gv[j] = vt - un * ny
            if moving:
                gu[j] += uw
                gv[j] += vw
            kind[j] = WALL_IMAGE
            j += 1
    for c in range(nc):
        cx, cy = corners[c, 0], corners[c, 1]
        cu, cv = corners[c, 6], corners[c, 7]
        for i in range(n):
            if not hit[ns + c, i]:
                continue
            src[j] = i
            wall[j] = ns + c
            gx[j] = 2.0 * cx - x[i]
            gy[j] = 2.0 * cy - y[i]
            if no_slip:  # 2 v_c - v_i, written -(v_i - 2 v_c): -v_i's bits when v_c = 0
                gu[j] = -(u[i] - 2.0 * cu)
                gv[j] = -(v[i] - 2.0 * cv)
            else:  # reflected across both walls: their (tangential) velocities drop out
                gu[j] = -u[i]
                gv[j] = -v[i]
            kind[j] = CORNER_IMAGE
            j += 1
    return gx, gy, gu, gv, src, kind, wall


PARAMS = {
    "slip": Param("case", "image velocity relative to the wall's surface velocity v_w: "
                  "free-slip reverses the normal component (Libersky 1993), no-slip both "
                  "(2 v_w - v_i); case: the case's condition, else free-slip",
                  choices=("case", "no-slip", "free-slip")),
    "continuity_velocity": Param("image", "image velocity in the continuity sum: image "
                                 "(Libersky), wall (the wall's own, v_w: 0 for a still wall; "
                                 "Adami et al. 2012) or tangential (midway between particle "
                                 "and image: the particle's tangential velocity under free "
                                 "slip, v_w under no slip)",
                                 choices=("image", "wall", "tangential")),
    "viscosity_factor": Param(20.0, "multiplies the artificial viscosity alpha between a "
                              "fluid particle and the images (DualSPHysics's "
                              "ViscoBoundFactor)", low=0.0, high=1000.0),
    "reflect_crossing": Param(True, "replace a particle found behind a wall after a step by its "
                              "image (the symmetry condition's own answer to crossing)"),
    "arc_slip": Param("zero-stress", "free slip at an arc: the image turns at the particle's "
                      "angular velocity about the centre (zero-stress: r d(u_theta/r)/dr = 0 "
                      "at the wall) or keeps its tangential velocity, reflected across the "
                      "tangent (tangent: Libersky's straight-wall rule, d u_theta/dr = 0)",
                      choices=("zero-stress", "tangent")),
    "crossing_restitution": Param(1.0, "normal velocity a reflected crossing particle leaves "
                                  "with, as a fraction of the one it arrived with (1: its "
                                  "image's, elastic; 0: it stays at its mirrored position)",
                                  low=0.0, high=1.0),
}


@takes(PARAMS)
class MirrorGhosts:
    """Libersky ghost mirroring (one instance per run)."""

    def __init__(self, *, slip, reflect_crossing, continuity_velocity, crossing_restitution,
                 viscosity_factor, arc_slip):
        self.slip = slip
        self.arc_turn = arc_slip == "zero-stress"
        self.viscosity_factor = viscosity_factor
        self.crossing_restitution = crossing_restitution
        self.continuity_velocity = continuity_velocity
        self.reflect_crossing = reflect_crossing
        self.images = ParticleSet.empty()
        self.reflections = 0

    @hookimpl
    def sphbc_boundary_setup(self, sim):
        # the condition applied: own parameter, else the case's, else Libersky's free slip
        self.no_slip = sim.wall_slip(self.slip, PAPER_SLIP) == "no-slip"
        self._build(sim.walls)
        check_radii(self.arc_list, sim.walls, self._body[self._first_arc:], sim.support)

    def _build(self, walls):
        """The straight segments, corners and arcs of ``walls`` (at setup the walls at t = 0;
        on a moving wall, before each image pass, the walls at the stage time): ``segments``
        (a, t, n, length, v_w), ``corners`` (c, n_in, n_out, v_w), their rows ``_segs`` and
        ``_corners`` for :func:`mirror_images`, the arcs' rows ``_arcs`` (and ``arc_list``)
        for :func:`sphbc_plugins.mirror_arcs.arc_images`, ``_wall_uv`` the surface velocity
        of each row (segments, corners, arcs), ``_body`` the index in ``walls`` of each
        row's wall."""
        self.segments = []
        self.corners = []
        seg_body, corner_body = [], []
        for k, wall in enumerate(walls):
            nseg = len(wall.segments)
            for (a, b, arc), vel in zip(wall.pieces(), wall.velocity):
                if arc is not None:  # mirrored across the arc, not its chord
                    continue
                t, n, length = frame(a, b)
                self.segments.append((a, t, n, length, vel))
                seg_body.append(k)
            for j, (point, kind, n_in, n_out) in enumerate(wall.vertices()):
                if kind == CONVEX:
                    raise ConfigError(
                        f"scheme mirror: wall {wall.name!r} has a sharp (convex) edge at "
                        f"({point[0]:g}, {point[1]:g}); mirroring has no consistent image there "
                        "-- use liu-shao or monaghan")
                if kind != 0:  # vertex j joins segments j and j + 1: their mean v_w
                    vel = 0.5 * (wall.velocity[j] + wall.velocity[(j + 1) % nseg])
                    self.corners.append((point, n_in, n_out, vel))
                    corner_body.append(k)
        self._segs = np.array([[a[0], a[1], t[0], t[1], n[0], n[1], length, w[0], w[1]]
                               for a, t, n, length, w in self.segments],
                              np.float64).reshape(-1, 9)
        self._corners = np.array([[c[0], c[1], n1[0], n1[1], n2[0], n2[1], w[0], w[1]]
                                  for c, n1, n2, w in self.corners], np.float64).reshape(-1, 8)
        self._arcs, self.arc_list, arc_body = arc_rows(walls)
        self._first_arc = len(self.segments) + len(self.corners)
        # the surface velocity of each row of segs, corners, arcs (the images' v_w)
        self._wall_uv = np.concatenate([self._segs[:, 7:9], self._corners[:, 6:8],
                                        np.zeros((self._arcs.shape[0], 2))])
        self._body = np.array(seg_body + corner_body + arc_body, np.int64)

    @hookimpl
    def sphbc_boundary_update(self, sim):
        # the images mirror sim.fluid itself and search no fluid grid; in a periodic run
        # they mirror it put back inside the period (a particle just past an end faces
        # the wall there) and the core adds the image set's own images across it
        f = sim.fluid
        x, y = f.x, f.y
        if any(p is not None for p in sim.periodic):
            x, y = x.copy(), y.copy()
            wrap(x, y, sim.periodic)
        moving = sim.wall_motion
        if moving is not None:  # across the walls where they are at the stage time
            self._build(sim.walls)
        gx, gy, gu, gv, src, kind, wall = mirror_images(x, y, f.u, f.v, self._segs,
                                                        self._corners, sim.support,
                                                        self.no_slip)
        if self._arcs.shape[0]:  # a straight-walled run never comes here
            more = arc_images(x, y, f.u, f.v, self._arcs, sim.support, self.no_slip,
                              self.arc_turn, self._first_arc)
            gx, gy, gu, gv, src, kind, wall = (np.concatenate(p) for p in
                                               zip((gx, gy, gu, gv, src, kind, wall), more))
        wall_uv = None
        if moving is not None and src.size:
            gu, gv, wall_uv = self._relative_to_moving_wall(moving, x[src], y[src], f.u[src],
                                                            f.v[src], gx, gy, kind, wall)
        # the loads (sphbc.core.loads): each image's wall, a corner image's the corner's
        body = self._body[wall] if sim.case.loads else None
        self._set_images(f, gx, gy, gu, gv, src, kind, wall, wall_uv, body)

    def _relative_to_moving_wall(self, moving, xs, ys, us, vs, gx, gy, kind, wall):
        """The images' velocities on moving walls: (gu, gv, (uW, vW)), the particle's
        velocity (us, vs) reflected relative to the wall's full velocity v_W = V(x_f) + v_w
        at the foot point x_f = (x_i + x_g) / 2 (module docstring), V the rigid velocity
        of the image's wall there, v_w its surface velocity; v_W is also the continuity
        velocity of ``continuity_velocity = wall``.  Wall images: free slip
        v - 2 ((v - v_W) . n) n, no slip 2 v_W - v; corner images 2 V(c) - v (free slip)
        or 2 v_W(c) - v (no slip)."""
        fx, fy = 0.5 * (xs + gx), 0.5 * (ys + gy)  # on an arc: its nearest point
        ns = self._segs.shape[0]
        corner = kind == CORNER_IMAGE
        arc = wall >= self._first_arc
        crow = wall[corner] - ns
        fx[corner], fy[corner] = self._corners[crow, 0], self._corners[crow, 1]
        ru, rv = moving.velocity(self._body[wall], fx, fy)  # rigid velocity V(x_f)
        uw, vw = ru + self._wall_uv[wall, 0], rv + self._wall_uv[wall, 1]
        gu, gv = np.empty(us.shape), np.empty(vs.shape)
        seg = ~corner & ~arc
        rows = self._segs[wall[seg]]
        gu[seg], gv[seg] = self._reflected_velocity(us[seg], vs[seg], (rows[:, 4], rows[:, 5]),
                                                    (uw[seg], vw[seg]))
        if arc.any():  # across the tangent at the foot
            rows = self._arcs[wall[arc] - self._first_arc]
            n = arc_normals(rows, xs[arc], ys[arc])
            gu[arc], gv[arc] = self._reflected_velocity(us[arc], vs[arc], n, (uw[arc], vw[arc]),
                                                        turn=arc_turn(rows, xs[arc], ys[arc],
                                                                      self.arc_turn))
        cu, cv = (uw[corner], vw[corner]) if self.no_slip else (ru[corner], rv[corner])
        gu[corner], gv[corner] = 2.0 * cu - us[corner], 2.0 * cv - vs[corner]
        return gu, gv, (uw, vw)

    def _images_numpy(self, sim):
        """The images as numpy computes them wall by wall: the plain version that
        :func:`mirror_images` reproduces (tests/test_mirror.py), for straight walls at rest
        (the arcs' images are checked against the analytic reflection instead,
        tests/test_curved_ghosts.py)."""
        f = sim.fluid
        reach = sim.support
        parts = []
        for a, t, n, length, w in self.segments:
            d = (f.x - a[0]) * n[0] + (f.y - a[1]) * n[1]
            s = (f.x - a[0]) * t[0] + (f.y - a[1]) * t[1]
            sel = np.nonzero((d >= 0.0) & (d < reach) & (s >= 0.0) & (s <= length))[0]
            if not sel.size:
                continue
            dd = d[sel]
            gu, gv = self._reflected_velocity(f.u[sel], f.v[sel], n, w)
            parts.append((f.x[sel] - 2.0 * dd * n[0], f.y[sel] - 2.0 * dd * n[1], gu, gv,
                          sel, WALL_IMAGE))
        for c, n1, n2, w in self.corners:
            d1 = (f.x - c[0]) * n1[0] + (f.y - c[1]) * n1[1]
            d2 = (f.x - c[0]) * n2[0] + (f.y - c[1]) * n2[1]
            sel = np.nonzero((d1 >= 0) & (d1 < reach) & (d2 >= 0) & (d2 < reach))[0]
            if sel.size:
                if self.no_slip:
                    gu, gv = -(f.u[sel] - 2.0 * w[0]), -(f.v[sel] - 2.0 * w[1])
                else:
                    gu, gv = -f.u[sel], -f.v[sel]
                parts.append((2.0 * c[0] - f.x[sel], 2.0 * c[1] - f.y[sel], gu, gv,
                              sel, CORNER_IMAGE))
        if not parts:
            return tuple(np.empty(0) for _ in range(4)) + (np.empty(0, np.int64),
                                                           np.empty(0, np.int8))
        return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]),
                np.concatenate([p[2] for p in parts]), np.concatenate([p[3] for p in parts]),
                np.concatenate([p[4] for p in parts]),
                np.concatenate([np.full(p[4].size, p[5], np.int8) for p in parts]))

    def _set_images(self, f, gx, gy, gu, gv, src, kind, wall, wall_uv=None, body=None):
        """The image set; ``wall_uv`` the wall's velocity at each image on moving walls
        (None: the surface velocity of its row); ``body`` each image's wall (index in
        ``sim.walls``; None: untagged, a run without loads)."""
        if not src.size:
            self.images = ParticleSet.empty()
            return
        self.images = ParticleSet(gx, gy, gu, gv, f.rho[src], f.p[src], f.m[src], id=f.id[src],
                                  kind=kind, alpha_factor=self.viscosity_factor, body=body)
        if self.continuity_velocity == "wall" and wall_uv is not None:  # v_W at the foot
            self.images.uc = np.ascontiguousarray(wall_uv[0])
            self.images.vc = np.ascontiguousarray(wall_uv[1])
        elif self.continuity_velocity == "wall":  # the wall's own velocity v_w
            self.images.uc = np.ascontiguousarray(self._wall_uv[wall, 0])
            self.images.vc = np.ascontiguousarray(self._wall_uv[wall, 1])
        elif self.continuity_velocity == "tangential":
            # midway between particle and image: the particle's tangential part under free
            # slip (the corner images': 0), v_w under no slip
            self.images.uc = 0.5 * (f.u[src] + self.images.u)
            self.images.vc = 0.5 * (f.v[src] + self.images.v)

    @hookimpl
    def sphbc_boundary_sources(self, sim):
        return self.images

    @hookimpl
    def sphbc_boundary_correct(self, sim):
        if not self.reflect_crossing:
            return
        f = sim.fluid
        poses = None
        if sim.wall_motion is not None:  # the walls at the step's end (the fluid's time)
            poses = self._poses_at(sim.wall_motion, sim.t + sim.last_dt)
            self._build([w if p.still else w.placed(p)
                         for w, p in zip(sim.wall_motion.reference, poses)])
        for k, (a, t, n, length, w) in enumerate(self.segments):
            d = (f.x - a[0]) * n[0] + (f.y - a[1]) * n[1]
            s = (f.x - a[0]) * t[0] + (f.y - a[1]) * t[1]
            # behind the segment's line, within one support of the segment (the line is
            # extended by one support at its ends, so a corner crossing meets both walls)
            reach = sim.support
            sel = np.nonzero((d < 0.0) & (d > -reach) & (s >= -reach) & (s <= length + reach))[0]
            if not sel.size:
                continue
            self.reflections += sel.size
            ds = d[sel]
            pose = None if poses is None else poses[self._body[k]]
            if pose is not None and not pose.still:  # v_W = V + v_w at the foot point
                ru, rv = pose.velocity(f.x[sel] - ds * n[0], f.y[sel] - ds * n[1])
                w = (ru + w[0], rv + w[1])
            f.x[sel] -= 2.0 * ds * n[0]
            f.y[sel] -= 2.0 * ds * n[1]
            f.u[sel], f.v[sel] = self._reflected_velocity(f.u[sel], f.v[sel], n, w,
                                                          self.crossing_restitution)
        if self._arcs.shape[0]:
            self.reflections += reflect_behind_arcs(self, f, sim.support, poses,
                                                    self._first_arc)

    @staticmethod
    def _poses_at(moving, t):
        """Each wall's :class:`Pose` at time t, as :meth:`MovingWalls.at` places them, without
        moving ``sim.walls`` (the core places those itself)."""
        return [Pose() if w.motion is None else w.motion.pose(t) for w in moving.reference]

    @hookimpl
    def sphbc_boundary_state(self, sim):
        """The reflection count so far (written to the output; a resumed run goes on)."""
        return {"reflections": self.reflections}

    @hookimpl
    def sphbc_boundary_restore(self, sim, state):
        self.reflections = int(state["reflections"])

    def _reflected_velocity(self, u, v, n, w, restitution=1.0, turn=None):
        """Velocity mirrored across a wall of unit normal n and velocity w (the surface
        velocity v_w; on a moving wall v_W at the foot point; each one pair or one value per
        particle), relative to w: the normal part reversed and scaled by ``restitution`` (1:
        the image's velocity), the tangential part kept (free slip; times ``turn`` where
        given, an arc's zero-stress factor) or reversed (no slip); w added back only where
        it is not 0 (a still wall's bits)."""
        ru, rv = u - w[0], v - w[1]
        un = ru * n[0] + rv * n[1]
        ut, vt = ru - un * n[0], rv - un * n[1]
        if self.no_slip:
            ut, vt = -ut, -vt
        elif turn is not None:
            ut, vt = turn * ut, turn * vt
        gu, gv = ut - restitution * un * n[0], vt - restitution * un * n[1]
        if np.any(w[0] != 0.0) or np.any(w[1] != 0.0):  # n, w: one each or one per particle
            gu, gv = gu + w[0], gv + w[1]
        return gu, gv

    @hookimpl
    def sphbc_output_attrs(self, sim):
        return {"mirror_reflections": int(self.reflections)}


@hookimpl
def sphbc_register_schemes(register):
    register("mirror", MirrorGhosts,
             "Libersky et al. (1993) ghost mirroring across straight walls, circular arcs "
             "and tank corners", PARAMS,
             features=("no-slip", "free-slip", "wall-velocity", "periodic", "moving-walls",
                       "curved-walls"))
