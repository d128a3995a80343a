"""Conformance kit (:mod:`sphbc.testing`), property by property: The opt-in field properties:
mirror images, constant and linear fields reproduced by the virtual particles.

The cases, findings and helpers are tests/conformance_common.py's."""
from conformance_common import check_case, parametrize_cases, with_kajtar  # noqa: F401


@parametrize_cases("mirror_images", "constant_fields", "linear_fields")
def test_conformance(scheme, prop, label, params, request, with_kajtar):  # noqa: F811
    """One conformance property for one scheme, by its registered name."""
    check_case(scheme, prop, label, params, request)
