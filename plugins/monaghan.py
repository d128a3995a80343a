"""``monaghan`` -- repulsive wall particles, Monaghan (1994), J. Comput. Phys. 110:399-406.

Wall particles sit on the wall lines at spacing ``spacing_over_dx`` * dx and push a
fluid particle at distance r < r0 with the Lennard-Jones-like force per unit mass

    f = D [(r0/r)^p1 - (r0/r)^p2] r_ij / r^2,

r_ij from the wall particle to the fluid particle (Monaghan 1994, eq. 4.1).
They do not enter the density or momentum sums: the fluid near a wall has a
truncated kernel and no pressure from the wall, the source of the pressure
oscillations the seed paper shows.

Defaults, all parameters: p1 = 12, p2 = 4 (Monaghan 1994); r0 = dx/2, the
initial fluid-wall distance, so no particle starts inside the range (a larger
r0 gives (r0/r)^12 = 4096 at t = 0 for r0 = dx); D = 5 g H, the value Monaghan
(1994) used for his dam break; spacing dx/4 = r0/2, so that between two wall
particles the nearest one is within 0.71 r0 of any point at height r0/2 and no
gap opens in the repulsion.

Its own wall pressure (``probe_p_scheme``): the wall load, i.e. the repulsion that the
wall particles within dx of the probe (hat-weighted) exert on the fluid along the wall
normal, per unit length -- what a flush sensor would feel, since the wall carries the
fluid by force, not pressure (Newton's third law; not in Monaghan 1994).  The floor of
the still tank carries 0.981 of the water's weight with it at H/dx = 10
(tests/test_schemes.py).

Known failure (traced with ``studies/trace_divergence.py``): the H/dx = 80 dam break stops
at t = 0.603 s (with either snapshot interval) when the first impact compresses a
floor-layer particle next to the right wall to +11.3 %; the r^-12 wall stops the first
layer abruptly and the stream behind it is compressed by up to u/c0 (water hammer).  The
largest first-impact compression is 0.096 here at H/dx = 40, 0.061-0.065 for liu-shao.
Softer exponents do not help: p1, p2 = 4, 2 and 6, 4 stop at 0.601 s too.  It is the
core's 10 % guard on a transient, not an instability: with ``--set max_density_change=0.2``
the H/dx = 80 run completes, and |rho/rho0 - 1| passes 0.10 on 14 steps within 1.4 ms.  At
H/dx = 40 the defaults complete with 4 % of the guard to spare; D = 1 or 20 g H, p1, p2 = 6, 4
or 4, 2 and spacing dx/8 each stop at 0.61-0.62 s; at H/dx = 80 each stops by 0.607 s.
With the guard at 20 % all of them complete at both resolutions; the best P1 RMS
against Buchner is 0.36.  A stiffer fluid, ``--set c0_factor=25`` (or 30), lets the
defaults complete at both under the 10 % guard (H/dx 80 peak 0.096 / 0.078), at 1.23 / 1.47
times the steps and with a rougher wall pressure (``python studies/paper_comparison.py
options --scheme monaghan [--resolution 80]``, studies/RESULTS.md).
"""
import numpy as np
from numba import njit, prange

from sphbc.errors import ConfigError
from sphbc.geometry import distance_to_walls, nearest_normals, sample_walls
from sphbc.neighbours import CellGrid
from sphbc.params import Param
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


@njit(cache=True)
def wall_particle_loads(start, index, wx, wy, x, y, m, r0, strength, p1, p2, nx, ny):
    """Force [N/m] each queried wall particle exerts on the fluid along (nx, ny)."""
    out = np.zeros(start.size - 1)
    for k in range(start.size - 1):
        for q in range(start[k], start[k + 1]):
            i = index[q]
            fx, fy = lj_force(x[i] - wx[k], y[i] - wy[k], r0, strength, p1, p2)
            out[k] += m[i] * (fx * nx + fy * ny)
    return out


class MonaghanRepulsive:
    """Monaghan (1994) repulsive wall particles (one instance per run)."""

    def __init__(self, r0_over_dx=0.5, spacing_over_dx=0.25, D_over_gH=5.0, p1=12.0, p2=4.0):
        if spacing_over_dx >= r0_over_dx:
            raise ConfigError(f"scheme.spacing_over_dx = {spacing_over_dx}: must be < "
                              f"scheme.r0_over_dx = {r0_over_dx} so that no gap opens in the wall")
        if p1 <= p2:
            raise ConfigError(f"scheme.p1 = {p1}: must be > scheme.p2 = {p2}")
        self.r0_over_dx = r0_over_dx
        self.spacing_over_dx = spacing_over_dx
        self.D_over_gH = D_over_gH
        self.p1, self.p2 = p1, p2

    @hookimpl
    def sphbc_boundary_setup(self, sim):
        self.wx, self.wy = sample_walls(sim.walls, self.spacing_over_dx * sim.dx)
        self.r0 = self.r0_over_dx * sim.dx
        self.D = self.D_over_gH * sim.g * sim.H
        self.grid = CellGrid(self.wx, self.wy, self.r0)

    @hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        f = sim.fluid
        nb = self.grid.query(f.x, f.y)
        repulsion(f.x, f.y, nb.start, nb.index, self.wx, self.wy, self.r0, self.D,
                  self.p1, self.p2, ax, ay)


    @hookimpl
    def sphbc_wall_pressure(self, sim, px, py):
        """Wall load: the repulsion the wall particles within dx of the probe (along its
        wall, hat-weighted) exert on the fluid, along the wall normal, per unit length
        (wall-particle spacing).  Monaghan's wall has no pressure of its own, so this is
        the pressure a flush sensor would feel.  NaN off the walls."""
        f = sim.fluid
        grid = CellGrid(f.x, f.y, self.r0)
        normals = nearest_normals(px, py, sim.walls)
        spacing = self.spacing_over_dx * sim.dx
        on_wall = distance_to_walls(px, py, sim.walls) < 1e-6 * sim.dx
        out = np.full(len(px), np.nan)
        for k, (x, y) in enumerate(zip(px, py)):
            if not on_wall[k]:
                continue
            d = np.hypot(self.wx - x, self.wy - y)
            off = np.abs((self.wx - x) * normals[k, 0] + (self.wy - y) * normals[k, 1])
            near = np.flatnonzero((d < sim.dx) & (off < 1e-6 * sim.dx))
            if near.size == 0:
                continue
            wx, wy = self.wx[near], self.wy[near]
            nb = grid.query(wx, wy)
            loads = wall_particle_loads(nb.start, nb.index, wx, wy, f.x, f.y, f.m, self.r0,
                                        self.D, self.p1, self.p2, normals[k, 0],
                                        normals[k, 1])
            weights = 1.0 - d[near] / sim.dx
            out[k] = float(np.sum(weights * loads) / (np.sum(weights) * spacing))
        return out


PARAMS = {
    "r0_over_dx": Param(0.5, "range r0 / dx of the repulsion", low=0.0, open_low=True, high=0.5),
    "spacing_over_dx": Param(0.25, "wall particle spacing / dx (must be < r0_over_dx)",
                             low=0.0, open_low=True),
    "D_over_gH": Param(5.0, "strength D / (g H)", low=0.0, open_low=True),
    "p1": Param(12.0, "repulsive exponent", low=0.0, open_low=True),
    "p2": Param(4.0, "attractive exponent", low=0.0, open_low=True),
}


@hookimpl
def sphbc_register_schemes(register):
    register("monaghan", MonaghanRepulsive,
             "Monaghan (1994) Lennard-Jones repulsive particles on the wall, no wall pressure",
             PARAMS)
