"""The loads of the fluid on the walls (sphbc.core.loads, sphbc.io.load_series).

* the identity: summed over all bodies, the loads are minus the momentum the fluid receives
  from the virtual particles, - sum_i m_i a_i^virtual, to round-off -- a_i^virtual from the
  solver's own kernel (fluid_rates_listed with and without the fluid-virtual lists), for
  adami and mirror, one wall and two, a periodic channel (images), the pressure policies;
* physics: a closed block held fully submerged in still water carries Archimedes' force
  rho0 g V upward and no horizontal force or moment, and the walls together carry the
  fluid's weight;
* output: a streamed run with loads killed (SIGKILL) and resumed is the uninterrupted run
  bit for bit; the streamed and the in-memory file agree; a case without loads writes no
  load variables, and recording loads changes nothing of the run;
* the case key, the body tags and the ``sphbc_boundary_loads`` hook.
"""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

import sphbc
from sphbc import api
from sphbc.cases.casefile import parse_case
from sphbc.core import solver
from sphbc.core.loads import PARTS, bodies
from sphbc.core.moving import hydrostatic_g, nearest_wall
from sphbc.core.numerics import central_laminar
from sphbc.core.physics import fluid_rates_listed
from sphbc.errors import ConfigError, PluginError
from sphbc.io.load_series import LOAD_VARIABLES
from sphbc.particles import ParticleSet
from sphbc.record import write_netcdf
from sphbc_plugins.adami import AdamiWall

RHO0, G = 1000.0, 9.81
BLOCK = """
[case]
name = "submerged-block"
description = "a closed 0.2 m x 0.2 m block held fully submerged in still water"
H = 0.6
t_end_star = 3.0           # the hydrostatic case's settling: t* < 3 relaxed
damping_tstar = 3.0
damping_rate_star = 10.0
loads = {loads}

[tank]
length = 1.2
height = 1.0

[[water]]
x0 = 0.0
y0 = 0.0
x1 = 1.2
y1 = 0.6

[[obstacle]]
name = "obstacle"
x0 = 0.5
y0 = 0.2
x1 = 0.7
y1 = 0.4

[probes]
B = [0.6, 0.0]
"""
VOLUME = 0.2 * 0.2  # [m^2] the block's area (per unit span)


def block_case(tmp_path, loads='["obstacle", "tank"]'):
    path = tmp_path / "block.toml"
    path.write_text(BLOCK.format(loads=loads))
    return str(path)


# ------------------------------------------------------------------ the identity
def virtual_part(sim, f, vs, fp, vp, pl):
    """a_i^virtual of the real fluid: the solver's sums with the fluid-virtual lists minus
    the same sums without them (the fluid-fluid part is then bit for bit the same)."""
    n = sim.numerics

    def accelerations(vstart):
        drho, ax, ay = np.empty(f.n), np.empty(f.n), np.empty(f.n)
        work = tuple(np.empty_like(a) for a in pl.work(vs.n))
        fluid_rates_listed(f.x, f.y, f.u, f.v, f.rho, fp, f.m, pl.order, pl.start, pl.index,
                           pl.tstart, pl.tentry, vs.x, vs.y, vs.u, vs.v,
                           vs.u if vs.uc is None else vs.uc, vs.v if vs.vc is None else vs.vc,
                           vs.rho, vp, vs.m, pl.vorder, vstart, pl.vindex, sim.h,
                           sim.kernel_id, sim.c0, sim.rho0, hydrostatic_g(sim), n["alpha"],
                           n["alpha"] * vs.alpha_factor, n["nu"], n["delta"],
                           n["delta_hydrostatic"], n["negative_pressure"] == "clip-wall",
                           drho, ax, ay, work, n["nu"] * vs.nu_factor, central_laminar(n))
        return ax, ay

    ax, ay = accelerations(pl.vstart)
    ax0, ay0 = accelerations(np.zeros_like(pl.vstart))
    real = slice(0, sim.fluid.n)
    return (ax - ax0)[real], (ay - ay0)[real]


