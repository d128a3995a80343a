"""Conformance kit (:mod:`sphbc.testing`), property by property: No fluid particle crosses a
wall: every scheme's no_crossing case.

The cases, findings and helpers are tests/conformance_common.py's."""
from conformance_common import check_case, parametrize_cases, with_kajtar  # noqa: F401


@parametrize_cases("no_crossing")
def test_conformance(scheme, prop, label, params, request, with_kajtar):  # noqa: F811
    """One conformance property for one scheme, by its registered name."""
    check_case(scheme, prop, label, params, request)
