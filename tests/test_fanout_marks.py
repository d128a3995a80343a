"""The fan-out's done-marks (a dask recomputation of a finished run returns its file, runs
nothing) and an unreachable ``--scheduler`` (one line, exit status 2, nothing run)."""
import os
import socket
import sys

import pytest

from sphbc import cli, fanout, hookimpl
from sphbc.errors import ConfigError
from sphbc.fanout import fan_out, run_one

CONFIG = {"case": "hydrostatic", "scheme": "mirror", "resolution": 8, "t_end": 0.02,
          "dt_out": 0.01}


class Starts:
    """Observer: counts the runs that start."""

    plugin_name = "test:starts"

    def __init__(self):
        self.n = 0

    @hookimpl
    def sphbc_run_start(self, sim):
        self.n += 1


def test_a_finished_run_leaves_its_mark_and_a_recomputation_runs_nothing(tmp_path):
    out = str(tmp_path / "r.nc")
    starts = Starts()
    config = dict(CONFIG, out=out, observers=(starts,))
    first = run_one(config, token="tok-0")
    assert first.path == out and first.signal is None and starts.n == 1
    assert os.path.exists(f"{out}.tok-0.done")
    stamp = os.stat(out).st_mtime_ns
    again = run_one(config, token="tok-0")  # dask recomputing the finished task
    assert again.path == out and again.refused is None and again.failed is None
    assert starts.n == 1 and os.stat(out).st_mtime_ns == stamp
    # another task's token has no mark: that one runs
    assert run_one(config, token="tok-1").path == out and starts.n == 2


def test_no_mark_without_a_token_or_for_an_interrupted_run(tmp_path):
    class CtrlC:
        plugin_name = "ctrl-c"

        @hookimpl
        def sphbc_step_end(self, sim):
            raise KeyboardInterrupt

    out = str(tmp_path / "i.nc")
    stopped = run_one(dict(CONFIG, out=out, observers=(CtrlC(),)), token="tok-2")
    assert stopped.signal == 2 and stopped.path == out
    plain = run_one(dict(CONFIG, out=str(tmp_path / "p.nc")))
    assert plain.path and plain.signal is None
    assert not list(tmp_path.glob("*.done"))


def closed_port():
    """A loopback port nothing listens on."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_is_a_one_line_error(tmp_path, capsys, monkeypatch):
    # the module that reads it (sphbc.fanout may re-export another module's names)
    monkeypatch.setattr(sys.modules[fanout.fan_out.__module__], "CONNECT_TIMEOUT", "1s")
    address = f"tcp://127.0.0.1:{closed_port()}"
    with pytest.raises(ConfigError, match=f"--scheduler {address}: cannot connect"):
        fan_out([dict(CONFIG, out=str(tmp_path / "f.nc"))], scheduler=address, progress=False)
    out = tmp_path / "study"
    rc = cli.main(["compare", "hydrostatic", "--schemes", "mirror", "--resolution", "8",
                   "--t-end", "0.02", "--scheduler", address, "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1, err
    assert err[0].startswith("sphbc: error: --scheduler ") and "cannot connect" in err[0]
    assert not list(tmp_path.rglob("*.nc"))


def test_a_cluster_fan_out_leaves_no_marks(tmp_path):
    """The marks are the cluster's business while it runs: fan_out removes every one it made
    (the runs' files stay)."""
    configs = [dict(CONFIG, out=str(tmp_path / f"r{k}.nc")) for k in range(2)]
    outcomes = fan_out(configs, ["r0", "r1"], workers=1, progress=False)
    assert [o.path for o in outcomes] == [c["out"] for c in configs]
    assert all(os.path.exists(c["out"]) for c in configs)
    assert not list(tmp_path.glob("*.done"))
