"""Built-in cases whose walls move by a prescribed rigid motion (:mod:`sphbc.core.moving`),
registered in :data:`sphbc.cases.builtin.CASES`.

* ``accelerated-tank``: the hydrostatic case's tank (1.2 m, water 0.6 m deep, wall height
  1 m), settled as that case is (velocities relaxed for t* < 3), then accelerated upward in
  the lab frame -- the tank's walls move, gravity stays on -- with a = ``acceleration`` g
  reached under a half-cosine ramp over ``ramp_time`` (no jump in a, so no pressure wave
  from the start; :class:`sphbc.geometry.motion.Accelerating`), starting at t* =
  ``start_tstar``.  Once the ramp is over the exact pressure is hydrostatic with g + a,
  p = rho0 (g + a) (eta - y'), y' the height above the moving floor
  (:func:`sphbc.analysis.moving.accelerated_tank_error`).  TrixiParticles'
  ``accelerated_tank_2d`` runs the same test without gravity.  The probes B (floor centre)
  and S (right wall at mid-depth) ride with the tank (``Case.probe_walls``); the tank is
  the case's frame (the delta-SPH hydrostatic term uses g + a).
* ``piston``: a piston wavemaker (the wall ``paddle``, x = 0 at rest) in a flume of still
  depth d = ``H``; the wave number k = ``kd`` / d, the period from the dispersion relation
  omega^2 = g k tanh kd, the stroke S from Biesel's transfer function H_w / S =
  2 (cosh 2kd - 1) / (sinh 2kd + 2kd) for the wave height H_w = ``wave_height`` d
  (Dean & Dalrymple 1991, ch. 6).  The paddle moves x = (S/2) r(t) sin(omega t), r the
  half-cosine ramp over ``ramp_periods`` periods, from t* = ``start_tstar`` (after a settling
  phase as the hydrostatic case's).  The floor runs ``back`` d behind the paddle, so that
  the paddle never leaves it.  The flume is ``length`` d long: a disturbance at the
  shallow-water speed sqrt(g d) (faster than any linear wave component) leaves the paddle at
  the start, is reflected at the far end and reaches the gauge at 3 d after period 7
  (27 d at kd = 1); the gauges at 2 d and 3 d read the free surface from the snapshots
  (:func:`sphbc.analysis.moving.surface_height`), taken every period / 40.  The case sets
  h = 1.5 dx and alpha = 0.01 (``--set h_over_dx=1.3 --set alpha=0.02`` gives the core's
  defaults back): at h = 1.3 dx the Wendland kernel's sums make gravity waves 5-9 % too
  fast, so the flume's wave comes out 8 % long and, by Biesel's H/S for that wave number,
  7 % low, at every resolution; the artificial viscosity damps it along the flume
  (studies/waves).
* ``moving-square``: SPHERIC benchmark 6 at Re = 100: a square of side D = 1 m (= H, so
  the resolution is D/dx) in a closed 10 D x 5 D box, its centre from (1.5, 2.5) along +x
  with the benchmark's motion (the reference series ``spheric_test6_moving_square_motion.csv``
  with its own velocity and acceleration columns: 0 to U = 1 m/s by t ~ 1.2 s), g = 0,
  nu = U D / Re; numerics as the shear flows' (alpha 0, c0 = 10 U, the cubic spline).  The
  drag coefficient Cd = -F_x / (0.5 rho0 U^2 D) from the loads on the square
  (:mod:`sphbc.core.loads`) against ``spheric_test6_moving_square_Re100.csv``.  Probes
  ``lead0``, ``lead1``, ... and ``trail0``, ... ride with the square on the faces it moves
  towards (x = 2 at t = 0) and away from (x = 1), ``face_points`` of each evenly from
  y = 2 to 3, corners included.  They give the pressure drag also as the integral of the
  probed pressure over those faces (:func:`sphbc.analysis.moving.surface_drag`), which a
  uniform pressure leaves unchanged, as it leaves the continuum's force; the pair sums'
  load does not (docs/physics.md, Loads on a body).
* ``sloshing``: SPHERIC benchmark 10's tank (900 x 508 mm, 93 mm of water) rolled about the
  bottom centre at the lateral-impact period 0.85 T1 = 1.6295 s.  The measured roll-angle
  series is not in the reference data, so the roll is harmonic with amplitude
  ``roll_deg`` -- 4 degrees is our reading of the value quoted for this test, not checked
  against the benchmark's files (the PDF states none) -- under a half-cosine ramp over one
  period; sensor 1 on the left wall at the still-water level rides with the tank.  The
  tank's length is no multiple of dx = H / resolution (0.9 / 0.093 = 9.68), so the water's
  columns are spread over it (``Case.fill`` = "fit"): on the dx lattice the last column
  stood 0.27 dx from the right wall at H/dx 10 and monaghan's repulsion threw it out in the
  first step.  c0 = 40 sqrt(g H) (``c0_factor``; Marrone et al. 2011's choice for impacts):
  with the core's 20 the waves' impacts on the walls and the roof changed the density by
  more than the guard's 10 % within three periods for every scheme at H/dx 20
  (studies/moving/).
"""
import math

