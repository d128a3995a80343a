"""Probe lines: n probes at evenly spaced points between two ends, named ``NAME[0]`` ...
``NAME[n-1]`` (a velocity or pressure profile across the flow, read as the single probes
are).  Given as ``--probe-line NAME=X0,Y0,X1,Y1,N``, ``probe_lines={"NAME": (x0, y0, x1,
y1, n)}`` in the Python API or ``[probe_lines]`` in a case file; the run file records them
in its ``probe_lines`` attribute (JSON).  Every check raises a one-line ConfigError that
names the field and what is allowed."""
import math
import numbers

import numpy as np

from ..errors import ConfigError

FORMAT = "(x0, y0, x1, y1, n): four finite numbers [m] and an integer n >= 2"


def check_line(field, spec):
    """``spec`` as a (x0, y0, x1, y1, n) tuple of floats and an int; ``field`` names it
    in the message (``probe_lines['A']``, ``--probe-line A``)."""
    if isinstance(spec, (str, bytes)) or not hasattr(spec, "__len__") or len(spec) != 5:
        raise ConfigError(f"{field} = {spec!r}: must be {FORMAT}")
    *ends, n = spec
    for k, v in zip(("x0", "y0", "x1", "y1"), ends):
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
            raise ConfigError(f"{field}: {k} = {v!r}: must be a finite number [m]")
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 2:
        raise ConfigError(f"{field}: n = {n!r}: must be an integer >= 2 (points on the line)")
    return (*(float(v) for v in ends), int(n))


def check_lines(lines, field="probe_lines"):
    """{name: spec} checked by :func:`check_line`; a non-str or empty name refused."""
    if lines is None:
        return {}
    if not isinstance(lines, dict):
        raise ConfigError(f"{field} = {lines!r}: must be a dict {{name: (x0, y0, x1, y1, n)}}")
    out = {}
    for name, spec in lines.items():
        if not isinstance(name, str) or not name or "[" in name or "]" in name:
            raise ConfigError(f"{field}: name {name!r}: must be a non-empty str without [ ]")
        out[name] = check_line(f"{field}[{name!r}]", spec)
    return out


def parse_option(text):
    """``NAME=X0,Y0,X1,Y1,N`` (the CLI's ``--probe-line``) -> (name, spec)."""
    name, sep, value = text.partition("=")
    name = name.strip()
    parts = value.split(",")
    allowed = "expected NAME=X0,Y0,X1,Y1,N with X, Y in metres and an integer N >= 2"
    if not sep or not name or len(parts) != 5:
        raise ConfigError(f"--probe-line {text!r}: {allowed}")
    field = f"--probe-line {name}"
    ends = []
    for k, v in zip(("x0", "y0", "x1", "y1"), parts):
        try:
            ends.append(float(v))
        except ValueError:
            raise ConfigError(f"{field}: {k} = {v.strip()!r}: must be a finite number [m]") \
                from None
    try:
        n = int(parts[4])
    except ValueError:
        raise ConfigError(f"{field}: n = {parts[4].strip()!r}: must be an integer >= 2 "
                          "(points on the line)") from None
    return name, check_line(field, (*ends, n))


def line_points(spec):
    """(x, y) arrays of the n evenly spaced points from (x0, y0) to (x1, y1), both ends
    included."""
    x0, y0, x1, y1, n = spec
    return np.linspace(x0, x1, n), np.linspace(y0, y1, n)


def expand(lines, probes, tank_length, tank_height, field="probe_lines"):
    """The probes {NAME[k]: (x, y)} of the lines {name: spec}; refuses a point outside
    the tank (0 <= x <= tank_length, 0 <= y <= tank_height) and a name that clashes with
    one of ``probes``."""
    out = {}
    for name, spec in lines.items():
        label = f"{field}[{name!r}]"
        for k, v in zip(("x0", "y0", "x1", "y1"), spec[:4]):
            high = tank_length if k[0] == "x" else tank_height
            if not 0.0 <= v <= high:
                raise ConfigError(f"{label}: {k} = {v:g}: must be inside the tank, "
                                  f"0 <= {k[0]} <= {high:g}")
        xs, ys = line_points(spec)
        names = [f"{name}[{k}]" for k in range(spec[4])]
        for n in [name, *names]:
            if n in probes:
                raise ConfigError(f"{label}: name {n!r} clashes with the probe {n!r}; "
                                  "must differ from every probe name")
        out.update((n, (float(x), float(y))) for n, x, y in zip(names, xs, ys))
    return out

