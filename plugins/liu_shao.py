"""``liu-shao`` -- repulsive (type 1) and ghost (type 2) virtual particles, Liu & Shao (seed paper).

M. B. Liu, J. R. Shao, "A new solid boundary treatment algorithm for smoothed particle
hydrodynamics" (CITATION.cff).  Theory and defaults: docs/schemes/liu-shao.md, docs/physics.md.

* **Type 1, repulsive particles** on the wall lines, spacing Delta_d = dx, counted from the
  corners (:func:`sphbc.geometry.segment_stations`; periodic runs: :func:`wall_stations`).
  Per unit mass, on a fluid particle at normal distance y > 0, tangential distance x (seed eq. 1):

      F = (coef c0^2 / y) chi f(q) r_ij / |r_ij|,   q = y / (0.75 h),
      chi = 1 - |x| / Delta_d for |x| < Delta_d (else 0),
      f(q) = 2/3 (0 < q <= 2/3), 2q - 1.5q^2 (2/3 < q <= 1), 0.5 (2 - q)^2 (1 < q < 2), 0,

  r_ij from the repulsive to the fluid particle, ``coef`` = 0.01 (the seed's), |x| in chi.
* **Type 2, ghost particles** on the same stations at depths (``ghost_offset`` + k) dx behind
  the wall down to 2h, mass rho0 dx^2; a right-angle corner is filled by a square lattice.
* **Values** of both types (the seed's enhancement): rho, p from the fluid by Shepard or MLS
  (``interpolation`` = shepard; MLS guarded by ``mls_min_det``, ``mls_max_gain``); velocity
  from the Shepard average v~ relative to the wall's velocity v_w: free slip
  v~ - 2 ((v~ - v_w) . n) n or no slip 2 v_w - v~ (corners: the page), in the viscous terms;
  ``slip`` = case: the case's condition, else free slip (this project's default).

Choices the seed leaves open, with the defaults (this project's, unless marked the seed's):
``direction`` = radial (the seed's r_ij / |r_ij|) or normal; ``edge_repulsion`` = face (a
station at a convex edge pushes only fluid beside its own face) or both-sides (the seed's chi);
``edge_ghosts`` = nearest-face (the solid behind a convex edge filled once) or both-faces;
``wall_row_weight`` = 0 (type-1 particles repel but carry no mass in the sums) with
``ghost_offset`` = 0.5 (the ghost rows continue the fluid lattice; the seed's single lattice is
1 and 1); ``continuity_velocity`` = wall (v_w in the continuity sum, Adami et al. 2012) or
slip; ``sample_at`` = self (the seed) or mirror and ``hydrostatic`` = false (variants after
Marrone et al. 2011; true: p + rho0 g . (x - x_sample), g = sim.body_acceleration);
``startup_tstar`` = 0 (no start-up ramp of the repulsion; T* > 0: a half-cosine ramp over t*
in [0, T*]) with ``startup_guard`` = wall-distance (only the force up to its value at dx/2
ramped); ``own_pressure`` = load (``probe_p_scheme``: the force the wall exerts on the
fluid per unit length, repulsion plus the ghosts' pair forces) or interpolated (MLS only).

**Arcs** (:mod:`sphbc_plugins.liu_shao_arcs`): eq. 1's y, x from the circle; ghosts on rings.
**Moving walls**: everything is built from the walls at t = 0 (:mod:`sphbc_plugins.liu_shao_layout`)
and carried by their motion; velocities relative to the wall's, ``hydrostatic`` with g - a_w.
**Loads** (``Case.loads``): the virtual set tagged with its walls, plus eq. 1's reaction -m_i F_i.
"""
import numpy as np
from numba import njit, prange

from sphbc.core.loads import reference_points
from sphbc.core.numerics import central_laminar
from sphbc.core.periodic import periods
from sphbc.eos import density_array
from sphbc.errors import ConfigError
from sphbc.interpolation import METHODS, SHEPARD, interpolate
from sphbc.neighbours import CellGrid
from sphbc.params import Param, takes
from sphbc.physics import pair_acceleration
from sphbc.record import fluid_values_at
from sphbc.particles import ParticleSet
from sphbc.registry import hookimpl
from sphbc.wall_particles import hydrostatic_step
from sphbc_plugins.liu_shao_arcs import arc_frame, arc_reach
from sphbc_plugins.liu_shao_layout import (GHOST, REPULSIVE, arc_feet,  # noqa: F401
                                           carrier_columns, imaged_carriers, placed_carriers,
                                           placed_virtual, probe_stations, virtual_layout,
                                           wall_stations, wall_values)


