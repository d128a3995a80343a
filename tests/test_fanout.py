"""The fan-out engine (sphbc.fanout on dask.distributed), ensembles and sweeps."""
import csv
import math
import textwrap

import numpy as np
import pytest
import xarray as xr

from sphbc import api, cli
from sphbc.ensemble import overlap_markdown, overlaps, statistics
from sphbc.errors import ConfigError
from sphbc.fanout import fan_out
from sphbc.study import compare

# variables that say when and how long a run took, not what it computed
CLOCK = ("wall_time_s", "history")


def test_a_local_cluster_gives_the_serial_study_variable_by_variable(tmp_path):
    """Two worker processes (loopback) and the serial run with the same numba thread count
    write the same combined dataset: every variable equal, the clocks aside."""
    config = dict(resolution=8, t_end=0.1, dt_out=0.05, threads=1, ensemble=2)
    compare("dambreak", ["mirror", "monaghan"], tmp_path / "serial", **config)
    compare("dambreak", ["mirror", "monaghan"], tmp_path / "cluster", workers=2, **config)
    with xr.open_dataset(tmp_path / "serial" / "study.nc") as a, \
            xr.open_dataset(tmp_path / "cluster" / "study.nc") as b:
        assert dict(a.sizes) == dict(b.sizes) and a.sizes["member"] == 2
        assert sorted(a.data_vars) == sorted(b.data_vars)
        for name in a.data_vars:
            if name not in CLOCK:
                xr.testing.assert_identical(a[name], b[name])
        assert (a["status"].values == "completed").all()
        # member 1 really is another run: its positions differ from member 0's
        assert not np.array_equal(a["x"].sel(member=0).values, a["x"].sel(member=1).values)


def test_member_zero_is_the_plain_run_and_members_follow_their_seed():
    base, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    x0, y0 = base.fluid.x.copy(), base.fluid.y.copy()
    api.perturb_member(base, 0, 0.05, 7)
    np.testing.assert_array_equal(base.fluid.x, x0)
    one, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    api.perturb_member(one, 3, 0.05, 7)
    d = np.concatenate([one.fluid.x - x0, one.fluid.y - y0]) / one.dx
    assert 0 < np.abs(d).max() <= 0.05 and np.abs(d).mean() > 0.02
    again, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    api.perturb_member(again, 3, 0.05, 7)
    np.testing.assert_array_equal(again.fluid.x, one.fluid.x)
    other, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    api.perturb_member(other, 3, 0.05, 8)
    assert not np.array_equal(other.fluid.x, one.fluid.x)
    assert one.ensemble == {"member": 3, "seed": 7, "perturb_dx": 0.05}


@pytest.mark.parametrize("member, perturb, seed, field", [
    (-1, 0.05, 0, "member"), (1, 0.3, 0, "perturb"), (1, -0.1, 0, "perturb"),
    (1, 0.05, 1.5, "seed"), (True, 0.05, 0, "member")])
def test_bad_ensemble_values_are_one_line_errors(member, perturb, seed, field):
    sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    with pytest.raises(ConfigError, match=field) as err:
        api.perturb_member(sim, member, perturb, seed)
    assert "\n" not in str(err.value)


def test_statistics_are_over_completed_members_and_count_the_diverged():
    rows = [{"scheme": "a", "member": 0, "status": "completed", "rms": 0.30},
            {"scheme": "a", "member": 1, "status": "completed", "rms": 0.34},
            {"scheme": "a", "member": 2, "status": "diverged: density", "rms": 9.0},
            {"scheme": "b", "member": 0, "status": "completed", "rms": 0.36},
            {"scheme": "b", "member": 1, "status": "completed", "rms": 0.40},
            {"scheme": "c", "member": 0, "status": "completed", "rms": 0.33},
            {"scheme": "c", "member": 1, "status": "refused: no"}]
    a, b, c = statistics(rows)
    assert (a["members"], a["completed"], a["diverged"], a["not_run"]) == (3, 2, 1, 0)
    assert a["rms_mean"] == pytest.approx(0.32) and a["rms_max"] == 0.34
    assert a["rms_std"] == pytest.approx(math.sqrt(2 * 0.02 ** 2))
    assert c["not_run"] == 1 and math.isnan(c["rms_std"])  # one member: no spread
    verdicts = {(x, y): v for x, y, _, v in overlaps([a, b, c])}
    assert verdicts == {("a", "b"): "apart", ("a", "c"): "overlap", ("b", "c"): "apart"}
    assert "| a / b | apart |" in overlap_markdown([a, b, c])


