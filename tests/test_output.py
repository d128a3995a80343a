"""The netCDF output contract (CF-1.10) of a short dam-break run, and of a diverged run."""
import json
import math
import re

import numpy as np
import pytest
import xarray as xr

import sphbc
from sphbc_plugins.mirror import MirrorGhosts
from sphbc import __version__, api, hookimpl
from sphbc.numerics import NUMERICS

DT_OUT = 0.01
PROBE_DT = 0.001
T_END = 0.05


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """Dam break, resolution 8, t_end 0.05 s, snapshots 0.01 s, an extra probe Q."""
    out = tmp_path_factory.mktemp("output") / "short.nc"
    sim, path = api.execute({"case": "dambreak", "scheme": "liu-shao", "resolution": 8,
                             "t_end": T_END, "dt_out": DT_OUT, "out": str(out),
                             "probes": {"Q": (1.0, 0.1)}})
    with xr.open_dataset(path) as ds:
        ds.load()
    return sim, ds


def test_dimensions(short_run):
    sim, ds = short_run
    assert set(ds.dims) == {"time", "particle", "probe_time", "probe"}
    assert ds.sizes["time"] == 6  # t = 0, 0.01, ..., 0.05
    assert ds.sizes["particle"] == sim.fluid.n
    assert ds.sizes["probe_time"] == 51  # t = 0, 0.001, ..., 0.05
    assert ds.sizes["probe"] == 4


@pytest.mark.parametrize("name,units", [("x", "m"), ("y", "m"), ("u", "m s-1"),
                                        ("v", "m s-1"), ("rho", "kg m-3"), ("p", "Pa")])
def test_particle_fields(short_run, name, units):
    """x, y, u, v, rho, p on (time, particle), finite, with units and long names."""
    _, ds = short_run
    var = ds[name]
    assert var.dims == ("time", "particle")
    assert var.attrs["units"] == units
    assert var.attrs.get("long_name")
    assert np.isfinite(var.values).all()


def test_particle_fields_are_the_final_state(short_run):
    """The last snapshot holds the simulation's final state (stored as float32)."""
    sim, ds = short_run
    last = ds.isel(time=-1)
    np.testing.assert_allclose(last["x"].values, sim.fluid.x, rtol=1e-6)
    np.testing.assert_allclose(last["rho"].values, sim.fluid.rho, rtol=1e-6)
    np.testing.assert_array_equal(ds["particle"].values, sim.fluid.id)


def test_initial_snapshot_is_the_initial_state(short_run):
    """Snapshot 0 is the t = 0 lattice: at rest, hydrostatic pressure."""
    _, ds = short_run
    first = ds.isel(time=0)
    assert float(first["time"]) == 0.0
    assert np.all(first["u"].values == 0) and np.all(first["v"].values == 0)
    rho0, g, H = (float(ds.attrs[k]) for k in ("rho0", "g", "H"))
    np.testing.assert_allclose(first["p"].values, rho0 * g * (H - first["y"].values),
                               rtol=1e-5, atol=1e-2)


def test_probe_pressure(short_run):
    _, ds = short_run
    assert ds["probe_p"].dims == ("probe_time", "probe")
    assert ds["probe_p"].attrs["units"] == "Pa"
    assert np.isfinite(ds["probe_p"].values).all()


def test_front_position(short_run):
    """front_x on probe_time, in metres, starting at the column's edge and moving right."""
    _, ds = short_run
    fx = ds["front_x"]
    assert fx.dims == ("probe_time",)
    assert fx.attrs["units"] == "m"
    dx = float(ds.attrs["dx"])
    assert fx.values[0] == pytest.approx(1.2 - 0.5 * dx)
    assert fx.values[-1] > fx.values[0]


def test_time_coordinates_exact_multiples(short_run):
    """time == k dt_out and probe_time == k probe_dt (within 1e-12), in seconds."""
    _, ds = short_run
    t = ds["time"].values
    assert t.dtype == np.float64
    np.testing.assert_allclose(t, np.arange(t.size) * DT_OUT, rtol=0, atol=1e-12)
    assert ds["time"].attrs["units"] == "s"
    pt = ds["probe_time"].values
    np.testing.assert_allclose(pt, np.arange(pt.size) * PROBE_DT, rtol=0, atol=1e-12)
    assert ds["probe_time"].attrs["units"] == "s"
    assert pt[-1] == pytest.approx(T_END, abs=1e-12)