@njit(cache=True)
def f_of_q(q):
    """The seed's radial shape f(q), eq. (1)."""
    if q <= 0.0:
        return 0.0
    if q <= 2.0 / 3.0:
        return 2.0 / 3.0
    if q <= 1.0:
        return 2.0 * q - 1.5 * q * q
    if q < 2.0:
        return 0.5 * (2.0 - q) * (2.0 - q)
    return 0.0


def startup_ramp(t, duration):
    """Start-up factor of the seed repulsion at time t: half-cosine 0.5 (1 - cos(pi t /
    duration)) from 0 at t = 0 to 1 at ``duration``, exactly 1 from then on (and always
    when duration <= 0)."""
    if duration <= 0.0 or t >= duration:
        return 1.0
    return 0.5 * (1.0 - np.cos(np.pi * max(t, 0.0) / duration))


@njit(cache=True, inline="always")
def seed_force(dx, dy, nx, ny, tx, ty, ds, back, fwd, coef_c2, h, along_normal, ramp=1.0,
               kept=0.0, curv=0.0):
    """Seed eq. (1) force per unit mass on a fluid particle at (dx, dy) from a repulsive
    particle with normal (nx, ny), tangent (tx, ty) and spacing ds; (0, 0) out of range.
    The particle's tangential offset must also lie in (-back, fwd) (ds each, or 0 on the
    side of a sharp edge that lies beyond the particle's face).  With ``ramp`` < 1 (the
    start-up) the radial part coef_c2 f(q) / y becomes F - (1 - ramp) min(F, ``kept``):
    ramp F wherever F <= kept (from the initial wall distance on), F's excess over
    ``kept`` unramped closer to the wall.  On an arc (curvature ``curv`` != 0) y, x and
    the normal are the circle's (:func:`sphbc_plugins.liu_shao_arcs.arc_frame`)."""
    if curv == 0.0:
        yn = dx * nx + dy * ny
        if yn <= 0.0:
            return 0.0, 0.0
        along = dx * tx + dy * ty
    else:
        yn, along, nx, ny = arc_frame(dx, dy, nx, ny, tx, ty, curv)
        if yn <= 0.0:
            return 0.0, 0.0
    xt = abs(along)
    if xt >= ds or along <= -back or along >= fwd:
        return 0.0, 0.0
    fq = f_of_q(yn / (0.75 * h))
    if fq == 0.0:
        return 0.0, 0.0
    if ramp < 1.0:
        base = coef_c2 / yn * fq
        mag = (base - (1.0 - ramp) * min(base, kept)) * (1.0 - xt / ds)
    else:
        mag = coef_c2 / yn * (1.0 - xt / ds) * fq
    if along_normal:
        return mag * nx, mag * ny
    r = np.sqrt(dx * dx + dy * dy)
    return mag * dx / r, mag * dy / r


@njit(cache=True, parallel=True)
def repulsion(x, y, start, index, rx_, ry_, nx, ny, tx, ty, ds, back, fwd, curv, coef_c2, h,
              along_normal, ramp, kept, ax, ay):
    """Add the seed's eq. (1) force of the repulsive particles within range, along
    r_ij / |r_ij| (the seed) or, with ``along_normal``, along the wall normal; ``ramp``,
    ``kept``: the start-up (:func:`seed_force`)."""
    for i in prange(x.shape[0]):
        for k in range(start[i], start[i + 1]):
            j = index[k]
            fx, fy = seed_force(x[i] - rx_[j], y[i] - ry_[j], nx[j], ny[j], tx[j], ty[j],
                                ds[j], back[j], fwd[j], coef_c2, h, along_normal, ramp, kept,
                                curv[j])
            ax[i] += fx
            ay[i] += fy


