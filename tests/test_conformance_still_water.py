"""Conformance kit (:mod:`sphbc.testing`): still water keeps hydrostatic pressure, for
every scheme -- the kit's pass threshold (3 % RMS at H/dx 10 and 20) and each scheme's own
band around what it measures, so that a passing scheme's error cannot rise (or a failing
one's fall) unseen.

The cases, findings and helpers are tests/conformance_common.py's."""
import re
import sys

import pytest

from sphbc import testing

from conformance_common import (FACTORIES, band, check_case, parametrize_cases,  # noqa: F401
                                with_kajtar)


@parametrize_cases("still_water")
def test_conformance(scheme, prop, label, params, request, with_kajtar):  # noqa: F811
    """One conformance property for one scheme, by its registered name."""
    check_case(scheme, prop, label, params, request)


# The RMS of (p - rho0 g (eta - y)) / (rho0 g H) in % at t* = 5 (the kit's fixed still-water
# cases, tank 2H), per scheme and H/dx, measured with `python -m pytest -n 0 -s
# tests/test_conformance_still_water.py -k band` (the test prints them); the same every run
# on a machine (fixed cases, no drawn example).  Band: measured -+ 10 % of it.
STILL_WATER_RMS_PERCENT = {
    "adami": {10: 0.90, 20: 0.84},
    "dbc": {10: 0.80, 20: 1.06},
    "kajtar": {10: 6.45, 20: 3.77},
    "liu-shao": {10: 4.98, 20: 2.62},
    "marrone": {10: 0.82, 20: 1.02},
    "mdbc": {10: 0.80, 20: 0.98},
    "mirror": {10: 1.35, 20: 1.18},
    "monaghan": {10: 5.34, 20: 4.81},
}
MARGIN = 0.10  # of the measured value


def still_water_errors(scheme, monkeypatch):
    """{H/dx: RMS in %} of the kit's still-water cases for ``scheme`` (the kit's own
    function, its threshold set below any error so that its message lists them all)."""
    # in the module whose still_water reads it (sphbc.testing may re-export its names)
    monkeypatch.setattr(sys.modules[testing.still_water.__module__], "STILL_WATER_RMS", -1.0)
    with pytest.raises(AssertionError) as err:
        testing.still_water(testing.scheme_under_test(FACTORIES[scheme]), None)
    text = str(err.value).splitlines()[0]
    errors = {int(r): float(e) for e, r in re.findall(r"([\d.]+) % at H/dx (\d+)", text)}
    assert set(errors) == set(testing.STILL_WATER_RESOLUTIONS), text
    return errors


def test_every_scheme_has_its_still_water_band():
    assert set(STILL_WATER_RMS_PERCENT) == set(FACTORIES)


@pytest.mark.parametrize("scheme", sorted(STILL_WATER_RMS_PERCENT))
def test_still_water_error_in_its_band(scheme, monkeypatch):
    """Each scheme's still-water RMS at each resolution lies within 10 % of its measured
    value: a passing scheme's 1 % rising to 2.9 % fails here though the kit passes it."""
    errors = still_water_errors(scheme, monkeypatch)
    print(f"{scheme}: " + ", ".join(f"{e:.2f} % at H/dx {r}" for r, e in errors.items()))
    for resolution, measured in STILL_WATER_RMS_PERCENT[scheme].items():
        low, high = band(measured, MARGIN * measured)
        assert low <= errors[resolution] <= high, (
            f"{scheme}: still-water RMS {errors[resolution]:.2f} % at H/dx {resolution}, "
            f"outside its band [{low:.2f}, {high:.2f}] % (measured {measured:.2f} %)")
