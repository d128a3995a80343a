"""Running the kit's problems to an answer, for the properties of
:mod:`sphbc.testing.properties` and :mod:`sphbc.testing.curved`: fluid launched at a wall
watched step by step, still water run to t* and its hydrostatic error."""
import math

import numpy as np

from ..contract.params import resolve
from ..core.constants import G, RHO0
from ..core.numerics import NUMERICS
from ..core.solver import Simulation
from .problems import DX, H, V_REF, _start, advance, nearest_wall_points, simulation

STILL_WATER_TSTAR = 5.0           # run length t* = t sqrt(g/H): 2 t* past the settling damping
RELAXED_GUARDS = {"max_density_change": 1.0, "max_speed_factor": 100.0}


def launch_and_watch(sut, geometry, launch):
    """The run of :func:`no_crossing` for one launch; AssertionError at the first step that
    ends with a particle behind a wall, or at a divergence."""
    sim = simulation(sut, geometry, launch.fluid, RELAXED_GUARDS)
    v_normal = launch.speed * math.cos(launch.angle)
    t_end = min(2.0 * (launch.distance + sim.support) / max(v_normal, 1e-9), 8 * DX / V_REF)
    while sim.t < t_end:
        reason = advance(sim)
        assert reason is None, f"run diverged ({reason}) at t = {sim.t:.4g} s: {launch.describe()}"
        f = sim.fluid
        behind = geometry.crossed(f.x, f.y)
        if behind.any():
            k = int(np.argmax(behind))
            _, _, dist = nearest_wall_points(f.x[k:k + 1], f.y[k:k + 1], geometry.walls)
            raise AssertionError(
                f"particle {int(f.id[k])} is {dist[0] / DX:.3g} dx behind a wall of the "
                f"{geometry.kind}, at ({f.x[k]:.4g}, {f.y[k]:.4g}) m, after step "
                f"{sim.step_count} (t = {sim.t:.4g} s): {launch.describe()}")


def hydrostatic_rms(sut, case, numerics, resolution, what):
    """The RMS of (p - rho0 g (eta - y)) / (rho0 g H) over the fluid of ``case`` run with
    the scheme to t* = STILL_WATER_TSTAR (``numerics`` over the core's defaults), eta the
    fitted surface mean(p / (rho0 g) + y); AssertionError naming ``what`` on a divergence."""
    sim = Simulation(case, resolve(NUMERICS, dict(numerics)), resolution, sut.name,
                     sut.make(), sut.params)
    _start(sim)
    t_end = STILL_WATER_TSTAR * math.sqrt(H / G)
    while sim.t < t_end:
        reason = advance(sim)
        assert reason is None, (f"{what} diverged ({reason}) at t = {sim.t:.4g} s "
                                f"(H/dx = {resolution})")
    f = sim.fluid
    eta = np.mean(f.p / (RHO0 * G) + f.y)
    return float(np.sqrt(np.mean(((f.p - RHO0 * G * (eta - f.y)) / (RHO0 * G * H)) ** 2)))