@njit(cache=True)
def repulsion_loads(x, y, m, start, index, rx_, ry_, nx, ny, tx, ty, ds, back, fwd, curv, body,
                    cx, cy, coef_c2, h, along_normal, ramp, kept, out):
    """Add to ``out[b]`` = (fx, fy, mz) the reaction -m_i F_ij of each pair of
    :func:`repulsion` (fluid i, carrier j of wall b = ``body[j]``) and its moment about
    (cx[b], cy[b]), the force applied at the carrier; one thread, in list order."""
    for i in range(x.shape[0]):
        for k in range(start[i], start[i + 1]):
            j = index[k]
            fx, fy = seed_force(x[i] - rx_[j], y[i] - ry_[j], nx[j], ny[j], tx[j], ty[j],
                                ds[j], back[j], fwd[j], coef_c2, h, along_normal, ramp, kept,
                                curv[j])
            b = body[j]
            gx, gy = -m[i] * fx, -m[i] * fy
            out[b, 0] += gx
            out[b, 1] += gy
            out[b, 2] += (rx_[j] - cx[b]) * gy - (ry_[j] - cy[b]) * gx


@njit(cache=True)
def _fluid_near(px, py, fgrid):
    """Fluid indices in the 3 x 3 cells around (px, py) of the fluid's cell grid."""
    x0, y0, cell, ncx, ncy, cstart, order = fgrid
    cx = int(np.floor((px - x0) / cell))
    cy = int(np.floor((py - y0) / cell))
    out = []
    for jy in range(max(cy - 1, 0), min(cy + 2, ncy)):
        for jx in range(max(cx - 1, 0), min(cx + 2, ncx)):
            c = jy * ncx + jx
            for s in range(cstart[c], cstart[c + 1]):
                out.append(order[s])
    return out


@njit(cache=True)
def station_loads(stations, members, shares, member_start, cx, cy, cnx, cny, ctx, cty, cds,
                  cback, cfwd, ccurv, vx, vy, vu, vv, vrho, vp, vm, fx, fy, fu, fv, frho, fp, fm,
                  fgrid, h, kernel_id, c0, alpha, nu, coef_c2, along_normal, wall_pushes_only,
                  ramp=1.0, kept=0.0, central=False):
    """Normal force per unit depth [N/m] that each station in ``stations`` exerts on the
    fluid: its seed repulsion (with the start-up ``ramp``, ``kept`` of :func:`seed_force`)
    plus the momentum-equation pair forces (pressure and viscosity) of its virtual
    particles ``members[member_start[k]:member_start[k + 1]]`` (each times its ``shares``:
    1 but behind an arc, :mod:`sphbc_plugins.liu_shao_arcs`), all projected on the
    station's normal."""
    out = np.zeros(stations.size)
    r2max = 4.0 * h * h
    for k in range(stations.size):
        s = stations[k]
        load = 0.0
        for i in _fluid_near(cx[s], cy[s], fgrid):
            ax, ay = seed_force(fx[i] - cx[s], fy[i] - cy[s], cnx[s], cny[s], ctx[s], cty[s],
                                cds[s], cback[s], cfwd[s], coef_c2, h, along_normal, ramp,
                                kept, ccurv[s])
            load += fm[i] * (ax * cnx[s] + ay * cny[s])
        for q in range(member_start[k], member_start[k + 1]):
            j = members[q]
            for i in _fluid_near(vx[j], vy[j], fgrid):
                rx = fx[i] - vx[j]
                ry = fy[i] - vy[j]
                r2 = rx * rx + ry * ry
                if r2 <= 0.0 or r2 >= r2max:
                    continue
                pi_rho2 = fp[i] / (frho[i] * frho[i])
                if wall_pushes_only:
                    pi_rho2 = max(pi_rho2, 0.0)
                ax, ay, _, _ = pair_acceleration(rx, ry, r2, fu[i] - vu[j], fv[i] - vv[j],
                                                 pi_rho2, frho[i], vrho[j],
                                                 vp[j] / (vrho[j] * vrho[j]), vm[j], h,
                                                 kernel_id, c0, alpha, nu, central)
                load += shares[q] * fm[i] * (ax * cnx[s] + ay * cny[s])
        out[k] = load
    return out