import numpy as np

from ..contract.params import Param
from ..core.constants import G
from ..errors import ConfigError
from ..geometry import walls as geometry
from ..geometry.motion import Accelerating, Harmonic, Ramped, RigidMotion
from .case import Case

POSITIVE = dict(low=0.0, open_low=True)

ACCELERATED_TANK = {
    "H": Param(0.6, "water depth [m]", **POSITIVE),
    "tank_length": Param(1.2, "tank length [m]", **POSITIVE),
    "tank_height": Param(1.0, "tank wall height [m] (the water stays 0.6 m deep)", **POSITIVE),
    "acceleration": Param(1.0, "the tank's upward acceleration once ramped, in units of g",
                          low=0.0, high=5.0),
    "ramp_time": Param(0.1, "the half-cosine ramp of the acceleration [s]", **POSITIVE),
    "start_tstar": Param(4.0, "start of the motion, t* = t sqrt(g/H) (after the settling)",
                         low=0.0),
    "window_tstar": Param(4.0, "the measuring window after the ramp, in t*", **POSITIVE),
    "damping_tstar": Param(3.0, "settling phase in t* (velocities relaxed as in hydrostatic)",
                           low=0.0),
    "damping_rate_star": Param(10.0, "relaxation rate during settling, in units of sqrt(g/H)",
                               low=0.0),
}


def _accelerated_tank(p):
    H, L, top = p["H"], p["tank_length"], p["tank_height"]
    if H >= top:
        raise ConfigError(f"H = {H}: must be < tank_height = {top}")
    tref = math.sqrt(H / G)
    if p["damping_tstar"] > p["start_tstar"]:
        raise ConfigError(f"damping_tstar = {p['damping_tstar']}: must be <= start_tstar = "
                          f"{p['start_tstar']} (the tank is settled before it moves)")
    start = p["start_tstar"] * tref
    tank = geometry.tank(L, top)
    tank.motion = RigidMotion(y=Accelerating(p["acceleration"] * G, p["ramp_time"]),
                              start=start)
    probes = {"B": (0.5 * L, 0.0), "S": (L, 0.5 * H)}
    return Case("accelerated-tank", p, H, L, top, [tank], [(0.0, 0.0, L, H)], probes,
                t_end=start + p["ramp_time"] + p["window_tstar"] * tref,
                damping_time=p["damping_tstar"] * tref,
                damping_rate=p["damping_rate_star"] / tref, frame=tank.name,
                probe_walls={"B": tank.name, "S": tank.name})