@pytest.fixture
def identity(monkeypatch):
    """Wraps the solver's loads hook: after each, (loads summed over bodies, - sum m a^v,
    sum m |a^v|) appended to the returned list."""
    seen = []
    original = solver.record_loads

    def check(sim, f, vs, fp, vp, pl):
        original(sim, f, vs, fp, vp, pl)
        ax, ay = virtual_part(sim, f, vs, fp, vp, pl)
        m = sim.fluid.m
        loads = np.array([sim.loads[k] for k in sim.case.loads])
        got = np.array([(loads[:, 0] + loads[:, 2]).sum(), (loads[:, 1] + loads[:, 3]).sum()])
        seen.append((got, np.array([-(m * ax).sum(), -(m * ay).sum()]),
                     (m * np.hypot(ax, ay)).sum()))

    monkeypatch.setattr(solver, "record_loads", check)
    return seen


IDENTITY_RUNS = {
    "dambreak-adami": ("dambreak", "adami", {}, ("tank",), 0.05),
    "dambreak-mirror": ("dambreak", "mirror", {}, ("tank",), 0.05),
    "dambreak-adami-leapfrog": ("dambreak", "adami", {"integrator": "leapfrog"}, ("tank",),
                                0.05),
    "dambreak-adami-clip-wall": ("dambreak", "adami", {"negative_pressure": "clip-wall"},
                                 ("tank",), 0.05),
    "hydrostatic-mirror-background": ("hydrostatic", "mirror", {"background_pressure": 0.01,
                                                                "negative_pressure": "keep"},
                                      ("tank",), 0.05),
    "block-adami": ("block", "adami", {}, ("obstacle", "tank"), 0.05),
    "poiseuille-adami": ("poiseuille", "adami", {}, ("bottom plate", "top plate"), 0.1, 20),
    "poiseuille-mirror": ("poiseuille", "mirror", {}, ("bottom plate", "top plate"), 0.1, 20),
    "poiseuille-adami-central": ("poiseuille", "adami", {"laminar_form": "monaghan-cleary"},
                                 ("bottom plate", "top plate"), 0.1, 20),
}


@pytest.mark.parametrize("run", list(IDENTITY_RUNS))
def test_loads_summed_over_bodies_are_the_virtual_momentum(run, identity, tmp_path):
    """sum_B F_B = - sum_i m_i a_i^virtual at every step, to 1e-12 of sum_i m_i |a_i^v|
    (measured: below 2e-15 in these runs), H/dx 10 (the channel 20: its period must hold
    twice the lists' reach); once a step (leapfrog's first step evaluates twice)."""
    case, scheme, settings, loads, t_end, *res = IDENTITY_RUNS[run]
    if case == "block":
        case = block_case(tmp_path)
    sim, _ = api.prepare(case, scheme, res[0] if res else 10, settings=settings)
    sim.case.loads = loads
    assert sim.run(t_end, t_end) == "completed"
    assert len(identity) == sim.step_count > 3
    worst = max(float(np.abs(got - want).max() / scale) for got, want, scale in identity)
    print(f"{run}: worst identity residual {worst:.3g} of sum m |a^v|")
    assert worst < 1e-12, f"loads sum off the virtual momentum by {worst:.3g} of its scale"
    got, want, scale = identity[-1]
    assert scale > 0.0 and np.abs(want).max() > 1e-3 * scale  # a real load, not 0 = 0


# ------------------------------------------------------------------ physics
def test_submerged_block_carries_archimedes_force(tmp_path):
    """The block 0.2 m x 0.2 m, 0.2 m under the surface of still water, settled under the
    hydrostatic case's damping (adami, H/dx 20): over t* in [2.5, 3] the vertical load is
    rho0 g V (392.4 N/m) to within 3 % (measured +1.1 %, the last sample +1.5 %; at the
    lattice-aligned H/dx 18, 24, 30 +2.0, +0.3, +1.2 %: the load follows the volume the
    fluid leaves free, which the settling moves by a fraction of dx around the corners, and
    creeps by ~1 % over the last t* of the damping), the horizontal load and the moment
    about the block's centre ~0 (the case is mirror-symmetric: measured 1e-10 N/m), and the
    tank and the block together carry the fluid's weight to 1 % (measured 0.35 %)."""
    sim, rec = api.prepare(block_case(tmp_path), "adami", 20)
    assert sim.run(sim.case.t_end, 0.1) == "completed"
    t = np.array(rec.probe_t) / sim.t_ref
    rows = np.array(rec.probe_loads)  # (sample, PARTS, body)
    late = t >= 2.5
    block, tank = rows[late, :, 0], rows[late, :, 1]
    archimedes = RHO0 * G * VOLUME
    fy = (block[:, 1] + block[:, 3]).mean()
    assert abs(fy / archimedes - 1.0) < 0.03, f"block's vertical load {fy:.1f} N/m"
    assert np.abs(block[:, 0] + block[:, 2]).max() < 1e-3 * archimedes
    assert np.abs(block[:, 4]).max() < 1e-3 * archimedes * 0.2
    weight = sim.fluid.m.sum() * sim.g
    carried = -(block[:, 1] + block[:, 3] + tank[:, 1] + tank[:, 3]).mean()
    assert abs(carried / weight - 1.0) < 1e-2, (carried, weight)
    assert np.isnan(rows[0]).all()  # t = 0: no evaluation yet