def test_probes(short_run):
    """Probes P1, P2, P3 of the case (on the right wall) and the extra Q, with positions."""
    _, ds = short_run
    names = [str(n) for n in ds["probe"].values]
    assert names == ["P1", "P2", "P3", "Q"]
    L = float(ds.attrs["tank_length"])
    px = ds["probe_x"].values
    py = ds["probe_y"].values
    np.testing.assert_allclose(px, [L, L, L, 1.0])
    np.testing.assert_allclose(py, [0.160, 0.584, 1.000, 0.1])
    assert ds["probe_x"].dims == ("probe",) and ds["probe_x"].attrs["units"] == "m"
    assert ds["probe_y"].attrs["units"] == "m"


def test_probe_inside_the_column_sees_hydrostatic_pressure(short_run):
    """Q at (1.0, 0.1) starts inside the water column: p close to rho0 g (H - 0.1)."""
    _, ds = short_run
    rho0, g, H = (float(ds.attrs[k]) for k in ("rho0", "g", "H"))
    q0 = float(ds["probe_p"].sel(probe="Q").values[0])
    assert q0 == pytest.approx(rho0 * g * (H - 0.1), rel=0.05)
    # the wall probes are dry at t = 0 (no fluid within 2h): 0 Pa
    assert np.all(ds["probe_p"].isel(probe_time=0).values[:3] == 0.0)


def test_global_attributes(short_run):
    sim, ds = short_run
    a = ds.attrs
    assert a["Conventions"] == "CF-1.10"
    assert a["case"] == "dambreak"
    assert a["scheme"] == "liu-shao"
    assert isinstance(json.loads(a["scheme_params"]), dict)
    assert json.loads(a["scheme_params"]) == sim.scheme_params
    for key in ("H", "dx", "h", "c0", "rho0", "g", "tank_length", "tank_height",
                "wall_time_s"):
        assert isinstance(a[key], (float, np.floating)), key
    assert a["H"] == pytest.approx(0.6)
    assert a["dx"] == pytest.approx(0.6 / 8)
    assert a["h"] == pytest.approx(1.3 * 0.6 / 8)
    assert a["c0"] == pytest.approx(20 * math.sqrt(9.81 * 0.6))
    assert a["rho0"] == 1000.0 and a["g"] == pytest.approx(9.81)
    assert a["tank_length"] == pytest.approx(3.22) and a["tank_height"] == pytest.approx(1.8)
    assert int(a["steps"]) == sim.step_count > 0
    assert int(a["rate_evaluations"]) == 2 * sim.step_count  # both integrators: two a step
    assert a["wall_time_s"] >= 0
    assert int(a["threads"]) >= 1
    assert a["sphbc_version"] == __version__
    assert a["status"] == "completed"


def test_numerics_attribute(short_run):
    """numerics is JSON with every numerical parameter plus probe_dt and probe_method."""
    _, ds = short_run
    numerics = json.loads(ds.attrs["numerics"])
    for key in ("kernel", "h_over_dx", "c0_factor", "alpha", "nu", "delta", "cfl",
                "integrator", "reinit", "reinit_every", "negative_pressure", "probe_dt",
                "probe_method"):
        assert key in numerics, key
    for key, param in NUMERICS.items():
        assert numerics[key] == param.default, key
    assert numerics["probe_dt"] == PROBE_DT
    assert isinstance(numerics["probe_method"], str) and numerics["probe_method"]


def test_settings_recorded(run_case):
    """Numerics and scheme settings given by the user appear in the attributes."""
    _, ds = run_case(case="dambreak", scheme="monaghan", resolution=8, t_end=0.004,
                     dt_out=0.002, settings={"kernel": "cubic", "probe_dt": 0.002,
                                             "scheme.D_over_gH": 2.5})
    numerics = json.loads(ds.attrs["numerics"])
    assert numerics["kernel"] == "cubic"
    assert numerics["probe_dt"] == 0.002
    assert json.loads(ds.attrs["scheme_params"])["D_over_gH"] == 2.5
    np.testing.assert_allclose(ds["probe_time"].values, [0.0, 0.002, 0.004], rtol=0, atol=1e-12)


@pytest.mark.parametrize("own,method,expected", [("load", "shepard", True),
                                                  ("interpolated", "shepard", False),
                                                  ("interpolated", "mls", True)])