CRASHY = '''
import os
from sphbc.params import Param
from sphbc.registry import hookimpl


class Crashy:
    def __init__(self, mode="raise"):
        if mode == "exit":
            os._exit(3)  # the worker process dies
        raise RuntimeError("boom")


@hookimpl
def sphbc_register_schemes(register):
    register("crashy", Crashy, "a test scheme whose factory raises or exits",
             {"mode": Param("raise", "raise or exit", choices=("raise", "exit"))})
'''


@pytest.fixture
def crashy_on_the_path(tmp_path, monkeypatch):
    """A scheme package installed for spawned workers: a module and its dist-info (entry
    point group ``sphbc``) in a folder on sys.path."""
    site = tmp_path / "site"
    (site / "crashy_sphbc-0.1.dist-info").mkdir(parents=True)
    (site / "crashy_sphbc.py").write_text(CRASHY)
    (site / "crashy_sphbc-0.1.dist-info" / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: crashy-sphbc\nVersion: 0.1\n")
    (site / "crashy_sphbc-0.1.dist-info" / "entry_points.txt").write_text(
        "[sphbc]\ncrashy = crashy_sphbc\n")
    # spawned processes start with the parent's sys.path (multiprocessing's spawn)
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("SPHBC_BUILTIN_ONLY", "0")  # the workers inherit it (conftest.py)
    return site


def test_a_run_that_kills_its_worker_loses_none_of_the_others(tmp_path, crashy_on_the_path):
    """One worker holds both runs; the first kills the worker process.  The second, lost
    with it, is run once more alone and completes; the first is reported failed."""
    base = {"case": "hydrostatic", "resolution": 8, "t_end": 0.02, "dt_out": 0.01}
    configs = [dict(base, scheme="crashy", settings={"scheme.mode": "exit"},
                    out=str(tmp_path / "crash.nc")),
               dict(base, scheme="mirror", out=str(tmp_path / "mirror.nc"))]
    crash, mirror = fan_out(configs, ["crash", "mirror"], workers=1, progress=False)
    assert crash.failed and crash.failed.startswith("KilledWorker"), crash
    assert mirror.path == configs[1]["out"] and not mirror.failed, mirror
    with xr.open_dataset(mirror.path) as ds:
        assert ds.attrs["status"] == "completed"


def test_a_sweep_delivers_every_point_a_failing_one_marked_and_resume_skips(
        tmp_path, crashy_on_the_path, capsys):
    sweep = tmp_path / "s.toml"
    sweep.write_text(textwrap.dedent('''
        case = "hydrostatic"
        t_end = 0.02
        [settings]
        alpha = 0.02
        [[points]]
        scheme = "mirror"
        resolution = 8
        [[points]]
        scheme = "crashy"
        resolution = 8
        [[points]]
        scheme = "crashy"
        resolution = 8
        "scheme.mode" = "exit"
        [[points]]
        scheme = "monaghan"
        resolution = 8
    '''))
    out = tmp_path / "out"
    argv = ["sweep", str(sweep), "--out", str(out), "--workers", "2"]
    assert cli.main(argv) == 0
    with open(out / "sweep.csv") as fh:
        status = {r["file"]: r["status"] for r in csv.DictReader(fh)}
    assert status["scheme=mirror_resolution=8.nc"] == "completed"
    assert status["scheme=monaghan_resolution=8.nc"] == "completed"
    refused = status["scheme=crashy_resolution=8.nc"]
    assert refused.startswith("refused: plugin") and "boom" in refused
    assert status["scheme=crashy_resolution=8_scheme.mode=exit.nc"].startswith(
        "failed: KilledWorker")
    with xr.open_dataset(out / "sweep.nc") as table:
        assert set(table["status"].dims) == {"scheme", "resolution", "scheme.mode"}
    stamps = {p.name: p.stat().st_mtime_ns for p in out.glob("*.nc") if p.name != "sweep.nc"}
    assert len(stamps) == 2
    assert cli.main(argv + ["--resume"]) == 0
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("*.nc")
            if p.name != "sweep.nc"} == stamps


