"""TOML case files: the shipped examples equal the built-in cases; every invalid file
stops with one line naming the file, the line and the key."""
import json
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphbc import api, cli
from sphbc.cases import CASES, build_case
from sphbc.casefile import key_lines, load_case, parse_case
from sphbc.errors import ConfigError
from sphbc.geometry.motion_spec import rigid_spec

EXAMPLES = Path(__file__).resolve().parent.parent / "studies" / "cases"
TINY = ["--resolution", "8", "--t-end", "0.002", "--dt-out", "0.001"]

VALID = """\
[case]
name = "mine"
t_end = 1.0

[tank]
length = 2.0
height = 1.0

[[water]]
x0 = 0.0
y0 = 0.0
x1 = 0.6
y1 = 0.3

[[obstacle]]
x0 = 1.2
y0 = 0.0
x1 = 1.4
y1 = 0.1

[probes]
P = [2.0, 0.1]

[numerics]
resolution = 8
cfl = 0.2

[scheme]
name = "monaghan"
D_over_gH = 4.0
"""


VELOCITY_FIELD = {"standing-wave"}  # built in only: their initial velocity field is a function
PERIODIC_XY = {"cylinder-array"}  # built in only: a file is periodic along x in a channel only
CODE_ONLY = VELOCITY_FIELD | PERIODIC_XY


def test_only_cases_a_file_cannot_express_lack_a_case_file():
    for name in CASES:
        assert (EXAMPLES / f"{name}.toml").exists() != (name in CODE_ONLY), name
        assert (build_case(name).velocity is not None) == (name in VELOCITY_FIELD), name
        assert (build_case(name).periodic[1] is not None) == (name in PERIODIC_XY), name


@pytest.mark.parametrize("name", [c for c in CASES if c not in CODE_ONLY])
def test_examples_give_the_builtin_cases(name):
    """studies/cases/<name>.toml: same walls, water blocks, probes, end time, settling."""
    builtin = build_case(name)
    from_file = build_case(str(EXAMPLES / f"{name}.toml"))
    assert from_file.name == builtin.name
    assert len(from_file.walls) == len(builtin.walls)
    for a, b in zip(from_file.walls, builtin.walls):
        np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-12)
        assert a.closed == b.closed
        assert [v[1] for v in a.vertices()] == [v[1] for v in b.vertices()]
    assert from_file.blocks == builtin.blocks
    assert list(from_file.probes) == list(builtin.probes)
    for probe, point in builtin.probes.items():
        np.testing.assert_allclose(from_file.probes[probe], point, rtol=0, atol=1e-12)
    assert from_file.t_end == pytest.approx(builtin.t_end, rel=1e-15)
    assert from_file.H == builtin.H
    assert from_file.damping_time == pytest.approx(builtin.damping_time, rel=1e-15)
    assert from_file.damping_rate == pytest.approx(builtin.damping_rate, rel=1e-15)
    assert len(from_file.obstacles) == len(builtin.obstacles)
    for a, b in zip(from_file.obstacles, builtin.obstacles):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    for a, b in zip(from_file.walls, builtin.walls):  # moving walls: the same motion
        assert a.name == b.name and (a.motion is None) == (b.motion is None)
        if a.motion is not None:
            assert json.dumps(rigid_spec(a.motion)) == json.dumps(rigid_spec(b.motion))
    assert (from_file.frame, from_file.probe_walls) == (builtin.frame, builtin.probe_walls)
    assert from_file.dt_out == builtin.dt_out and from_file.fill == builtin.fill
    fa = from_file.initial_fluid(0.06, 1000.0, 50.0, 9.81)
    fb = builtin.initial_fluid(0.06, 1000.0, 50.0, 9.81)
    np.testing.assert_array_equal(fa.x, fb.x)
    np.testing.assert_array_equal(fa.p, fb.p)


def test_run_from_a_case_file_records_its_name_path_and_text(tmp_path, capsys):
    """The file's [numerics] and [scheme] are used; --set overrides them; the output's
    case attribute is the file's name, case_file its path, case_toml its text."""
    path = tmp_path / "mine.toml"
    path.write_text(VALID)
    out = tmp_path / "run.nc"
    rc = cli.main(["run", str(path), "--t-end", "0.004", "--dt-out", "0.002", "--out", str(out),
                   "--set", "cfl=0.1"])
    captured = capsys.readouterr()
    assert rc == 0, captured
    assert captured.out.startswith("mine/monaghan: completed;")
    with xr.open_dataset(out) as ds:
        assert ds.attrs["case"] == "mine"
        assert ds.attrs["case_file"] == str(path.resolve())
        assert ds.attrs["case_toml"] == VALID
        assert ds.attrs["resolution"] == 8
        assert '"cfl": 0.1' in ds.attrs["numerics"]
        assert '"D_over_gH": 4.0' in ds.attrs["scheme_params"]
        assert [str(p) for p in ds["probe"].values] == ["P"]