def test_moment_is_about_the_reference_point(tmp_path, monkeypatch):
    """M_z about the reference point is the moment about the origin minus r_c x F (the
    same evaluation's loads with the reference moved to 0), to round-off; a still block's
    reference point is its centroid, a moving one's its motion's centre displaced."""
    from sphbc.core import loads as core_loads
    seen = []
    original, reference = solver.record_loads, core_loads.reference_points

    def both(sim, f, vs, fp, vp, pl):
        original(sim, f, vs, fp, vp, pl)
        about = core_loads.wall_loads(sim, f, vs, fp, vp, pl)
        monkeypatch.setattr(core_loads, "reference_points",
                            lambda sim: (np.zeros(len(sim.walls)), np.zeros(len(sim.walls))))
        origin = core_loads.wall_loads(sim, f, vs, fp, vp, pl)
        monkeypatch.setattr(core_loads, "reference_points", reference)
        seen.append((about, origin, reference(sim)))

    monkeypatch.setattr(solver, "record_loads", both)
    sim, _ = api.prepare(block_case(tmp_path), "adami", 10)
    sim.run(0.01, 0.01)
    for about, origin, (cx, cy) in seen:
        fx, fy = origin[:, 0] + origin[:, 2], origin[:, 1] + origin[:, 3]
        assert np.allclose(about[:, :4], origin[:, :4], rtol=0, atol=0)
        shifted = origin[:, 4] - (cx * fy - cy * fx)
        assert np.abs(about[:, 4] - shifted).max() < 1e-12 * np.abs(cx * fy).max()
    assert (cx[1], cy[1]) == pytest.approx((0.6, 0.3))
    moving = tmp_path / "moving.toml"
    moving.write_text(BLOCK.format(loads='["obstacle"]').replace(
        "y1 = 0.4\n", 'y1 = 0.4\nmotion = { x = { form = "constant", velocity = 0.1 }, '
        "centre = [0.6, 0.3] }\n"))
    sim, _ = api.prepare(str(moving), "adami", 10)
    sim.run(0.01, 0.01)
    cx, cy = reference(sim)
    assert (cx[1], cy[1]) == pytest.approx((0.6 + 0.1 * sim.t, 0.3), abs=1e-15)


# ------------------------------------------------------------------ output
def test_case_without_loads_writes_none_and_loads_change_nothing(tmp_path):
    """No load variable, no body dimension, sim.loads None without loads; with loads every
    other variable of the file is the same bit for bit (recording changes nothing), and the
    load variables have the contract's units, dims and the body coordinate."""
    config = {"case": "dambreak", "scheme": "adami", "resolution": 8, "t_end": 0.03,
              "dt_out": 0.01}
    sim, plain = api.execute(dict(config, out=str(tmp_path / "plain.nc")))
    assert sim.loads is None
    text = (Path(__file__).parents[1] / "studies" / "cases" / "dambreak.toml").read_text()
    case = tmp_path / "dambreak.toml"
    case.write_text(text.replace("[case]\n", '[case]\nloads = ["tank"]\n', 1))
    from_file = parse_case(case.read_text(), str(case))
    assert from_file.loads == ("tank",)
    sim2, plain2 = api.execute(dict(config, case=str(case), out=str(tmp_path / "loads.nc")))
    with xr.open_dataset(plain) as a, xr.open_dataset(plain2) as b:
        assert "body" not in a.dims and not any(k.startswith("load_") for k in a.variables)
        assert set(b.variables) - set(a.variables) == {"body", *LOAD_VARIABLES}
        for k in a.variables:
            assert np.array_equal(a[k].values, b[k].values,
                                  equal_nan=a[k].dtype.kind == "f"), k
        assert list(b["body"].values) == ["tank"]
        for k in LOAD_VARIABLES:
            assert b[k].dims == ("probe_time", "body")
            assert b[k].attrs["units"] == ("N" if k == "load_mz" else "N m-1")
            assert b[k].attrs["long_name"]
        assert np.isnan(b["load_fy"].values[0]).all()
        assert (b["load_fy"].values[1:] < 0).all()  # the water pushes the floor down


