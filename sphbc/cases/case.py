"""A resolved case (:class:`Case`): the walls, the initial fluid's blocks, the probes and
the end time, whether built in (:mod:`sphbc.cases.builtin`) or read from a TOML case file
(:mod:`sphbc.cases.casefile`)."""
from dataclasses import dataclass, field

import numpy as np

from ..contract.particles import ParticleSet
from ..core.eos import GAMMA, density_array
from ..geometry import walls as geometry


@dataclass
class Case:
    """A resolved case: everything the solver needs besides numerics and scheme."""

    name: str
    params: dict
    H: float
    tank_length: float
    tank_height: float
    walls: list
    blocks: list  # water rectangles (x0, y0, x1, y1)
    probes: dict  # name -> (x, y)
    t_end: float
    damping_time: float = 0.0  # [s]: velocities relaxed for t < damping_time
    damping_rate: float = 0.0  # [1/s]
    extra: dict = field(default_factory=dict)
    obstacles: list = field(default_factory=list)  # solid outlines, closed polygons (k, 2)
    # from a TOML case file: its path and text, and the run settings it gives
    case_file: str = ""
    case_toml: str = ""
    resolution: int | None = None
    numerics: dict = field(default_factory=dict)
    scheme: str | None = None
    scheme_params: dict = field(default_factory=dict)
    # probe lines {name: (x0, y0, x1, y1, n)}: a case file's, and in a prepared run also
    # those the run adds (sphbc.cases.probelines; the run file's probe_lines attribute)
    probe_lines: dict = field(default_factory=dict)

    def initial_fluid(self, dx, rho0, c0, g, gamma=GAMMA):
        xs, ys, tops = [], [], []
        for x0, y0, x1, y1 in self.blocks:
            nx = int(round((x1 - x0) / dx))
            ny = int(round((y1 - y0) / dx))
            gx, gy = np.meshgrid(x0 + (np.arange(nx) + 0.5) * dx, y0 + (np.arange(ny) + 0.5) * dx)
            xs.append(gx.ravel())
            ys.append(gy.ravel())
            tops.append(np.full(gx.size, float(y1)))
        x = np.concatenate(xs)
        y = np.concatenate(ys)
        top = np.concatenate(tops)
        if self.obstacles:
            keep = ~geometry.inside_obstacles(x, y, self.obstacles, margin=0.5 * dx * (1 - 1e-6))
            x, y, top = x[keep], y[keep], top[keep]
        p = rho0 * g * (top - y)
        rho = density_array(p, rho0, c0, gamma)
        z = np.zeros_like(x)
        return ParticleSet(x, y, z, z.copy(), rho, p, np.full_like(x, rho0 * dx * dx))
