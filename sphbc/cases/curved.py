"""Built-in cases with curved walls (circular arcs, :mod:`sphbc.geometry.arcs`).

* ``cylinder-still``: still water of depth H in the hydrostatic case's open tank with a
  horizontal cylinder of radius ``radius_over_H`` H held fixed, its centre at mid-depth
  (``position`` = "mid-depth") or resting on the floor ("floor": no fluid under the contact,
  reported only).  ``surface_probes`` probes c0, c1, ... sit on its surface at the angles
  2 pi k / n from the +x axis, anticlockwise; the exact pressure there is rho0 g (H - y),
  and the net pressure force on the cylinder is Archimedes' rho0 g pi R^2 upward (the
  mid-depth cylinder, wholly under water).  Settled as the hydrostatic case is (velocities
  relaxed for ``damping_tstar``), run to 10 t*.  The fluid beside the cylinder starts on
  rings (:mod:`sphbc.cases.fill`).  The case sets h = 1.5 dx (``--set h_over_dx=1.3`` gives
  the core's default back): with the Wendland kernel at h = 1.3 dx the square lattice's
  gradient moment -sum_j V_j x_ij dW/dx_i is 0.974, not 1, so the settled water carries a
  pressure gradient 2.6 % steeper than rho0 g -- 2 % of rho0 g H at the floor of a straight
  tank, beyond this case's 1 % -- and 0.997 at 1.5 dx (studies/curved, "h/dx").
"""
import math

import numpy as np

from ..contract.params import Param
from ..core.constants import G
from ..errors import ConfigError
from ..geometry import walls as geometry
from .case import Case

POSITIVE = dict(low=0.0, open_low=True)

CYLINDER_STILL = {
    "H": Param(0.6, "water depth [m]", **POSITIVE),
    "tank_length": Param(1.2, "tank length [m]", **POSITIVE),
    "tank_height": Param(1.0, "tank wall height [m]", **POSITIVE),
    "radius_over_H": Param(1.0 / 6.0, "cylinder radius / H (at resolution = H/dx 60 the "
                           "radius is 10 dx)", low=0.0, open_low=True, high=0.49),
    "position": Param("mid-depth", "the cylinder's centre at mid-depth, or resting on the "
                      "floor", choices=("mid-depth", "floor")),
    "surface_probes": Param(16, "probes evenly round the cylinder's surface, c0 at +x",
                            low=4, high=720),
    "damping_tstar": Param(3.0, "settling phase t* = t sqrt(g/H) (velocities relaxed)",
                           low=0.0),
    "damping_rate_star": Param(10.0, "relaxation rate during settling, in units of sqrt(g/H)",
                               low=0.0),
}


def surface_angles(n):
    """The angles [rad] of ``n`` surface probes, 2 pi k / n."""
    return 2.0 * math.pi * np.arange(int(n)) / int(n)


def circle_outline(cx, cy, radius, n=512):
    """A cylinder's outline as the (n, 2) polygon its inside tests use (the wall itself is
    the exact circle)."""
    a = surface_angles(n)
    return np.stack([cx + radius * np.cos(a), cy + radius * np.sin(a)], 1)


def _cylinder_still(p):
    H, L, top = p["H"], p["tank_length"], p["tank_height"]
    R = p["radius_over_H"] * H
    if H >= top:
        raise ConfigError(f"H = {H}: must be < tank_height = {top}")
    if 2.0 * R >= L:
        raise ConfigError(f"radius_over_H = {p['radius_over_H']}: the cylinder (diameter "
                          f"{2 * R:g} m) must fit in tank_length = {L:g} m")
    cx, cy = 0.5 * L, (0.5 * H if p["position"] == "mid-depth" else R)
    body = geometry.cylinder(cx, cy, R)
    probes = {f"c{k}": (cx + R * math.cos(a), cy + R * math.sin(a))
              for k, a in enumerate(surface_angles(p["surface_probes"]))}
    probes.update({"B": (0.25 * L, 0.0), "S": (L, 0.5 * H)})
    tref = math.sqrt(H / G)
    polygon = circle_outline(cx, cy, R)
    case = Case("cylinder-still", p, H, L, top, [geometry.tank(L, top), body],
                [(0.0, 0.0, L, H)], probes, t_end=10.0 * tref,
                damping_time=p["damping_tstar"] * tref, damping_rate=p["damping_rate_star"] / tref,
                obstacles=[polygon], loads=(body.name,), numerics={"h_over_dx": 1.5})
    case.extra.update(centre=(cx, cy), radius=R)
    return case




TAYLOR_COUETTE = {
    "inner_radius": Param(0.25, "inner cylinder's radius R_i [m]", **POSITIVE),
    "outer_radius": Param(1.0, "outer cylinder's radius R_o [m]", **POSITIVE),
    "omega": Param(1.0, "the inner cylinder's angular velocity [rad/s], anticlockwise",
                   low=0.0, open_low=True),
    "viscosity": Param(1.0, "kinematic viscosity nu [m^2/s]", **POSITIVE),
    "t_end_viscous": Param(3.0, "end time in gap^2 / nu", **POSITIVE),
}


def taylor_couette_exact(r, p):
    """u_theta(r) of steady circular Couette flow, the inner cylinder turning at omega, the
    outer at rest: A r + B / r, A = -omega R_i^2 / (R_o^2 - R_i^2), B = omega R_i^2 R_o^2 /
    (R_o^2 - R_i^2)."""
    ri, ro, w = p["inner_radius"], p["outer_radius"], p["omega"]
    a = -w * ri * ri / (ro * ro - ri * ri)
    b = w * ri * ri * ro * ro / (ro * ro - ri * ri)
    return a * np.asarray(r, float) + b / np.asarray(r, float)


def _taylor_couette(p):
    from ..geometry.motion import Constant, RigidMotion
    from .fill import Region
    ri, ro = p["inner_radius"], p["outer_radius"]
    if ri >= ro:
        raise ConfigError(f"inner_radius = {ri}: must be < outer_radius = {ro}")
    gap, c = ro - ri, ro  # the circles' centre (c, c): the domain [0, 2 R_o]^2
    inner = geometry.cylinder(c, c, ri, name="inner")
    inner.motion = RigidMotion(angle=Constant(p["omega"]), centre=(c, c))
    outer = geometry.round_tank(c, c, ro, name="outer")
    nu = p["viscosity"]
    return Case("taylor-couette", p, gap, 2 * ro, 2 * ro, [outer, inner], [],
                {"mid": (c + 0.5 * (ri + ro), c)},
                t_end=p["t_end_viscous"] * gap * gap / nu, g=0.0, U_ref=p["omega"] * ri,
                L_ref=gap, slip="no-slip", regions=[Region("annulus", c, c, ro, ri)],
                numerics={"nu": nu, "alpha": 0.0}, dt_out=gap * gap / nu / 20.0,
                loads=("inner", "outer"))


CURVED_CASES = {
    "cylinder-still": (CYLINDER_STILL, _cylinder_still,
                       "still water, H = 0.6 m, with a fixed cylinder of radius H/6 at "
                       "mid-depth; probes c0.. on its surface; exact: hydrostatic, Archimedes"),
    "taylor-couette": (TAYLOR_COUETTE, _taylor_couette,
                       "fluid between concentric circles, R_i = 0.25 m turning at 1 rad/s, "
                       "R_o = 1 m at rest, nu = 1, g = 0; resolution = gap / dx; exact: "
                       "u_theta = A r + B / r"),
}
