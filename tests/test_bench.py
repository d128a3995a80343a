"""``sphbc bench``: it runs, reports what the issue asks for, reuses its start state and
refuses bad input in one line; the bare loop it compares with computes the core's sums.
Speed itself is never asserted here."""
import json

import numpy as np
import pytest
from test_physics import C0, RHO0, random_fluid
from hypothesis import given

from sphbc import cli
from sphbc.bench_loop import bare_loop
from sphbc.kernels import SUPPORT, WENDLAND
from sphbc.neighbours import CellGrid
from sphbc.physics import fluid_rates

KEYS = ("particle_evaluations_per_s", "particle_steps_per_s", "fluid_particles",
        "virtual_particles", "mean_fluid_neighbours", "evaluations_per_step",
        "list_rebuilds_per_step", "ms_per_step", "share_fluid_sums", "share_scheme_hooks",
        "share_shifting", "share_other", "peak_rss_mb", "bytes_per_particle", "threads",
        "threading_layer")


def test_bench_reports_in_motion_and_reuses_its_start(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SPHBC_CACHE_DIR", str(tmp_path))
    args = ["bench", "dambreak", "--resolution", "8", "--steps", "3", "--t-start", "0.05",
            "--json", "--bare"]
    assert cli.main(args) == 0
    out, err = capsys.readouterr()
    res = json.loads(out.strip().splitlines()[-1])
    for key in KEYS:
        assert key in res, key
    assert res["steps"] == 3 and res["t_start"] == 0.05 and res["t"] > 0.05
    assert res["fluid_particles"] == 8 * 16 and res["virtual_particles"] > 0
    assert res["particle_evaluations_per_s"] > 0 and res["bare_loop_particle_evaluations_per_s"] > 0
    assert abs(res["share_fluid_sums"] + res["share_scheme_hooks"] + res["share_other"] - 1) < 1e-9
    assert res["share_shifting"] == 0.0  # shifting is off
    assert "reaching t = 0.05 s untimed" in err
    assert len(list((tmp_path / "bench").glob("*.npz"))) == 1
    assert cli.main(args) == 0
    assert "read from" in capsys.readouterr().err


def test_bench_times_the_shifting_sums_apart(tmp_path, monkeypatch, capsys):
    """With particle shifting on, its sums are a share of their own, and the shares still
    add up to the step."""
    monkeypatch.setenv("SPHBC_CACHE_DIR", str(tmp_path))
    assert cli.main(["bench", "cavity", "--scheme", "mdbc", "--resolution", "10", "--steps",
                     "3", "--repeat", "1", "--set", "shifting=4", "--json"]) == 0
    out = capsys.readouterr().out
    res = json.loads(out.strip().splitlines()[-1])
    assert res["share_shifting"] > 0
    assert abs(res["share_fluid_sums"] + res["share_scheme_hooks"] + res["share_shifting"]
               + res["share_other"] - 1) < 1e-9
    assert "shifting" in out


def test_refine_splits_each_particle_over_its_own_square():
    """refine: k * k children per particle, centred on it, a dx / k lattice inside its
    square, with its velocity and density."""
    from sphbc.runner.bench import refine
    x, y = np.array([0.5, 3.0]), np.array([1.0, -2.0])
    u, v, rho = np.array([1.0, 2.0]), np.array([-1.0, 0.5]), np.array([1000.0, 1010.0])
    for k in (2, 3):
        fx, fy, fu, fv, frho = refine(x, y, u, v, rho, 0.1, k)
        assert fx.size == 2 * k * k
        for i in range(2):
            c = slice(i * k * k, (i + 1) * k * k)
            assert np.allclose([fx[c].mean(), fy[c].mean()], [x[i], y[i]])
            assert np.all(np.abs(fx[c] - x[i]) < 0.05) and np.all(np.abs(fy[c] - y[i]) < 0.05)
            assert np.allclose(np.sort(np.unique(np.round(fx[c], 12))) - x[i],
                               ((np.arange(k) + 0.5) / k - 0.5) * 0.1)
            assert np.all(fu[c] == u[i]) and np.all(fv[c] == v[i]) and np.all(frho[c] == rho[i])


def test_bench_starts_from_a_refined_state(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SPHBC_CACHE_DIR", str(tmp_path))
    args = ["bench", "dambreak", "--resolution", "16", "--refine-from", "8", "--steps", "2",
            "--repeat", "1", "--t-start", "0.05", "--json"]
    assert cli.main(args) == 0
    out, err = capsys.readouterr()
    res = json.loads(out.strip().splitlines()[-1])
    assert res["fluid_particles"] == 16 * 32 and res["refined_from"] == 8
    assert "split 2 x 2" in err and res["t"] > 0.05


def test_bench_starts_any_case_in_motion_with_its_walls_there(tmp_path, monkeypatch):
    """Beside the dam break's 0.3 s, a case's timed steps start at a tenth of its end time
    (its case parameters applied), and a state read back from the cache has its moving
    walls placed at its time before the scheme's setup."""
    from sphbc.cases import build_case
    from sphbc.runner.bench import default_start, start_state
    monkeypatch.setenv("SPHBC_CACHE_DIR", str(tmp_path))
    assert default_start("dambreak", {}) == 0.3
    assert default_start("cavity", {}) == pytest.approx(0.1 * build_case("cavity").t_end)
    assert default_start("piston", {"periods": 5, "alpha": 0.1}) == pytest.approx(
        0.1 * build_case("piston", {"periods": 5}).t_end)
    for _ in range(2):  # run there, then read back
        sim = start_state("piston", "adami", 8, {}, 0.05, say=lambda s: None)
        assert sim.t == pytest.approx(0.05) and sim.wall_motion.time == sim.t


@pytest.mark.skipif(__import__("numba").config.NUMBA_NUM_THREADS < 2,
                    reason="needs two numba threads")
def test_bench_scaling_reports_both_speedups(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SPHBC_CACHE_DIR", str(tmp_path))
    args = ["bench", "dambreak", "--resolution", "8", "--steps", "2", "--repeat", "1",
            "--t-start", "0.05", "--scaling", "--json"]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    res = json.loads(out.strip().splitlines()[-1])
    for key in ("step_ms_1_thread", "step_ms_2_threads", "step_speedup_2_threads",
                "bare_speedup_2_threads"):
        assert res[key] > 0, key
    assert "1 -> 2 threads, alternating" in out


def test_bench_refuses_bad_input_in_one_line(capsys):
    for args, field in ((["--steps", "0"], "--steps"), (["--repeat", "0"], "--repeat"),
                        (["--threads", "999"], "--threads"),
                        (["--resolution", "2"], "resolution"), (["--scheme", "nope"], "scheme"),
                        (["--resolution", "16", "--refine-from", "6"], "--refine-from")):
        assert cli.main(["bench", *args]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("sphbc: error: ") and field in err[0]


@given(fluid=random_fluid())
def test_bare_loop_computes_the_core_sums(fluid):
    """With no delta-SPH, no laminar viscosity and no virtual particles, Wendland: the bare
    loop over a prebuilt list gives the core's continuity and momentum."""
    x, y, u, v, rho, p, m, h = fluid
    n = x.size
    nb = CellGrid(x, y, SUPPORT * h).query(x, y, exclude_self=True)
    got = [np.empty(n) for _ in range(3)]
    bare_loop(x, y, u, v, rho, p, m, nb.start, nb.index, h, C0, 0.3, *got)
    want = [np.empty(n) for _ in range(3)]
    e = np.zeros(0)
    fluid_rates(x, y, u, v, rho, p, m, CellGrid(x, y, SUPPORT * h).arrays, e, e, e, e, e, e, e,
                e, e, CellGrid(e, e, SUPPORT * h).arrays, h, WENDLAND, C0, RHO0, 9.81, 0.3, 0.3,
                0.0, 0.0, False, False, *want)
    for g, w in zip(got, want):
        np.testing.assert_allclose(g, w, rtol=0, atol=1e-10 * (np.abs(w).max() + 1e-300))