def test_the_loads_asked_for_are_part_of_the_run_identity():
    """A Case built in Python with loads and the same case without them hash differently
    (--resume then refuses the one's checkpoint for the other), not only through a case
    file's text."""
    from types import SimpleNamespace
    from sphbc.io.fingerprint import config_hash
    rec = SimpleNamespace(probe_names=[], px=np.zeros(0), py=np.zeros(0))
    sim, _ = api.prepare("dambreak", "adami", 8)
    plain = config_hash(sim, rec, 0.01)
    sim.case.loads = ("tank",)
    assert config_hash(sim, rec, 0.01) != plain


def test_streamed_file_equals_the_in_memory_one(tmp_path):
    """The streamed, finished file's load variables and body coordinate equal what the
    in-memory Recorder writes, bit for bit, with the same attributes."""
    case = block_case(tmp_path)
    _, streamed = api.execute({"case": case, "scheme": "adami", "resolution": 10,
                               "t_end": 0.03, "dt_out": 0.01, "out": str(tmp_path / "s.nc")})
    sim, rec = api.prepare(case, "adami", 10)
    sim.run(0.03, 0.01)
    write_netcdf(rec.dataset(sim, api.output_attrs(sim)), tmp_path / "m.nc")
    with netCDF4.Dataset(streamed) as s, netCDF4.Dataset(tmp_path / "m.nc") as m:
        assert set(s.variables) == set(m.variables)
        for k in ("body", *LOAD_VARIABLES):
            sv, mv = s[k], m[k]
            assert (sv.dtype, sv.dimensions) == (mv.dtype, mv.dimensions), k
            assert {a: str(sv.getncattr(a)) for a in sv.ncattrs()} \
                == {a: str(mv.getncattr(a)) for a in mv.ncattrs()}, k  # str: NaN fill
            if k == "body":
                assert list(sv[:]) == list(mv[:]) == ["obstacle", "tank"]
            else:
                assert np.array_equal(sv[:], mv[:], equal_nan=True), k


def _flushed(path):
    try:
        with netCDF4.Dataset(path) as nc:
            return int(nc["progress_snapshots"][...])
    except (OSError, RuntimeError, IndexError):
        return 0


