"""Boundary schemes: discovery, the plugin contract, and the two physical checks
(still water, dam-break impact) for each built-in scheme."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import sphbc
from sphbc_plugins.liu_shao import LiuShao
from sphbc_plugins.mirror import MirrorGhosts
from sphbc_plugins.monaghan import MonaghanRepulsive
from sphbc import api, cli, metrics
from sphbc.eos import density_array
from sphbc.errors import PluginError

from conftest import SCHEMES, Finding, known_finding, needs_reference


# ------------------------------------------------------------------ discovery
def test_load_schemes_lists_exactly_the_builtins():
    """With SPHBC_BUILTIN_ONLY the catalogue is the built-in schemes."""
    schemes = sphbc.load_schemes()
    assert sorted(schemes) == sorted(SCHEMES)
    for name, info in schemes.items():
        assert info.name == name
        assert isinstance(info.description, str) and info.description.strip()
        assert "\n" not in info.description
        assert isinstance(info.provider, str) and info.provider.strip()
        assert callable(info.factory)
        for pname, param in info.params.items():
            assert isinstance(param, sphbc.Param), (name, pname)


def test_builtin_schemes_are_entry_points_of_sphbc():
    """The built-ins travel the entry-point road: provider is the entry-point name."""
    schemes = sphbc.load_schemes()
    assert schemes["monaghan"].provider == "monaghan"
    assert schemes["liu-shao"].provider == "liu_shao"
    assert schemes["mirror"].provider == "mirror"
    for name in ("adami", "dbc", "mdbc", "marrone"):
        assert schemes[name].provider == name


def test_cli_schemes_one_line_per_scheme(capsys):
    """`sphbc schemes` prints one line per scheme: name, description, [provider]."""
    assert cli.main(["schemes"]) == 0
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    schemes = sphbc.load_schemes()
    assert [line.split()[0] for line in lines] == sorted(SCHEMES)
    for line in lines:
        info = schemes[line.split()[0]]
        assert info.description in line
        assert line.endswith(f"[{info.provider}]")
    assert captured.err == ""


def test_cli_schemes_executable():
    """The installed `sphbc` console script lists the same schemes."""
    exe = Path(sys.executable).with_name("sphbc")
    cmd = [str(exe), "schemes"] if exe.exists() else [sys.executable, "-m", "sphbc.cli",
                                                      "schemes"]
    env = dict(os.environ, SPHBC_BUILTIN_ONLY="1")
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert [ln.split()[0] for ln in lines] == sorted(SCHEMES)


# ------------------------------------------------------- one scheme per run
@pytest.fixture
def small_sim():
    sim, _ = api.prepare(case="hydrostatic", scheme="liu-shao", resolution=8)
    return sim


@pytest.mark.parametrize("other", [MirrorGhosts, MonaghanRepulsive, LiuShao])
def test_second_boundary_scheme_refused(small_sim, other):
    """add_plugin of another scheme object raises PluginError: two boundary schemes."""
    with pytest.raises(PluginError, match="two boundary schemes"):
        small_sim.add_plugin(other())


def test_second_scheme_refused_as_observer_at_prepare():
    """A scheme object passed among the observers is refused the same way."""
    with pytest.raises(PluginError, match="two boundary schemes"):
        api.prepare(case="hydrostatic", scheme="mirror", resolution=8,
                    observers=(MonaghanRepulsive(),))


def test_plugin_with_only_wall_pressure_is_a_boundary_plugin(small_sim):
    """sphbc_wall_pressure is a boundary hook too: an observer may not implement it."""
    class Sneaky:
        @sphbc.hookimpl
        def sphbc_wall_pressure(self, sim, px, py):
            return np.zeros(len(px))

    with pytest.raises(PluginError, match="two boundary schemes"):
        small_sim.add_plugin(Sneaky())


class StepCounter:
    """Observer-only plugin: counts steps and checks that time advances."""

    def __init__(self):
        self.steps = 0
        self.times = []
        self.started = 0
        self.ended = []

    @sphbc.hookimpl
    def sphbc_run_start(self, sim):
        self.started += 1

    @sphbc.hookimpl
    def sphbc_step_end(self, sim):
        self.steps += 1
        self.times.append(sim.t)

    @sphbc.hookimpl
    def sphbc_run_end(self, sim, status):
        self.ended.append(status)


def test_observer_called_once_per_step(small_sim):
    """An observer-only plugin is accepted and sphbc_step_end runs once per step."""
    counter = StepCounter()
    small_sim.add_plugin(counter)
    status = small_sim.run(0.01, 0.005)
    assert status == "completed"
    assert small_sim.step_count > 0
    assert counter.steps == small_sim.step_count
    assert counter.started == 1 and counter.ended == ["completed"]
    assert np.all(np.diff(counter.times) > 0)
    assert counter.times[-1] == pytest.approx(0.01, abs=1e-12)


def test_observer_at_prepare_called_once_per_step():
    """Observers given to prepare() take part in the run as well."""
    counter = StepCounter()
    sim, _ = api.prepare(case="hydrostatic", scheme="monaghan", resolution=8,
                         observers=(counter,))
    sim.run(0.005, 0.005)
    assert counter.steps == sim.step_count > 0


def test_observer_output_attrs_merged(run_case):
    """sphbc_output_attrs of an observer lands in the file; core attributes win."""
    class Attrs:
        @sphbc.hookimpl
        def sphbc_output_attrs(self, sim):
            return {"my_note": "hello", "status": "overridden?", "my_list": [1, 2]}

    _, ds = run_case(case="hydrostatic", scheme="mirror", resolution=8, t_end=0.002,
                     dt_out=0.001, observers=(Attrs(),))
    assert ds.attrs["my_note"] == "hello"
    assert ds.attrs["status"] == "completed"
    assert ds.attrs["my_list"] == "[1, 2]"


# ------------------------------------------------------- runtime registration
class NullScheme:
    """A scheme with no boundary hooks at all (the fluid sees no wall)."""


def test_runtime_registration(registered):
    """register_scheme makes a scheme available to prepare() and the catalogue."""
    registered("test-null", NullScheme, "does nothing")
    schemes = sphbc.load_schemes()
    assert "test-null" in schemes
    assert schemes["test-null"].provider == "<runtime>"
    assert schemes["test-null"].description == "does nothing"
    sim, _ = api.prepare(case="hydrostatic", scheme="test-null", resolution=8)
    assert sim.scheme_name == "test-null"
    assert sim.run(0.002, 0.001) == "completed"


def test_runtime_registration_with_params(registered):
    """Declared params are resolved (defaults, validation) before the factory is called."""
    seen = {}

    def factory(gain=1.5):
        seen["gain"] = gain
        return NullScheme()

    registered("test-params", factory, params={"gain": sphbc.Param(1.5, "gain", low=0.0)})
    api.prepare(case="hydrostatic", scheme="test-params", resolution=8,
                settings={"scheme.gain": 3})
    assert seen["gain"] == 3.0 and isinstance(seen["gain"], float)
    with pytest.raises(sphbc.ConfigError, match="scheme.gain"):
        api.prepare(case="hydrostatic", scheme="test-params", resolution=8,
                    settings={"scheme.gain": -1})


def test_register_same_name_twice_refused(registered):
    registered("test-null", NullScheme)
    with pytest.raises(PluginError, match="test-null"):
        sphbc.register_scheme("test-null", NullScheme, "again")


@pytest.mark.parametrize("name", ["Test", "test_x", "9lives", "", "a b"])
def test_register_bad_name_refused(name):
    """Names are lower case letters, digits and '-', starting with a letter."""
    try:
        with pytest.raises(PluginError):
            sphbc.register_scheme(name, NullScheme, "bad name")
    finally:
        sphbc.unregister_scheme(name)


def test_register_non_callable_factory_refused():
    try:
        with pytest.raises(PluginError, match="not callable"):
            sphbc.register_scheme("test-notcallable", object(), "bad factory")
    finally:
        sphbc.unregister_scheme("test-notcallable")


def test_runtime_name_clashing_with_builtin_reported():
    """A runtime scheme named like a built-in one is a PluginError (at registration or
    when the catalogue is built), never a silent replacement."""
    try:
        with pytest.raises(PluginError, match="mirror"):
            sphbc.register_scheme("mirror", NullScheme, "impostor")
            sphbc.load_schemes()
    finally:
        sphbc.unregister_scheme("mirror")
    assert sphbc.load_schemes()["mirror"].factory is MirrorGhosts


def test_factory_that_raises_names_the_scheme(registered):
    def broken(**_):
        raise RuntimeError("boom")

    registered("test-broken", broken)
    with pytest.raises(PluginError, match="test-broken") as err:
        api.prepare(case="hydrostatic", scheme="test-broken", resolution=8)
    assert "boom" in str(err.value)


def test_hook_argument_unknown_to_spec_refused_for_scheme(registered):
    """A scheme hook with an argument the spec lacks: pluggy validation -> PluginError."""
    class BadArgs:
        @sphbc.hookimpl
        def sphbc_boundary_forces(self, sim, ax, ay, az):
            pass

    registered("test-badargs", BadArgs)
    with pytest.raises(PluginError, match="test-badargs") as err:
        api.prepare(case="hydrostatic", scheme="test-badargs", resolution=8)
    assert "az" in str(err.value)


def test_hook_argument_unknown_to_spec_refused_for_observer(small_sim):
    class BadObserver:
        @sphbc.hookimpl
        def sphbc_step_end(self, sim, foo):
            pass

    with pytest.raises(PluginError, match="BadObserver") as err:
        small_sim.add_plugin(BadObserver())
    assert "foo" in str(err.value)


def test_plugin_validation_error_is_one_line(registered):
    """PluginError messages are one line (errors.py, cli.py: the CLI prints them as a
    single 'sphbc: error:' line), also when they wrap pluggy's validation message."""
    class BadArgs:
        @sphbc.hookimpl
        def sphbc_boundary_forces(self, sim, ax, ay, az):
            pass

    registered("test-badargs", BadArgs)
    with pytest.raises(PluginError) as err:
        api.prepare(case="hydrostatic", scheme="test-badargs", resolution=8)
    assert "\n" not in str(err.value), str(err.value)


