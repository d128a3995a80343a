"""Declared parameters: defaults, allowed ranges and documentation, validated in one place."""
import functools
import inspect
from dataclasses import dataclass, field
from typing import Any

from ..errors import ConfigError


@dataclass(frozen=True)
class Param:
    """One parameter.  ``low``/``high`` bound numbers (``open_low``: strict), ``choices`` strings."""

    default: Any
    doc: str
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    choices: tuple = field(default_factory=tuple)

    def allowed(self):
        if self.choices:
            return "one of " + ", ".join(map(str, self.choices))
        if isinstance(self.default, bool):
            return "true or false"
        lo = "" if self.low is None else (f"> {self.low}" if self.open_low else f">= {self.low}")
        hi = "" if self.high is None else f"<= {self.high}"
        return " and ".join(s for s in (lo, hi) if s) or "a number"

    def check(self, name, value):
        """Return ``value`` converted to the default's type, or raise ConfigError."""
        bad = ConfigError(f"{name} = {value!r}: must be {self.allowed()}")
        if self.choices:
            if value not in self.choices:
                raise bad
            return value
        if isinstance(self.default, bool):
            if not isinstance(value, bool):
                raise bad
            return value
        if isinstance(self.default, (int, float)):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise bad
            if isinstance(self.default, int) and not float(value).is_integer():
                raise bad
            value = type(self.default)(value)
            if value != value:  # NaN
                raise bad
            if self.low is not None and (value <= self.low if self.open_low else value < self.low):
                raise bad
            if self.high is not None and value > self.high:
                raise bad
            return value
        return value


def resolve(spec, given, prefix=""):
    """Merge ``given`` over the defaults of ``spec`` and validate every value."""
    unknown = sorted(set(given) - set(spec))
    if unknown:
        raise ConfigError(f"unknown parameter {prefix}{unknown[0]}: known are "
                          + ", ".join(prefix + k for k in spec))
    out = {}
    for name, p in spec.items():
        out[name] = p.check(prefix + name, given.get(name, p.default))
    return out


def takes(spec):
    """Class decorator: a scheme whose ``__init__`` takes the parameters that ``spec`` (a
    dict of :class:`Param`, the scheme's ``PARAMS``) declares, with their defaults from
    ``spec`` only.

    ``__init__`` names each parameter keyword-only and without a default
    (``def __init__(self, *, coef, slip)``); the decorated class, still the scheme's factory,
    fills in every parameter a call leaves out with its default and checks every value
    (:func:`resolve`), so ``cls()`` builds the scheme with its declared defaults.  Its
    signature shows them.  A parameter that ``__init__`` and ``spec`` do not both name, or a
    default written into ``__init__``, is a TypeError when the class is defined."""
    def decorate(cls):
        init = cls.__init__
        sig = inspect.signature(init)
        self_param, *params = sig.parameters.values()
        named = [p.name for p in params if p.kind is p.KEYWORD_ONLY]
        where = f"{cls.__qualname__}.__init__"
        if len(named) != len(params):
            raise TypeError(f"{where}: every parameter keyword-only (after '*')")
        if set(named) != set(spec):
            odd = sorted(set(named) ^ set(spec))
            raise TypeError(f"{where} and its Params name different parameters: {odd[0]!r}")
        for p in params:
            if p.default is not p.empty:
                raise TypeError(f"{where}: {p.name} = {p.default!r} -- its default is declared "
                                "in its Param only")

        @functools.wraps(init)
        def __init__(self, **given):
            init(self, **resolve(spec, given, prefix="scheme."))

        __init__.__signature__ = sig.replace(parameters=[self_param] + [
            inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=p.default)
            for name, p in spec.items()])
        cls.__init__ = __init__
        return cls
    return decorate


def parse_value(text):
    """Parse a --set value: int, float, true/false, else the string itself."""
    low = text.strip().lower()
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text.strip()
