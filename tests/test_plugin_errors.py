"""Errors a plugin author meets: each is one line (sphbc.errors.PluginError) naming the
plugin and the hook, or the scheme, that broke the contract."""
from dataclasses import dataclass

import numpy as np
import pytest

import sphbc
from sphbc import api, cli, registry
from sphbc.errors import PluginError
from sphbc.particles import ParticleSet


def one_line(err):
    text = str(err.value)
    assert "\n" not in text, text
    return text


def refusal(registered, name, factory):
    """Register ``factory`` as scheme ``name``; the one-line PluginError preparing it raises."""
    registered(name, factory)
    with pytest.raises(PluginError) as err:
        api.prepare(case="hydrostatic", scheme=name, resolution=8)
    return one_line(err)


def run_briefly(scheme):
    sim, _ = api.prepare(case="hydrostatic", scheme=scheme, resolution=8)
    sim.run(0.002, 0.001)


# ------------------------------------------------------ hook implementations
class WrongArgument:
    @sphbc.hookimpl
    def sphbc_boundary_update(self, sim, fluid):
        pass


class MisspeltHook:
    @sphbc.hookimpl
    def sphbc_boundary_force(self, sim, ax, ay):
        pass


def test_hook_argument_the_spec_lacks(registered):
    text = refusal(registered, "test-wrong-argument", WrongArgument)
    assert "scheme:test-wrong-argument" in text and "sphbc_boundary_update" in text
    assert "fluid" in text


def test_misspelt_hook_of_a_scheme(registered):
    """A scheme hook that matches no spec would never be called: refused when the run is
    assembled."""
    text = refusal(registered, "test-misspelt", MisspeltHook)
    assert "scheme:test-misspelt" in text and "'sphbc_boundary_force'" in text
    assert "did you mean sphbc_boundary_forces?" in text


def test_two_boundary_schemes_in_one_run():
    class Second:
        @sphbc.hookimpl
        def sphbc_boundary_sources(self, sim):
            return None

    with pytest.raises(PluginError) as err:
        api.prepare(case="hydrostatic", scheme="mirror", resolution=8, observers=(Second(),))
    text = one_line(err)
    assert "two boundary schemes" in text and "Second" in text
    assert "sphbc_boundary_sources" in text and "'mirror'" in text


def test_factory_that_raises(registered):
    def factory():
        raise ZeroDivisionError("no walls today")

    text = refusal(registered, "test-raising-factory", factory)
    assert "test-raising-factory" in text and "<runtime>" in text
    assert "ZeroDivisionError: no walls today" in text


def test_factory_rejecting_its_parameters_is_a_config_error(registered):
    """A factory raising ConfigError (a bad combination of parameter values) reaches the
    user as that one-line ConfigError, not as a broken plugin."""
    def factory(width=1.0):
        raise sphbc.ConfigError(f"scheme.width = {width}: too wide for this tank")

    registered("test-config-factory", factory, params={"width": sphbc.Param(1.0, "width")})
    with pytest.raises(sphbc.ConfigError) as err:
        api.prepare(case="hydrostatic", scheme="test-config-factory", resolution=8)
    assert not isinstance(err.value, PluginError)
    assert one_line(err) == "scheme.width = 1.0: too wide for this tank"


# ----------------------------------------------------- discovery (entry points)
@dataclass
class FakeEntryPoint:
    """Stands in for importlib.metadata.EntryPoint of a third-party distribution."""

    name: str
    target: object
    value: str = "sphbc_fake_plugin"
    dist: object = None

    def load(self):
        if isinstance(self.target, Exception):
            raise self.target
        return self.target


class Announces:
    """A plugin module announcing schemes ``names``."""

    def __init__(self, *names):
        self.names = names

    @sphbc.hookimpl
    def sphbc_register_schemes(self, register):
        for name in self.names:
            register(name, object, f"scheme {name}")


class AnnouncesBrokenly:
    @sphbc.hookimpl
    def sphbc_register_schemes(self, register):
        raise KeyError("walls")


class TypoModule:
    @sphbc.hookimpl
    def sphbc_register_scheme(self, register):  # missing "s"
        pass


@pytest.fixture
def entry_points(monkeypatch):
    """Replace the installed entry points by fakes (and let non-sphbc ones load)."""
    monkeypatch.setenv("SPHBC_BUILTIN_ONLY", "0")

    def install(*eps):
        monkeypatch.setattr(registry, "entry_points", lambda group: list(eps))

    return install


def test_entry_point_plugin_appears(entry_points):
    entry_points(FakeEntryPoint("third", Announces("third-scheme")))
    schemes = sphbc.load_schemes()
    assert list(schemes) == ["third-scheme"] and schemes["third-scheme"].provider == "third"