class Misspelt:
    """An observer whose hook matches no spec (sphbc_step_ended)."""

    @sphbc.hookimpl
    def sphbc_step_ended(self, sim):
        pass


def test_unknown_hook_refused_at_prepare():
    """A hook implementation with no spec is refused when the run is assembled."""
    with pytest.raises(PluginError, match="Misspelt"):
        api.prepare(case="hydrostatic", scheme="mirror", resolution=8, observers=(Misspelt(),))


def test_unknown_hook_refused_by_add_plugin(small_sim):
    """... and equally when the observer is added later with add_plugin (otherwise the
    hook is silently never called)."""
    with pytest.raises(PluginError, match="Misspelt"):
        small_sim.add_plugin(Misspelt())


def test_sources_of_wrong_type_refused(registered):
    """sphbc_boundary_sources must return a ParticleSet or None."""
    class WrongSources:
        @sphbc.hookimpl
        def sphbc_boundary_sources(self, sim):
            return [1, 2, 3]

    registered("test-wrong-sources", WrongSources)
    sim, _ = api.prepare(case="hydrostatic", scheme="test-wrong-sources", resolution=8)
    with pytest.raises(PluginError, match="test-wrong-sources"):
        sim.run(0.002, 0.001)


# --------------------------------------------------- physics, each scheme
_runs = {}


