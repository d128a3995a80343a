"""Velocity probes and probe lines: every probe records the fluid velocity
(``probe_u``, ``probe_v``) by the weights of ``probe_p``; a probe line is n probes evenly
spaced between two ends, named NAME[k], recorded in the ``probe_lines`` attribute; bad
lines are refused in one line before any file is written."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import sphbc
from sphbc import api, cli, hookimpl
from sphbc.cases.casefile import parse_case
from sphbc.errors import ConfigError
from conftest import interrupted_and_resumed

LINE = {"L": (0.05, 0.05, 1.1, 0.5, 6)}  # across the dam-break column, into the air


class States:
    """Observer: the fluid's float64 state after every step (the state a probe sample
    taken in that step reads)."""

    plugin_name = "test:states"

    def __init__(self):
        self.rows = []

    @hookimpl
    def sphbc_step_end(self, sim):
        f = sim.fluid
        self.rows.append((sim.t, {k: getattr(f, k).copy() for k in ("x", "y", "u", "v", "m",
                                                                    "rho", "p")}))


def wendland_or_spline(r, h, kernel):
    """The 2-D kernel W(r, h) in numpy, written out here (not the core's numba one)."""
    q = r / h
    if kernel == "wendland":
        t = np.clip(1.0 - 0.5 * q, 0.0, None)
        return 7.0 / (4.0 * math.pi * h * h) * t ** 4 * (2.0 * q + 1.0)
    a = 10.0 / (7.0 * math.pi * h * h)
    return np.where(q < 1.0, a * (1.0 - 1.5 * q ** 2 + 0.75 * q ** 3),
                    np.where(q < 2.0, a * 0.25 * np.clip(2.0 - q, 0.0, None) ** 3, 0.0))


def shepard(state, qx, qy, h, kernel, field):
    """Shepard sum of ``field`` at (qx, qy) over the fluid particles within 2h."""
    r = np.hypot(state["x"] - qx, state["y"] - qy)
    near = r < 2.0 * h
    w = wendland_or_spline(r[near], h, kernel) * state["m"][near] / state["rho"][near]
    return float((w * state[field][near]).sum() / w.sum()) if w.sum() > 0 else 0.0


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    """A few steps of the dam break at H/dx 10 with a probe line and a probe, and the
    fluid state of every step."""
    states = States()
    out = tmp_path_factory.mktemp("vp") / "d.nc"
    sim, path = api.execute({"case": "dambreak", "resolution": 10, "t_end": 0.02,
                             "dt_out": 0.01, "out": str(out), "threads": 1,
                             "probes": {"Q": (0.6, 0.3)}, "probe_lines": LINE,
                             "observers": (states,)})
    with xr.open_dataset(path) as ds:
        ds.load()
    return sim, ds, states.rows


def test_probe_velocity_is_the_shepard_sum_of_the_fluid_velocity(dambreak):
    """At every sample time after t = 0, probe_u and probe_v equal a numpy Shepard sum of
    the fluid velocity of the step that took the sample (the same kernel, smoothing length
    probe_h_factor h, volumes m / rho), on a flow that moves (the collapsing column)."""
    sim, ds, rows = dambreak
    times = np.array([t for t, _ in rows])
    h = sim.h * sim.numerics["probe_h_factor"]
    kernel = sim.numerics["kernel"]
    px, py = ds["probe_x"].values, ds["probe_y"].values
    checked = 0
    for k, tk in enumerate(ds["probe_time"].values):
        if k == 0:
            continue  # sampled at run start, before any step
        state = rows[int(np.argmax(times >= tk - 1e-12))][1]
        for j in range(len(px)):
            for var, field in (("probe_u", "u"), ("probe_v", "v")):
                want = shepard(state, px[j], py[j], h, kernel, field)
                got = float(ds[var].values[k, j])
                assert got == pytest.approx(want, rel=1e-10, abs=1e-12), (var, tk, j)
                checked += 1
    assert checked > 100
    inside = [list(ds["probe"].values).index(n) for n in ("L[0]", "L[1]", "Q")]
    speed = np.hypot(ds["probe_u"].values[1:, inside], ds["probe_v"].values[1:, inside])
    assert speed.max() > 0.05, "the flow at the probes should move"
    for var in ("probe_u", "probe_v"):
        assert ds[var].dims == ("probe_time", "probe")
        assert ds[var].attrs["units"] == "m s-1"
        assert "velocity" in ds[var].attrs["long_name"]


def test_a_probe_line_is_n_evenly_spaced_points_named_and_recorded(dambreak):
    """The line becomes L[0] .. L[5] from one end to the other, ends included, after the
    case's probes and Q; the file's probe_lines attribute records it."""
    _, ds, _ = dambreak
    names = [str(n) for n in ds["probe"].values]
    assert names == ["P1", "P2", "P3", "Q"] + [f"L[{k}]" for k in range(6)]
    x0, y0, x1, y1, n = LINE["L"]
    np.testing.assert_allclose(ds["probe_x"].values[4:], x0 + (x1 - x0) * np.arange(n) / (n - 1),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(ds["probe_y"].values[4:], y0 + (y1 - y0) * np.arange(n) / (n - 1),
                               rtol=0, atol=1e-15)
    assert (ds["probe_x"].values[4], ds["probe_x"].values[-1]) == (x0, x1)
    assert json.loads(ds.attrs["probe_lines"]) == {"L": [x0, y0, x1, y1, n]}


def test_a_case_file_probe_line(tmp_path):
    """[probe_lines] in a TOML case file: the probes of the run, the attribute."""
    text = CASE + '[probe_lines]\nfloor = [0.1, 0.0, 0.9, 0.0, 5]\n'
    case = parse_case(text)
    assert case.probe_lines == {"floor": (0.1, 0.0, 0.9, 0.0, 5)}
    path = tmp_path / "c.toml"
    path.write_text(text)
    sim, rec = api.prepare(str(path), probe_lines={"up": (0.5, 0.05, 0.5, 0.25, 3)})
    assert rec.probe_names == ["B", *(f"floor[{k}]" for k in range(5)), "up[0]", "up[1]",
                               "up[2]"]
    np.testing.assert_allclose(rec.px[1:6], [0.1, 0.3, 0.5, 0.7, 0.9], rtol=0, atol=1e-15)
    np.testing.assert_allclose(rec.py[6:], [0.05, 0.15, 0.25], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(rec.py[1:6], 0.0)
    assert sim.case.probe_lines == {"floor": (0.1, 0.0, 0.9, 0.0, 5),
                                    "up": (0.5, 0.05, 0.5, 0.25, 3)}


CASE = """[case]
name = "box"
H = 0.3
t_end = 0.01
[tank]
length = 1.0
height = 0.5
[[water]]
x0 = 0.0
y0 = 0.0
x1 = 1.0
y1 = 0.3
[probes]
B = [0.5, 0.0]
"""


def test_still_tank_reads_no_velocity_and_its_pressure_by_the_same_weights(tmp_path):
    """In the hydrostatic tank with mirror walls (H/dx 10, to 0.1 s; the fluid's speed
    stays below 0.005 m/s) the probes read |u|, |v| below 0.5 % of sqrt(g H), and probe_p
    is still the Shepard sum of the fluid pressure (the interpolation now carries three
    fields; p's sum is its own)."""
    states = States()
    sim, path = api.execute({"case": "hydrostatic", "scheme": "mirror", "resolution": 10,
                             "t_end": 0.1, "dt_out": 0.05, "out": str(tmp_path / "h.nc"),
                             "threads": 1, "observers": (states,)})
    times = np.array([t for t, _ in states.rows])
    h = sim.h * sim.numerics["probe_h_factor"]
    with xr.open_dataset(path) as ds:
        assert ds["probe_p"].values.min() > 1000.0  # the probes read the water column
        px, py = ds["probe_x"].values, ds["probe_y"].values
        for k in (1, ds.sizes["probe_time"] // 2, ds.sizes["probe_time"] - 1):
            row = states.rows[int(np.argmax(times >= ds["probe_time"].values[k] - 1e-12))][1]
            if sim.numerics["probe_clip"]:
                row = dict(row, p=np.maximum(row["p"], 0.0))
            for j in range(len(px)):
                want = shepard(row, px[j], py[j], h, sim.numerics["kernel"], "p")
                assert float(ds["probe_p"].values[k, j]) == pytest.approx(want, rel=1e-10)
        scale = math.sqrt(9.81 * ds.attrs["H"])
        for var in ("probe_u", "probe_v"):
            assert np.abs(ds[var].values).max() < 5e-3 * scale, var


# ------------------------------------------------------------------ bad input
BAD = [  # (--probe-line text, the API's spec, words the message names)
    ("A=0.1,0.1,1,0.1,1", (0.1, 0.1, 1.0, 0.1, 1), "n = 1: must be an integer >= 2"),
    ("A=0.1,0.1,1,0.1,2.5", (0.1, 0.1, 1.0, 0.1, 2.5), "must be an integer >= 2"),
    ("A=0.1,nan,1,0.1,3", (0.1, math.nan, 1.0, 0.1, 3), "finite"),
    ("A=0.1,inf,1,0.1,3", (0.1, 0.1, math.inf, 0.1, 3), "finite"),
    ("A=0.1,x,1,0.1,3", (0.1, "x", 1.0, 0.1, 3), "y0 = 'x': must be a finite number"),
    ("A=0.1,0.1,4,0.1,3", (0.1, 0.1, 4.0, 0.1, 3),
     "x1 = 4: must be inside the tank, 0 <= x <= 3.22"),
    ("A=-0.1,0.1,1,0.1,3", (-0.1, 0.1, 1.0, 0.1, 3), "x0 = -0.1: must be inside the tank"),
    ("A=0.1,0.1,1,1.9,3", (0.1, 0.1, 1.0, 1.9, 3),
     "y1 = 1.9: must be inside the tank, 0 <= y <= 1.8"),
    ("A=0.1,-1e-9,1,0.1,3", (0.1, -1e-9, 1.0, 0.1, 3), "y0 = -1e-09: must be inside the tank"),
    ("P1=0.1,0.1,1,0.1,3", None, "clashes with the probe 'P1'"),
    ("A=0.1,0.1,1,0.1", (0.1, 0.1, 1.0, 0.1), "NAME=X0,Y0,X1,Y1,N"),
]


@pytest.mark.parametrize("text,spec,words", BAD)
def test_bad_probe_line_on_the_command_line(tmp_path, capsys, text, spec, words):
    """sphbc run: one line naming the field, exit 2, no output file."""
    out = tmp_path / "r.nc"
    rc = cli.main(["run", "dambreak", "--resolution", "8", "--t-end", "0.01",
                   "--probe-line", text, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("sphbc: error: ") and words in err, err
    assert "--probe-line" in err or "probe_lines" in err
    assert not out.exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("text,spec,words", [b for b in BAD if b[1] is not None])
def test_bad_probe_line_in_the_python_api(tmp_path, text, spec, words):
    """sphbc.run: ConfigError (one line, naming probe_lines['A'] and what is allowed),
    no output file."""
    out = tmp_path / "r.nc"
    with pytest.raises(sphbc.ConfigError) as err:
        sphbc.run("dambreak", resolution=8, t_end=0.01, probe_lines={"A": spec}, out=out,
                  progress=False)
    message = str(err.value)
    assert "\n" not in message and "probe_lines['A']" in message
    assert (words if len(spec) == 5 else "must be (x0, y0, x1, y1, n)") in message, message
    assert not out.exists()


def test_a_line_named_as_a_probe_and_api_shapes_are_refused(tmp_path):
    """A line whose point names would be a probe's (a probe 'A[0]'), a name with
    brackets, a spec that is no 5-sequence, a non-dict: ConfigError each."""
    for kw in ({"probes": {"A[0]": (0.5, 0.5)}, "probe_lines": {"A": (0.1, 0.1, 1, 0.1, 3)}},
               {"probe_lines": {"A[1]": (0.1, 0.1, 1, 0.1, 3)}},
               {"probe_lines": {"A": "0.1,0.1,1,0.1,3"}},
               {"probe_lines": {"A": (0.1, 0.1, 1, 0.1, True)}},
               {"probe_lines": [("A", (0.1, 0.1, 1, 0.1, 3))]}):
        with pytest.raises(ConfigError, match="probe_lines"):
            sphbc.run("dambreak", resolution=8, t_end=0.01, out=tmp_path / "r.nc",
                      progress=False, **kw)
    assert not list(tmp_path.iterdir())


def test_bad_probe_line_in_compare_leaves_no_folder(tmp_path, capsys):
    """sphbc compare and sphbc.compare refuse the line before any run: no study folder."""
    out = tmp_path / "study"
    rc = cli.main(["compare", "dambreak", "--schemes", "dbc", "--resolution", "8",
                   "--t-end", "0.01", "--probe-line", "A=0.1,0.1,9,0.1,3", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "x1 = 9: must be inside the tank" in err
    with pytest.raises(ConfigError, match="n = 0"):
        sphbc.compare("dambreak", schemes="dbc", resolution=8, t_end=0.01, out=out,
                      probe_lines={"A": (0.1, 0.1, 1, 0.1, 0)}, progress=False)
    assert not out.exists()


@pytest.mark.parametrize("line,words", [
    ("a = [0.1, 0.0, 0.9, 0.0, 1]", "n = 1: must be an integer >= 2"),
    ("a = [0.1, 0.0, 0.9, 0.0, 3.0]", "n = 3.0"),
    ("a = [0.1, 0.0, 1.1, 0.0, 3]", "x1 = 1.1: must be inside the tank, 0 <= x <= 1"),
    ("a = [0.1, 0.0, 0.9, 0.6, 3]", "y1 = 0.6: must be inside the tank, 0 <= y <= 0.5"),
    ('a = [0.1, "0", 0.9, 0.0, 3]', "y0 = '0': must be a finite number"),
    ("a = [0.1, 0.0, 0.9, 3]", "probe_lines.a = [0.1, 0.0, 0.9, 3]: must be [x0, y0, x1, y1, n]"),
    ("B = [0.1, 0.0, 0.9, 0.0, 3]", "clashes with the probe 'B'"),
])
def test_bad_probe_line_in_a_case_file(line, words):
    """[probe_lines]: one line naming the file's line and the key."""
    text = CASE + "[probe_lines]\n" + line + "\n"
    with pytest.raises(ConfigError) as err:
        parse_case(text)
    message = str(err.value)
    assert "\n" not in message and words in message, message
    assert message.startswith("<case> line 16:"), message


def test_resume_with_probe_lines_is_bit_for_bit(tmp_path):
    """A run stopped mid-way and resumed writes the uninterrupted run's file, probe_u,
    probe_v and the line's probes included (tests/test_stream.py checks the rest)."""
    config = {"case": "dambreak", "resolution": 8, "t_end": 0.05, "dt_out": 0.01,
              "probe_lines": LINE}
    ref, out = interrupted_and_resumed(tmp_path, config)
    with xr.open_dataset(ref) as a, xr.open_dataset(out) as b:
        assert set(a.variables) == set(b.variables) and "probe_u" in a
        for k in a.variables:
            assert np.array_equal(a[k].values, b[k].values,
                                  equal_nan=a[k].dtype.kind == "f"), k
        assert np.abs(a["probe_u"].values).max() > 0
        assert a.attrs["probe_lines"] == b.attrs["probe_lines"]


def test_cli_probe_line_end_to_end(tmp_path):
    """``sphbc run --probe-line`` (the real command): the line's probes and velocities in
    the file, the velocity in the study file of ``sphbc compare``."""
    out = tmp_path / "study"
    done = subprocess.run([sys.executable, "-m", "sphbc.cli", "compare", "dambreak",
                           "--schemes", "dbc,liu-shao", "--resolution", "8", "--t-end", "0.02",
                           "--threads", "1", "--probe-line", "L=0.05,0.05,1.1,0.5,3",
                           "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with xr.open_dataset(out / "study.nc") as study, \
            xr.open_dataset(out / "dambreak-dbc.nc") as run:
        assert [str(n) for n in study["probe"].values][-3:] == ["L[0]", "L[1]", "L[2]"]
        for var in ("probe_u", "probe_v"):
            assert study[var].dims == ("scheme", "probe_time", "probe")
            assert study[var].attrs["units"] == "m s-1"
            np.testing.assert_array_equal(study[var].sel(scheme="dbc").values, run[var].values)
        assert json.loads(study.attrs["probe_lines"]) == {"L": [0.05, 0.05, 1.1, 0.5, 3]}


def test_compare_commits_accepts_named_new_variables_only(tmp_path, study_script):
    """studies/compare_commits.py --new-variables: a variable named there may be new in
    NEW's file; one not named, one NEW lacks, or a common variable that differs by one bit
    is still a difference."""
    compare_commits = study_script("compare_commits")
    base = xr.Dataset({"p": ("t", np.array([1.0, 2.0]))})
    base.to_netcdf(tmp_path / "old.nc")
    base.assign(u=("t", np.zeros(2)), v=("t", np.ones(2))).to_netcdf(tmp_path / "new.nc")
    bit = base.assign(p=("t", np.array([1.0, np.nextafter(2.0, 3.0)])), u=("t", np.zeros(2)))
    bit.to_netcdf(tmp_path / "bit.nc")
    same = compare_commits.same
    assert same(tmp_path / "old.nc", tmp_path / "new.nc", ["u", "v"]) == []
    assert same(tmp_path / "old.nc", tmp_path / "new.nc") != []
    assert same(tmp_path / "old.nc", tmp_path / "new.nc", ["u"]) != []
    assert same(tmp_path / "new.nc", tmp_path / "old.nc", ["u", "v"]) != []
    assert same(tmp_path / "old.nc", tmp_path / "bit.nc", ["u"]) == ["p: 1 values differ"]