def test_scheme_probe_pressure(run_case, own, method, expected):
    """liu-shao reports probe_p_scheme (Pa, beside probe_p): its wall load by default, the
    interpolated value only with MLS."""
    _, ds = run_case(case="dambreak", scheme="liu-shao", resolution=8, t_end=0.004,
                     dt_out=0.002, settings={"scheme.interpolation": method,
                                             "scheme.own_pressure": own})
    assert ("probe_p_scheme" in ds) == expected
    if expected:
        assert ds["probe_p_scheme"].dims == ("probe_time", "probe")
        assert ds["probe_p_scheme"].attrs["units"] == "Pa"
        assert np.isfinite(ds["probe_p_scheme"].values).all()


@pytest.mark.parametrize("scheme", ["liu-shao", "monaghan"])
def test_wall_load_is_nan_off_the_walls(run_case, scheme):
    """The wall-load pressure exists only on a wall: NaN for a probe inside the fluid."""
    _, ds = run_case(case="hydrostatic", scheme=scheme, resolution=8, t_end=0.004,
                     dt_out=0.002, probes={"inside": (0.6, 0.3)})
    own = ds["probe_p_scheme"]
    assert np.isnan(own.sel(probe="inside")).all()
    # on the floor: finite, and pushing once the fluid has settled onto the wall
    # (monaghan's fluid starts exactly at its range r0, where the force is zero)
    assert np.isfinite(own.sel(probe="B")).all() and float(own.sel(probe="B")[-1]) > 0


STATUS_RE = re.compile(r"^diverged: (nan|speed|density) at t=\S+$")


class StepEnds:
    """Observer: the time of every step that passed the divergence guards (step_end is not
    called for the step that stops a run)."""

    plugin_name = "test:step-ends"

    def __init__(self):
        self.times = []

    @hookimpl
    def sphbc_run_start(self, sim):
        self.times.append(sim.t)

    @hookimpl
    def sphbc_step_end(self, sim):
        self.times.append(sim.t)


class NanMirror(MirrorGhosts):
    """mirror, whose correction puts a NaN into one particle's density in the first step
    that ends at or after ``nan_time`` (the guards see it at the end of that step)."""

    nan_time = 0.12

    @hookimpl
    def sphbc_boundary_correct(self, sim):
        super().sphbc_boundary_correct(sim)
        if sim.t + sim.last_dt >= self.nan_time:
            sim.fluid.rho[0] = np.nan


# runs that diverge mid-way, many snapshots after t = 0 (small dam break, H/dx 8, mirror):
# speed: the surge front passes sqrt(gH) at about t = 0.16 s; density: with c0 = 5 sqrt(gH)
# the column starts 3.4 % compressed and the collapse passes 4.5 % at about t = 0.15 s;
# nan: mirror with a NaN density put in at t = 0.12 s (NanMirror)
DIVERGING = {
    "speed": ("mirror", {"max_speed_factor": 1.0}),
    "density": ("mirror", {"c0_factor": 5.0, "max_density_change": 0.045}),
    "nan": ("test-nan-mirror", {}),
}
DIV_T_END = 0.3


@pytest.fixture(scope="module", params=sorted(DIVERGING))
def diverged_run(request, tmp_path_factory):
    """A small dam break stopped mid-way by each divergence guard."""
    reason = request.param
    scheme, settings = DIVERGING[reason]
    steps = StepEnds()
    out = tmp_path_factory.mktemp("output") / f"diverged-{reason}.nc"
    sphbc.register_scheme("test-nan-mirror", NanMirror, "mirror that puts in a NaN")
    try:
        sim, path = api.execute({"case": "dambreak", "scheme": scheme, "resolution": 8,
                                 "t_end": DIV_T_END, "dt_out": DT_OUT, "out": str(out),
                                 "settings": settings, "observers": (steps,)})
    finally:
        sphbc.unregister_scheme("test-nan-mirror")
    with xr.open_dataset(path) as ds:
        ds.load()
    return reason, sim, ds, steps.times


def test_diverged_status(diverged_run):
    reason, sim, ds, _ = diverged_run
    assert STATUS_RE.match(ds.attrs["status"]), ds.attrs["status"]
    assert ds.attrs["status"].startswith(f"diverged: {reason} at t=")
    assert sim.status == ds.attrs["status"]
    assert float(ds.attrs["status"].split("t=")[1]) == pytest.approx(sim.t, rel=1e-5)


