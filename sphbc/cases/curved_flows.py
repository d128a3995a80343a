"""Built-in cases with a cylinder in a flow (curved walls, :mod:`sphbc.cases.curved`):
``dambreak-cylinder`` (code-to-code, no exact answer) and ``cylinder-array`` (a drag with a
published Stokes-flow value), registered in :data:`sphbc.cases.builtin.CASES`.

* ``dambreak-cylinder``: Buchner's dam break (``dambreak``: H = 0.6 m, a 1.2 m column in a
  3.22 m tank) with a horizontal cylinder on the floor where ``dambreak-obstacle`` has its
  0.24 m block.  Radius R = 0.12 m, the block's half-height, so that the cylinder has the
  block's width and height (its top 6 mm higher, by the gap); centre x 2.40 m, the
  block's centre, so its upstream side is at the block's upstream face 2.28 m.  It rests on the floor with a gap: the centre is
  R + ``floor_gap`` above it.  A circle touching the floor makes a cusp where the floor's
  and the cylinder's walls meet at a point. A cylinder cut by the floor (an arc spliced
  into the tank's polyline) would be one wall with the tank, so its load could not be
  told from the tank's (loads are per wall, :mod:`sphbc.core.loads`), and a case file
  cannot give an arc inside a polyline.  So the cylinder is its own closed wall
  (geometry.cylinder), and the gap is 6 mm = H/100. A lattice point fits under it only
  if it is at least dx/2 from both walls, which needs dx <= gap, so no fluid starts under
  it below resolution 100. The floor's and the cylinder's wall particles never overlap.
  In the surge, fluid is driven into the gap, thinner than dx at the study's resolutions;
  studies/curved/ traces the runs that stop there and runs every scheme with a 30 mm gap.
  Probes ``C0``, ``C45``, ``C90``, ``C135``, ``C180`` lie on its surface at those angles
  [deg] from the upstream side, over the top (C0 faces the surge, C90 is the crest, C180
  is the lee).  They name the cylinder in ``probe_walls``, and the fluid's load on it is
  recorded (``loads``).  ``P1`` is Buchner's sensor on the right wall.  The end time is
  the dam break's 1.8 s; the numerics are the dam break's (the core's defaults).  No water
  touches the cylinder at t = 0, so the ring fill beside curves (:mod:`sphbc.cases.fill`)
  leaves the column as it is.
* ``cylinder-array``: see :func:`_cylinder_array`.
"""
import math

from ..contract.params import Param
from ..errors import ConfigError
from ..geometry import walls as geometry
from .case import Case
from .curved import circle_outline

POSITIVE = dict(low=0.0, open_low=True)
SURFACE_ANGLES = (0, 45, 90, 135, 180)  # [deg] from the upstream side, over the top

DAMBREAK_CYLINDER = {  # H .. column_width: sphbc.cases.builtin.DAMBREAK's (a test checks)
    "H": Param(0.6, "initial water column height [m]", **POSITIVE),
    "tank_length": Param(3.22, "tank length [m] (Buchner 2002)", **POSITIVE),
    "tank_height": Param(1.8, "tank wall height [m]", **POSITIVE),
    "column_width": Param(1.2, "initial water column width [m], against the left wall",
                          **POSITIVE),
    "cylinder_x": Param(2.40, "the cylinder's centre x [m] (the block's centre in "
                        "dambreak-obstacle)", **POSITIVE),
    "cylinder_radius": Param(0.12, "the cylinder's radius R [m] (the block's half-height)",
                             **POSITIVE),
    "floor_gap": Param(0.006, "gap [m] between the floor and the cylinder's bottom (H/100: "
                       "no fluid fits under it below resolution 100)", **POSITIVE, high=0.1),
}


def surface_probes(cx, cy, radius, prefix="C"):
    """{name: (x, y)} of the probes on a cylinder's surface at SURFACE_ANGLES from its
    upstream side (-x), over the top: (cx - R cos a, cy + R sin a)."""
    out = {}
    for deg in SURFACE_ANGLES:
        a = math.radians(deg)
        out[f"{prefix}{deg}"] = (cx - radius * math.cos(a), cy + radius * math.sin(a))
    return out