def _run_once(tmp_path_factory, key, config):
    """Run a configuration once per session (several tests read the same file)."""
    if key not in _runs:
        out = tmp_path_factory.mktemp("runs") / f"{key[0]}-{key[1]}.nc"
        sim, path = api.execute(dict(config, out=str(out)))
        ds = xr.open_dataset(path)
        ds.load()
        ds.close()
        _runs[key] = (sim, ds)
    return _runs[key]


@pytest.fixture(params=SCHEMES)
def still_water(request, tmp_path_factory):
    """Hydrostatic tank, resolution 10, the case's end time (t* = 10), snapshots 0.05 s."""
    scheme = request.param
    return _run_once(tmp_path_factory, ("hydrostatic", scheme),
                     {"case": "hydrostatic", "scheme": scheme, "resolution": 10,
                      "dt_out": 0.05})


@pytest.fixture(params=[pytest.param(s, marks=pytest.mark.slow) for s in SCHEMES], ids=SCHEMES)
def dam_break(request, tmp_path_factory):
    """Buchner dam break, resolution 20, t_end 0.9 s, snapshots 0.05 s."""
    scheme = request.param
    return _run_once(tmp_path_factory, ("dambreak", scheme),
                     {"case": "dambreak", "scheme": scheme, "resolution": 20, "t_end": 0.9,
                      "dt_out": 0.05})


