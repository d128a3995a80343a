"""The Python API (sphbc.run, sphbc.compare, sphbc.plots returning Figures), --version, and
the reference-absent message; tiny runs (H/dx 10, a few hundredths of a second)."""
import logging

import pandas as pd
import pytest
import xarray as xr
from matplotlib.figure import Figure

import sphbc
from sphbc import cli, metrics, plots, study

TINY = dict(resolution=10, t_end=0.05, dt_out=0.01, progress=False)


def test_run_returns_a_dataset_with_the_output_dims():
    ds = sphbc.run("hydrostatic", **TINY)
    assert isinstance(ds, xr.Dataset)
    assert set(ds.dims) == {"time", "particle", "probe_time", "probe"}
    assert ds["x"].dims == ("time", "particle")
    assert ds["probe_p"].dims == ("probe_time", "probe")
    assert ds.attrs["status"] == "completed" and ds.attrs["resolution"] == 10
    assert ds.sizes["time"] == 6


def test_run_equals_the_cli_run(tmp_path, capsys):
    """sphbc.run and `sphbc run` with the same arguments write the same data."""
    path = tmp_path / "cli.nc"
    args = ["run", "dambreak", "--scheme", "mirror", "--resolution", "10", "--t-end", "0.05",
            "--set", "alpha=0.05", "--probe", "Q=1.0,0.1", "--out", str(path)]
    assert cli.main(args) == 0
    ds = sphbc.run("dambreak", scheme="mirror", settings={"alpha": 0.05},
                   probes={"Q": (1.0, 0.1)}, **TINY)
    with xr.open_dataset(path) as ref:
        xr.testing.assert_equal(ds, ref)  # values, dims and coordinates
        for key in ("scheme", "numerics", "scheme_params", "steps", "status"):
            assert ds.attrs[key] == ref.attrs[key], key


def test_run_writes_out_when_given(tmp_path):
    out = tmp_path / "sub" / "run.nc"
    ds = sphbc.run("hydrostatic", out=out, **TINY)
    assert out.is_file() and ds.encoding["source"] == str(out)


def test_compare_returns_the_study_and_its_metrics(tmp_path):
    study_ds, table = sphbc.compare("dambreak", schemes=["monaghan", "mirror"], out=tmp_path,
                                    **TINY)
    assert isinstance(study_ds, xr.Dataset) and isinstance(table, pd.DataFrame)
    assert list(study_ds["scheme"].values) == ["monaghan", "mirror"]
    assert study_ds["p"].dims == ("scheme", "time", "particle")
    assert list(table.index) == ["monaghan", "mirror"]
    assert (table["status"] == "completed").all()
    assert (tmp_path / "metrics.csv").is_file()


@pytest.mark.parametrize("kwargs,field", [
    (dict(t_end=-1), "t_end"),
    (dict(t_end="1"), "t_end"),
    (dict(dt_out=0), "dt_out"),
    (dict(resolution=0), "resolution"),
    (dict(settings={"alpha": -1}), "alpha"),
    (dict(settings={"scheme.coef": -1}), "scheme.coef"),
    (dict(settings=["alpha"]), "settings"),
    (dict(probes={"P": (1.0, float("nan"))}), "probes"),
    (dict(probes={"P": "abc"}), "probes"),
    (dict(threads=0), "threads"),
    (dict(scheme="nosuch"), "nosuch"),
    (dict(case=3), "case"),
])
def test_bad_input_raises_a_one_line_sphbc_error(kwargs, field):
    kwargs = {"case": "dambreak", **TINY, **kwargs}
    with pytest.raises(sphbc.SphbcError) as err:
        sphbc.run(**kwargs)
    assert isinstance(err.value, sphbc.ConfigError)
    assert field in str(err.value) and "\n" not in str(err.value)


def test_compare_refuses_bad_schemes_and_workers():
    with pytest.raises(sphbc.ConfigError, match="schemes"):
        sphbc.compare("dambreak", schemes=[], **TINY)
    with pytest.raises(sphbc.ConfigError, match="workers"):
        sphbc.compare("dambreak", schemes="mirror", workers=0, **TINY)
    with pytest.raises(sphbc.ConfigError, match="'nosuch' is not a scheme"):
        sphbc.compare("dambreak", schemes="mirror,nosuch", **TINY)


def test_plots_return_figures_and_save_only_with_a_path(tmp_path):
    ds = sphbc.run("dambreak", scheme="mirror", **TINY)
    before = sorted(tmp_path.iterdir())
    for fig in (plots.probe_figure(ds), plots.snapshot_figure(ds, [0.05]), plots.front_figure(ds)):
        assert isinstance(fig, Figure)
    assert sorted(tmp_path.iterdir()) == before
    fig = plots.probe_figure(ds, tmp_path / "p.png")
    assert isinstance(fig, Figure) and (tmp_path / "p.png").stat().st_size > 0


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"sphbc {sphbc.__version__}"


def test_help_is_plain_text(capsys):
    with pytest.raises(SystemExit):
        cli.main(["--help"])
    out = capsys.readouterr().out
    assert "``" not in out and ":func:" not in out
    for command in ("schemes", "run", "compare", "plot", "export", "reference"):
        assert command in out


def test_reference_absent_is_said_in_one_line_and_in_the_table(no_reference, caplog):
    """With no reference series reachable (SPHBC_REFERENCE_DIR an empty folder, an empty
    fetch cache, the checkout's ../shared not read), Buchner's and Lobovsky's metrics read
    'reference absent' (the package's own TrixiParticles series is still found)."""
    ds = sphbc.run("dambreak", scheme="mirror", resolution=10, t_end=0.05, progress=False)
    assert metrics.reference_path("trixiparticles_WCSPH_H40_S4.csv") is not None
    with caplog.at_level(logging.WARNING, logger="sphbc"):
        row = study.run_metrics(ds)
        study.run_metrics(ds)
    assert row["P1_rms_2_5.6"] == metrics.ABSENT and row["P1_rms_lobovsky"] == metrics.ABSENT
    said = [r.getMessage() for r in caplog.records]
    buchner, = [m for m in said if "buchner2002_P1.csv" in m]
    assert "sphbc reference fetch buchner2002_P1.csv" in buchner
    assert all("\n" not in m for m in said)