PISTON = {
    "H": Param(0.5, "still water depth d [m]", **POSITIVE),
    "kd": Param(1.0, "k d of the generated wave (intermediate depth)", **POSITIVE),
    "wave_height": Param(0.1, "target wave height H_w / d (sets the stroke by Biesel)",
                         **POSITIVE),
    "length": Param(27.0, "flume length from the paddle to the far wall, in d", low=4.0),
    "back": Param(0.2, "floor behind the paddle at rest, in d", **POSITIVE),
    "tank_height": Param(1.5, "wall height, in d", low=1.0, open_low=True),
    "ramp_periods": Param(2.0, "half-cosine ramp of the paddle motion, in periods", **POSITIVE),
    "periods": Param(7.0, "periods run after the start (the wave height is measured over "
                     "periods 4 to 7)", **POSITIVE),
    "gauges": Param("2,3", "wave gauges' distances from the paddle at rest, in d (comma "
                    "separated)"),
    "start_tstar": Param(4.0, "start of the paddle motion, t* = t sqrt(g/d)", low=0.0),
    "damping_tstar": Param(3.0, "settling phase in t* (velocities relaxed)", low=0.0),
    "damping_rate_star": Param(10.0, "relaxation rate during settling, in units of sqrt(g/d)",
                               low=0.0),
}


def wave_period(d, kd):
    """The period [s] of the linear wave of wave number kd / d in depth d."""
    k = kd / d
    return 2.0 * math.pi / math.sqrt(G * k * math.tanh(kd))


def biesel_stroke(kd, wave_height):
    """The piston stroke S (same units as ``wave_height``) that makes a wave of that height
    at k d = ``kd``: S = H_w (sinh 2kd + 2kd) / (2 (cosh 2kd - 1)) (first order, Biesel)."""
    return wave_height * (math.sinh(2 * kd) + 2 * kd) / (2.0 * (math.cosh(2 * kd) - 1.0))


def gauge_distances(p):
    """The piston's gauge distances from the paddle [in d], refused in one line if bad."""
    try:
        out = [float(v) for v in str(p["gauges"]).split(",")]
    except ValueError:
        raise ConfigError(f"gauges = {p['gauges']!r}: must be comma-separated numbers (in d)")
    if not out or any(not 0.0 < g < p["length"] for g in out):
        raise ConfigError(f"gauges = {p['gauges']!r}: each must be > 0 and < length = "
                          f"{p['length']:g} (in d)")
    return out


def _piston(p):
    d, L, top = p["H"], p["length"] * p["H"], p["tank_height"] * p["H"]
    gauge_distances(p)
    if p["damping_tstar"] > p["start_tstar"]:
        raise ConfigError(f"damping_tstar = {p['damping_tstar']}: must be <= start_tstar = "
                          f"{p['start_tstar']} (the flume is settled before the paddle moves)")
    T = wave_period(d, p["kd"])
    stroke = biesel_stroke(p["kd"], p["wave_height"] * d)
    tref = math.sqrt(d / G)
    start = p["start_tstar"] * tref
    paddle = geometry.Wall([(0.0, top), (0.0, 0.0)], name="paddle")
    paddle.motion = RigidMotion(x=Ramped(Harmonic(0.5 * stroke, T), p["ramp_periods"] * T),
                                start=start)
    flume = geometry.Wall([(-p["back"] * d, 0.0), (L, 0.0), (L, top)], name="flume")
    probes = {"paddle": (0.0, 0.5 * d), "end": (L, 0.5 * d)}
    case = Case("piston", p, d, L, top, [paddle, flume], [(0.0, 0.0, L, d)], probes,
                t_end=start + p["periods"] * T, damping_time=p["damping_tstar"] * tref,
                damping_rate=p["damping_rate_star"] / tref, probe_walls={"paddle": "paddle"},
                dt_out=T / 40.0, numerics={"h_over_dx": 1.5, "alpha": 0.01})
    case.extra.update(period=T, stroke=stroke, start=start)
    return case


MOVING_SQUARE = {
    "Re": Param(100.0, "Reynolds number U D / nu (the benchmark's reference: 100)", **POSITIVE),
    "t_end": Param(8.0, "end time [s] (= t U / D; the reference series ends at 8)",
                   **POSITIVE),
    "face_points": Param(21, "probes on each of the square's leading and trailing faces "
                         "(the surface pressure drag)", low=2, high=201),
}
SQUARE_MOTION = "spheric_test6_moving_square_motion.csv"  # the benchmark's motion series


