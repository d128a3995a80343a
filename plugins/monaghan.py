"""``monaghan`` -- repulsive wall particles, Monaghan (1994), J. Comput. Phys. 110:399-406.

Theory and defaults: docs/schemes/monaghan.md; the core's equations: docs/physics.md.

Wall particles sit on the walls (segments and circular arcs, by arc length) at spacing
``spacing_over_dx`` * dx and push a fluid particle at r < r0 with the force per unit mass

    f = D [(r0/r)^p1 - (r0/r)^p2] r_ij / r^2,

r_ij from the wall particle to the fluid particle (Monaghan 1994, eq. 4.1).  They do not
enter the density or momentum sums: the fluid near a wall has a truncated kernel and no
pressure from the wall.  Nor is there a tangential force (``wall_alpha`` brakes only the normal
approach): the wall is free-slip, it cannot impose no-slip or a surface velocity (refused
before the run); it declares "free-slip", "moving-walls" and "curved-walls" (radial normals).

Moving walls (``sim.wall_motion``): the wall particles, made from the walls at t = 0 and tagged
with their wall, are carried with it to the stage time (``m.place``; normals ``m.rotate``) and
found by ``sim.kept_query``; the repulsion depends only on positions relative to them, the wall
viscosity on the fluid's velocity relative to the wall's (rigid plus surface), so a tank moving
with its water gives the still tank's sums (tests/test_monaghan_moving.py).  Loads on a wall
(``Case.loads``): the reaction of its particles' forces, -sum m_i a_i (``sphbc_boundary_loads``).

Choices the paper leaves open, with the defaults:

* ``p1`` = 12, ``p2`` = 4 (Monaghan 1994); ``D_over_gH`` = 5 (D = 5 g H, his dam break's
  value); ``r0_over_dx`` = 0.5 (r0 = dx/2, the initial fluid-wall distance, so no particle
  starts inside the range); ``spacing_over_dx`` = 0.25 (dx/4 = r0/2, so no gap opens in the
  repulsion between two wall particles; it must be < r0_over_dx).
* ``wall_alpha`` = 0 (off, as Monaghan 1994): optional wall viscosity, the viscous part of
  Monaghan & Kajtar's (2009, Comput. Phys. Commun. 180:1811) boundary force,
  -sum_b m_b Pi_ab grad_a W_ab over the wall particles in the support, Pi_ab the core's
  artificial viscosity with alpha = ``wall_alpha`` and rho_bar = rho_a; each wall particle has
  m_b = rho0 dx spacing and moves with the fluid particle's tangential velocity,
  v_ab = (v_a . n_b) n_b, so only an approach along the normal is braked (free slip; at a
  corner n_b is the bisector); on a moving wall v_a is relative to the wall's velocity.

Its own wall pressure (``probe_p_scheme``, not in Monaghan 1994): the wall load, the force
(repulsion, and the wall viscosity if on) that the wall particles within dx of the probe
(hat-weighted) exert on the fluid along the wall normal, per unit length -- what a flush
sensor would feel, since this wall carries the fluid by force, not pressure.
"""
import numpy as np
from numba import njit, prange

from sphbc.core.loads import reference_points
from sphbc.errors import ConfigError
from sphbc.geometry import distance_to_walls, frame, nearest_normals, piece_foot, sample_walls
from sphbc.neighbours import CellGrid
from sphbc.params import Param, takes
from sphbc.physics import pair_acceleration
from sphbc.registry import hookimpl


@njit(cache=True, inline="always")
def lj_force(rx, ry, r0, strength, p1, p2):
    """Monaghan's force per unit mass on a fluid particle at r_ij = (rx, ry) from a wall
    particle: D[(r0/r)^p1 - (r0/r)^p2] r_ij / r^2 for r < r0, else (0, 0)."""
    r2 = rx * rx + ry * ry
    if r2 <= 0.0 or r2 >= r0 * r0:
        return 0.0, 0.0
    ratio = r0 / np.sqrt(r2)
    f = strength * (ratio ** p1 - ratio ** p2) / r2
    return f * rx, f * ry