def test_a_grid_sweep_has_one_dimension_per_swept_parameter(tmp_path):
    sweep = tmp_path / "g.toml"
    sweep.write_text(textwrap.dedent('''
        case = "hydrostatic"
        t_end = 0.02
        [grid]
        scheme = ["mirror", "monaghan"]
        alpha = [0.02, 0.05]
        member = [0, 1]
    '''))
    assert cli.main(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--threads", "1"]) == 0
    table = xr.open_dataset(tmp_path / "o" / "sweep.nc")
    assert dict(table["hydrostatic_rms"].sizes) == {"scheme": 2, "alpha": 2, "member": 2}
    rms = table["hydrostatic_rms"]
    assert np.isfinite(rms.values).all()
    assert not (rms.sel(member=0) == rms.sel(member=1)).all()  # members differ


@pytest.mark.parametrize("text, field", [
    ('t_end = 1\n[grid]\nscheme = ["mirror"]', "case"),
    ('case = "hydrostatic"', "grid"),
    ('case = "hydrostatic"\n[grid]\nscheme = []', "grid.scheme"),
    ('case = "hydrostatic"\nbogus = 1\n[grid]\nscheme = ["mirror"]', "bogus"),
    ('case = "hydrostatic"\n[grid\n', "TOML"),
])
def test_bad_sweep_files_are_one_line_errors(tmp_path, capsys, text, field):
    sweep = tmp_path / "bad.toml"
    sweep.write_text(text)
    assert cli.main(["sweep", str(sweep), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert field in err and "\n" not in err


@pytest.mark.parametrize("argv, field", [
    (["--workers", "0"], "--workers"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
    (["--ensemble", "0"], "--ensemble"),
    (["--ensemble", "2", "--perturb", "0.5"], "perturb"),
])
def test_bad_fan_out_options_are_one_line_errors(tmp_path, capsys, argv, field):
    rc = cli.main(["compare", "hydrostatic", "--schemes", "mirror", "--resolution", "8",
                   "--t-end", "0.02", "--out", str(tmp_path / "c"), *argv])
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert field in err and "\n" not in err


@pytest.mark.slow
def test_the_last_run_takes_up_the_cores_the_others_left(tmp_path):
    """Local cluster, default threads: when the short run finishes, the long one is offered
    the machine's cores and ends with that many numba threads (2 on the 2-core machine);
    its file holds what a one-thread run in this process writes."""
    import numba
    from sphbc.fanout import fan_out, local_cores
    cores = min(local_cores(), numba.config.NUMBA_NUM_THREADS)
    base = {"case": "dambreak", "scheme": "mirror", "resolution": 10, "dt_out": 0.05}
    configs = [dict(base, t_end=0.05, out=str(tmp_path / "short.nc")),
               dict(base, t_end=2.5, out=str(tmp_path / "long.nc"))]
    outcomes = fan_out(configs, ["short", "long"], workers=2, progress=False)
    assert [o.path for o in outcomes] == [c["out"] for c in configs]
    api.execute(dict(configs[1], threads=1, out=str(tmp_path / "serial.nc")))
    with xr.open_dataset(tmp_path / "long.nc") as a, \
            xr.open_dataset(tmp_path / "serial.nc") as b, \
            xr.open_dataset(tmp_path / "short.nc") as c:
        assert (a.attrs["threads"], b.attrs["threads"], c.attrs["threads"]) == (cores, 1, 1)
        assert sorted(a.data_vars) == sorted(b.data_vars)
        for name in a.data_vars:
            xr.testing.assert_identical(a[name], b[name])


def test_an_existing_scheduler_runs_the_study(tmp_path):
    """--scheduler ADDRESS: the runs go to a cluster that is already up (here a local one
    started by the test, loopback only), the same study as serially."""
    from sphbc.fanout import _worker_environ, local_cluster
    config = dict(resolution=8, t_end=0.05, dt_out=0.05, threads=1)
    with _worker_environ(), local_cluster(1) as cluster:
        compare("hydrostatic", ["mirror"], tmp_path / "remote",
                scheduler=cluster.scheduler_address, **config)
    compare("hydrostatic", ["mirror"], tmp_path / "serial", **config)
    with xr.open_dataset(tmp_path / "remote" / "study.nc") as a, \
            xr.open_dataset(tmp_path / "serial" / "study.nc") as b:
        for name in a.data_vars:
            if name not in CLOCK:
                xr.testing.assert_identical(a[name], b[name])


@pytest.mark.slow
def test_a_signal_stops_a_cluster_study_and_resume_finishes_it(tmp_path):
    """SIGTERM to ``compare --workers 2``: the runs are cancelled, the cluster closed, exit
    143, no study.nc; the cut-off run's file keeps what it flushed and ``--resume``
    finishes the study, that run equal to one never interrupted."""
    import signal
    import subprocess
    import sys
    from test_stream import RUN, T_END, assert_same_run, stop_after
    out = tmp_path / "study"
    argv = ["compare", "dambreak", "--schemes", "liu-shao,mirror", "--workers", "2",
            "--resolution", "10", "--threads", "1", "--t-end", T_END, "--out", str(out)]
    proc = subprocess.Popen([sys.executable, "-m", "sphbc.cli", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    _, _, stderr = stop_after(proc, out / "dambreak-liu-shao.nc", 3, signal.SIGTERM)
    assert proc.returncode == 143, stderr
    assert "study interrupted" in stderr
    assert not (out / "study.nc").exists()
    assert cli.main([*argv, "--resume"]) == 0
    ref = tmp_path / "ref.nc"
    assert cli.main(["run", *RUN, "--t-end", T_END, "--out", str(ref)]) == 0
    assert_same_run(ref, out / "dambreak-liu-shao.nc")
    assert not list(out.glob("*.done"))  # the fan-out's marks are cleaned up


def test_a_script_without_a_main_guard_gets_one_line(tmp_path):
    """Spawned workers import the main module: a script calling compare(workers=...) at
    module level cannot start them, and is told how to fix it in one line."""
    import subprocess
    import sys
    script = tmp_path / "no_guard.py"
    script.write_text("import sphbc\n"
                      "try:\n"
                      "    sphbc.compare('hydrostatic', schemes='mirror', resolution=8, "
                      "t_end=0.02, workers=1, progress=False)\n"
                      "except sphbc.SphbcError as exc:\n"
                      "    print('error:', exc)\n")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("error:")]
    assert lines and all("__main__" in ln for ln in lines), done.stdout + done.stderr


def _worker_environ_of_a_worker():
    import os
    return {k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")}


def test_local_workers_start_without_the_nannys_malloc_trim_threshold(monkeypatch):
    """dask's nanny sets MALLOC_TRIM_THRESHOLD_ for its workers (and in the process that
    starts them, so a cluster started before leaves it behind), which makes every large
    temporary array an mmap/munmap (a dam break 1.7x slower); the fan-out's workers start
    without it and without OMP_NUM_THREADS = 1, and this process gets its own back."""
    import os
    from distributed import Client
    from sphbc.fanout import _worker_environ, local_cluster
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")  # as a default cluster leaves it
    with _worker_environ():
        with local_cluster(1) as cluster, Client(cluster) as client:
            env = client.submit(_worker_environ_of_a_worker, pure=False).result()
    assert env == {"MALLOC_TRIM_THRESHOLD_": None, "OMP_NUM_THREADS": None}
    assert os.environ["MALLOC_TRIM_THRESHOLD_"] == "65536"