def _moving_square(p):
    from ..geometry.motion_spec import tabulated_from_spec
    D, L, W = 1.0, 10.0, 5.0
    try:
        along = tabulated_from_spec({"form": "tabulated", "file": SQUARE_MOTION,
                                     "position": "displ", "velocity": "vel",
                                     "acceleration": "acc"}, "moving-square motion")
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    square = geometry.rectangle(1.0, 2.0, 2.0, 3.0, name="square")
    square.motion = RigidMotion(x=along, centre=(1.5, 2.5))
    probes = {"front": (1.0, 2.5), "back": (2.0, 2.5)}
    n = int(p["face_points"])
    for k, y in enumerate(np.linspace(2.0, 3.0, n)):
        probes[f"lead{k}"] = (2.0, float(y))
        probes[f"trail{k}"] = (1.0, float(y))
    nu = 1.0 * D / p["Re"]
    case = Case("moving-square", p, D, L, W, [geometry.box(L, W), square],
                [(0.0, 0.0, L, W)], probes, t_end=p["t_end"], g=0.0, U_ref=1.0, L_ref=D,
                slip="no-slip", obstacles=[square.points.copy()], dt_out=0.5,
                probe_walls={name: "square" for name in probes}, loads=("square",),
                numerics={"nu": nu, "alpha": 0.0, "c0_factor": 10.0, "kernel": "cubic",
                          "probe_dt": 0.01})
    return case


SLOSHING = {
    "H": Param(0.093, "water depth [m] (the benchmark's low filling)", **POSITIVE),
    "tank_length": Param(0.9, "tank length [m]", **POSITIVE),
    "tank_height": Param(0.508, "tank height [m] (closed at the top)", **POSITIVE),
    "period": Param(1.6295, "roll period [s] (0.85 T1, the lateral water impact)", **POSITIVE),
    "roll_deg": Param(4.0, "roll amplitude [degrees] (see the module docstring)",
                      low=0.0, open_low=True, high=30.0),
    "periods": Param(5.0, "roll periods run", **POSITIVE),
}


def _sloshing(p):
    H, L, top, T = p["H"], p["tank_length"], p["tank_height"], p["period"]
    if H >= top:
        raise ConfigError(f"H = {H}: must be < tank_height = {top}")
    tank = geometry.box(L, top)
    tank.motion = RigidMotion(angle=Ramped(Harmonic(math.radians(p["roll_deg"]), T), T),
                              centre=(0.5 * L, 0.0))
    probes = {"sensor1": (0.0, H)}
    return Case("sloshing", p, H, L, top, [tank], [(0.0, 0.0, L, H)], probes,
                t_end=p["periods"] * T, frame=tank.name, probe_walls={"sensor1": tank.name},
                dt_out=T / 20.0, fill="fit", numerics={"c0_factor": 40.0})


MOVING_CASES = {
    "accelerated-tank": (ACCELERATED_TANK, _accelerated_tank,
                         "the hydrostatic tank, settled, then accelerated upward at g (ramped "
                         "over 0.1 s) in the lab frame; exact: hydrostatic with g + a"),
    "piston": (PISTON, _piston,
               "piston wavemaker, d = 0.5 m, kd = 1, wave height 0.1 d by Biesel's stroke, "
               "gauges at 2 d and 3 d; a 27 d flume"),
    "moving-square": (MOVING_SQUARE, _moving_square,
                      "SPHERIC 6: a square moved through a closed 10 x 5 box at Re = 100 with "
                      "the benchmark's motion; drag against the reference"),
    "sloshing": (SLOSHING, _sloshing,
                 "SPHERIC 10's tank, 93 mm of water, rolled 4 degrees about the bottom centre "
                 "at 1.6295 s; sensor 1 rides with the tank"),
}
