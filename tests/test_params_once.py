"""A scheme's parameters are declared once: its ``PARAMS`` hold the defaults, and its factory
builds the scheme with those defaults.

For every registered scheme, the example plugin's ``kajtar`` included (loaded from the source
tree and registered through its own ``sphbc_register_schemes``, as its entry point would):
the factory's signature gives each declared parameter the declared default (same value, same
type), and calling the factory with no parameters builds the same object as calling it with
every declared default.  The built-in schemes declare their defaults only in ``PARAMS``
(:func:`sphbc.params.takes`); their ``__init__`` has none of its own."""
import dataclasses
import importlib
import inspect
import sys
from pathlib import Path

import numpy as np
import pytest

import sphbc
from sphbc.errors import ConfigError
from sphbc.params import Param, takes
from sphbc.registry import SchemeInfo

from conftest import SCHEMES

EXAMPLE_PLUGIN = Path(__file__).resolve().parent.parent / "studies" / "example-plugin"


def example_plugin_schemes():
    """The schemes the unmodified example plugin registers, as its entry point would."""
    if str(EXAMPLE_PLUGIN) not in sys.path:
        sys.path.insert(0, str(EXAMPLE_PLUGIN))
    module = importlib.import_module("sphbc_kajtar")
    found = {}

    def register(name, factory, description, params=None):
        found[name] = SchemeInfo(name, factory, description, dict(params or {}), "kajtar")
    module.sphbc_register_schemes(register=register)
    return found


CATALOGUE = {**sphbc.load_schemes(), **example_plugin_schemes()}


def test_every_scheme_is_covered():
    assert set(CATALOGUE) == set(SCHEMES) | {"kajtar"}


def declared_defaults(info):
    return {name: p.default for name, p in info.params.items()}


def same(a, b):
    """Equal, and of the same type, down through arrays, containers and object state."""
    if type(a) is not type(b):
        return False
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(map(same, a, b))
    if dataclasses.is_dataclass(a) or (hasattr(a, "__dict__") and not callable(a)):
        return same(vars(a), vars(b))
    return a == b


@pytest.mark.parametrize("scheme", sorted(CATALOGUE))
def test_factory_signature_defaults_are_the_declared_ones(scheme):
    """Each declared parameter is a parameter of the factory whose default is PARAMS'."""
    info = CATALOGUE[scheme]
    sig = inspect.signature(info.factory).parameters
    for name, default in declared_defaults(info).items():
        assert name in sig, f"{scheme}: the factory takes no parameter {name!r}"
        got = sig[name].default
        assert got is not inspect.Parameter.empty, (
            f"{scheme}: the factory gives {name} no default (PARAMS: {default!r})")
        assert type(got) is type(default) and got == default, (
            f"{scheme}: the factory's default {name} = {got!r}, PARAMS' = {default!r}")


@pytest.mark.parametrize("scheme", sorted(CATALOGUE))
def test_factory_without_parameters_builds_the_declared_defaults(scheme):
    """``factory()`` and ``factory(**the declared defaults)`` build the same scheme object
    (what a run gets: the registry passes every declared parameter)."""
    info = CATALOGUE[scheme]
    bare, declared = info.factory(), info.factory(**declared_defaults(info))
    assert type(bare) is type(declared)
    assert vars(bare).keys() == vars(declared).keys()
    for key in vars(declared):
        assert same(vars(bare)[key], vars(declared)[key]), (
            f"{scheme}: {key} = {vars(bare)[key]!r} from factory(), "
            f"{vars(declared)[key]!r} from the declared defaults")


@pytest.mark.parametrize("scheme", SCHEMES)
def test_builtin_schemes_declare_each_default_once(scheme):
    """A built-in scheme's class is built with :func:`takes` from its module's PARAMS, and its
    own ``__init__`` declares no default."""
    info = CATALOGUE[scheme]
    module = sys.modules[info.factory.__module__]
    assert module.__name__.startswith("sphbc_plugins.")
    assert info.params == module.PARAMS
    init = getattr(info.factory.__init__, "__wrapped__", None)
    assert init is not None, f"{scheme}: {info.factory.__name__} is not declared with takes(PARAMS)"
    own = inspect.signature(init).parameters
    assert list(own)[1:] and set(list(own)[1:]) == set(module.PARAMS)
    assert all(p.default is inspect.Parameter.empty for p in own.values())


# ---------------------------------------------------------------- the helper
SPEC = {"gain": Param(2.0, "gain", low=0.0), "mode": Param("a", "mode", choices=("a", "b"))}


@takes(SPEC)
class Scheme:
    def __init__(self, *, gain, mode):
        self.gain, self.mode = gain, mode


def test_takes_fills_defaults_and_checks_values():
    s = Scheme()
    assert (s.gain, s.mode) == (2.0, "a")
    s = Scheme(gain=3)
    assert type(s.gain) is float and s.gain == 3.0
    assert str(inspect.signature(Scheme)) == "(*, gain=2.0, mode='a')"
    with pytest.raises(ConfigError, match=r"scheme.gain = -1: must be >= 0.0"):
        Scheme(gain=-1)
    with pytest.raises(ConfigError, match="unknown parameter scheme.other"):
        Scheme(other=1)


def test_takes_keeps_subclasses_working():
    class Recording(Scheme):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.seen = kw

    r = Recording(mode="b")
    assert (r.gain, r.mode, r.seen) == (2.0, "b", {"mode": "b"})


@pytest.mark.parametrize("init,message", [
    ("def __init__(self, *, gain, mode='a'): pass", "mode = 'a' -- its default is declared"),
    ("def __init__(self, *, gain): pass", "name different parameters: 'mode'"),
    ("def __init__(self, *, gain, mode, extra): pass", "name different parameters: 'extra'"),
    ("def __init__(self, gain, *, mode): pass", "every parameter keyword-only"),
])
def test_takes_refuses_a_second_declaration(init, message):
    space = {}
    exec(f"class Bad:\n    {init}", space)
    with pytest.raises(TypeError, match=message):
        takes(SPEC)(space["Bad"])
