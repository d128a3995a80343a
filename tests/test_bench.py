"""``sphbc bench``: it runs, reports what the issue asks for, reuses its start state and
refuses bad input in one line; the bare loop it compares with computes the core's sums.
Speed itself is never asserted here."""
import json

import numpy as np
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
        "share_other", "peak_rss_mb", "bytes_per_particle", "threads", "threading_layer")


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
    assert "reaching t = 0.05 s untimed" in err
    assert len(list((tmp_path / "bench").glob("*.npz"))) == 1
    assert cli.main(args) == 0
    assert "read from" in capsys.readouterr().err


def test_bench_refuses_bad_input_in_one_line(capsys):
    for args, field in ((["--steps", "0"], "--steps"), (["--repeat", "0"], "--repeat"),
                        (["--threads", "999"], "--threads"),
                        (["--resolution", "2"], "resolution"), (["--scheme", "nope"], "scheme")):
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