PARAMS = {
    "coef": Param(0.01, "repulsion coefficient of seed eq. (1): F = coef c0^2 / y ...",
                  low=0.0),
    "direction": Param("radial", "force direction: radial r_ij/|r_ij| (seed eq. 1) or normal "
                       "(the wall normal: same magnitude, no tangential part)",
                       choices=("radial", "normal")),
    "interpolation": Param("shepard", "how virtual particles take rho and p from the fluid (velocity: always Shepard)",
                           choices=("shepard", "mls")),
    "slip": Param("case", "virtual particle velocity in the viscous terms, relative to the "
                  "wall's surface velocity v_w: free-slip (normal part of the fluid's velocity "
                  "reversed) or no-slip (2 v_w - v~); case: the case's condition, else "
                  "free-slip", choices=("case", "no-slip", "free-slip")),
    "continuity_velocity": Param("wall", "virtual particle velocity in the continuity sum: wall "
                                 "(the wall's own, v_w: 0 for a still wall; Adami et al. 2012) "
                                 "or slip (as in the viscous terms)", choices=("wall", "slip")),
    "ghost_offset": Param(0.5, "depth of the first ghost row behind the wall / dx (0.5: the "
                          "rows continue the fluid lattice)",
                          low=0.0, open_low=True, high=2.0),
    "mls_min_det": Param(1e-4, "MLS falls back to Shepard below this determinant of the "
                         "neighbours' position covariance (units of h^4)", low=0.0, high=1.0),
    "sample_at": Param("self", "where virtual values are interpolated: self (the seed: at the "
                       "virtual particle) or mirror (at its image inside the fluid, Marrone et al. "
                       "2011 fixed ghosts)", choices=("self", "mirror")),
    "hydrostatic": Param(False, "add rho0 g . (x_virtual - x_sample) to the interpolated "
                         "pressure, g the body acceleration (rho0 g (y_sample - y_virtual) "
                         "under gravity; density from the EOS), i.e. extend the hydrostatic "
                         "gradient into the wall"),
    "edge_ghosts": Param("nearest-face", "ghosts behind a sharp (convex) edge: nearest-face "
                         "(each solid point filled once, by the nearer face's rows) or "
                         "both-faces (both faces' rows, double mass behind the edge)",
                         choices=("nearest-face", "both-faces")),
    "edge_repulsion": Param("face", "repulsive particle at a sharp (convex) edge: face (pushes "
                            "only fluid beside its own face) or both-sides (the seed's chi on "
                            "both sides, also beyond the edge)", choices=("face", "both-sides")),
    "wall_row_weight": Param(0.0, "mass of a type-1 particle on a straight wall / (rho0 dx^2) in the "
                             "fluid sums: 0 = repulsion and wall values only (default, with "
                             "ghost_offset 0.5), 0.5 = trapezoid rule, 1 = a full cell (the seed's "
                             "single lattice, with ghost_offset 1)", low=0.0, high=1.0),
    "own_pressure": Param("load", "the scheme's own wall pressure (probe_p_scheme): load (the "
                          "force the wall exerts on the fluid -- repulsion plus its virtual "
                          "particles' pair forces -- per unit length) or interpolated (MLS "
                          "value at the probe; only with interpolation = mls)",
                          choices=("load", "interpolated")),
    "startup_tstar": Param(0.0, "start-up: the seed repulsion (force and wall load) is "
                           "ramped from 0 to full (half cosine) over t* = t sqrt(g/H) in "
                           "[0, startup_tstar]; 0 = off (default, see the docstring)",
                           low=0.0),
    "startup_guard": Param("wall-distance", "during the start-up: wall-distance (only the "
                           "force up to its value at the initial wall distance dx/2 is "
                           "ramped, its excess closer to the wall is kept) or none (all of "
                           "it ramped)", choices=("wall-distance", "none")),
    "mls_max_gain": Param(2.0, "MLS falls back to Shepard where the sum of |MLS weights| "
                          "exceeds this (noise amplification)", low=1.0),
}


PAPER_SLIP = "free-slip"  # this project's default where the case sets none (docstring)


