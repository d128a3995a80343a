"""``mdbc`` -- the modified dynamic boundary condition of English et al. (2022).

A. English, J. M. Dominguez, R. Vacondio, A. J. C. Crespo, P. K. Stansby, S. J. Lind,
L. Chiapponi, M. Gomez-Gesteira, "Modified dynamic boundary conditions (mDBC) for
general-purpose smoothed particle hydrodynamics (SPH): application to tank sloshing,
dam break and fish pass problems", Comp. Part. Mech. 9 (2022) 1-15.  DualSPHysics'
``Boundary=2`` (its ``KerInteractionMdbcCorrection``).

* **Wall particles**: those of ``dbc`` (:func:`sphbc.wall_particles.wall_lattice`,
  fixed, mass rho0 times their volume), entering the fluid sums as neighbours.
* **Ghost node** of wall particle b: its image x_g mirrored across its wall line into the
  fluid (through the corner point for the particles filling a concave corner) -- the
  paper's node "mirrored across the boundary interface", x_g = x_b + 2 d n.
* **Density at the node** by first-order kernel-corrected interpolation of the fluid
  (the paper's 3 x 3 system in 2D for rho_g and grad rho_g,
  :func:`sphbc.interpolation.corrected_interpolate`), extrapolated back to the particle:
  rho_b = rho_g + (x_b - x_g) . grad rho_g.  Where |det A| < ``min_det`` (1e-3,
  DualSPHysics' ``determlimit`` for first order) the Shepard value at the node,
  rho_b = sum rho_f W V_f / sum W V_f; with no fluid in the node's support rho0.
  Recomputed from the fluid at every force evaluation (no time-evolving state).
* **Pressure** from the core's Tait equation of rho_b; no repulsion force.
* **Minimum density** (``min_density``, default ``"none"``): DualSPHysics stores the
  extrapolated density as it is (no floor in KerInteractionMdbcCorrection); its
  symplectic step applies DBC's rho >= rho0 floor to the continuity-updated density of
  mDBC particles, which only the corrector stage sees (the correction is not re-applied
  there by default, MdbcCorrector = 0).  ``"rho0"`` floors rho_b at rho0 after every
  evaluation here.
* **Velocity**: 0 in the viscous terms and in continuity (DualSPHysics' default
  SlipMode 1, "DBC vel=0"); alpha of the fluid-wall pairs is the fluid's.

Choices the paper leaves open: the ghost nodes of deeper layers lie deeper in the fluid
(2 d from their particle), the gradient carrying the density back over that distance;
fluid volumes m_f / rho_f; the core's negative-pressure policy applying to p_b; the
kernel sum threshold (DualSPHysics' MdbcThreshold, default 0) is not used.
``pressure_offset`` (not in the paper: TrixiParticles' offset against penetration,
:func:`sphbc.wall_particles.offset_pressure`) adds a constant to p_b where the image has
fluid, in units of rho0 g H.
"""
import numpy as np

from sphbc.eos import pressure_array
from sphbc.interpolation import corrected_interpolate
from sphbc.params import Param
from sphbc.registry import hookimpl
from sphbc.wall_particles import (at_rest, offset_pressure, pressure_offset_param,
                                  wall_lattice)


def ghost_density(sim, lat, min_det):
    """(rho_b, used corrected interpolation, fluid at the image) of the wall particles of
    ``lat`` from ``sim.fluid``: kernel-corrected rho and grad rho at their images,
    extrapolated back; Shepard at the image where |det A| < ``min_det``; rho0 with no
    fluid there."""
    f = sim.fluid
    nb = sim.fluid_grid.query(lat.ix, lat.iy)
    rho_g, gx, gy, _, wsum, ok = corrected_interpolate(lat.ix, lat.iy, nb, f, f.rho, sim.h,
                                                       sim.kernel_id, min_det)
    rho = rho_g + (lat.x - lat.ix) * gx + (lat.y - lat.iy) * gy
    return np.where(wsum > 0.0, rho, sim.rho0), ok, wsum > 0.0


class ModifiedDBC:
    """English et al. (2022) mDBC wall particles (one instance per run)."""

    def __init__(self, min_det=1e-3, min_density="none", pressure_offset=0.0):
        self.min_det = min_det
        self.clamp = min_density == "rho0"
        self.pressure_offset = pressure_offset

    @hookimpl
    def sphbc_boundary_setup(self, sim):
        self.lattice = lat = wall_lattice(sim.walls, sim.dx, sim.support, "mdbc")
        self.virtual = at_rest(lat, sim.rho0)

    @hookimpl
    def sphbc_boundary_update(self, sim):
        rho, self.corrected, wet = ghost_density(sim, self.lattice, self.min_det)
        if self.clamp:
            rho = np.maximum(rho, sim.rho0)
        vs = self.virtual
        vs.rho = np.ascontiguousarray(rho)
        vs.p = offset_pressure(pressure_array(vs.rho, sim.rho0, sim.c0, sim.gamma), wet,
                               self.pressure_offset, sim)

    @hookimpl
    def sphbc_boundary_sources(self, sim):
        return self.virtual


PARAMS = {
    "min_det": Param(1e-3, "|det A| of the ghost node's corrected interpolation below which "
                     "its Shepard value is used (DualSPHysics: 1e-3)", low=0.0),
    "min_density": Param("none", "floor of the wall density: none (DualSPHysics' corrected "
                         "value as it is) or rho0 (p_b >= 0)", choices=("none", "rho0")),
    "pressure_offset": pressure_offset_param(),
}


@hookimpl
def sphbc_register_schemes(register):
    register("mdbc", ModifiedDBC,
             "English et al. (2022) modified DBC: wall density by kernel-corrected "
             "interpolation at a ghost node in the fluid, extrapolated back", PARAMS)