def test_diverged_file_keeps_what_was_recorded(diverged_run):
    """Every snapshot time and probe grid time up to the last step that passed the guards
    is in the file, and nothing after it: the exact counts, with the run stopped mid-way
    (many snapshots after t = 0)."""
    _, sim, ds, step_ends = diverged_run
    t_div = float(ds.attrs["status"].split("t=")[1])
    t_ok = step_ends[-1]  # the last step before the one that diverged
    assert 0.1 <= t_ok < sim.t and t_div < DIV_T_END
    assert sim.t - t_ok == pytest.approx(sim.last_dt, rel=1e-9)
    assert len(step_ends) == sim.step_count  # t = 0 and every step but the last
    snaps = [k * DT_OUT for k in range(int(DIV_T_END / DT_OUT) + 1) if k * DT_OUT <= t_ok + 1e-12]
    assert len(snaps) >= 11
    np.testing.assert_allclose(ds["time"].values, snaps, rtol=0, atol=1e-12)
    grid = [k * PROBE_DT for k in range(int(DIV_T_END / PROBE_DT) + 1)
            if k * PROBE_DT <= t_ok + 1e-12]
    assert ds.sizes["probe_time"] == len(grid)
    np.testing.assert_allclose(ds["probe_time"].values, grid, rtol=0, atol=1e-12)
    assert ds["x"].shape == (len(snaps), ds.sizes["particle"])
    assert ds["probe_p"].shape == (len(grid), 3)
    for var in ("x", "y", "u", "v", "rho", "p"):
        assert np.isfinite(ds[var].values).all(), var
    assert np.isfinite(ds["probe_p"].values).all()
    # the last snapshot is the state at its time, not the first one repeated
    assert np.abs(ds["x"].values[-1] - ds["x"].values[0]).max() > 0.5 * float(ds.attrs["dx"])


class StepRecords:
    """Observer: time, probe pressures and front position at t = 0 and after every step."""

    plugin_name = "test:step-records"

    def __init__(self, px, py):
        self.px, self.py = np.array(px, float), np.array(py, float)
        self.rows = []

    def _take(self, sim):
        from sphbc.record import front_position, shepard_pressure
        self.rows.append((sim.t, shepard_pressure(sim, self.px, self.py), front_position(sim)))

    @hookimpl
    def sphbc_run_start(self, sim):
        self._take(sim)

    @hookimpl
    def sphbc_step_end(self, sim):
        self._take(sim)


@pytest.mark.parametrize("probe_dt,t_end", [(0.001, 0.0125), (0.0001, 0.004)])
def test_probe_sample_is_the_first_step_at_or_after_each_grid_time(tmp_path, probe_dt, t_end):
    """Each grid time k probe_dt takes the values of the first step ending at or after it;
    grid times passed in one step (probe_dt 0.1 ms, about a fifth of the step) share that
    step's values; an end time that is no multiple of probe_dt (12.5 ms) ends the grid at
    the last multiple before it."""
    probes = {"W": (0.0, 0.1)}  # on the left wall, in the column
    watched = {"P1": (3.22, 0.16), **probes}
    rec = StepRecords(*zip(*watched.values()))
    sim, path = api.execute({"case": "dambreak", "scheme": "liu-shao", "resolution": 8,
                             "t_end": t_end, "dt_out": 0.002, "out": str(tmp_path / "p.nc"),
                             "settings": {"probe_dt": probe_dt}, "probes": probes,
                             "observers": (rec,)})
    with xr.open_dataset(path) as ds:
        ds.load()
    n_grid = int(math.floor(t_end / probe_dt + 1e-9)) + 1
    np.testing.assert_allclose(ds["probe_time"].values, np.arange(n_grid) * probe_dt,
                               rtol=0, atol=1e-12)
    times = np.array([r[0] for r in rec.rows])
    assert np.all(np.diff(times) > 0) and times[-1] == pytest.approx(t_end, abs=1e-12)
    used = []
    for k, tk in enumerate(ds["probe_time"].values):
        j = int(np.argmax(times >= tk - 1e-12))
        assert times[j] >= tk - 1e-12 and (j == 0 or times[j - 1] < tk - 1e-12)
        sel = [list(ds["probe"].values).index(name) for name in watched]
        np.testing.assert_array_equal(ds["probe_p"].values[k, sel], rec.rows[j][1],
                                      err_msg=f"grid time {tk}")
        assert ds["front_x"].values[k] == rec.rows[j][2]
        used.append(j)
    shared = len(used) - len(set(used))
    if probe_dt < sim.last_dt:
        assert shared > len(used) // 2, "several grid times per step should share a step"
    else:
        assert shared == 0
    assert len(set(used)) > 3

