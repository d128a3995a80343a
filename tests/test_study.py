"""sphbc compare: combined study dataset and metrics table on a tiny case."""
import csv
from pathlib import Path

import numpy as np
import xarray as xr

from sphbc import api, cli
from sphbc.study import combine, compare, run_schemes

SCHEMES = ["monaghan", "liu-shao", "mirror"]


def test_combined_dataset_equals_individual_runs(tmp_path):
    path, rows = compare("dambreak", SCHEMES, tmp_path, resolution=8, t_end=0.03, dt_out=0.01)
    study = xr.open_dataset(path)
    assert list(study["scheme"].values) == SCHEMES
    for name in SCHEMES:
        single = xr.open_dataset(tmp_path / f"dambreak-{name}.nc")
        part = study.sel(scheme=name)
        for var in ("x", "y", "u", "v", "rho", "p", "probe_p", "front_x"):
            np.testing.assert_array_equal(part[var].values, single[var].values)
        np.testing.assert_array_equal(study["time"].values, single["time"].values)
        np.testing.assert_array_equal(study["probe_time"].values, single["probe_time"].values)
        assert part["status"].item() == single.attrs["status"]
        assert int(part["steps"]) == single.attrs["steps"]
        assert part["scheme_params"].item() == single.attrs["scheme_params"]
    with open(tmp_path / "metrics.csv") as fh:
        table = list(csv.DictReader(fh))
    assert [r["scheme"] for r in table] == SCHEMES
    assert all(r["status"] == "completed" for r in table)
    assert (tmp_path / "metrics.md").read_text().count("\n") == len(SCHEMES) + 2
    for png in ("study-probes.png", "study-snapshots.png", "study-front.png"):
        assert (tmp_path / png).stat().st_size > 10_000


def test_compare_cli(tmp_path, capsys):
    rc = cli.main(["compare", "hydrostatic", "--schemes", "mirror,monaghan", "--resolution", "8",
                   "--t-end", "0.02", "--out", str(tmp_path / "c")])
    assert rc == 0
    out = capsys.readouterr().out
    assert "mirror: completed" in out and "metrics.csv" in out
    table = list(csv.DictReader(open(tmp_path / "c" / "metrics.csv")))
    assert {"hydrostatic_rms", "lift_dx", "max_speed_last_fifth"} <= set(table[0])


def test_scheme_only_variable_is_nan_for_the_others(tmp_path):
    """liu-shao with MLS writes probe_p_scheme; the combined file keeps it, NaN for mirror."""
    paths, _ = run_schemes("dambreak", ["liu-shao"], tmp_path / "a", resolution=8, t_end=0.02,
                           settings={"scheme.interpolation": "mls"})
    paths.update(run_schemes("dambreak", ["mirror"], tmp_path / "b", resolution=8, t_end=0.02)[0])
    study = combine(paths)
    assert np.isfinite(study["probe_p_scheme"].sel(scheme="liu-shao")).all()
    assert np.isnan(study["probe_p_scheme"].sel(scheme="mirror")).all()


