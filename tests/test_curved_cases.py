"""The cylinder cases of sphbc.cases.curved_flows, ``dambreak-cylinder`` and ``cylinder-array``.
Each builds, its fluid stays out of the cylinder and at least dx/2 from every wall, its
probes lie on the arc, and a few adami steps record the cylinder's load. The drag measure is
checked against a dataset built by hand, and a case file's [[wall]] cannot carry an arc
(refused in one line)."""
import json
import math

import numpy as np
import pytest
import xarray as xr

from sphbc import api
from sphbc.analysis.curved import cylinder_array_drag, sangani_acrivos, taylor_couette_torque
from sphbc.cases import build_case
from sphbc.cases.builtin import DAMBREAK
from sphbc.cases.casefile import parse_case
from sphbc.cases.curved_flows import DAMBREAK_CYLINDER, SURFACE_ANGLES
from sphbc.errors import ConfigError
from sphbc.geometry import Wall
from sphbc.geometry.walls import distance_to_walls

RHO0 = 1000.0
# (case, resolution): the dam break at its study's coarse H/dx, the array at L/dx 40
CASES = [("dambreak-cylinder", 20), ("cylinder-array", 40)]


def _fluid(name, resolution):
    case = build_case(name)
    dx = case.H / resolution
    c0 = 20.0 * (case.U_ref or math.sqrt(9.81 * case.H))
    return case, dx, case.initial_fluid(dx, RHO0, c0, case.g)


@pytest.mark.parametrize("name, resolution", CASES)
def test_fluid_starts_outside_the_cylinder_and_half_a_spacing_from_every_wall(name, resolution):
    case, dx, f = _fluid(name, resolution)
    (cx, cy), R = case.extra["centre"], case.extra["radius"]
    assert f.n > 0
    assert np.hypot(f.x - cx, f.y - cy).min() >= R + 0.5 * dx * (1 - 1e-6)
    assert distance_to_walls(f.x, f.y, case.walls).min() >= 0.5 * dx * (1 - 1e-6)
    assert f.x.min() > 0 and f.x.max() < case.tank_length and f.y.min() > 0


def test_the_arrays_fluid_is_even_across_its_periodic_edges():
    """At L/dx >= 27 the rings beside the cylinder stay inside the cell: no two particles,
    periodic images included, closer than dx/2 (at 20 they are cut at the edges: 0.16 dx)."""
    case, dx, f = _fluid("cylinder-array", 30)
    L = case.params["cell"]
    sx = f.x[:, None] - f.x[None, :]
    sy = f.y[:, None] - f.y[None, :]
    d = np.hypot(sx - L * np.round(sx / L), sy - L * np.round(sy / L))  # nearest images
    np.fill_diagonal(d, np.inf)
    assert d.min() >= 0.5 * dx


@pytest.mark.parametrize("name, resolution", CASES)
def test_surface_probes_lie_on_the_arc(name, resolution):
    case = build_case(name)
    (cx, cy), R = case.extra["centre"], case.extra["radius"]
    on = list(case.probe_walls)
    assert on and all(case.probe_walls[k] == "cylinder" for k in on)
    for k in on:
        x, y = case.probes[k]
        assert math.hypot(x - cx, y - cy) == pytest.approx(R, rel=1e-12)
    assert case.loads == ("cylinder",) and case.demands() >= {"curved-walls"}


def test_dambreak_cylinder_is_the_dam_break_with_a_cylinder_on_the_floor():
    for key, param in DAMBREAK.items():  # the same tank and column as the dam break
        assert DAMBREAK_CYLINDER[key] == param, key
    case = build_case("dambreak-cylinder")
    (cx, cy), R = case.extra["centre"], case.extra["radius"]
    assert cy - R == pytest.approx(case.params["floor_gap"]) and R == 0.12 and cx == 2.40
    assert [f"C{a}" for a in SURFACE_ANGLES] == [k for k in case.probes if k != "P1"]
    np.testing.assert_allclose(case.probes["C0"], (cx - R, cy))  # faces the surge
    np.testing.assert_allclose(case.probes["C90"], (cx, cy + R))  # the crest
    np.testing.assert_allclose(case.probes["C180"], (cx + R, cy))  # the lee
    dx = case.H / 99  # below resolution 100 no lattice point fits in the gap
    f = case.initial_fluid(dx, RHO0, 50.0, 9.81)
    assert not np.any((np.abs(f.x - cx) < R) & (f.y < cy - R))
    twin = build_case("studies/cases/dambreak-cylinder.toml")  # test_casefile checks the rest
    assert twin.loads == case.loads and twin.probe_walls == case.probe_walls


