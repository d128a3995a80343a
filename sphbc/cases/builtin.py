"""Built-in cases: geometry, initial fluid, probes, end time.  SI units, origin at the
tank's inner bottom-left corner, y up.

Every case parameter is a :class:`sphbc.params.Param` (``--set KEY=VALUE``).
The fluid starts on a square lattice of spacing dx = H / resolution, offset dx/2
from every wall, mass m = rho0 dx^2, hydrostatic pressure rho0 g (top - y) below
the top of its water block and the density that the Tait equation gives for it.
Lattice points inside an obstacle or closer than dx/2 to its outline are left out
(an obstacle whose edges lie on multiples of dx from the tank's corner keeps the
lattice exactly dx/2 from its faces).

The shear flows without gravity (``poiseuille``, ``couette``, ``cavity``) are built in
:mod:`sphbc.cases.flows`.  ``build_case`` also takes the path of a TOML case file
(:mod:`sphbc.casefile`).
"""
import math
from pathlib import Path

import numpy as np

from ..contract.params import Param, resolve
from ..core.constants import G, RHO0  # noqa: F401  (the cases' g and rho0, re-exported)
from ..errors import ConfigError
from ..geometry import walls as geometry
from .case import Case
from .casefile import load_case
from .flows import FLOW_CASES
from .moving import MOVING_CASES
from .curved import CURVED_CASES
from .curved_flows import CURVED_FLOW_CASES
from .waves import WAVE_CASES

HYDROSTATIC = {
    "H": Param(0.6, "water depth [m]", low=0.0, open_low=True),
    "tank_length": Param(1.2, "tank length [m]", low=0.0, open_low=True),
    "tank_height": Param(1.0, "tank wall height [m]", low=0.0, open_low=True),
    "damping_tstar": Param(3.0, "settling phase t* = t sqrt(g/H) during which velocities are "
                           "relaxed (u <- u / (1 + zeta dt), zeta = damping_rate_star sqrt(g/H))",
                           low=0.0),
    "damping_rate_star": Param(10.0, "relaxation rate during settling, in units of sqrt(g/H)",
                               low=0.0),
}

DAMBREAK = {
    "H": Param(0.6, "initial water column height [m]", low=0.0, open_low=True),
    "tank_length": Param(3.22, "tank length [m] (Buchner 2002)", low=0.0, open_low=True),
    "tank_height": Param(1.8, "tank wall height [m]", low=0.0, open_low=True),
    "column_width": Param(1.2, "initial water column width [m], against the left wall",
                          low=0.0, open_low=True),
}


def _hydrostatic(p):
    H, L = p["H"], p["tank_length"]
    if H >= p["tank_height"]:
        raise ConfigError(f"H = {H}: must be < tank_height = {p['tank_height']}")
    tref = math.sqrt(H / G)
    return Case("hydrostatic", p, H, L, p["tank_height"], [geometry.tank(L, p["tank_height"])],
                [(0.0, 0.0, L, H)], {"B": (0.5 * L, 0.0), "S": (L, 0.5 * H)},
                t_end=10.0 * tref, damping_time=p["damping_tstar"] * tref,
                damping_rate=p["damping_rate_star"] / tref)


def _dambreak(p):
    H, L, W = p["H"], p["tank_length"], p["column_width"]
    if W >= L:
        raise ConfigError(f"column_width = {W}: must be < tank_length = {L}")
    if H >= p["tank_height"]:
        raise ConfigError(f"H = {H}: must be < tank_height = {p['tank_height']}")
    probes = {"P1": (L, 0.160), "P2": (L, 0.584), "P3": (L, 1.000)}
    return Case("dambreak", p, H, L, p["tank_height"], [geometry.tank(L, p["tank_height"])],
                [(0.0, 0.0, W, H)], probes, t_end=1.8)


DAMBREAK_OBSTACLE = dict(DAMBREAK, **{
    "obstacle_x0": Param(2.28, "upstream face of the block [m] (0.94 m from the right wall)",
                         low=0.0, open_low=True),
    "obstacle_width": Param(0.24, "block width [m]", low=0.0, open_low=True),
    "obstacle_height": Param(0.24, "block height [m] (0.4 H), standing on the floor",
                             low=0.0, open_low=True),
})