@takes(PARAMS)
class LiuShao:
    """Liu & Shao two-type virtual particles (one instance per run)."""

    def __init__(self, *, coef, direction, interpolation, slip, continuity_velocity,
                 ghost_offset, mls_min_det, mls_max_gain, sample_at, hydrostatic, wall_row_weight,
                 own_pressure, edge_ghosts, edge_repulsion, startup_tstar, startup_guard):
        self.coef = coef
        self.direction = direction
        self.method = METHODS[interpolation]
        self.interpolation = interpolation
        self.slip = slip
        self.continuity_velocity = continuity_velocity
        self.ghost_offset = ghost_offset
        self.mls_min_det = mls_min_det
        self.mls_max_gain = mls_max_gain
        self.sample_at = sample_at
        self.hydrostatic = hydrostatic
        self.wall_row_weight = wall_row_weight
        self.own_pressure = own_pressure
        self.edge_ghosts = edge_ghosts
        self.edge_repulsion = edge_repulsion
        self.startup_tstar = startup_tstar
        self.startup_guard = startup_guard
        self._probe_stations = {}

    # ---------------------------------------------------------------- setup
    @hookimpl
    def sphbc_boundary_setup(self, sim):
        # the condition applied: own parameter, else the case's, else free slip
        self.free_slip = sim.wall_slip(self.slip, PAPER_SLIP) == "free-slip"
        if sim.wall_motion is not None and periods(sim.periodic):
            raise ConfigError("scheme liu-shao: moving walls in a periodic case are not supported")
        dx = sim.dx
        # the stations of every wall (sim.walls at t = 0), one at a period's far end left
        # to the images; the carriers and the virtual set on them (sphbc_plugins.liu_shao_layout)
        stations = wall_stations(sim, dx)
        self.carriers = carrier_columns(stations, dx, self.edge_repulsion)
        # start-up: its duration [s] and the radial force at the fluid's initial wall
        # distance dx/2, above which the force stays unramped (``startup_guard``)
        self.startup_time = self.startup_tstar * sim.t_ref
        y0 = 0.5 * dx
        self.startup_kept = (self.coef * sim.c0 ** 2 * f_of_q(y0 / (0.75 * sim.h)) / y0
                             if self.startup_guard == "wall-distance" else np.inf)
        reach = max(np.sqrt((1.5 * sim.h) ** 2 + dx ** 2), arc_reach(self.carriers, 1.5 * sim.h))
        self.carrier_reach = reach
        # a periodic run: the carriers' images across the period; carrier_source: the
        # station each of them is
        c = self.carriers
        self.carriers_all, self.carrier_source = imaged_carriers(c, sim, reach)

        # virtual particles: type 1 (row on the wall) and type 2 rows behind it, at t = 0
        v, self.members, self.member_bounds, self.member_share = virtual_layout(
            sim, stations, c, self.ghost_offset, self.wall_row_weight, self.edge_ghosts)
        self.vx = np.ascontiguousarray(v["x"])
        self.vy = np.ascontiguousarray(v["y"])
        self.vnx, self.vny = v["nx"], v["ny"]
        self.vkind = v["kind"]
        self.vcorner = v["corner"]
        self.vbody = v["body"]  # the wall each one moves with
        self.wall_u = np.ascontiguousarray(v["wu"])  # v_w (surface) at each virtual particle
        self.wall_v = np.ascontiguousarray(v["wv"])
        self.rigid_zero = np.zeros(self.vx.size)  # the rigid velocity of still walls
        self.arc_feet = arc_feet(v)  # where an arc's particles take a turning wall's speed
        if self.sample_at == "mirror":
            self.qx = np.ascontiguousarray(v["mx"])
            self.qy = np.ascontiguousarray(v["my"])
        else:
            self.qx, self.qy = self.vx, self.vy
        # hydrostatic pressure difference between the sample point and the particle,
        # rho0 g . (x_virtual - x_sample) with g = sim.body_acceleration (moving walls:
        # g - a_w, placed at each update)
        self.dp_hydro = (hydrostatic_step(sim, self.vx, self.vy, self.qx, self.qy)
                         if self.hydrostatic else 0.0)
        self.vmass = np.ascontiguousarray(v["weight"] * sim.rho0 * dx * dx)
        self.virtual = ParticleSet(self.vx, self.vy, np.zeros_like(self.vx),
                                   np.zeros_like(self.vx), np.full_like(self.vx, sim.rho0),
                                   np.zeros_like(self.vx), self.vmass, kind=self.vkind)
        if sim.case.loads:  # each one's wall: the loads of its pairs (sphbc.core.loads)
            self.virtual.body = self.vbody

    # --------------------------------------------------------------- update
    @hookimpl
    def sphbc_boundary_update(self, sim):
        self._fill_virtual(sim, sim.fluid_grid)

    def _fill_virtual(self, sim, fluid_grid):
        """Place every virtual particle at the present walls (``sim.wall_motion``) and
        interpolate its rho, p and velocity from the fluid (the set ``fluid_grid``'s indices
        index: a periodic run's images too)."""
        x, y, nx, ny, qx, qy, wall_u, wall_v, ru, rv, accel = placed_virtual(self, sim)
        dp_hydro = self.dp_hydro
        if self.hydrostatic and accel is not None:  # rho0 (g - a_w) . (x - x_sample)
            dp_hydro = hydrostatic_step(sim, x, y, qx, qy, accel)
        f = fluid_grid.fluid
        nb = fluid_grid.query(qx, qy)
        fields = [f.rho, f.p, f.u, f.v] if self.method == SHEPARD else [f.rho, f.p]
        vals, wsum, _ = interpolate(qx, qy, nb, f, fields, sim.h, sim.kernel_id,
                                    self.method, min_det=self.mls_min_det,
                                    max_gain=self.mls_max_gain)
        rho, p = vals[0], vals[1]
        if self.method == SHEPARD:
            u, v = vals[2], vals[3]
        else:  # velocities always by Shepard (docs/schemes/liu-shao.md)
            u, v = interpolate(qx, qy, nb, f, [f.u, f.v], sim.h, sim.kernel_id, SHEPARD)[0]
        if accel is not None:  # no fluid in reach: at rest with the moving wall
            dry = wsum <= 0.0
            u, v = np.where(dry, ru, u), np.where(dry, rv, v)
        if self.hydrostatic:
            p = p + np.where(wsum > 0.0, dp_hydro, 0.0)
            rho = density_array(p, sim.rho0, sim.c0, sim.gamma)
        vs = self.virtual
        if sim.wall_motion is not None:
            vs.x, vs.y = x, y
        vs.rho, vs.p = np.ascontiguousarray(rho), np.ascontiguousarray(p)
        vs.u, vs.v = np.empty_like(u), np.empty_like(v)
        wall_values(vs.rho, wsum, sim.rho0, u, v, nx, ny, self.vcorner,
                    self.free_slip, vs.u, vs.v, wall_u, wall_v, ru, rv)
        if self.continuity_velocity == "wall":  # the wall's own velocity
            vs.uc, vs.vc = wall_u, wall_v
        else:
            vs.uc, vs.vc = vs.u, vs.v

    @hookimpl
    def sphbc_boundary_sources(self, sim):
        return self.virtual

    @hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        f = sim.fluid
        c = placed_carriers(self.carriers_all, sim)  # at the stage time
        # the fluid near the carriers, from a candidate list the run keeps within its
        # Verlet skin (the same neighbours as a fresh search): the real fluid particles
        # are the queries, the forces act on them; in a periodic run the carriers' images
        # are sources too, so a station pushes fluid across the period's end
        nb = sim.kept_query("liu-shao:carriers", self.carrier_reach).query(c["x"], c["y"],
                                                                             f.x, f.y)
        ramp = self.ramp(sim.stage_time)
        repulsion(f.x, f.y, nb.start, nb.index, c["x"], c["y"], c["nx"], c["ny"], c["tx"],
                  c["ty"], c["ds"], c["back"], c["fwd"], c["curv"], self.coef * sim.c0 ** 2, sim.h,
                  self.direction == "normal", ramp, self.startup_kept, ax, ay)
        if sim.case.loads:  # this evaluation's carriers and pairs, for the loads
            self.evaluated = (c, nb, ramp)

    @hookimpl
    def sphbc_boundary_loads(self, sim):
        """{wall: (fx, fy, mz)}: the reaction on each wall of its stations' seed repulsion
        (eq. 1) of :meth:`sphbc_boundary_forces`, - sum_i m_i F_i, and its moment about the
        wall's reference point (:func:`sphbc.core.loads.reference_points`), each pair's force
        at its carrier; from the carriers, pairs and state of the evaluation just made.  The
        pair forces of the virtual set are the core's (each tagged with its wall, ``body``)."""
        c, nb, ramp = self.evaluated
        f, out = sim.fluid, np.zeros((len(sim.walls), 3))
        repulsion_loads(f.x, f.y, f.m, nb.start, nb.index, c["x"], c["y"], c["nx"], c["ny"],
                        c["tx"], c["ty"], c["ds"], c["back"], c["fwd"], c["curv"], c["body"],
                        *reference_points(sim), self.coef * sim.c0 ** 2, sim.h,
                        self.direction == "normal", ramp, self.startup_kept, out)
        return {b: tuple(float(v) for v in out[b]) for b in range(out.shape[0])}

    def ramp(self, t):
        """The start-up factor of the seed repulsion at time t [s] (1 without a start-up)."""
        return startup_ramp(t, self.startup_time)

    @hookimpl
    def sphbc_wall_pressure(self, sim, px, py):
        if self.own_pressure == "interpolated":
            if self.interpolation != "mls":
                return None
            return fluid_values_at(sim, px, py, [sim.fluid.p], self.method,
                                   min_det=self.mls_min_det, max_gain=self.mls_max_gain)[0]
        return self._wall_load(sim, px, py)

    def _stations_at(self, sim, px, py, dx):
        """Per probe (cached unless the walls move): its stations, their hat weights and
        virtual particles (:func:`sphbc_plugins.liu_shao_layout.probe_stations`)."""
        key = (tuple(px), tuple(py))
        if sim.wall_motion is not None:
            self._probe_stations.clear()
        if key not in self._probe_stations:
            # a periodic run's images too: a probe near an end
            self._probe_stations[key] = probe_stations(
                placed_carriers(self.carriers_all, sim), self.carrier_source, self.members,
                self.member_bounds, self.member_share, px, py, dx)
        return self._probe_stations[key]

    def _wall_load(self, sim, px, py):
        """Wall pressure from the force the wall exerts on the fluid (Newton's third law):
        each station's seed repulsion plus the pressure and viscous forces of its virtual
        particles, along its normal, per unit wall length (station spacing dx); hat-weighted
        between the two stations beside the probe.  NaN off the walls."""
        vs, c, n = self.virtual, placed_carriers(self.carriers, sim), sim.numerics
        # a grid of the fluid as it is now, a periodic run's images within the support of
        # an end included (the stations' and their virtual particles' reach)
        f, _ = sim.fluid_images(sim.support)
        grid = CellGrid(f.x, f.y, sim.support)
        grid.fluid = f
        self._fill_virtual(sim, grid)  # values (and places) for the current, post-step, time
        vp = sim.virtual_pressure(vs.p)
        out = np.full(len(px), np.nan)
        for k, (stations, weights, members, shares, member_start) in enumerate(
                self._stations_at(sim, px, py, sim.dx)):
            if stations.size == 0:
                continue
            loads = station_loads(stations, members, shares, member_start, c["x"], c["y"], c["nx"],
                                  c["ny"], c["tx"], c["ty"], c["ds"], c["back"], c["fwd"],
                                  c["curv"], vs.x, vs.y, vs.u, vs.v,
                                  vs.rho, vp, vs.m, f.x, f.y, f.u, f.v, f.rho, f.p, f.m,
                                  grid.arrays, sim.h, sim.kernel_id, sim.c0, n["alpha"],
                                  n["nu"], self.coef * sim.c0 ** 2, self.direction == "normal",
                                  n["negative_pressure"] == "clip-wall", self.ramp(sim.t),
                                  self.startup_kept, central_laminar(n))
            out[k] = float(np.sum(weights * loads / c["ds"][stations]) / np.sum(weights))
        return out


@hookimpl
def sphbc_register_schemes(register):
    register("liu-shao", LiuShao,
             "Liu & Shao repulsive (type 1) + ghost (type 2) particles, values interpolated "
             "from the fluid (seed paper)", PARAMS,
             features=("no-slip", "free-slip", "wall-velocity", "periodic", "moving-walls",
                       "curved-walls"))