def test_file_scheme_params_apply_only_to_its_scheme(tmp_path):
    """Run with another scheme, the file's [scheme] parameters are not passed on; an
    explicit scheme, resolution or setting wins over the file's."""
    path = tmp_path / "mine.toml"
    path.write_text(VALID)
    sim, _ = api.prepare(str(path), "liu-shao")
    assert sim.scheme_name == "liu-shao" and sim.resolution == 8
    assert sim.numerics["cfl"] == 0.2
    assert "D_over_gH" not in sim.scheme_params
    sim, _ = api.prepare(str(path), None, 10, settings={"scheme.D_over_gH": 3.0})
    assert sim.scheme_name == "monaghan" and sim.resolution == 10
    assert sim.scheme_params["D_over_gH"] == 3.0


def replace(text, old, new):
    assert old in text
    return text.replace(old, new, 1)


def line_of(text, fragment):
    """The line of the first occurrence of ``fragment``, or of the n-th for (fragment, n)."""
    fragment, n = fragment if isinstance(fragment, tuple) else (fragment, 1)
    return [k for k, ln in enumerate(text.splitlines(), 1) if fragment in ln][n - 1]


WATER = "[[water]]\nx0 = 0.0\ny0 = 0.0\nx1 = 0.6\ny1 = 0.3\n"
RECT = "x0 = 1.2\ny0 = 0.0\nx1 = 1.4\ny1 = 0.1"