def test_probe_offset_moves_the_sample_point_inside():
    """probe_offset samples along the nearest wall's inward normal: 3 dx above the floor
    probe B the support lies inside the still water and reads rho0 g (H - 3 dx)."""
    from sphbc import api
    from sphbc.geometry import nearest_normals, tank
    n = nearest_normals([0.6, 1.2, 0.0], [0.0, 0.3, 0.5], [tank(1.2, 1.0)])
    np.testing.assert_allclose(n, [[0, 1], [-1, 0], [1, 0]])
    sim, rec = api.prepare("hydrostatic", "mirror", 10, settings={"probe_offset": 3.0})
    sim.run(0.002, 0.001)
    assert rec.probe_p[0][0] == pytest.approx(1000 * 9.81 * (0.6 - 3 * 0.06), rel=0.02)
    sim0, rec0 = api.prepare("hydrostatic", "mirror", 10)
    sim0.run(0.002, 0.001)
    assert rec0.probe_p[0][0] > rec.probe_p[0][0] + 0.5 * 1000 * 9.81 * 3 * 0.06


def test_probe_h_factor_and_clip_match_a_brute_force_shepard_sum():
    """probe_h_factor widens the probe's kernel (smoothing length factor * h, support
    2 factor h) and probe_clip takes negative fluid pressure as 0 before the Shepard sum
    (TrixiParticles' sensors: factor 2, clipped); checked against a numpy sum over every
    fluid particle."""
    from sphbc.kernels import kernel_w
    from sphbc.record import shepard_pressure
    px, py = np.array([1.2, 0.6, 0.3]), np.array([0.3, 0.0, 0.45])
    readings = {}
    for factor, clip in [(1.0, False), (2.0, False), (2.0, True), (0.7, True)]:
        sim, _ = api.prepare("hydrostatic", "mirror", 10,
                             settings={"probe_h_factor": factor, "probe_clip": clip})
        f = sim.fluid
        f.p[:] = np.random.default_rng(3).normal(0.0, 2000.0, f.n)  # tension and compression
        got = shepard_pressure(sim, px, py)
        h = sim.h * factor
        p = np.maximum(f.p, 0.0) if clip else f.p
        want = []
        for qx, qy in zip(px, py):
            w = np.array([kernel_w(r, h, sim.kernel_id)
                          for r in np.hypot(f.x - qx, f.y - qy)]) * f.m / f.rho
            want.append((w * p).sum() / w.sum())
        np.testing.assert_allclose(got, want, rtol=1e-10)
        readings[factor, clip] = got
    # each option changes the reading
    assert np.abs(readings[2.0, False] - readings[1.0, False]).min() > 1.0
    assert np.all(readings[2.0, True] > readings[2.0, False])


def test_probe_settings_do_not_change_the_flow():
    """The probe options only change what is read: same particles, different P1."""
    runs = []
    for settings in ({}, {"probe_h_factor": 2.0, "probe_clip": True}):
        sim, rec = api.prepare("dambreak", "liu-shao", 8, settings=settings,
                               probes={"C": (0.0, 0.1)})  # on the left wall, in the column
        sim.run(0.03, 0.01)
        runs.append((sim.fluid.x.copy(), np.array(rec.probe_p)))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert not np.array_equal(runs[0][1], runs[1][1])


def test_interrupted_run_writes_what_it_has(tmp_path):
    """Ctrl-C (KeyboardInterrupt) mid-run: status 'interrupted', the file is still written
    with every snapshot and probe sample taken so far."""
    from conftest import CtrlC

    sim, path = api.execute({"case": "dambreak", "scheme": "mirror", "resolution": 8,
                             "t_end": 0.05, "dt_out": 0.01, "out": str(tmp_path / "i.nc"),
                             "observers": (CtrlC(),)})
    ds = xr.open_dataset(path)
    assert ds.attrs["status"] == "interrupted"
    np.testing.assert_allclose(ds["time"].values, [0.0, 0.01, 0.02], atol=1e-12)
    assert 0.02 <= ds["probe_time"].values[-1] <= sim.t + 1e-12
