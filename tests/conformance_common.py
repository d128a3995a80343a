"""What the conformance test files share: the schemes under test (every registered one and
the example plugin ``kajtar``, loaded from the source tree), the opt-in properties, the
findings (strict xfails), the parametrised cases and the check of one case.

The kit's cases are split by property over tests/test_conformance_*.py so that
pytest-xdist's workers (``--dist loadfile``: one file per worker) share them; the kit's own
tests (each property can fail, the catalogue, fixed-example findings) stay in
tests/test_conformance.py."""
import importlib
import sys
from pathlib import Path

import pytest

import sphbc
from sphbc import testing

from conftest import Finding, known_finding

EXAMPLE_PLUGIN = Path(__file__).resolve().parent.parent / "studies" / "example-plugin"


def load_example_plugin():
    """The example plugin's module, imported from the source tree (CI does not install it)."""
    if str(EXAMPLE_PLUGIN) not in sys.path:
        sys.path.insert(0, str(EXAMPLE_PLUGIN))
    return importlib.import_module("sphbc_kajtar")


kajtar = load_example_plugin()
FACTORIES = {name: info.factory for name, info in sphbc.load_schemes().items()}
FACTORIES["kajtar"] = kajtar.KajtarBoundary
PARAM_SPECS = {name: info.params for name, info in sphbc.load_schemes().items()}
PARAM_SPECS["kajtar"] = kajtar.PARAMS

# opt-in properties (testing.default_properties leaves them out): scheme -> [(property,
# parameter label, scheme parameters)]
MLS_UNGUARDED = {"interpolation": "mls", "mls_min_det": 0.0, "mls_max_gain": 1e6}
OPT_IN = {
    "mirror": [("mirror_images", "default", {}), ("mirror_images", "no-slip", {"slip": "no-slip"}),
               ("constant_fields", "default", {})],
    "mdbc": [("wall_velocity", "ghost", {"velocity": "ghost"})],
    "liu-shao": [("constant_fields", "default", {}),
                 ("linear_fields", "mls", {"interpolation": "mls"}),
                 ("linear_fields", "mls-unguarded", MLS_UNGUARDED)],
}


def band(measured, margin):
    """(low, high) = measured -+ margin: a recorded band whose lower bound sits below the
    measured value by a stated margin (not at the pass threshold), so that an improvement
    beyond the margin is flagged as well as a worsening."""
    return (measured - margin, measured + margin)


# Properties a scheme violates with its documented defaults (strict xfails: the check still
# runs and the suite fails the day the scheme meets it -- then delete the entry -- or the day
# it fails otherwise: another message, or a first failing example's measured value outside
# the finding's band, conftest.known_finding).  Measured with
# `python -m pytest -n 0 -rx tests/test_conformance_<property>.py` (ci profile); the message
# is the first failing example's.  Examples are derandomised and independent of the loaded
# modules (testing.module_independent_examples).  Each band is the measured value -+ a stated
# margin (:func:`band`).
RMS = r"hydrostatic RMS error (\S+) % > 3 %"
CROSSED = r"^particle \d+ is (\S+) dx behind a wall"
# monaghan's r^-12 force throwing a particle launched at rest close to a wall past the speed
# guard: the band (-+ 25 %) is on the measured time the run diverges (an output), not on
# the launch distance (an input of the drawn example)
MONAGHAN_THROWN = (r"^run diverged \(speed\) at t = (\S+) s: \d+ particle\(s\) launched at ",
                   band(0.0004019, 0.25 * 0.0004019))
REFLECTED_CYLINDER = r"^reflected cylinder: after up to 20 steps [a-z]+ differs by (\S+) "
COUETTE = r"^row-averaged u misses the Couette series by (\S+) % of U > 2 %"
# dbc and mdbc (its velocity = wall default: DualSPHysics' SlipMode 1) share the wall
# particles' velocity, so their start-ups are the same to the digits shown
WALL_PARTICLES_AT_WALL_VELOCITY = (
    "measured 8.77 % of U at 8 across (the first example: the top plate at +U, cubic "
    "spline), 7.04 % at 10, 5.88 % at 12 (error x N = 0.70: first order in dx; the same "
    "with Wendland), the row next to the plate at 0.833 U where the series has 0.920 U: "
    "the fluid lags the plate.  The wall particles at v_w in the viscous sums make a "
    "no-slip wall 0.57 dx behind each wall line: the series of a channel 1.14 dx wider "
    "fits the rows to 0.05 % of U (the same fit gives adami 0.03 dx)")