@njit(cache=True, parallel=True)
def repulsion(x, y, start, index, wx, wy, r0, strength, p1, p2, ax, ay):
    """Add D[(r0/r)^p1 - (r0/r)^p2] r_ij / r^2 over wall particles within r0."""
    for i in prange(x.shape[0]):
        for k in range(start[i], start[i + 1]):
            j = index[k]
            fx, fy = lj_force(x[i] - wx[j], y[i] - wy[j], r0, strength, p1, p2)
            ax[i] += fx
            ay[i] += fy


@njit(cache=True, inline="always")
def viscous_force(rx, ry, u, v, wnx, wny, rho, m_wall, alpha, c0, h, kernel_id):
    """-m_b Pi_ab grad_a W_ab per unit mass on a fluid particle at r_ab = (rx, ry) from a
    wall particle of normal (wnx, wny) (Monaghan & Kajtar 2009; Pi_ab the core's
    :func:`sphbc.physics.pair_acceleration` with no pressure), with the wall particle
    moving at the fluid particle's tangential velocity, v_ab = (v_a . n_b) n_b: only an
    approach along the wall normal is braked (free slip); (0, 0) when receding."""
    r2 = rx * rx + ry * ry
    un = u * wnx + v * wny
    if r2 <= 0.0 or un * (wnx * rx + wny * ry) >= 0.0:
        return 0.0, 0.0
    ax, ay, _, _ = pair_acceleration(rx, ry, r2, un * wnx, un * wny, 0.0, rho, rho, 0.0, m_wall,
                                     h, kernel_id, c0, alpha, 0.0)
    return ax, ay


@njit(cache=True, parallel=True)
def wall_viscosity(x, y, u, v, rho, start, index, wx, wy, wnx, wny, wu, wv, m_wall, alpha,
                   c0, h, kernel_id, ax, ay):
    """Add the wall viscosity (``viscous_force``) over wall particles in the support, the
    fluid's velocity taken relative to the wall particle's (wu, wv) (zeros on a still wall:
    u - 0.0 is u to the bit)."""
    for i in prange(x.shape[0]):
        for k in range(start[i], start[i + 1]):
            j = index[k]
            fx, fy = viscous_force(x[i] - wx[j], y[i] - wy[j], u[i] - wu[j], v[i] - wv[j],
                                   wnx[j], wny[j], rho[i], m_wall, alpha, c0, h, kernel_id)
            ax[i] += fx
            ay[i] += fy


def segments_under(wx, wy, walls, tol):
    """(wall, segment index, inward normal, mask of the points (wx, wy) on that segment)
    for every segment of ``walls``; on an arc the points within ``tol`` of it (its circle,
    its angle range widened by tol at each end) and the normal per point on it, (nx, ny)
    of the mask's points: the exact arc normal at each, radial, into the fluid."""
    for wall in walls:
        for j, (a, b, arc) in enumerate(wall.pieces()):
            if arc is not None:
                off = np.abs(np.hypot(wx - arc.cx, wy - arc.cy) - arc.radius)
                walked = arc.walked(wx, wy) * arc.radius  # arc length from its start
                along = arc.closed | (walked < arc.length + tol) | \
                    (walked > 2.0 * np.pi * arc.radius - tol)
                on = (off < tol) & along
                s, _, _ = arc.nearest(wx[on], wy[on])
                yield wall, j, arc.normal(s), on
                continue
            t, n, length = frame(a, b)
            rel_x, rel_y = wx - a[0], wy - a[1]
            along = rel_x * t[0] + rel_y * t[1]
            off = rel_x * n[0] + rel_y * n[1]
            yield wall, j, n, (np.abs(off) < tol) & (along > -tol) & (along < length + tol)


