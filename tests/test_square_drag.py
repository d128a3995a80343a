"""The moving square's surface pressure drag (sphbc.analysis.moving.surface_drag) and the
face probes of the ``moving-square`` case it reads."""
import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import needs_reference
from sphbc import api
from sphbc.analysis.moving import SQUARE_REFERENCE, face_probes, square_drag, surface_drag
from sphbc.cases.builtin import build_case
from sphbc.cases.moving import SQUARE_MOTION
from sphbc.errors import ConfigError


def faces_dataset(p_lead, p_trail, ys, rho0=1000.0, U=1.0, D=1.0):
    """A run-like dataset with probes lead0.. and trail0.. at heights ``ys`` whose pressure
    series are the columns of ``p_lead`` and ``p_trail`` (times, points), and a probe
    named otherwise that must be left out."""
    n = len(ys)
    names = [f"lead{k}" for k in range(n)] + ["front"] + [f"trail{k}" for k in range(n)]
    p = np.concatenate([p_lead, np.full((p_lead.shape[0], 1), 1e9), p_trail], axis=1)
    y = np.concatenate([ys, [0.5 * (ys[0] + ys[-1])], ys])
    ds = xr.Dataset({"probe_p": (("probe_time", "probe"), p)},
                    coords={"probe": names, "probe_y": ("probe", y),
                            "probe_time": np.arange(p.shape[0], dtype=float)})
    ds.attrs.update(rho0=rho0, U_ref=U, L_ref=D)
    return ds


@settings(max_examples=50, deadline=None)
@given(p0=st.floats(-1e5, 1e5), step=st.floats(-1e3, 1e3), slope=st.floats(-1e3, 1e3),
       n=st.integers(2, 41), rho0=st.floats(1.0, 2000.0), U=st.floats(0.1, 10.0))
def test_a_uniform_pressure_adds_no_drag_and_a_pressure_step_its_force(p0, step, slope, n,
                                                                       rho0, U):
    """p_lead = p0 + step + slope y and p_trail = p0 + slope y over the faces y in [2, 3]:
    Cd = step D / (0.5 rho0 U^2 D) whatever p0 and the slope (the trapezoidal rule is exact
    for a linear profile)."""
    ys = np.linspace(2.0, 3.0, n)
    lead = (p0 + step + slope * ys)[None, :].repeat(3, axis=0)
    trail = (p0 + slope * ys)[None, :].repeat(3, axis=0)
    cd = surface_drag(faces_dataset(lead, trail, ys, rho0=rho0, U=U))
    expect = step * 1.0 / (0.5 * rho0 * U * U * 1.0)
    scale = (abs(p0) + abs(step) + 3 * abs(slope)) / (0.5 * rho0 * U * U)
    np.testing.assert_allclose(cd, expect, rtol=0, atol=1e-12 * max(scale, 1.0))


def test_the_faces_are_integrated_in_index_order_not_name_order():
    """lead10 comes after lead9 (not after lead1): a profile that is 1 on the upper half of
    the leading face only gives half a face's force."""
    ys = np.linspace(2.0, 3.0, 11)
    lead = np.where(ys >= 2.5, 1.0, 0.0)[None, :]
    cd = surface_drag(faces_dataset(lead, np.zeros_like(lead), ys, rho0=2.0, U=1.0))
    # the trapezoidal rule over 11 points of a step at 2.5: 0.5 + half a panel
    assert cd[0] == pytest.approx(0.55, abs=1e-12)
    assert face_probes(faces_dataset(lead, lead, ys), "lead")[-2:] == ["lead9", "lead10"]


def test_no_face_probes_no_surface_drag():
    ds = faces_dataset(np.zeros((2, 2)), np.zeros((2, 2)), np.array([2.0, 3.0]))
    assert surface_drag(ds.sel(probe=["front"])) is None


def test_the_moving_square_case_has_face_probes_that_ride_with_it():
    needs_reference(SQUARE_MOTION)
    case = build_case("moving-square", {"face_points": 5})
    for face, x in (("lead", 2.0), ("trail", 1.0)):  # the square spans 1 <= x <= 2 at t = 0
        pts = [case.probes[f"{face}{k}"] for k in range(5)]
        assert [p[0] for p in pts] == [x] * 5
        np.testing.assert_allclose([p[1] for p in pts], np.linspace(2.0, 3.0, 5))
        assert all(case.probe_walls[f"{face}{k}"] == "square" for k in range(5))
    assert "lead5" not in case.probes
    with pytest.raises(ConfigError, match="face_points"):
        build_case("moving-square", {"face_points": 1})


@pytest.mark.slow
def test_the_faces_read_the_start_up_drag_of_the_reference():
    """The start-up's drag (t in [0.3, 0.7] s, the added mass of the accelerating square:
    a mean Cd of 6.58 in the reference) from the face probes riding with the square, adami
    at D/dx 16 with c0 = 20 U and shifting (the study's settings): within 5 % of the
    reference's mean."""
    needs_reference(SQUARE_MOTION)
    needs_reference(SQUARE_REFERENCE)
    ds = api.run("moving-square", scheme="adami", resolution=16, t_end=0.8, progress=False,
                 settings={"c0_factor": 20.0, "shifting": 4.0})
    d = square_drag(ds, 0.3, 0.7)
    assert d["ref_mean"] == pytest.approx(6.577, abs=1e-3)
    assert abs(d["surface_mean"] / d["ref_mean"] - 1.0) < 0.05, d["surface_mean"]