# (name, edit of VALID, words the message must contain, the line it must name)
ERRORS = [
    ("wrong type", lambda t: replace(t, "length = 2.0", 'length = "long"'),
     ["tank.length = 'long'", "must be a number"], 'length = "long"'),
    ("out of range", lambda t: replace(t, "length = 2.0", "length = -1"),
     ["tank.length = -1", "must be > 0"], "length = -1"),
    ("out of the tank", lambda t: replace(t, "x1 = 0.6", "x1 = 3.0"),
     ["water[0].x1 = 3.0", "<= 2.0"], "x1 = 3.0"),
    ("numerics range", lambda t: replace(t, "cfl = 0.2", "cfl = 5"),
     ["numerics.cfl = 5", "<= 1.0"], "cfl = 5"),
    ("numerics choice", lambda t: replace(t, "cfl = 0.2", 'kernel = "gauss"'),
     ["numerics.kernel = 'gauss'", "wendland"], 'kernel = "gauss"'),
    ("scheme param", lambda t: replace(t, "D_over_gH = 4.0", "D_over_gH = -4.0"),
     ["scheme.D_over_gH = -4.0", "> 0"], "D_over_gH = -4.0"),
    ("scheme name", lambda t: replace(t, 'name = "monaghan"', 'name = "nosuch"'),
     ["scheme.name = 'nosuch'", "liu-shao"], 'name = "nosuch"'),
    ("unknown key", lambda t: replace(t, "height = 1.0", "height = 1.0\nwidth = 2.0"),
     ["unknown key tank.width", "length, height"], "width = 2.0"),
    ("unknown scheme key", lambda t: replace(t, "D_over_gH = 4.0", "coef = 0.1"),
     ["unknown key scheme.coef", "D_over_gH"], "coef = 0.1"),
    ("unknown table", lambda t: t + "\n[tnak]\nlength = 1\n", ["unknown table", "tnak"],
     "[tnak]"),
    ("missing key", lambda t: replace(t, "height = 1.0\n", ""),
     ["missing key tank.height"], "[tank]"),
    ("missing key in an array table", lambda t: replace(t, "y1 = 0.1\n", ""),
     ["missing key obstacle[0].y1"], "[[obstacle]]"),
    ("two end times", lambda t: replace(t, "t_end = 1.0", "t_end = 1.0\nt_end_star = 3"),
     ["t_end", "t_end_star"], "[case]"),
    ("bad probe", lambda t: replace(t, "P = [2.0, 0.1]", "P = [2.0]"),
     ["probes.P = [2.0]", "[x, y]"], "P = [2.0]"),
    ("open outline off the floor", lambda t: replace(
        t, "x0 = 1.2\ny0 = 0.0\nx1 = 1.4\ny1 = 0.1", "points = [[1.2, 0.1], [1.3, 0.2], [1.4, 0.0]]"),
     ["obstacle[0].points", "floor"], "points = "),
    ("syntax error", lambda t: replace(t, "height = 1.0", "height = "),
     ["TOML syntax error", "column"], "height = "),
    # fragment None: an error about something missing from the file names no line
    ("no water", lambda t: replace(t, WATER, ""), ["missing [[water]]"], None),
    ("water not tables", lambda t: "water = 3\n" + replace(t, WATER, ""),
     ["water = 3", "[[water]] tables"], "water = 3"),
    ("water overlaps", lambda t: t + "\n[[water]]\nx0 = 0.5\ny0 = 0.1\nx1 = 0.8\ny1 = 0.2\n",
     ["water[1] overlaps water[0]"], ("[[water]]", 2)),
    ("empty water", lambda t: replace(t, "x1 = 0.6", "x1 = 0.0"),
     ["water[0].x1 = 0.0", "> water[0].x0 = 0"], "x1 = 0.0"),
    ("water to the lid", lambda t: replace(t, "y1 = 0.3", "y1 = 1.0"),
     ["water[0].y1 = 1.0", "< tank.height = 1"], "y1 = 1.0"),
    ("H at the lid", lambda t: replace(t, "t_end = 1.0", "t_end = 1.0\nH = 1.0"),
     ["case.H = 1.0", "< tank.height = 1"], "H = 1.0"),
    ("case name", lambda t: replace(t, 'name = "mine"', 'name = "a/b"'),
     ["case.name = 'a/b'", "without '/'"], 'name = "a/b"'),
    ("description", lambda t: replace(t, 'name = "mine"', 'name = "mine"\ndescription = 3'),
     ["case.description = 3", "a string"], "description = 3"),
    ("probe outside the tank", lambda t: replace(t, "P = [2.0, 0.1]", "P = [2.5, 0.1]"),
     ["probes.P = [2.5, 0.1]", "inside the tank, 0 <= x <= 2"], "P = [2.5, 0.1]"),
    ("missing scheme name", lambda t: replace(t, 'name = "monaghan"\n', ""),
     ["missing key scheme.name"], "[scheme]"),
    ("degenerate polygon", lambda t: replace(t, RECT, "points = [[1.2, 0.2], [1.3, 0.3], "
                                                      "[1.4, 0.4]]\nclosed = true"),
     ["obstacle[0].points", "an outline enclosing an area"], "points = "),
    ("too few points", lambda t: replace(t, RECT, "points = [[1.2, 0.2], [1.3, 0.3]]\n"
                                                  "closed = true"),
     ["obstacle[0].points", "at least three"], "points = "),
    ("point outside the tank", lambda t: replace(t, RECT, "points = [[1.2, 0.2], [3.0, 0.3], "
                                                          "[1.4, 0.5]]\nclosed = true"),
     ["obstacle[0].points = [3.0, 0.3]", "inside the tank"], "points = "),
    ("block touching a wall", lambda t: replace(t, "x1 = 1.4", "x1 = 2.0"),
     ["obstacle[0].x1 = 2.0", "strictly between the side walls"], "x1 = 2.0"),
    ("floor outline at a wall", lambda t: replace(t, RECT, "points = [[0.0, 0.0], [0.1, 0.2], "
                                                           "[0.3, 0.0]]"),
     ["obstacle[0].points", "strictly between the side walls"], "points = "),
    ("obstacles overlap", lambda t: t + "\n[[obstacle]]\nx0 = 1.3\ny0 = 0.0\nx1 = 1.5\n"
                                        "y1 = 0.1\n",
     ["obstacle[1] overlaps obstacle[0] on the floor"], ("[[obstacle]]", 2)),
    ("rectangle and points", lambda t: replace(t, RECT, RECT + "\npoints = [[1.2, 0.2], "
                                                               "[1.3, 0.3], [1.4, 0.5]]"),
     ["obstacle[0]", "not both"], "[[obstacle]]"),
    ("closed rectangle", lambda t: replace(t, RECT, RECT + "\nclosed = true"),
     ["unknown key obstacle[0].closed"], "closed = true"),
]


@pytest.mark.parametrize("name,edit,words,fragment", ERRORS, ids=[e[0] for e in ERRORS])
def test_error_is_one_line_with_key_and_line(name, edit, words, fragment):
    text = edit(VALID)
    with pytest.raises(ConfigError) as info:
        parse_case(text, "mine.toml")
    message = str(info.value)
    assert "\n" not in message
    where = "mine.toml:" if fragment is None else f"mine.toml line {line_of(text, fragment)}\\b"
    assert re.match(where, message), message
    for word in words:
        assert word in message, message


@pytest.mark.parametrize("name,edit,words,fragment", ERRORS[::3], ids=[e[0] for e in ERRORS[::3]])
def test_cli_exit_2_without_traceback(tmp_path, capsys, name, edit, words, fragment):
    path = tmp_path / "bad.toml"
    text = edit(VALID)
    path.write_text(text)
    out = tmp_path / "never.nc"
    rc = cli.main(["run", str(path), *TINY, "--out", str(out)])
    captured = capsys.readouterr()
    assert rc == 2
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    where = ":" if fragment is None else rf" line {line_of(text, fragment)}\b"
    assert re.match(rf"sphbc: error: {re.escape(str(path))}{where}", lines[0]), lines[0]
    assert "Traceback" not in captured.err + captured.out
    assert not out.exists()