def _dambreak_cylinder(p):
    H, L, W, top = p["H"], p["tank_length"], p["column_width"], p["tank_height"]
    cx, R, gap = p["cylinder_x"], p["cylinder_radius"], p["floor_gap"]
    if W >= L:
        raise ConfigError(f"column_width = {W}: must be < tank_length = {L}")
    if H >= top:
        raise ConfigError(f"H = {H}: must be < tank_height = {top}")
    if cx - R <= W:
        raise ConfigError(f"cylinder_x = {cx}: must be > column_width + cylinder_radius = "
                          f"{W + R:g} (the cylinder stands downstream of the water column)")
    if cx + R >= L:
        raise ConfigError(f"cylinder_x = {cx}: must be < tank_length - cylinder_radius = "
                          f"{L - R:g} (the cylinder must not touch the right wall)")
    cy = R + gap
    if cy + R >= top:
        raise ConfigError(f"cylinder_radius = {R}: must be < (tank_height - floor_gap) / 2 = "
                          f"{(top - gap) / 2:g}")
    body = geometry.cylinder(cx, cy, R)
    probes = {"P1": (L, 0.160), **surface_probes(cx, cy, R)}
    on_body = {name: body.name for name in probes if name != "P1"}
    case = Case("dambreak-cylinder", p, H, L, top, [geometry.tank(L, top), body],
                [(0.0, 0.0, W, H)], probes, t_end=1.8, obstacles=[circle_outline(cx, cy, R)],
                probe_walls=on_body, loads=(body.name,))
    case.extra.update(centre=(cx, cy), radius=R)
    return case


CYLINDER_ARRAY = {
    "radius": Param(0.02, "cylinder radius R [m] (PySPH lattice_cylinders.py: a = 0.02)",
                    **POSITIVE),
    "cell": Param(0.1, "side L [m] of the square periodic cell (PySPH: L = 0.1); "
                  "resolution = L / dx", **POSITIVE),
    "viscosity": Param(1e-6, "kinematic viscosity nu [m^2/s] (PySPH: nu = a Umax / Re = "
                       "1e-6)", **POSITIVE),
    "body_force": Param(1.5e-7, "body force f [m/s^2] along +x on the fluid (PySPH: fx = "
                        "1.5e-7)", **POSITIVE),
    "t_end_tau": Param(10.0, "end time in Darcy spin-up times tau = L^2 / (K nu (1 - phi)) "
                       "(377 s at the defaults)", **POSITIVE),
}
C0_FACTOR = 20.0  # c0 / U_ref (_cylinder_array says why)


def sangani_acrivos(phi):
    """The Stokes drag per unit length of a square array of cylinders, F / (mu U), at the
    solid fraction ``phi`` = pi R^2 / L^2: 4 pi / (-ln(phi) / 2 - 0.738 + phi - 0.887 phi^2
    + 2.039 phi^3) (Sangani & Acrivos 1982, Int. J. Multiphase Flow 8:193, the dilute series
    after Hasimoto 1959). U is the superficial velocity (flux / L), F = rho f L^2 is the
    drive per cell. It gives 24.81 and 50.76 at phi = 0.1 and 0.2, where their Table 1 has
    24.83 and 51.53 (0.08 % and 1.5 % off: the series' error grows with phi)."""
    phi = float(phi)
    if not 0.0 < phi < math.pi / 4.0:
        raise ValueError(f"phi = {phi!r}: must be in (0, pi/4) (cylinders apart)")
    return 4.0 * math.pi / (-0.5 * math.log(phi) - 0.738 + phi - 0.887 * phi ** 2
                            + 2.039 * phi ** 3)


def solid_fraction(radius, cell):
    """phi = pi R^2 / L^2, the cylinders' share of the plane."""
    return math.pi * radius * radius / (cell * cell)