def test_plot_cli_on_a_single_run(tmp_path, capsys):
    out = tmp_path / "run.nc"
    assert cli.main(["run", "dambreak", "--scheme", "mirror", "--resolution", "8",
                     "--t-end", "0.03", "--out", str(out)]) == 0
    assert cli.main(["plot", str(out), "--out", str(tmp_path / "fig")]) == 0
    assert (tmp_path / "fig" / "run-probes.png").exists()
    assert (tmp_path / "fig" / "run-snapshots.png").exists()
    assert cli.main(["plot", str(tmp_path / "missing.nc")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_a_scheme_that_refuses_the_case_is_a_row_not_a_stop(tmp_path):
    """mirror refuses the obstacle's convex edges; monaghan still runs and both are tabulated."""
    path, rows = compare("dambreak-obstacle", ["mirror", "monaghan"], tmp_path, resolution=10,
                         t_end=0.02, dt_out=0.01)
    study = xr.open_dataset(path)
    assert list(study["scheme"].values) == ["monaghan"]
    status = {r["scheme"]: r["status"] for r in rows}
    assert status["monaghan"] == "completed"
    assert status["mirror"].startswith("refused: ") and "convex" in status["mirror"]
    table = list(csv.DictReader(open(tmp_path / "metrics.csv")))
    assert [r["scheme"] for r in table] == ["monaghan", "mirror"]


def test_toml_case_files_are_named_by_their_stem(tmp_path):
    toml = Path(__file__).resolve().parents[1] / "studies" / "cases" / "hydrostatic.toml"
    paths, refused = run_schemes(str(toml), ["mirror"], tmp_path, resolution=8, t_end=0.01)
    assert not refused and paths["mirror"] == str(tmp_path / "hydrostatic-mirror.nc")


def test_worker_processes_after_parallel_numba_in_the_parent(tmp_path):
    """run_schemes(workers=2) after the parent has run numba's parallel sums on two threads
    (as a study that tabulates one resolution before running the next): a forked worker of
    such a process aborts under GNU OpenMP; the spawned workers give the in-process runs."""
    import numba
    sim, _ = api.prepare(case="hydrostatic", scheme="mirror", resolution=8)
    sim.hook.sphbc_boundary_setup(sim=sim)
    threads = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        sim.evaluate_rates()
    finally:
        numba.set_num_threads(threads)
    config = dict(resolution=8, t_end=0.02, dt_out=0.01, threads=1)
    spawned, _ = run_schemes("hydrostatic", ["mirror", "monaghan"], tmp_path / "pool",
                             workers=2, **config)
    serial, _ = run_schemes("hydrostatic", ["mirror", "monaghan"], tmp_path / "serial", **config)
    for name in ("mirror", "monaghan"):
        a, b = xr.open_dataset(spawned[name]), xr.open_dataset(serial[name])
        assert a.attrs["status"] == b.attrs["status"] == "completed"
        np.testing.assert_array_equal(a["p"].values, b["p"].values)


def _p1_dataset(t, p_star, resolution):
    p = np.asarray(p_star) * 1000.0 * 9.81 * 0.6
    return xr.Dataset({"probe_p": (("probe_time", "probe"), p[:, None])},
                      coords={"probe_time": t, "probe": ["P1"]},
                      attrs={"case": "dambreak", "H": 0.6, "dx": 0.6 / resolution,
                             "resolution": resolution, "g": 9.81, "rho0": 1000.0})


def test_p1_against_trixiparticles_at_the_same_resolution():
    """P1_rms_trixiparticles compares with TrixiParticles' WCSPH at the run's own H/dx (40 or
    80): its own curve scores 0 there and not at the other resolution; other H/dx get NaN."""
    from sphbc import metrics
    from sphbc.study import _p1_metrics
    ref = metrics.read_reference(metrics.REFERENCE_DIR / "trixiparticles_WCSPH_H40_S4.csv")
    t, p = ref["t_s"], ref["p_nd"]
    score = {n: _p1_metrics(_p1_dataset(t, p, n), "probe_p", "P1_")["P1_rms_trixiparticles"]
             for n in (20, 40, 80)}
    assert score[40] < 1e-9 and score[80] > 0.05 and np.isnan(score[20])


def test_study_file_written_run_by_run_equals_the_combined_dataset(tmp_path):
    """write_study (particle fields copied a chunk of snapshots at a time) writes what
    combine + write_netcdf wrote: the same variables, dims, dtypes, attributes and values,
    NaN after a run that diverged early (the outer join on time)."""
    from sphbc.api import execute
    from sphbc.record import write_netcdf
    from sphbc.study import combine, write_study
    base = {"case": "dambreak", "resolution": 8, "t_end": 0.3, "dt_out": 0.01}
    paths = {}
    for scheme, settings in (("mirror", {}), ("liu-shao", {"max_speed_factor": 1.0})):
        sim, paths[scheme] = execute({**base, "scheme": scheme, "settings": settings,
                                      "out": str(tmp_path / f"{scheme}.nc")})
    assert sim.status.startswith("diverged")
    write_netcdf(combine(paths), tmp_path / "in_memory.nc")
    write_study(paths, tmp_path / "streamed.nc")
    with xr.open_dataset(tmp_path / "in_memory.nc") as a, \
            xr.open_dataset(tmp_path / "streamed.nc") as b:
        assert set(a.variables) == set(b.variables) and a.attrs == b.attrs
        for k in a.variables:
            assert (a[k].dims, a[k].dtype, a[k].attrs) == (b[k].dims, b[k].dtype, b[k].attrs), k
            if a[k].dtype.kind == "f":
                assert np.array_equal(a[k].values, b[k].values, equal_nan=True), k
            else:
                assert (a[k].values == b[k].values).all(), k
        assert np.isnan(b["x"].sel(scheme="liu-shao").values[-1]).all()
        assert np.isfinite(b["x"].sel(scheme="mirror").values).all()