def test_missing_file_and_case_settings_are_one_line_errors(tmp_path, capsys):
    assert cli.main(["run", str(tmp_path / "nope.toml"), *TINY]) == 2
    assert "does not exist" in capsys.readouterr().err
    path = tmp_path / "mine.toml"
    path.write_text(VALID)
    assert cli.main(["run", str(path), *TINY, "--set", "H=0.5"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "'H'" in err


def test_mirror_refuses_a_closed_block_from_a_case_file(tmp_path, capsys):
    """A floating (closed) block has sharp convex edges: mirror refuses the case in one
    line naming the block and its edge, exit status 2, no file; monaghan runs it."""
    path = tmp_path / "block.toml"
    path.write_text(replace(VALID, RECT, 'name = "raft"\nx0 = 1.2\ny0 = 0.4\nx1 = 1.4\ny1 = 0.5'))
    out = tmp_path / "never.nc"
    assert cli.main(["run", str(path), "--scheme", "mirror", *TINY, "--out", str(out)]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1, lines
    assert re.match(r"sphbc: error: scheme mirror: wall 'raft' has a sharp \(convex\) edge at "
                    r"\(1\.[24], 0\.[45]\)", lines[0]), lines[0]
    assert not out.exists()
    assert cli.main(["run", str(path), "--scheme", "monaghan", *TINY, "--out", str(out)]) == 0
    assert out.exists()


def test_unreadable_case_file_is_one_line_error(tmp_path, capsys):
    """A case file that cannot be read (here a folder named like one) is one error line
    naming it and why, exit status 2."""
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    with pytest.raises(ConfigError, match=r"^case file '.*folder\.toml': Is a directory$"):
        load_case(folder)
    assert cli.main(["run", str(folder), *TINY]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [f"sphbc: error: case file {str(folder)!r}: Is a directory"]


def test_case_file_not_utf8_is_one_line_error(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(VALID.replace('"mine"', '"m\xeene"').encode("latin-1"))
    with pytest.raises(ConfigError, match=r"latin1.toml.*not UTF-8 text \(byte \d+\)"):
        load_case(path)


def test_key_lines_skips_values_over_several_lines():
    text = 'a = 1\nb = [\n  1,\n  "c = 2",\n]\ns = """\nd = 3\n"""\n[t]\n"q.k" = 1\n[[w]]\nx = 1\n[[w]]\nx = 2\n'
    lines = key_lines(text)
    assert lines[("a",)] == 1 and lines[("b",)] == 2 and lines[("s",)] == 6
    assert ("c",) not in lines and ("d",) not in lines
    assert lines[("t", "q.k")] == 10
    assert lines[("w", 0, "x")] == 12 and lines[("w", 1, "x")] == 14


def test_polyline_obstacles_closed_and_on_the_floor():
    """A closed outline is oriented clockwise (normals out of the solid); an open one on
    the floor is spliced into the tank with concave feet and a convex top."""
    from sphbc.geometry import CONCAVE, CONVEX
    text = replace(VALID, "x0 = 1.2\ny0 = 0.0\nx1 = 1.4\ny1 = 0.1",
                   "points = [[1.4, 0.0], [1.3, 0.2], [1.2, 0.0]]")
    text += ('\n[[obstacle]]\nname = "float"\npoints = [[1.6, 0.5], [1.8, 0.5], [1.8, 0.7]]\n'
             "closed = true\n")
    case = parse_case(text)
    tank, floating = case.walls
    kinds = {tuple(np.round(p, 9)): k for p, k, _, _ in tank.vertices()}
    assert kinds[(1.2, 0.0)] == CONCAVE and kinds[(1.3, 0.2)] == CONVEX
    assert kinds[(1.4, 0.0)] == CONCAVE
    assert floating.closed and floating.name == "float"
    assert all(k == CONVEX for _, k, _, _ in floating.vertices())


def test_the_documented_example_is_a_valid_case():
    """docs/cases.md's full example parses: three obstacles, two water blocks."""
    doc = (EXAMPLES.parent.parent / "docs" / "cases.md").read_text()
    text = re.search(r"```toml\n(.*?)```", doc, re.S).group(1)
    case = parse_case(text, "example.toml")
    assert case.name == "wet-bed-block" and len(case.obstacles) == 3 and len(case.blocks) == 2
    assert case.resolution == 20 and case.scheme == "liu-shao"
    assert [w.name for w in case.walls] == ["tank with obstacles", "beam"]