FINDINGS = {
    # still water: fixed cases (H/dx 10 and 20, tank 2H, t* = 5, the same every run); the
    # finding's band is on the worst case's RMS in % -+ 10 % of it; each resolution's own
    # value has its band in tests/test_conformance_still_water.py (STILL_WATER_RMS_PERCENT)
    ("monaghan", "still_water", "default"): Finding(
        "measured RMS 5.34 % at H/dx 10, 4.81 % at H/dx 20 (> 3 %, t* = 5): no wall "
        "pressure, the truncated kernel next to the wall disturbs the pressure", RMS,
        band(5.34, 0.53)),
    ("liu-shao", "still_water", "default"): Finding(
        "measured RMS 4.98 % at H/dx 10 (> 3 %), 2.62 % at H/dx 20 (t* = 5): the repulsion "
        "(coef 0.01) holds the first row about 1.2 dx off every wall, a large part of the "
        "depth at H/dx 10; not the t = 0 kick: with scheme.startup_tstar = 0.5 it is 4.79 % "
        "/ 2.15 %", RMS, band(4.98, 0.50)),
    ("kajtar", "still_water", "default"): Finding(
        "measured RMS 6.45 % at H/dx 10, 3.77 % at H/dx 20 (> 3 %, t* = 5): no wall "
        "pressure, the boundary force holds the fluid ~1.2 dx off the wall", RMS,
        band(6.45, 0.65)),
    # no crossing: launches anywhere along the floor and the block faces, examples
    # independent of the loaded modules; the crossing depth of a grazing particle is a
    # chaotic output: its band is wide (a factor ~3 either side)
    ("adami", "no_crossing", "default"): Finding(
        "measured: 8 particles launched along the floor at 1.98 sqrt(gH), 85 deg off the "
        "normal, reach a step's face; one ends 0.00106 dx inside it after 130 steps (a "
        "pressure-only wall; the 0.1 rho0 g H offset does not hold a fast grazing particle)",
        CROSSED, (1e-4, 0.005)),
    ("marrone", "no_crossing", "default"): Finding(
        "measured: the same launch as adami's; a particle ends 0.00619 dx inside the step's "
        "face after 300 steps (ghost pressure only, free slip)", CROSSED, (1e-3, 0.02)),
    ("kajtar", "no_crossing", "default"): Finding(
        "measured: 4 particles launched 0.333 dx off the left wall at 1.27 sqrt(gH), 55.8 deg "
        "off the normal, cross the step's face by 0.0145 dx after 114 steps",
        CROSSED, (2e-3, 0.03)),
    ("monaghan", "no_crossing", "default"): Finding(
        "measured: 12 particles at rest 0.305 dx above the floor; the r^-12 force that close "
        "to the wall particles throws them past the relaxed 100 sqrt(gH) guard at t = "
        "0.000402 s (diverged: speed): at 0.61 r0 (r0 = dx/2) Monaghan (1994)'s (r0/r)^12 "
        "is 380",
        *MONAGHAN_THROWN),
    # the curved wall (sphbc.testing.curved): monaghan's launches at a cylinder diverge as at
    # a straight wall (the first drawn example starts a particle at rest 0.25 dx off it)
    ("monaghan", "no_crossing_curved", "default"): Finding(
        "measured: 1 particle at rest 0.25 dx off the cylinder; the r^-12 force throws it "
        "past the relaxed 100 sqrt(gH) guard at t = 0.000402 s (diverged: speed), as at a "
        "straight wall",
        *MONAGHAN_THROWN),
    ("monaghan", "still_water_curved", "default"): Finding(
        "measured RMS 4.85 % at H/dx 24 round the cylinder (> 3 %, t* = 5): no wall "
        "pressure, as in the straight tank",
        r"hydrostatic RMS error round a cylinder (\S+) % > 3 %", band(4.85, 0.49)),
    # reflected at a cylinder: the cylinder's stations and ghost rings are their own mirror
    # images (they start at its top, sphbc.geometry.arc_lattice); the tank floor's are not
    ("liu-shao", "reflection_symmetry_curved", "default"): Finding(
        "measured: the reflected cylinder's runs differ by 0.15 sqrt(gH) after 20 steps.  "
        "The floor's stations are counted from one end of a tank whose length is no "
        "multiple of dx, as in reflection_symmetry (tanks of 15.67 and 12.34 dx: 120 and 96 "
        "virtual particles of the floor and its corners not mirrored, every one of the "
        "cylinder's mirrored; a 10 dx tank: the rates agree to 1e-12)",
        REFLECTED_CYLINDER, band(0.15, 0.25 * 0.15)),
    ("liu-shao", "reflection_symmetry", "default"): Finding(
        "measured: in a step geometry the reflected run's v differs by 0.406 sqrt(gH) after "
        "20 steps.  Stations are counted from one end of a wall whose length is no multiple "
        "of dx, so the mirrored problem has other stations (12.5 dx box: states differ by "
        "0.40 sqrt(gH) after 20 steps; 12 dx box: 1e-15).  (With edge_repulsion = "
        "both-sides the first example diverges at step 2: the edge station's 1/y force "
        "beyond its face, 0.5 dx beside and 0.01 dx above it: 1390 g.)",
        r"^reflected step: after up to 20 steps [a-z]+ differs by (\S+) ", (1e-9, 0.6)),
    # wall velocity: a Couette start-up (t nu / W^2 = 0.2); the band on the first failing
    # example's worst row error in % of U -+ 10 % of it
    ("dbc", "wall_velocity", "default"): Finding(WALL_PARTICLES_AT_WALL_VELOCITY, COUETTE,
                                                 band(8.77, 0.88)),
    ("mdbc", "wall_velocity", "default"): Finding(WALL_PARTICLES_AT_WALL_VELOCITY, COUETTE,
                                                  band(8.77, 0.88)),
    ("liu-shao", "linear_fields", "mls"): Finding(
        "measured: 33 of 53 well-surrounded virtual particles miss the linear field (MLS "
        "falls back to Shepard at its determinant and gain guards), worst error 0.92 of the "
        "change over h; with both guards off (mls-unguarded) it passes",
        r"^linear field not reproduced at \d+ of \d+ well-surrounded virtual particles: "
        r"worst error (\S+) of the change over h", (1e-6, 1.2)),
}