def test_same_scheme_name_from_two_plugins(entry_points):
    entry_points(FakeEntryPoint("first", Announces("twin")),
                 FakeEntryPoint("second", Announces("twin")))
    with pytest.raises(PluginError) as err:
        sphbc.load_schemes()
    text = one_line(err)
    assert "'twin' registered twice" in text and "'first'" in text and "'second'" in text


def test_same_scheme_name_twice_from_one_plugin(entry_points):
    entry_points(FakeEntryPoint("greedy", Announces("again", "again")))
    with pytest.raises(PluginError, match="'again' registered twice: by 'greedy' and by 'greedy'"):
        sphbc.load_schemes()


def test_runtime_scheme_clashing_with_an_entry_point(entry_points, registered):
    entry_points(FakeEntryPoint("third", Announces("taken")))
    registered("taken", object)
    with pytest.raises(PluginError) as err:
        sphbc.load_schemes()
    assert "'third'" in one_line(err) and "<runtime>" in str(err.value)


def test_misspelt_hook_of_a_plugin_module(entry_points):
    entry_points(FakeEntryPoint("typo", TypoModule()))
    with pytest.raises(PluginError) as err:
        sphbc.load_schemes()
    text = one_line(err)
    assert "'typo'" in text and "sphbc_register_scheme" in text


def test_register_schemes_that_raises(entry_points):
    entry_points(FakeEntryPoint("shaky", AnnouncesBrokenly()))
    with pytest.raises(PluginError) as err:
        sphbc.load_schemes()
    text = one_line(err)
    assert "'shaky'" in text and "sphbc_register_schemes raised KeyError" in text


def test_plugin_that_fails_to_import(entry_points):
    entry_points(FakeEntryPoint("missing", ModuleNotFoundError("No module named 'numpyy'")))
    with pytest.raises(PluginError) as err:
        sphbc.load_schemes()
    text = one_line(err)
    assert "'missing'" in text and "failed to import" in text and "numpyy" in text


# ------------------------------------------- return values of boundary hooks
def virtual_set(n=5):
    z = np.zeros(n)
    return ParticleSet(np.linspace(0.1, 0.5, n), z - 0.05, z, z, z + 1000.0, z, z + 3.6)


def broken_sources(change):
    class Broken:
        @sphbc.hookimpl
        def sphbc_boundary_sources(self, sim):
            vs = virtual_set()
            change(vs)
            return vs

    return Broken


SOURCE_DEFECTS = {
    "rho as int64": (lambda vs: setattr(vs, "rho", np.full(5, 1000)), "rho has dtype int64"),
    "float32 x": (lambda vs: setattr(vs, "x", vs.x.astype(np.float32)), "x has dtype float32"),
    "short p": (lambda vs: setattr(vs, "p", np.zeros(4)), "p has shape (4,), expected (5,)"),
    "strided u": (lambda vs: setattr(vs, "u", np.zeros(10)[::2]), "u is not contiguous"),
    "NaN m": (lambda vs: vs.m.__setitem__(2, np.nan), "m has 1 non-finite value(s), the first nan"
              " at index 2"),
    "inf vc": (lambda vs: setattr(vs, "vc", np.full(5, np.inf)), "vc has 5 non-finite"),
    "list uc": (lambda vs: setattr(vs, "uc", [0.0] * 5), "uc is a list"),
    "negative alpha_factor": (lambda vs: setattr(vs, "alpha_factor", -1.0),
                              "alpha_factor is -1.0, expected a finite number >= 0"),
    "NaN alpha_factor": (lambda vs: setattr(vs, "alpha_factor", float("nan")),
                         "alpha_factor is nan"),
}


@pytest.mark.parametrize("defect", list(SOURCE_DEFECTS))
def test_sources_with_broken_arrays(registered, defect):
    change, expected = SOURCE_DEFECTS[defect]
    registered("test-broken-sources", broken_sources(change))
    with pytest.raises(PluginError) as err:
        run_briefly("test-broken-sources")
    text = one_line(err)
    assert text.startswith("plugin 'scheme:test-broken-sources': sphbc_boundary_sources returned")
    assert expected in text, text


def test_sources_of_the_wrong_type(registered):
    class Dict:
        @sphbc.hookimpl
        def sphbc_boundary_sources(self, sim):
            return {"x": np.zeros(3)}

    registered("test-dict-sources", Dict)
    with pytest.raises(PluginError) as err:
        run_briefly("test-dict-sources")
    assert "sphbc_boundary_sources returned a dict, expected a ParticleSet or None" in one_line(err)


