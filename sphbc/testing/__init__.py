"""The conformance kit for boundary schemes (``sphbc.testing``): hypothesis strategies and
the standard properties.

Needs hypothesis (``pip install "sphbc[test]"`` or ``pip install hypothesis``).  A
scheme author gets every property with one test::

    from sphbc.testing import check_scheme

    def test_my_scheme_conforms():
        check_scheme("my-scheme")              # a registered scheme name ...
        # check_scheme(MyScheme, {"gain": 2})  # ... or a factory and its parameters

:func:`check_scheme` runs each property of :data:`PROPERTIES` that applies
(:func:`default_properties`) as a hypothesis test and raises one AssertionError
naming every property that failed, with its falsifying example.
:func:`check_property` runs one.  Examples are derandomised (the same on every
run) and their number follows the loaded hypothesis profile: a property's
``examples`` is its count at 25 ``max_examples`` (the suite's ``ci`` profile),
scaled with the profile; ``max_examples=`` overrides it.

Problems are small: water depth H = 0.6 m at H/dx = 10 (:data:`H`, :data:`DX`),
the core's default numerics, walls from :func:`wall_geometries` -- a box (an
open tank), a step in the floor (a concave and a sharp convex corner) or a tank
with a submerged sharp-edged block.  A scheme that refuses a geometry with
:class:`sphbc.errors.ConfigError` at setup (``mirror`` refuses sharp edges) is
tested on the others.  ``wall_velocity`` runs a Couette start-up in a periodic
channel a few dx wide (:mod:`sphbc.testing.couette`), for the schemes that declare
no-slip, wall-velocity and periodic (their registry entry's features, or
``features=`` for a factory the registry does not know); ``no_crossing_curved``,
``still_water_curved`` and ``reflection_symmetry_curved`` run at a submerged cylinder
(:mod:`sphbc.testing.curved`) for those that declare curved-walls.

The strategies (:func:`wall_geometries`, :func:`particle_blocks`,
:func:`fluid_states`, :func:`launches`, :func:`couette_starts`) are public, for an
author's own properties.
"""
from .problems import (H, RESOLUTION, DX, V_REF, GEOMETRY_KINDS, WALL_HEIGHT, CROSSING_TOL,
    SchemeUnderTest, scheme_under_test, registered_features, Geometry, nearest_wall_points,
    box, step, block, CANONICAL, simulation, advance, stage, wall_forces, fluid_fluid_rates,
    supported_kinds)
from .strategies import (wall_geometries, particle_blocks, fluid_states, Launch, launches,
    couette_starts)
from .couette import (COUETTE_RESOLUTIONS, COUETTE_KERNELS, COUETTE_TVISC, CouetteStart,
    CouetteRun, smallest_period, couette_case, couette_run)
from .properties import (STILL_WATER_TSTAR, STILL_WATER_RESOLUTIONS, STILL_WATER_RMS,
    SYMMETRY_STEPS, SYMMETRY_MIN_STEPS, SYMMETRY_TOL, ROUND_OFF, RELAXED_GUARDS,
    WALL_VELOCITY_TOL, WALL_VELOCITY_DRAG, WALL_VELOCITY_FEATURES, wall_velocity,
    no_crossing, launch_and_watch, still_water, reflection_symmetry,
    permutation_invariance, momentum, fluid_untouched, repulsion, mirror_images,
    constant_fields, linear_fields, Property, PROPERTIES, default_properties)
from .kit import (PHASES, module_independent_examples, check_property, check_scheme)

__all__ = [
    "H",
    "RESOLUTION",
    "DX",
    "V_REF",
    "GEOMETRY_KINDS",
    "WALL_HEIGHT",
    "CROSSING_TOL",
    "SchemeUnderTest",
    "scheme_under_test",
    "registered_features",
    "Geometry",
    "nearest_wall_points",
    "box",
    "step",
    "block",
    "CANONICAL",
    "simulation",
    "advance",
    "stage",
    "wall_forces",
    "fluid_fluid_rates",
    "supported_kinds",
    "wall_geometries",
    "particle_blocks",
    "fluid_states",
    "Launch",
    "launches",
    "couette_starts",
    "COUETTE_RESOLUTIONS",
    "COUETTE_KERNELS",
    "COUETTE_TVISC",
    "CouetteStart",
    "CouetteRun",
    "smallest_period",
    "couette_case",
    "couette_run",
    "STILL_WATER_TSTAR",
    "STILL_WATER_RESOLUTIONS",
    "STILL_WATER_RMS",
    "SYMMETRY_STEPS",
    "SYMMETRY_MIN_STEPS",
    "SYMMETRY_TOL",
    "ROUND_OFF",
    "RELAXED_GUARDS",
    "WALL_VELOCITY_TOL",
    "WALL_VELOCITY_DRAG",
    "WALL_VELOCITY_FEATURES",
    "no_crossing",
    "launch_and_watch",
    "still_water",
    "reflection_symmetry",
    "permutation_invariance",
    "momentum",
    "fluid_untouched",
    "repulsion",
    "mirror_images",
    "constant_fields",
    "linear_fields",
    "wall_velocity",
    "Property",
    "PROPERTIES",
    "default_properties",
    "PHASES",
    "module_independent_examples",
    "check_property",
    "check_scheme",
]