def test_killed_and_resumed_run_continues_the_loads_bit_for_bit(tmp_path):
    """``sphbc run`` of the block with loads killed by SIGKILL after 5 snapshots, then
    ``--resume``d: the file equals the uninterrupted run's, every variable bit for bit (the
    load series included, NaN at t = 0 in both)."""
    case = block_case(tmp_path)
    run = [sys.executable, "-m", "sphbc.cli", "run", case, "--scheme", "adami",
           "--resolution", "10", "--dt-out", "0.01", "--threads", "1", "--t-end", "0.4"]
    ref, out = tmp_path / "ref.nc", tmp_path / "cut.nc"
    done = subprocess.run([*run, "--out", str(ref)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    proc = subprocess.Popen([*run, "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline and _flushed(out) < 5:
        time.sleep(0.005)
    assert proc.poll() is None, f"the run ended before 5 snapshots: {proc.communicate()}"
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    cut = _flushed(out)
    assert 5 <= cut < 41
    done = subprocess.run([*run, "--out", str(out), "--resume"], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with xr.open_dataset(ref) as a, xr.open_dataset(out) as b:
        assert set(a.variables) == set(b.variables) >= set(LOAD_VARIABLES)
        for k in a.variables:
            assert np.array_equal(a[k].values, b[k].values,
                                  equal_nan=a[k].dtype.kind == "f"), k
        assert np.isfinite(b["load_fy"].values[1:]).all()


# ------------------------------------------------------------------ the pieces
def test_case_refuses_an_unknown_wall_in_one_line(tmp_path):
    from sphbc.cases.builtin import build_case
    case = build_case("hydrostatic", {})
    from dataclasses import replace
    with pytest.raises(ConfigError) as err:
        replace(case, loads=("square",))
    text = str(err.value)
    assert "\n" not in text and "loads" in text and "'tank'" in text and "'square'" in text
    with pytest.raises(ConfigError, match="loads"):
        replace(case, loads="tank")  # a name, not a list of names
    with pytest.raises(ConfigError, match="named twice"):
        replace(case, loads=("tank", "tank"))
    assert replace(case, loads=["tank"]).loads == ("tank",)
    with pytest.raises(ConfigError) as err:
        parse_case(BLOCK.format(loads='["square"]'), str(tmp_path / "bad.toml"))
    text = str(err.value)
    assert "\n" not in text and "case.loads" in text and "'obstacle'" in text


def test_body_tags_travel_and_match_the_nearest_wall_fallback(tmp_path, registered):
    """ParticleSet.body is kept by subset and copy; adami's wall particles tagged with
    their wall (WallLattice.body) give the loads the nearest-wall fallback gives; a tag
    outside sim.walls is a one-line PluginError."""
    ps = ParticleSet(*(np.arange(4.0) + 1 for _ in range(7)), body=[0, 1, 1, 0])
    assert ps.copy().body.tolist() == [0, 1, 1, 0]
    assert ps.subset([1, 3]).body.tolist() == [1, 0]
    assert ParticleSet.empty().body is None

    class Tagged(AdamiWall):
        @sphbc.hookimpl
        def sphbc_boundary_setup(self, sim):
            super().sphbc_boundary_setup(sim)
            self.virtual.body = self.lattice.body.copy()

    registered("test-tagged-adami", Tagged)
    case = block_case(tmp_path)
    loads = []
    for scheme in ("adami", "test-tagged-adami"):
        sim, _ = api.prepare(case, scheme, 10)
        sim.run(0.01, 0.01)
        loads.append(sim.loads)
    assert loads[0] == loads[1]
    assert np.array_equal(nearest_wall(sim.virtual.x, sim.virtual.y, sim.walls),
                          sim.virtual.body)
    sim.virtual.body[0] = 7
    with pytest.raises(PluginError, match="body is 7"):
        bodies(sim, sim.virtual)


def test_a_schemes_own_wall_forces_enter_the_pressure_part(tmp_path, registered):
    """sphbc_boundary_loads' {body: (fx, fy, mz)} is added to that body's pressure part and
    moment; a broken answer is a one-line PluginError."""
    answer = {}

    class OwnForces(AdamiWall):
        @sphbc.hookimpl
        def sphbc_boundary_loads(self, sim):
            return answer.get("value")

    registered("test-own-forces", OwnForces)
    case = block_case(tmp_path)
    sim, _ = api.prepare(case, "test-own-forces", 10)
    sim.run(0.01, 0.01)
    plain = sim.loads
    answer["value"] = {0: (1.5, -2.0, 0.25)}
    sim, _ = api.prepare(case, "test-own-forces", 10)
    sim.run(0.01, 0.01)
    assert sim.loads["obstacle"] == plain["obstacle"]  # body 0 is the tank
    got, base = np.array(sim.loads["tank"]), np.array(plain["tank"])
    assert got[[2, 3]].tolist() == base[[2, 3]].tolist()
    assert got[[0, 1, 4]] - base[[0, 1, 4]] == pytest.approx([1.5, -2.0, 0.25], abs=1e-9)
    answer["value"] = {5: (0.0, 0.0, 0.0)}
    sim, _ = api.prepare(case, "test-own-forces", 10)
    with pytest.raises(PluginError, match="sphbc_boundary_loads returned body 5"):
        sim.run(0.01, 0.01)
    assert PARTS == ("fx_pressure", "fy_pressure", "fx_viscous", "fy_viscous", "mz")