def cases(properties=None):
    """(scheme, property, label, params) of every scheme, its default properties and its
    opt-in ones; only ``properties`` when given."""
    out = []
    for scheme in sorted(FACTORIES):
        for name in testing.default_properties(FACTORIES[scheme]):
            out.append((scheme, name, "default", {}))
        for name, label, params in OPT_IN.get(scheme, []):
            out.append((scheme, name, label, params))
    return [c for c in out if properties is None or c[1] in properties]


def parametrize_cases(*properties):
    """The parametrisation of ``test_conformance`` over the cases of ``properties``."""
    chosen = cases(properties)
    return pytest.mark.parametrize("scheme,prop,label,params", chosen,
                                   ids=[f"{s}-{p}-{lab}" for s, p, lab, _ in chosen])


@pytest.fixture
def with_kajtar():
    """Register the example plugin's scheme as its entry point would (undone afterwards)."""
    kajtar.sphbc_register_schemes(register=sphbc.register_scheme)
    yield
    sphbc.unregister_scheme("kajtar")


def check_case(scheme, prop, label, params, request):
    """One conformance property for one scheme, by its registered name (a strict xfail
    where FINDINGS has the case)."""
    with known_finding(request, FINDINGS.get((scheme, prop, label))):
        testing.check_property(scheme, prop, params)
