"""The kit on a curved wall: a tank with a submerged cylinder (:func:`cylinder_tank`), fluid
launched at the cylinder (:func:`cylinder_launches`) and still water round it, for the
schemes that declare ``curved-walls``.  Their own geometry kind, so that the straight-wall
properties keep their examples."""
import math

import numpy as np
from hypothesis import strategies as st

from ..cases.builtin import build_case
from ..geometry.walls import cylinder, tank
from .problems import DX, H, Geometry, V_REF, WALL_HEIGHT
from .runs import STILL_WATER_TSTAR, hydrostatic_rms, launch_and_watch
from .strategies import launched, particle_blocks

CURVED_KINDS = ("cylinder",)
STILL_WATER_CURVED_RESOLUTIONS = (24,)  # H/dx: the cylinder's radius H/6 is 4 dx
STILL_WATER_CURVED_RMS = 0.03             # as still_water's


def cylinder_tank(length, cx, cy, radius):
    """An open tank of the kit's wall height with a submerged cylinder (fluid outside)."""
    return Geometry("cylinder", [tank(length, WALL_HEIGHT), cylinder(cx, cy, radius)],
                    length, WALL_HEIGHT)


@st.composite
def cylinder_tanks(draw):
    """A tank 10-16 dx long with a cylinder of radius 1.5-4 dx, its surface 1.5-4 dx clear
    of the floor and at least 1.5 dx clear of each side wall."""
    length = draw(st.floats(10.0, 16.0)) * DX
    radius = draw(st.floats(1.5, min(4.0, 0.5 * length / DX - 1.5))) * DX
    cx = draw(st.floats(radius / DX + 1.5, length / DX - radius / DX - 1.5)) * DX
    cy = radius + draw(st.floats(1.5, 4.0)) * DX
    return cylinder_tank(length, cx, cy, radius)


@st.composite
def cylinder_launches(draw, geometry, max_speed=2.0):
    """A jittered block (:func:`particle_blocks`) launched at a random point of the
    cylinder (any angle round it) from 0.25 to 3 dx off it, at up to ``max_speed``
    sqrt(gH), within 85 degrees of the surface normal, in still air (p = 0, rho = rho0):
    :func:`sphbc.testing.launches` on the arc."""
    arc = draw(st.sampled_from([arc for _, _, arc in geometry.walls[1].pieces()]))
    s_arc = draw(st.floats(0.0, 1.0)) * arc.length
    target = np.array([float(v) for v in arc.point(s_arc)])
    n = np.array([float(v) for v in arc.normal(s_arc)])
    t = np.array([n[1], -n[0]])
    distance = draw(st.floats(0.25, 3.0)) * DX
    speed = draw(st.floats(0.0, max_speed)) * V_REF
    angle = draw(st.floats(-85.0, 85.0)) * math.pi / 180.0
    s, d = draw(particle_blocks())
    s = s - 0.5 * (s.max() + s.min())
    return launched(geometry, target, n, t, distance, s, d, speed, angle)


def no_crossing_curved(sut, data):
    """:func:`no_crossing` at a curved wall: fluid launched at a submerged cylinder
    (:func:`cylinder_launches`: any point round it, 0.25-3 dx off, up to 2 sqrt(gH),
    within 85 degrees of its normal) never ends a step behind a wall (the cylinder's exact
    circle or the tank's)."""
    geometry = data.draw(cylinder_tanks(), label="geometry")
    launch_and_watch(sut, geometry, data.draw(cylinder_launches(geometry), label="launch"))


def still_water_curved(sut, data):
    """:func:`still_water` round a cylinder: the ``cylinder-still`` case (H = 0.6 m, tank
    2H, cylinder of radius H/6 at mid-depth, fluid beside it on rings, the case's numerics)
    at the fixed H/dx 24 (a radius of 4 dx): RMS of (p - rho0 g (eta - y)) / (rho0 g H)
    <= 3 % at t* = 5.  Fixed, not drawn; one resolution, to keep the kit's cost."""
    errors = {}
    for resolution in STILL_WATER_CURVED_RESOLUTIONS:
        case = build_case("cylinder-still", {"H": H, "tank_length": 2.0 * H})
        errors[resolution] = hydrostatic_rms(sut, case, case.numerics, resolution,
                                             "still water round a cylinder")
    worst = max(errors.values())
    assert worst <= STILL_WATER_CURVED_RMS, (
        f"hydrostatic RMS error round a cylinder {100 * worst:.2f} % > "
        f"{100 * STILL_WATER_CURVED_RMS:g} % at t* = {STILL_WATER_TSTAR:g} ("
        + ", ".join(f"{100 * e:.2f} % at H/dx {r}" for r, e in errors.items()) + ")")