def _dambreak_obstacle(p):
    """Buchner's tank and column with a sharp-edged block on the floor (after Colicchio
    2004, who gives the experiment but no dimensions here; these are our choice).

    Defaults 2.28 m, 0.24 m, 0.24 m are multiples of 0.06 m = H/10, so the block's
    faces lie on the fluid lattice's cell edges at H/dx = 10, 20, 40, 80 (and on the
    liu-shao station grid).  The surge front (a few cm deep) meets the 0.4 H face,
    runs up it and leaves the upstream top edge as a sheet thrown up and over the
    block, which falls back onto the water; probes P1 on the right wall, O1 at mid-height
    of the upstream face, O2 on the top a quarter width behind the upstream edge.
    """
    H, L, W = p["H"], p["tank_length"], p["column_width"]
    x0, w, hb = p["obstacle_x0"], p["obstacle_width"], p["obstacle_height"]
    if H >= p["tank_height"]:
        raise ConfigError(f"H = {H}: must be < tank_height = {p['tank_height']}")
    if x0 <= W:
        raise ConfigError(f"obstacle_x0 = {x0}: must be > column_width = {W} (the block "
                          "stands downstream of the water column)")
    if x0 + w >= L:
        raise ConfigError(f"obstacle_width = {w}: must be < tank_length - obstacle_x0 = "
                          f"{L - x0:g} (the block must not touch the right wall)")
    if hb >= p["tank_height"]:
        raise ConfigError(f"obstacle_height = {hb}: must be < tank_height = {p['tank_height']}")
    block = [(x0, 0.0), (x0, hb), (x0 + w, hb), (x0 + w, 0.0)]
    probes = {"P1": (L, 0.160), "O1": (x0, 0.5 * hb), "O2": (x0 + 0.25 * w, hb)}
    return Case("dambreak-obstacle", p, H, L, p["tank_height"],
                [geometry.tank_with_floor_obstacles(L, p["tank_height"], [block])],
                [(0.0, 0.0, W, H)], probes, t_end=1.8, obstacles=[np.array(block)])


CASES = {
    "hydrostatic": (HYDROSTATIC, _hydrostatic,
                    "still water in a 1.2 m tank, H = 0.6 m; probes B (floor), S (right wall)"),
    "dambreak": (DAMBREAK, _dambreak,
                 "Buchner (2002) dam break, H = 0.6 m, 1.2 m column, 3.22 m tank; probes P1-P3"),
    "dambreak-obstacle": (DAMBREAK_OBSTACLE, _dambreak_obstacle,
                          "the dam break against a 0.24 m x 0.24 m sharp-edged block on the "
                          "floor at x = 2.28 m; probes P1 (right wall), O1, O2 (block)"),
    **FLOW_CASES,  # poiseuille, couette, cavity (sphbc.cases.flows)
    **MOVING_CASES,  # accelerated-tank (sphbc.cases.moving)
    **CURVED_CASES,  # cylinder-still (sphbc.cases.curved)
    **CURVED_FLOW_CASES,  # dambreak-cylinder, cylinder-array (sphbc.cases.curved_flows)
    **WAVE_CASES,  # standing-wave (sphbc.cases.waves)
}


def is_case_file(case):
    """True when ``case`` names a TOML case file rather than a built-in case."""
    return isinstance(case, str) and case.lower().endswith(".toml")


def case_label(case):
    """Short name of a case argument for file names: the built-in name or the file's stem."""
    return Path(case).stem if is_case_file(case) else case


def build_case(name, given=None):
    """Resolve case parameters and build the Case; ``name`` is a built-in case or the path
    of a TOML case file (which takes no parameters: its values are in the file)."""
    if is_case_file(name):
        if given:
            raise ConfigError(f"unknown setting {sorted(given)[0]!r}: case file {name} takes no "
                              "case parameters (edit the file)")
        return load_case(name)
    if name not in CASES:
        raise ConfigError(f"case = {name!r}: must be one of " + ", ".join(CASES)
                          + ", or a .toml case file")
    spec, builder, _ = CASES[name]
    return builder(resolve(spec, dict(given or {})))