def test_valid_sources_pass_the_checks(registered):
    """A well-formed set (and the empty set) passes and enters the sums."""
    class Valid:
        @sphbc.hookimpl
        def sphbc_boundary_sources(self, sim):
            return virtual_set()

    registered("test-valid-sources", Valid)
    sim, _ = api.prepare(case="hydrostatic", scheme="test-valid-sources", resolution=8)
    assert sim.run(0.002, 0.001) == "completed"
    assert sim.virtual.n == 5


def wall_pressure_scheme(value):
    class Pressure:
        @sphbc.hookimpl
        def sphbc_wall_pressure(self, sim, px, py):
            return value(px)

    return Pressure


@pytest.mark.parametrize("value,expected", [
    (lambda px: np.zeros(len(px) + 1), "dtype float64, shape (3,), expected a float64 array of "
                                       "len(px) = 2"),
    (lambda px: np.zeros(len(px), np.float32), "dtype float32"),
    (lambda px: [0.0] * len(px), "a list, expected"),
    (lambda px: 101325.0, "a float, expected"),
])
def test_wall_pressure_of_the_wrong_length_or_dtype(registered, value, expected):
    registered("test-wall-pressure", wall_pressure_scheme(value))
    with pytest.raises(PluginError) as err:
        run_briefly("test-wall-pressure")
    text = one_line(err)
    assert text.startswith("plugin 'scheme:test-wall-pressure': sphbc_wall_pressure returned")
    assert expected in text, text


def test_wall_pressure_none_or_valid_accepted(registered):
    """None means "no own method"; a float64 array of len(px) is written as probe_p_scheme."""
    registered("test-wall-pressure", wall_pressure_scheme(lambda px: np.full(len(px), 7.0)))
    sim, rec = api.prepare(case="hydrostatic", scheme="test-wall-pressure", resolution=8)
    sim.run(0.002, 0.001)
    assert rec.has_scheme_pressure and np.all(np.array(rec.probe_p_scheme) == 7.0)


def test_cli_prints_the_plugin_error_as_one_line(registered, capsys, tmp_path):
    """What the author sees from the command line: `sphbc: error: plugin ...`, status 2."""
    registered("test-broken-sources", broken_sources(SOURCE_DEFECTS["short p"][0]))
    rc = cli.main(["run", "hydrostatic", "--scheme", "test-broken-sources", "--resolution", "8",
                   "--t-end", "0.002", "--dt-out", "0.001", "--out", str(tmp_path / "x.nc")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.splitlines() == [err.strip()] and err.startswith(
        "sphbc: error: plugin 'scheme:test-broken-sources': sphbc_boundary_sources returned")


class RaisingForces:
    """A scheme whose force hook has a bug."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        raise ZeroDivisionError("division by\nzero in my kernel")


def test_a_hook_that_raises_is_one_line_naming_plugin_and_hook(registered):
    registered("test-raising-hook", RaisingForces)
    sim, _ = api.prepare(case="hydrostatic", scheme="test-raising-hook", resolution=8)
    with pytest.raises(PluginError) as err:
        sim.run(0.01, 0.01)
    assert one_line(err) == ("plugin 'scheme:test-raising-hook': sphbc_boundary_forces raised "
                             "ZeroDivisionError: division by zero in my kernel")


def test_a_hook_that_raises_exits_2_from_the_cli(registered, capsys, tmp_path):
    from sphbc import cli
    registered("test-raising-hook", RaisingForces)
    rc = cli.main(["run", "hydrostatic", "--scheme", "test-raising-hook", "--resolution", "8",
                   "--t-end", "0.01", "--out", str(tmp_path / "x.nc")])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert err.strip().endswith("sphbc_boundary_forces raised ZeroDivisionError: division by "
                                "zero in my kernel")


class Counting:
    """Announces one scheme and counts how often it is asked to."""

    def __init__(self, name):
        self.name, self.calls = name, 0

    @sphbc.hookimpl
    def sphbc_register_schemes(self, register):
        self.calls += 1
        register(self.name, object, f"scheme {self.name}")


def test_the_catalogue_is_built_once_for_a_set_of_plugins(entry_points, registered):
    """Calls of load_schemes do not ask the plugins again while the same plugin modules are
    installed; another plugin appearing rebuilds it; runtime schemes are seen at once."""
    first = Counting("first-scheme")
    entry_points(FakeEntryPoint("first", first))
    a, b = sphbc.load_schemes(), sphbc.load_schemes()
    assert first.calls == 1 and a == b and a["first-scheme"] is b["first-scheme"]
    registered("runtime-scheme", object)
    assert set(sphbc.load_schemes()) == {"first-scheme", "runtime-scheme"} and first.calls == 1
    second = Counting("second-scheme")
    entry_points(FakeEntryPoint("first", first), FakeEntryPoint("second", second))
    assert set(sphbc.load_schemes()) == {"first-scheme", "second-scheme", "runtime-scheme"}
    assert first.calls == 2 and second.calls == 1