def _cylinder_array(p):
    """Body-force driven flow through a square periodic array of cylinders (Morris, Fox & Zhu
    1997, J. Comput. Phys. 136:214, as PySPH's ``pysph/examples/lattice_cylinders.py`` @
    1f0b3ab2 runs it): one cylinder of radius R = 0.02 m at
    the centre of a square cell of side L = 0.1 m, periodic in x and y; rho0 = 1000
    (the core's), nu = 1e-6 m^2/s, body force f = 1.5e-7 m/s^2 along +x, g = 0, no-slip,
    from rest.  PySPH's other values (Umax = 5e-5 m/s, Re = a Umax / nu = 1, c0 = 10 Umax,
    tf = 1000 s, 100 x 100 particles, h = dx with the transport-velocity formulation) are
    its own numerics. Ellero & Adams 2011 (IJNME 86:1027) and Adami, Hu & Adams 2013 run
    another geometry (the cylinders between two plates, H = 4a, L = 6a: TrixiParticles'
    periodic_array_of_cylinders_2d.jl, PySPH's periodic_cylinders.py), not this one.

    The published answer: the Stokes drag per unit length of a square array, Sangani &
    Acrivos 1982 (Int. J. Multiphase Flow 8:193), F / (mu U) = 4 pi / (-ln(phi)/2 - 0.738 +
    phi - 0.887 phi^2 + 2.039 phi^3), phi = pi R^2 / L^2 = 0.1257: 30.30
    (:func:`sangani_acrivos`; their Table 1 has 24.83 at phi = 0.1
    and 51.53 at 0.2). U is the superficial velocity (the flux / L), and F = rho f L^2 is
    the force under a mean pressure gradient; :func:`sphbc.analysis.curved.
    cylinder_array_drag` says how the loads compare.  Re = U R / nu is about 1 here.
    Inertia adds O(Re^2) to a symmetric array's drag. U_ref is Sangani & Acrivos' U,
    f L^2 / (K nu) = 4.95e-5 m/s (PySPH's Umax 5e-5). The end time is ``t_end_tau`` Darcy
    spin-up times tau = U / ((1 - phi) f) = L^2 / (K nu (1 - phi)) (du/dt = f - u / tau;
    377 s): 10 tau = 3775 s. The flow is slower than that model: adami at resolution 40
    has its load at 96 % of the drive after 5 tau and 99.5 % after 10 (PySPH stops at
    1000 s, 2.6 tau).

    Numerics (defaults under the run's own, as the shear flows: sphbc.cases.flows): nu,
    alpha = 0, the cubic spline (the laminar term's Laplacian sum, studies/shear). c0 is
    20 U_ref, the core's factor, not PySPH's 10: PySPH's transport-velocity background
    pressure is not this WCSPH. The flow's pressure differences, about rho f L =
    1.5e-5 Pa, are 6 % of rho0 c0^2 at 10 U_ref and 1.5 % at 20. probe_dt is t_end / 1000,
    with a snapshot every t_end / 40.  The fluid fills the cell on the lattice. Within 8 dx
    of the cylinder it is on rings (:mod:`sphbc.cases.fill`), which stay inside the cell
    only while R + 8 dx <= L / 2, i.e. resolution >= 27 at the defaults. Below that the
    rings are cut at the cell's edges and sit unevenly against their periodic images.
    Probes ``front``, ``top``, ``back`` lie on the cylinder; ``gap`` is mid-way between two
    cylinders across the flow (cx, 0), where u peaks.
    """
    R, L, nu, f = p["radius"], p["cell"], p["viscosity"], p["body_force"]
    if 2.0 * R >= L:
        raise ConfigError(f"radius = {R}: must be < cell / 2 = {L / 2:g} (the cylinder inside "
                          "its cell)")
    phi = solid_fraction(R, L)
    K = sangani_acrivos(phi)
    U = f * L * L / (K * nu)
    tau = L * L / (K * nu * (1.0 - phi))
    t_end = p["t_end_tau"] * tau
    c = 0.5 * L
    body = geometry.cylinder(c, c, R)
    probes = {"front": (c - R, c), "top": (c, c + R), "back": (c + R, c), "gap": (c, 0.0)}
    numerics = {"nu": nu, "alpha": 0.0, "c0_factor": C0_FACTOR, "kernel": "cubic",
                "probe_dt": min(10.0, t_end / 1000.0)}
    case = Case("cylinder-array", p, L, L, L, [body], [(0.0, 0.0, L, L)], probes,
                t_end=t_end, g=0.0, body_force=(f, 0.0), U_ref=U, slip="no-slip",
                periodic=((0.0, L), (0.0, L)), numerics=numerics, dt_out=t_end / 40.0,
                obstacles=[circle_outline(c, c, R)], loads=(body.name,),
                probe_walls={k: body.name for k in ("front", "top", "back")})
    case.extra.update(centre=(c, c), radius=R, solid_fraction=phi, tau=tau)
    return case


CURVED_FLOW_CASES = {
    "dambreak-cylinder": (DAMBREAK_CYLINDER, _dambreak_cylinder,
                          "the dam break against a cylinder R = 0.12 m on the floor (6 mm "
                          "gap) at x = 2.40 m; probes C0..C180 on it, P1; loads on it"),
    "cylinder-array": (CYLINDER_ARRAY, _cylinder_array,
                       "body-force driven flow through a square periodic array of cylinders "
                       "(Morris et al. 1997: R = 0.02 m, L = 0.1 m, nu = 1e-6, f = 1.5e-7); "
                       "drag vs Sangani & Acrivos 1982"),
}
