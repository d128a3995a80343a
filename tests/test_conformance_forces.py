"""Conformance kit (:mod:`sphbc.testing`), property by property: The wall's forces: momentum
within 2h, the fluid left as it is by the boundary hooks, repulsion pushing away and
reaching no farther than 2h.

The cases, findings and helpers are tests/conformance_common.py's."""
from conformance_common import check_case, parametrize_cases, with_kajtar  # noqa: F401


@parametrize_cases("momentum", "fluid_untouched", "repulsion")
def test_conformance(scheme, prop, label, params, request, with_kajtar):  # noqa: F811
    """One conformance property for one scheme, by its registered name."""
    check_case(scheme, prop, label, params, request)