def test_the_cases_bad_geometry_is_refused_in_one_line():
    for name, given, key in (("dambreak-cylinder", {"cylinder_x": 1.25}, "cylinder_x"),
                             ("dambreak-cylinder", {"cylinder_x": 3.15}, "cylinder_x"),
                             ("dambreak-cylinder", {"floor_gap": 0.0}, "floor_gap"),
                             ("cylinder-array", {"radius": 0.05}, "radius"),
                             ("cylinder-array", {"viscosity": -1.0}, "viscosity")):
        with pytest.raises(ConfigError) as err:
            build_case(name, given)
        assert str(err.value).startswith(f"{key} = ") and "\n" not in str(err.value)


def test_cylinder_array_is_periodic_both_ways_and_driven_along_x():
    case = build_case("cylinder-array")
    L = case.params["cell"]
    assert case.periodic == ((0.0, L), (0.0, L)) and case.g == 0.0
    assert case.body_force == (case.params["body_force"], 0.0) and case.slip == "no-slip"
    assert [w.name for w in case.walls] == ["cylinder"]
    # U_ref: Sangani & Acrivos' superficial velocity for the drive, PySPH's Umax to 1 %
    assert case.U_ref == pytest.approx(5e-5, rel=0.01)


@pytest.mark.parametrize("name, resolution, t_end", [("dambreak-cylinder", 10, 0.004),
                                                     ("cylinder-array", 30, 4.0)])
def test_a_few_adami_steps_record_the_cylinders_load(name, resolution, t_end, tmp_path):
    ds = api.run(name, scheme="adami", resolution=resolution, t_end=t_end, dt_out=t_end,
                 out=tmp_path / "run.nc", progress=False, settings={"probe_dt": t_end / 4})
    assert ds.attrs["status"] == "completed"
    assert [str(b) for b in ds["body"].values] == ["cylinder"]
    fx = ds["load_fx"].sel(body="cylinder").values
    assert np.isnan(fx[0]) and np.isfinite(fx[1:]).all() and fx.size > 2
    for k in ds["probe"].values:
        assert np.isfinite(ds["probe_p"].sel(probe=k).values[1:]).all()


def _drag_dataset(F, u_mean, n=200, samples=11, snapshots=5):
    """A cylinder-array run by hand: load_fx = F throughout (t = 0 NaN), every particle at
    u_mean in the snapshots from 0.7 t_end (75 and 100 s), at rest before."""
    p = {"radius": 0.02, "cell": 0.1, "viscosity": 1e-6, "body_force": 1.5e-7}
    t_end = 100.0
    pt = np.linspace(0.0, t_end, samples)
    fx = np.full((samples, 1), F)
    fx[0] = np.nan
    times = np.linspace(0.0, t_end, snapshots)
    u = np.zeros((snapshots, n))
    u[times >= 0.7 * t_end] = u_mean
    return xr.Dataset(
        {"load_fx": (("probe_time", "body"), fx), "u": (("time", "particle"), u)},
        coords={"probe_time": pt, "time": times, "body": ["cylinder"]},
        attrs={"case_params": json.dumps(p), "rho0": RHO0, "t_end": t_end})


def test_the_drag_is_the_load_over_mu_and_the_superficial_velocity():
    phi = math.pi * 0.02 ** 2 / 0.1 ** 2
    mu = RHO0 * 1e-6
    drive = RHO0 * 1.5e-7 * (1 - phi) * 0.1 ** 2  # the body force on the cell's fluid
    out = cylinder_array_drag(_drag_dataset(drive, 5e-5))
    U = (1 - phi) * 5e-5
    assert out["F_x"] == pytest.approx(drive, rel=1e-12)
    assert out["U"] == pytest.approx(U, rel=1e-12)
    assert out["C_D"] == pytest.approx(drive / (mu * U), rel=1e-12)
    assert out["K"] == pytest.approx(drive / ((1 - phi) * mu * U), rel=1e-12)
    assert out["balance"] == pytest.approx(1.0, rel=1e-12)
    assert out["reference"] == pytest.approx(sangani_acrivos(phi)) and out["phi"] == phi
    # window 0.5 (from 50 s) takes in three snapshots, one of them at rest
    assert cylinder_array_drag(_drag_dataset(drive, 5e-5), window=0.5)["U"] == \
        pytest.approx(U * 2 / 3, rel=1e-12)
    with pytest.raises(ValueError, match="window"):
        cylinder_array_drag(_drag_dataset(drive, 5e-5), window=0.0)