def wall_particle_normals(wx, wy, walls, tol):
    """Unit normal (into the fluid) at each wall particle: its segment's (on an arc, the
    arc's own there: radial), or at a vertex the normalised sum of the normals of the
    segments meeting there (the bisector; at a smooth joint the common normal)."""
    nx = np.zeros(wx.size)
    ny = np.zeros(wx.size)
    for _, _, n, on in segments_under(wx, wy, walls, tol):
        nx[on] += n[0]
        ny[on] += n[1]
    norm = np.hypot(nx, ny)
    if np.any(norm == 0.0):
        raise RuntimeError("monaghan: a wall particle lies on no wall segment")
    return nx / norm, ny / norm


def wall_particles(walls, spacing):
    """(x, y, body, nx, ny, su, sv): the wall particles of ``walls`` at ``spacing``
    (:func:`sphbc.geometry.sample_walls` wall by wall), each tagged with the index of its
    wall (``body``), with its unit normal (:func:`wall_particle_normals`) and its wall's
    surface velocity (its segment's, at a vertex the mean of the segments there).

    Points closer than 1e-6 spacing are merged, the first kept, as sample_walls does --
    but only between walls of the same motion (one rigid body), so that a moving wall
    keeps its particles where it touches another at t = 0.  Walls without a motion are one
    body: the points, their order and their normals are then sample_walls' of all walls to
    the bit."""
    group = [next(j for j, o in enumerate(walls) if o.motion == w.motion) for w in walls]
    xs, ys, bs = [], [], []
    for k, wall in enumerate(walls):
        if not wall.segments:
            continue
        x, y = sample_walls([wall], spacing)
        xs.append(x)
        ys.append(y)
        bs.append(np.full(x.size, k, np.int64))
    x, y, body = np.concatenate(xs), np.concatenate(ys), np.concatenate(bs)
    tol = 1e-6 * spacing
    keys = np.round(np.stack([x, y], 1) / tol).astype(np.int64)
    keys = np.concatenate([keys, np.asarray(group, np.int64)[body][:, None]], 1)
    keep = np.sort(np.unique(keys, axis=0, return_index=True)[1])
    x, y, body = np.ascontiguousarray(x[keep]), np.ascontiguousarray(y[keep]), body[keep]
    nx, ny = np.zeros(x.size), np.zeros(x.size)
    su, sv = np.zeros(x.size), np.zeros(x.size)
    for g in sorted(set(group)):
        members = [w for w, h in zip(walls, group) if h == g]
        mine = np.isin(body, [k for k, h in enumerate(group) if h == g])
        nx[mine], ny[mine] = wall_particle_normals(x[mine], y[mine], members, tol)
        count = np.zeros(int(mine.sum()))
        usum, vsum = np.zeros(count.size), np.zeros(count.size)
        for wall, j, _, on in segments_under(x[mine], y[mine], members, tol):
            count[on] += 1.0
            usum[on] += wall.velocity[j, 0]
            vsum[on] += wall.velocity[j, 1]
        su[mine], sv[mine] = usum / count, vsum / count
    return x, y, body, nx, ny, su, sv


def nearest_arcs(px, py, walls):
    """Per point, the :class:`sphbc.geometry.arcs.Arc` of the wall piece nearest to it, or
    None where that piece is straight (the same choice as
    :func:`sphbc.geometry.walls.nearest_segments`)."""
    best = np.full(len(px), np.inf)
    out = [None] * len(px)
    x, y = np.asarray(px, float), np.asarray(py, float)
    for wall in walls:
        for a, b, arc in wall.pieces():
            d = piece_foot(x, y, a, b, arc)[2]
            for k in np.flatnonzero(d < best - 1e-12):
                best[k], out[k] = d[k], arc
    return out