# Physics findings: properties the issue asks for that a scheme does not meet with its
# documented defaults.  Each is a strict xfail, so the assertion still runs and the suite
# fails the day the scheme starts meeting it (then delete the entry), and the day it fails
# otherwise (another message, or the measured value outside the band: conftest.Finding).  Each
# band is the measured value -+ a stated margin (ONSET_MARGIN for the onsets), never reaching up
# to the pass threshold, so that an improvement is flagged as well as a worsening; measured with
# `python -m pytest -n 0 tests/test_schemes.py -k impact_onset` (the value follows "now:" in the
# KnownFinding's message).
ONSET = r"^onset t\* = (\S+)$"
ONSET_MARGIN = 0.03  # t*: P1's onset is fixed before the impact's chaos (about 1 % of it)


def onset_band(measured):
    return (measured - ONSET_MARGIN, measured + ONSET_MARGIN)


FINDINGS = {
    ("settles", "monaghan"): Finding(
        "measured 0.180 sqrt(gH) at H/dx = 10: the wall is not in the sums, near-wall pressure "
        "noise keeps the lattice moving and the elastic r^-12 wall does not damp it (0.015 "
        "with scheme.wall_alpha = 0.4, tests/test_monaghan.py)",
        r"^max speed (\S+) sqrt\(gH\)", (0.180 - 0.06, 0.180 + 0.06)),  # -+ a third
    ("onset", "monaghan"): Finding(
        "measured t* = 2.774 at H/dx = 20: P1's pressure rises after the front reaches the "
        "wall (studies/dambreak/)", ONSET, onset_band(2.774)),
    ("onset", "adami"): Finding(
        "measured t* = 2.786 at H/dx = 20 (2.721 at 40, 2.693 at 80; 2.940 / 2.806 / 3.021 "
        "with pressure_offset 0): the no-slip wall's viscous term brakes the thin surge tip "
        "along the floor; free slip (no wall viscosity, TrixiParticles' setting) reaches P1 "
        "at 2.523 at H/dx 40 (studies/options/); the band excludes 2.940, so reverting the "
        "offset fails", ONSET, onset_band(2.786)),
    ("stays", "mdbc"): Finding(
        "measured: 1 particle behind a wall at t = 0.9 s (H/dx = 20; 1 at H/dx 40, in a thin "
        "film creeping 0.15 dx through the right wall at 0.14 m/s and back out; "
        "studies/dambreak/): the wall's density extrapolated from a sparse film barely "
        "rises, and nothing else stops a particle at p <= 0",
        # a count: 0 passes (the strict xfail flags it), one particle more is allowed
        r"^(\d+) particles outside the tank", (1, 2)),
    ("onset", "liu-shao"): Finding(
        "measured t* = 2.758 at H/dx = 20 (2.705 at 40): the front reaches the wall on time "
        "but the impact pressure stays below P1's height at first, as in Lobovsky et al.'s "
        "(2014) experiment at the same scaled height (onset 2.754; studies/sensors/)",
        ONSET, onset_band(2.758)),
}


