"""Conformance kit (:mod:`sphbc.testing`) on a curved wall, for the schemes that declare
``curved-walls``: no fluid launched at a submerged cylinder crosses it, and reflecting the
problem with the cylinder reflects its result (still water round a cylinder:
tests/test_conformance_curved_still.py, a file of its own for pytest-xdist).

The cases, findings and helpers are tests/conformance_common.py's."""
from conformance_common import check_case, parametrize_cases, with_kajtar  # noqa: F401


@parametrize_cases("no_crossing_curved", "reflection_symmetry_curved")
def test_conformance(scheme, prop, label, params, request, with_kajtar):  # noqa: F811
    """One conformance property for one scheme, by its registered name."""
    check_case(scheme, prop, label, params, request)