@njit(cache=True)
def body_loads(x, y, u, v, rho, m, start, index, wx, wy, wnx, wny, wu, wv, body, cx, cy, r0,
               strength, p1, p2, m_wall, alpha, c0, h, kernel_id, viscous, out):
    """Add to ``out[b]`` = (fx, fy, mz) the reaction -m_i f_ij of every pair of fluid
    particle i and wall particle j (of wall b = ``body[j]``) in the lists (start, index) of
    :meth:`MonaghanRepulsive.sphbc_boundary_forces`, and its moment about (cx[b], cy[b]),
    the force applied at the wall particle; f_ij the repulsion (``lj_force``) or, with
    ``viscous``, the wall viscosity (``viscous_force``), as the forces add them.  One
    thread, in list order: the loads do not depend on the thread count."""
    for i in range(x.shape[0]):
        for k in range(start[i], start[i + 1]):
            j = index[k]
            rx, ry = x[i] - wx[j], y[i] - wy[j]
            if viscous:
                fx, fy = viscous_force(rx, ry, u[i] - wu[j], v[i] - wv[j], wnx[j], wny[j],
                                       rho[i], m_wall, alpha, c0, h, kernel_id)
            else:
                fx, fy = lj_force(rx, ry, r0, strength, p1, p2)
            b = body[j]
            gx, gy = -m[i] * fx, -m[i] * fy
            out[b, 0] += gx
            out[b, 1] += gy
            out[b, 2] += (wx[j] - cx[b]) * gy - (wy[j] - cy[b]) * gx


@njit(cache=True)
def wall_loads(start, index, wx, wy, wnx, wny, wu, wv, x, y, u, v, rho, m, r0, strength,
               p1, p2, m_wall, alpha, c0, h, kernel_id, nx, ny):
    """Force [N/m] each queried wall particle (moving at (wu, wv)) exerts on the fluid
    along (nx, ny): repulsion, plus the wall viscosity of the fluid's relative velocity
    when ``alpha`` > 0."""
    out = np.zeros(start.size - 1)
    for k in range(start.size - 1):
        for q in range(start[k], start[k + 1]):
            i = index[q]
            rx, ry = x[i] - wx[k], y[i] - wy[k]
            fx, fy = lj_force(rx, ry, r0, strength, p1, p2)
            if alpha > 0.0:
                vx, vy = viscous_force(rx, ry, u[i] - wu[k], v[i] - wv[k], wnx[k], wny[k],
                                       rho[i], m_wall, alpha, c0, h, kernel_id)
                fx += vx
                fy += vy
            out[k] += m[i] * (fx * nx + fy * ny)
    return out


@njit(cache=True)
def wall_particle_loads(start, index, wx, wy, wnx, wny, x, y, u, v, rho, m, r0, strength,
                        p1, p2, m_wall, alpha, c0, h, kernel_id, nx, ny):
    """:func:`wall_loads` of wall particles at rest."""
    zero = np.zeros(wx.size)
    return wall_loads(start, index, wx, wy, wnx, wny, zero, zero, x, y, u, v, rho, m, r0,
                      strength, p1, p2, m_wall, alpha, c0, h, kernel_id, nx, ny)


PARAMS = {
    "r0_over_dx": Param(0.5, "range r0 / dx of the repulsion", low=0.0, open_low=True, high=0.5),
    "spacing_over_dx": Param(0.25, "wall particle spacing / dx (must be < r0_over_dx)",
                             low=0.0, open_low=True),
    "D_over_gH": Param(5.0, "strength D / (g H)", low=0.0, open_low=True),
    "p1": Param(12.0, "repulsive exponent", low=0.0, open_low=True),
    "p2": Param(4.0, "attractive exponent", low=0.0, open_low=True),
    "wall_alpha": Param(0.0, "artificial viscosity coefficient between the fluid and the wall "
                        "particles (mass rho0 dx spacing each; normal approach only; "
                        "0: off, Monaghan 1994)", low=0.0, high=5.0),
}