def expect_finding(request, what, ds):
    """The finding's check: a strict xfail accepting only its message and band."""
    return known_finding(request, FINDINGS.get((what, ds.attrs["scheme"])))


def tstar(ds, t):
    return t * math.sqrt(float(ds.attrs["g"]) / float(ds.attrs["H"]))


def test_still_water_completes(still_water):
    sim, ds = still_water
    assert ds.attrs["status"] == "completed"
    assert tstar(ds, ds["time"].values[-1]) > 9.5


def test_still_water_settles(still_water, request):
    """After settling, max fluid speed over t* in [8, 10] stays below 0.05 sqrt(gH)."""
    _, ds = still_water
    t_ref = math.sqrt(float(ds.attrs["H"]) / float(ds.attrs["g"]))
    assert (tstar(ds, ds["time"].values) >= 8).sum() >= 5
    speed = metrics.max_speed(ds, 8 * t_ref, 10 * t_ref)
    with expect_finding(request, "settles", ds):
        assert speed < 0.05, f"max speed {speed:.3f} sqrt(gH) over t* in [8, 10]"


def test_still_water_stays_in_tank(still_water):
    _, ds = still_water
    outside = metrics.outside_count(ds)
    assert outside.shape == (ds.sizes["time"],)
    assert outside.max() == 0, f"{outside.max()} particles outside the tank"


@pytest.mark.parametrize("scheme", ["liu-shao", "monaghan"])
def test_wall_load_carries_the_weight(tmp_path_factory, scheme):
    """A repulsive scheme's own wall pressure is the force its wall exerts on the fluid per
    unit length: integrated over the floor of the still tank (probes every dx, trapezoid
    rule, mean over t* in [8, 10]) it carries the water's weight rho0 g H L within 2 %
    (measured at H/dx = 10: liu-shao 0.998, its centre station alone 1.043; monaghan 0.981,
    its lattice still moving)."""
    res, length = 10, 1.2
    dx = 0.6 / res
    n = int(round(length / dx))
    probes = {f"F{k}": (k * dx, 0.0) for k in range(n + 1)}
    _, ds = _run_once(tmp_path_factory, ("hydrostatic-floor", scheme),
                      {"case": "hydrostatic", "scheme": scheme, "resolution": res,
                       "dt_out": 0.5, "probes": probes})
    loads = []
    for k in range(n + 1):
        t, p = metrics.probe_series(ds, f"F{k}", var="probe_p_scheme")
        loads.append(p[t >= 8].mean())
    weights = np.full(n + 1, dx)
    weights[[0, -1]] = dx / 2
    carried = float(np.dot(loads, weights)) / length
    assert abs(carried - 1.0) < 0.02, f"floor carries {carried:.3f} of the weight"


def test_dam_break_completes(dam_break):
    _, ds = dam_break
    assert ds.attrs["status"] == "completed"


def test_dam_break_impact_onset(dam_break, request):
    """P1 impact onset (first p* > 0.1) at t* = 2.49 +- 0.25 (Buchner 2002)."""
    _, ds = dam_break
    t, p = metrics.probe_series(ds, "P1")
    onset = metrics.impact_onset(t, p)
    with expect_finding(request, "onset", ds):
        assert abs(onset - 2.49) <= 0.25, f"onset t* = {onset:.3f}"


def test_dam_break_impact_onset_lobovsky(dam_break):
    """P1's height scaled is Lobovsky et al.'s (2014) sensor 4 (80 mm at H = 0.3 m, y/H =
    0.267): the impact onset there (2.754 in his experiment) within +-0.25, the issue's
    tolerance at H/dx = 20.  It would fail for an onset at Buchner's 2.49."""
    ref = metrics.read_reference(needs_reference("lobovsky2014_H300_sensor4.csv"))
    _, ds = dam_break
    expected = metrics.impact_onset(ref["t_nd"], ref["p_nd"])
    assert abs(expected - 2.754) < 0.005  # the reference file is the one described
    t, p = metrics.probe_series(ds, "P1")
    onset = metrics.impact_onset(t, p)
    assert abs(onset - expected) <= 0.25, f"onset t* = {onset:.3f} against {expected:.3f}"


