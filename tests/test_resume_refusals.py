"""``--resume`` refuses, in one line and with exit status 2 (docs/options.md, "Resume"), a
checkpoint that belongs to another run, a file made by other code, and a checkpoint past
the requested end time; a refused resume leaves the file and its checkpoint as they were.

Each case starts from a dam break (H/dx 8, liu-shao, snapshots every 0.01 s) stopped by a
Ctrl-C after t = 0.02 s (status interrupted, checkpoint at the last flush), made in this
process with the configuration ``sphbc run dambreak --resolution 8 --dt-out 0.01`` gives."""
import shutil
import sys
from pathlib import Path

import pytest
import xarray as xr

from sphbc import api, cli, stream
from sphbc.errors import SphbcError
from sphbc.stream import checkpoint_path as _checkpoint
from conftest import CtrlC


def checkpoint_path(path):
    return Path(_checkpoint(path))

CONFIG = {"case": "dambreak", "scheme": "liu-shao", "resolution": 8, "dt_out": 0.01,
          "t_end": 0.05}
ARGV = ["run", "dambreak", "--resolution", "8", "--dt-out", "0.01"]


def interrupted(path, **config):
    sim, _ = api.execute(dict(CONFIG, out=str(path), observers=(CtrlC(),), **config))
    assert sim.status == "interrupted"
    return path


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """An interrupted run and, beside it, an interrupted run of another configuration."""
    folder = tmp_path_factory.mktemp("resume")
    return (interrupted(folder / "a.nc"),
            interrupted(folder / "other.nc", settings={"cfl": 0.2}))


@pytest.fixture
def run_file(made, tmp_path):
    """A fresh copy of the interrupted run (file and checkpoint)."""
    out = tmp_path / "r.nc"
    shutil.copy(made[0], out)
    shutil.copy(checkpoint_path(made[0]), checkpoint_path(out))
    return out


def refused(out, capsys, *extra):
    """Resume ``out`` with the CLI: (exit status, stderr lines); the file and its checkpoint
    are unchanged."""
    before = out.read_bytes(), checkpoint_path(out).read_bytes()
    rc = cli.main([*ARGV, "--out", str(out), "--resume", *extra])
    err = capsys.readouterr().err.strip().splitlines()
    assert (out.read_bytes(), checkpoint_path(out).read_bytes()) == before
    return rc, err


def test_the_interrupted_file_resumes_to_completion(run_file, capsys):
    """The starting point resumes (so each refusal below is the refusal's doing)."""
    assert cli.main([*ARGV, "--t-end", "0.05", "--out", str(run_file), "--resume"]) == 0
    with xr.open_dataset(run_file) as ds:
        assert ds.attrs["status"] == "completed" and ds.sizes["time"] == 6


def test_a_checkpoint_of_another_run_is_refused(made, run_file, capsys):
    shutil.copy(checkpoint_path(made[1]), checkpoint_path(run_file))
    rc, err = refused(run_file, capsys, "--t-end", "0.05")
    assert rc == 2 and len(err) == 1, err
    assert err[0].startswith("sphbc: error: --resume: ") and "belongs to another run" in err[0]


def test_a_missing_checkpoint_is_refused(run_file, capsys):
    checkpoint_path(run_file).unlink()
    before = run_file.read_bytes()
    rc = cli.main([*ARGV, "--t-end", "0.05", "--out", str(run_file), "--resume"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "no readable checkpoint" in err[0], err
    assert run_file.read_bytes() == before


def test_a_file_made_by_other_code_is_refused(run_file, capsys, monkeypatch):
    """The sources of sphbc and its plugins are in the configuration hash: a change of code
    (here: another sources hash) refuses the resume."""
    # in the module whose config_hash reads it (sphbc.stream may re-export another's names)
    monkeypatch.setattr(sys.modules[stream.config_hash.__module__], "sources_hash",
                        lambda: "0" * 64)
    rc, err = refused(run_file, capsys, "--t-end", "0.05")
    assert rc == 2 and len(err) == 1, err
    assert "different case, scheme, settings, dt_out or code" in err[0]


def test_a_checkpoint_past_the_end_time_is_refused(run_file, capsys):
    with xr.open_dataset(run_file) as ds:
        t_last = float(ds["time"].values[-1])
    assert t_last >= 0.02
    rc, err = refused(run_file, capsys, "--t-end", "0.01")
    assert rc == 2 and len(err) == 1, err
    assert f"the checkpoint is at t = {t_last:g} s, after --t-end 0.01" in err[0]


def test_refusals_are_sphbc_errors_in_the_api(made, run_file):
    """The Python API raises the same one-line SphbcError (sphbc.run / api.execute)."""
    with pytest.raises(SphbcError, match="after --t-end 0.01"):
        api.execute(dict(CONFIG, t_end=0.01, out=str(run_file), resume=True))