@takes(PARAMS)
class MonaghanRepulsive:
    """Monaghan (1994) repulsive wall particles (one instance per run)."""

    def __init__(self, *, r0_over_dx, spacing_over_dx, D_over_gH, p1, p2, wall_alpha):
        if spacing_over_dx >= r0_over_dx:
            raise ConfigError(f"scheme.spacing_over_dx = {spacing_over_dx}: must be < "
                              f"scheme.r0_over_dx = {r0_over_dx} so that no gap opens in the wall")
        if p1 <= p2:
            raise ConfigError(f"scheme.p1 = {p1}: must be > scheme.p2 = {p2}")
        self.r0_over_dx = r0_over_dx
        self.spacing_over_dx = spacing_over_dx
        self.D_over_gH = D_over_gH
        self.p1, self.p2 = p1, p2
        self.wall_alpha = wall_alpha

    @hookimpl
    def sphbc_boundary_setup(self, sim):
        """Wall particles on the walls at t = 0 (``sim.walls`` here), tagged with their wall."""
        spacing = self.spacing_over_dx * sim.dx
        (self.wx, self.wy, self.body, self.wnx, self.wny, self.su,
         self.sv) = wall_particles(sim.walls, spacing)
        self.zero = np.zeros(self.wx.size)
        self.r0 = self.r0_over_dx * sim.dx
        self.D = sim.energy_scale(self.D_over_gH)  # D_over_gH U_ref^2
        # note (periodic runs): its own CellGrids over its wall particles, queried with
        # sim.fluid, so a wall particle at one period end does not push fluid at the other
        # (moving walls: sim.kept_query over the placed particles instead, the same way)
        self.grid = CellGrid(self.wx, self.wy, self.r0)
        # the wall viscosity's mass: one fluid row's, rho0 dx per unit wall length
        self.m_wall = sim.rho0 * sim.dx * spacing
        # the wall acts on the fluid within r0 (repulsion) or the kernel support (viscosity)
        self.reach = sim.support if self.wall_alpha > 0.0 else self.r0
        if self.wall_alpha > 0.0:
            self.viscous_grid = CellGrid(self.wx, self.wy, sim.support)

    def present(self, sim):
        """(x, y, nx, ny, u, v) of the wall particles where ``sim.walls`` are now: placed
        with their walls' motion, (u, v) the wall's velocity there (rigid plus surface);
        without a motion the particles of the setup, at rest."""
        m = sim.wall_motion
        if m is None:
            return self.wx, self.wy, self.wnx, self.wny, self.zero, self.zero
        b = self.body
        x, y = m.place(b, self.wx, self.wy)
        nx, ny = m.rotate(b, self.wnx, self.wny)
        su, sv = m.rotate(b, self.su, self.sv)
        ru, rv = m.velocity(b, x, y)
        return x, y, nx, ny, su + ru, sv + rv

    def neighbours(self, sim, x, y, radius, grid, name):
        """Wall particles (x, y) within ``radius`` of the fluid: the setup's ``grid`` of a
        still wall, else the run's kept query ``name`` over the placed particles."""
        f = sim.fluid
        if sim.wall_motion is None:
            return grid.query(f.x, f.y)
        return sim.kept_query(name, radius).query(x, y, f.x, f.y)

    @hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        """Repulsion (Monaghan 1994, eq. 4.1) and the optional wall viscosity of the wall
        particles at the stage time."""
        f = sim.fluid
        wx, wy, wnx, wny, wu, wv = self.present(sim)
        nb = self.neighbours(sim, wx, wy, self.r0, self.grid, "monaghan:repulsion")
        repulsion(f.x, f.y, nb.start, nb.index, wx, wy, self.r0, self.D,
                  self.p1, self.p2, ax, ay)
        nbv = None
        if self.wall_alpha > 0.0:
            nbv = self.neighbours(sim, wx, wy, sim.support, self.viscous_grid,
                                  "monaghan:viscosity")
            wall_viscosity(f.x, f.y, f.u, f.v, f.rho, nbv.start, nbv.index, wx, wy, wnx, wny,
                           wu, wv, self.m_wall, self.wall_alpha, sim.c0, sim.h,
                           sim.kernel_id, ax, ay)
        if sim.case.loads:  # this evaluation's wall particles and pairs, for the loads
            self.evaluated = (wx, wy, wnx, wny, wu, wv, nb, nbv)

    @hookimpl
    def sphbc_boundary_loads(self, sim):
        """{wall: (fx, fy, mz)}: the reaction on each wall of the forces its wall particles
        exert on the fluid in :meth:`sphbc_boundary_forces` (repulsion, and the wall
        viscosity if on), F_b = - sum_i m_i a_i^b, the moment about the wall's reference
        point (:func:`sphbc.core.loads.reference_points`) with each pair's force at its wall
        particle -- from the wall particles, pairs and fluid state of the evaluation just
        made (the core asks right after it)."""
        wx, wy, wnx, wny, wu, wv, nb, nbv = self.evaluated
        f = sim.fluid
        cx, cy = reference_points(sim)
        out = np.zeros((len(sim.walls), 3))
        for lists, viscous in ((nb, False), (nbv, True)):
            if lists is not None:
                body_loads(f.x, f.y, f.u, f.v, f.rho, f.m, lists.start, lists.index, wx, wy,
                           wnx, wny, wu, wv, self.body, cx, cy, self.r0, self.D, self.p1,
                           self.p2, self.m_wall, self.wall_alpha, sim.c0, sim.h,
                           sim.kernel_id, viscous, out)
        return {b: tuple(float(v) for v in out[b]) for b in range(out.shape[0])}

    @hookimpl
    def sphbc_wall_pressure(self, sim, px, py):
        """Wall load: the force (repulsion, and the wall viscosity if on) the wall particles
        within dx of the probe (along its wall: its line, or its circle on an arc;
        hat-weighted) exert on the fluid, along the wall normal (radial on an arc), per unit
        length (wall-particle spacing).  Monaghan's wall has no
        pressure of its own, so this is the pressure a flush sensor would feel.  NaN off
        the walls.  Moving walls: the probes on the present walls (``sim.walls``), the wall
        particles placed there, the viscosity of the fluid's velocity relative to theirs."""
        f = sim.fluid
        grid = CellGrid(f.x, f.y, self.reach)  # note (periodic runs): without the images
        pwx, pwy, pnx, pny, pwu, pwv = self.present(sim)
        normals = nearest_normals(px, py, sim.walls)
        arcs = nearest_arcs(px, py, sim.walls)
        spacing = self.spacing_over_dx * sim.dx
        on_wall = distance_to_walls(px, py, sim.walls) < 1e-6 * sim.dx
        out = np.full(len(px), np.nan)
        for k, (x, y) in enumerate(zip(px, py)):
            if not on_wall[k]:
                continue
            d = np.hypot(pwx - x, pwy - y)
            if arcs[k] is None:  # on the probe's wall line
                off = np.abs((pwx - x) * normals[k, 0] + (pwy - y) * normals[k, 1])
            else:  # on the probe's circle
                off = np.abs(np.hypot(pwx - arcs[k].cx, pwy - arcs[k].cy) - arcs[k].radius)
            near = np.flatnonzero((d < sim.dx) & (off < 1e-6 * sim.dx))
            if near.size == 0:
                continue
            wx, wy = pwx[near], pwy[near]
            nb = grid.query(wx, wy)
            loads = wall_loads(nb.start, nb.index, wx, wy, pnx[near], pny[near], pwu[near],
                               pwv[near], f.x, f.y, f.u, f.v, f.rho, f.m, self.r0, self.D,
                               self.p1, self.p2, self.m_wall, self.wall_alpha, sim.c0, sim.h,
                               sim.kernel_id, normals[k, 0], normals[k, 1])
            weights = 1.0 - d[near] / sim.dx
            out[k] = float(np.sum(weights * loads) / (np.sum(weights) * spacing))
        return out


@hookimpl
def sphbc_register_schemes(register):
    register("monaghan", MonaghanRepulsive,
             "Monaghan (1994) Lennard-Jones repulsive particles on the wall, no wall pressure",
             PARAMS, features=("free-slip", "moving-walls", "curved-walls"))
    # no tangential force: no no-slip, no surface velocity v_w