def test_dam_break_stays_in_tank(dam_break, request):
    _, ds = dam_break
    outside = metrics.outside_count(ds)
    with expect_finding(request, "stays", ds):
        assert outside.max() == 0, (f"{outside.max()} particles outside the tank (first at "
                                    f"t = {ds['time'].values[np.argmax(outside > 0)]:.3f} s)")


# ------------------------------------------- negative pressure at a wall
def _lone_particle_wall_accel(scheme, p_fluid, policy="clip-virtual"):
    """Wall acceleration (a - g) on a lone fluid particle dx/2 above the floor."""
    sim, _ = api.prepare(case="hydrostatic", scheme=scheme, resolution=8,
                         settings={"negative_pressure": policy})
    f = sim.fluid
    k = int(np.argmin(np.abs(f.x - 0.6) + f.y))  # bottom row, mid tank
    sim.fluid = f.subset(np.array([k]))
    sim.fluid.p[:] = p_fluid
    sim.fluid.rho[:] = density_array(sim.fluid.p, sim.rho0, sim.c0)
    sim.hook.sphbc_boundary_setup(sim=sim)
    _, ax, ay = sim.evaluate_rates()
    return ax[0], ay[0] + sim.g


def test_mirror_wall_pushes_positive_pressure_particle():
    """A lone particle with p > 0 near the floor is pushed up by its mirror image."""
    ax, ay = _lone_particle_wall_accel("mirror", 1000.0)
    assert ay > 0 and abs(ax) < 1e-9 * ay


@pytest.mark.parametrize("scheme", ["mirror", "liu-shao"])
def test_clip_wall_never_pulls_the_fluid(scheme):
    """numerics.negative_pressure = 'clip-wall' is documented as 'a wall never pulls':
    a lone particle with p < 0 next to the floor is not accelerated into it by the
    wall's virtual particles (liu-shao's repulsion only adds to that)."""
    _, ay = _lone_particle_wall_accel(scheme, -1000.0, policy="clip-wall")
    assert ay >= 0.0, f"wall acceleration {ay:.3g} m/s^2 points into the floor"


def test_clip_virtual_keeps_the_fluid_tension():
    """'clip-virtual' clips only the virtual pressure, as documented: a lone fluid particle
    in tension still pulls on its mirror image (so it is drawn towards the wall)."""
    _, ay = _lone_particle_wall_accel("mirror", -1000.0, policy="clip-virtual")
    assert ay < 0.0


@pytest.mark.parametrize("factor", [0.0, 10.0])
def test_mirror_viscosity_factor_scales_the_wall_viscosity(factor):
    """scheme.viscosity_factor multiplies alpha between the fluid and its images only: a
    lone particle at p = 0 falling onto the floor is braked by artificial viscosity
    alone, factor times as hard as with the factor 1."""
    def wall_braking(viscosity_factor):
        sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8,
                             settings={"scheme.viscosity_factor": viscosity_factor})
        f = sim.fluid
        k = int(np.argmin(np.abs(f.x - 0.6) + f.y))  # bottom row, mid tank
        sim.fluid = f.subset(np.array([k]))
        sim.fluid.p[:] = 0.0
        sim.fluid.rho[:] = sim.rho0
        sim.fluid.v[:] = -1.0
        sim.hook.sphbc_boundary_setup(sim=sim)
        _, _, ay = sim.evaluate_rates()
        return ay[0] + sim.g

    one = wall_braking(1.0)
    assert one > 0.0
    assert wall_braking(factor) == pytest.approx(factor * one, rel=1e-12, abs=1e-12)


