"""Sweep files that cannot run stop before any run with one line and exit status 2
(docs/sweeps.md); a point whose value is out of range is a ``refused`` row while the others
run; two points that would write the same file are refused before any run."""
import csv
import textwrap

import pytest

from sphbc import cli


HEAD = 'case = "hydrostatic"\nt_end = 0.01\n'


def sweep(tmp_path, capsys, text):
    path = tmp_path / "s.toml"
    path.write_text(textwrap.dedent(text))
    out = tmp_path / "o"
    try:
        rc = cli.main(["sweep", str(path), "--out", str(out), "--threads", "1"])
    except Exception as exc:  # noqa: BLE001 -- what the user would see: a traceback
        rc = f"{type(exc).__name__}: {exc}"
    return rc, capsys.readouterr().err.strip(), out


@pytest.mark.parametrize("text, field", [
    (HEAD + '[grid]\nscheme = ["mirror"]\n[[points]]\nscheme = "mirror"\n', "either [grid]"),
    (HEAD + 'points = [1, 2]\n', "[[points]] must be non-empty tables"),
    (HEAD + '[[points]]\n', "[[points]] must be non-empty tables"),
    (HEAD + 'grid = [1]\n', "[grid] must map parameters to lists"),
    (HEAD + '[grid]\nalpha = 0.02\n', "grid.alpha must be a non-empty list"),
    (HEAD + 'settings = 3\n[grid]\nscheme = ["mirror"]\n', "[settings] must be a table"),
    ('case = 3\n[grid]\nscheme = ["mirror"]\n', "case = a built-in case name"),
    (HEAD + 'resolutions = [8]\n[grid]\nscheme = ["mirror"]\n', "unknown key 'resolutions'"),
    (HEAD + '[grid\nscheme = ["mirror"]\n', "not valid TOML"),
])
def test_bad_sweep_files_stop_before_any_run(tmp_path, capsys, text, field):
    rc, err, out = sweep(tmp_path, capsys, text)
    assert rc == 2 and len(err.splitlines()) == 1, (rc, err)
    assert err.startswith("sphbc: error: sweep file ") and field in err
    assert not list(out.glob("*.nc")) if out.exists() else True


def test_a_missing_sweep_file_is_one_line(tmp_path, capsys):
    rc = cli.main(["sweep", str(tmp_path / "none.toml"), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "does not exist" in err[0], err


def test_a_point_out_of_range_is_a_refused_row_and_the_others_run(tmp_path, capsys):
    rc, err, out = sweep(tmp_path, capsys, HEAD + '''
        [[points]]
        scheme = "mirror"
        resolution = 8
        alpha = -1.0
        [[points]]
        scheme = "mirror"
        resolution = 8
        alpha = 0.02
    ''')
    assert rc == 0, err
    with open(out / "sweep.csv", newline="") as fh:
        status = {r["alpha"]: r["status"] for r in csv.DictReader(fh)}
    assert status["-1.0"].startswith("refused: ") and "alpha" in status["-1.0"]
    assert status["0.02"] == "completed"
    assert sorted(p.name for p in out.glob("*.nc") if p.name != "sweep.nc") == [
        "scheme=mirror_resolution=8_alpha=0.02.nc"]


def test_points_that_would_share_a_file_are_refused_before_any_run(tmp_path, capsys):
    """Two points named alike would write one file (in parallel, over each other); the
    sweep refuses them in one line (exit 2) naming the file, before anything runs."""
    rc, err, out = sweep(tmp_path, capsys, HEAD + '''
        [grid]
        scheme = ["mirror", "mirror"]
        resolution = [8]
    ''')
    assert rc == 2, f"sweep with two points named scheme=mirror_resolution=8: {rc}"
    assert len(err.splitlines()) == 1 and "scheme=mirror_resolution=8.nc" in err, err
    assert not out.exists() or not list(out.glob("*.nc"))
