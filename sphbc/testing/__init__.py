"""The conformance kit for boundary schemes (``sphbc.testing``): the hypothesis strategies,
the standard properties and :func:`check_scheme`; see :mod:`.kit`."""
from .kit import (H, RESOLUTION, DX, V_REF, GEOMETRY_KINDS, WALL_HEIGHT, CROSSING_TOL,
    STILL_WATER_TSTAR, STILL_WATER_RESOLUTIONS, STILL_WATER_RMS, SYMMETRY_STEPS,
    SYMMETRY_MIN_STEPS, SYMMETRY_TOL, ROUND_OFF, PHASES, RELAXED_GUARDS, SchemeUnderTest,
    scheme_under_test, Geometry, nearest_wall_points, box, step, block, CANONICAL,
    wall_geometries, particle_blocks, fluid_states, Launch, launches, simulation, advance,
    stage, wall_forces, fluid_fluid_rates, supported_kinds, no_crossing, launch_and_watch,
    still_water, reflection_symmetry, permutation_invariance, momentum, fluid_untouched,
    repulsion, mirror_images, constant_fields, linear_fields, Property, PROPERTIES,
    default_properties, module_independent_examples, check_property, check_scheme)

__all__ = ["H", "RESOLUTION", "DX", "V_REF", "GEOMETRY_KINDS", "WALL_HEIGHT", "CROSSING_TOL", "STILL_WATER_TSTAR", "STILL_WATER_RESOLUTIONS", "STILL_WATER_RMS", "SYMMETRY_STEPS", "SYMMETRY_MIN_STEPS", "SYMMETRY_TOL", "ROUND_OFF", "PHASES", "RELAXED_GUARDS", "SchemeUnderTest", "scheme_under_test", "Geometry", "nearest_wall_points", "box", "step", "block", "CANONICAL", "wall_geometries", "particle_blocks", "fluid_states", "Launch", "launches", "simulation", "advance", "stage", "wall_forces", "fluid_fluid_rates", "supported_kinds", "no_crossing", "launch_and_watch", "still_water", "reflection_symmetry", "permutation_invariance", "momentum", "fluid_untouched", "repulsion", "mirror_images", "constant_fields", "linear_fields", "Property", "PROPERTIES", "default_properties", "module_independent_examples", "check_property", "check_scheme"]