def test_liu_shao_mirror_sampled_hydrostatic_ghosts_continue_the_gradient():
    """scheme.sample_at=mirror + scheme.hydrostatic: in the initial still water the virtual
    particles under the floor's middle carry rho0 g (H - y) within 2 % (they sample at their
    image inside the fluid and add the hydrostatic difference); with the seed's default
    (Shepard at the particle itself) the deepest row is about 6 % low."""
    results = {}
    for label, settings in (("mirror", {"scheme.sample_at": "mirror", "scheme.hydrostatic": True}),
                            ("self", {})):
        sim, _ = api.prepare(case="hydrostatic", scheme="liu-shao", resolution=40,
                             settings=settings)
        sim.hook.sphbc_boundary_setup(sim=sim)
        sim.evaluate_rates()
        v = sim.virtual
        sel = (v.x > 0.3) & (v.x < 0.9) & (v.y < -0.5 * sim.dx)
        results[label] = v.p[sel] / (sim.rho0 * sim.g * (sim.H - v.y[sel]))
    assert np.abs(results["mirror"] - 1.0).max() < 0.02
    assert results["self"].min() < 0.96


# ------------------------------------------- mirror: continuity velocity of the images
def _mirror_front_density_rates(continuity, u):
    """drho/dt of the dam-break column's bottom-front particles with the whole column
    sliding at u [m/s] along the floor."""
    sim, _ = api.prepare(case="dambreak", scheme="mirror", resolution=8,
                         settings={"scheme.continuity_velocity": continuity})
    sim.fluid.u[:] = u
    sim.hook.sphbc_boundary_setup(sim=sim)
    drho, _, _ = sim.evaluate_rates()
    f = sim.fluid
    front = (f.x > f.x.max() - 3 * sim.dx) & (f.y < sim.support)
    assert front.sum() >= 4
    return drho[front], sim.rho0 * u / sim.dx


def test_mirror_tangential_continuity_sees_no_sliding():
    """A column sliding uniformly along a free-slip floor is a translation: no density rate.
    scheme.continuity_velocity = tangential (the wall's normal velocity 0, the particle's
    tangential velocity) gives the sliding front exactly the rates of the column at rest;
    the default, the wall's velocity (0), lets the front particles see their floor images
    slide behind them (documented in plugins/mirror.py with why it stays the default)."""
    at_rest, _ = _mirror_front_density_rates("tangential", 0.0)
    sliding, scale = _mirror_front_density_rates("tangential", 1.0)
    np.testing.assert_allclose(sliding, at_rest, rtol=0, atol=1e-9 * scale)
    wall_rest, _ = _mirror_front_density_rates("wall", 0.0)
    wall_sliding, _ = _mirror_front_density_rates("wall", 1.0)
    assert np.abs(wall_sliding - wall_rest).max() > 1e-3 * scale


# ------------------------------------------- mirror: a particle found behind a wall
@pytest.mark.parametrize("slip, restitution", [("free-slip", 1.0), ("free-slip", 0.5),
                                               ("free-slip", 0.0), ("no-slip", 0.5)])
def test_mirror_crossing_particle_reflected_with_restitution(slip, restitution):
    """A particle found d behind the floor is put d above it; it leaves with -e times its
    normal velocity (scheme.crossing_restitution = e; 1 is its image's), the tangential
    velocity kept under free slip and reversed under no slip."""
    sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8,
                         settings={"scheme.slip": slip,
                                   "scheme.crossing_restitution": restitution})
    sim.hook.sphbc_boundary_setup(sim=sim)
    f = sim.fluid
    k = int(np.argmin(np.abs(f.x - 0.6) + f.y))  # bottom row, mid tank
    depth = 0.2 * sim.dx
    f.y[k], f.u[k], f.v[k] = -depth, 0.7, -1.5
    sim.hook.sphbc_boundary_correct(sim=sim)
    assert f.y[k] == pytest.approx(depth)
    assert f.v[k] == pytest.approx(1.5 * restitution)
    assert f.u[k] == pytest.approx(0.7 if slip == "free-slip" else -0.7)