def test_sangani_acrivos_series_meets_their_table():
    # Sangani & Acrivos 1982 Table 1: F / (mu U) = 24.83 at phi 0.1, 51.53 at 0.2
    assert sangani_acrivos(0.1) == pytest.approx(24.83, rel=1e-3)
    assert sangani_acrivos(0.2) == pytest.approx(51.53, rel=0.02)
    with pytest.raises(ValueError, match="phi"):
        sangani_acrivos(0.8)


def test_a_case_files_wall_takes_no_arc_in_one_line():
    """A [[wall]] polyline cannot carry arcs (only circle = [cx, cy, r] makes a curved wall
    in a file), so an arc that does not join its neighbour cannot be written: the key is
    refused in one line. In Python, Wall refuses an arc whose end is off its start's circle."""
    text = ('[case]\nname = "c"\nt_end = 0.1\n[tank]\nshape = "none"\nlength = 1.0\n'
            'height = 1.0\n[[water]]\nx0 = 0.2\ny0 = 0.0\nx1 = 0.8\ny1 = 0.5\n[[wall]]\n'
            'name = "bump"\npoints = [[0.0, 0.0], [0.4, 0.0], [0.6, 0.1], [1.0, 0.0]]\n'
            'arcs = ["none", [0.5, 0.0, false], "none"]\n')
    with pytest.raises(ConfigError) as err:
        parse_case(text, "c.toml")
    message = str(err.value)
    assert message.startswith("c.toml line 16: unknown key wall[0].arcs") and "\n" not in message
    with pytest.raises(ValueError, match="arc of segment 1: .*same distance") as err:
        Wall([(0.0, 0.0), (0.4, 0.0), (0.6, 0.1), (1.0, 0.0)], name="bump",
             arcs=[None, (0.5, 0.0, False), None])
    assert "\n" not in str(err.value)


@pytest.mark.slow
def test_adami_drag_of_the_cylinder_array_meets_sangani_and_acrivos(tmp_path):
    """Measured: resolution 40, to the default 10 tau (3775 s): K = 30.04 against 30.30
    (-0.8 %), the load 99.5 % of the drive (docs/cases.md, the array's drag)."""
    ds = api.run("cylinder-array", scheme="adami", resolution=40, out=tmp_path / "a.nc",
                 progress=False)
    out = cylinder_array_drag(ds, window=0.1)
    assert out["K"] == pytest.approx(out["reference"], rel=0.02)
    assert out["balance"] == pytest.approx(1.0, abs=0.02)


def test_the_torques_are_read_against_the_exact_one_on_each_cylinder():
    """taylor_couette_torque: a hand-made run whose inner load is the exact torque and whose
    outer load is its opposite over the averaging window (earlier samples off) reads 1 on
    both; a run with no outer load reads NaN there."""
    p = {"inner_radius": 0.25, "outer_radius": 1.0, "omega": 1.0, "viscosity": 1.0}
    kappa = 0.25
    exact = -4 * math.pi * RHO0 * kappa ** 2 / (1 - kappa ** 2)
    t = np.linspace(0.0, 1.6875, 28)  # 3 gap^2 / nu
    inner = np.where(t >= t[-1] - 0.5 * 0.75 ** 2, exact, 5 * exact)
    mz = np.stack([inner, -inner], axis=1)
    ds = xr.Dataset({"load_mz": (("probe_time", "body"), mz)},
                    coords={"probe_time": t, "body": ["inner", "outer"]},
                    attrs={"case_params": json.dumps(p), "rho0": RHO0})
    assert taylor_couette_torque(ds) == pytest.approx(1.0, rel=1e-12)
    assert taylor_couette_torque(ds, body="outer") == pytest.approx(1.0, rel=1e-12)
    assert math.isnan(taylor_couette_torque(ds.sel(body=["inner"]), body="outer"))
