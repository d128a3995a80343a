"""sphbc reference fetch / list and the reference lookup.

The public sources are stood in for by a loopback HTTP server (tests/upstream_mirror.py)
serving each upstream file in its own format, written from the values of the converted
series in ../shared/reference; those tests skip where that folder is not beside the
checkout.  Nothing here reaches the network.
"""
import contextlib
import math
import os
import socket
import threading
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr
from hypothesis import given
from hypothesis import strategies as st

from sphbc import cli, reference, study
from sphbc.reference import convert, fetch, sources
from upstream_mirror import EXECUTED_MARKER, SHARED, Mirror, shared_values, upstream_files

needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason="no ../shared/reference "
                                  "beside the checkout to write the upstream files from")
PINNED = [s for s in sources.SERIES if s.sha256 is not None]


@pytest.fixture(scope="module")
def mirror():
    if not SHARED.is_dir():
        pytest.skip("no ../shared/reference beside the checkout")
    with Mirror(upstream_files()) as served:
        yield served


@pytest.fixture
def fetched_env(no_reference, mirror, monkeypatch):
    """The isolated lookup of ``no_reference`` with the mirror as the sources' host."""
    monkeypatch.setenv("SPHBC_REFERENCE_MIRROR", mirror.base)
    return no_reference


@contextlib.contextmanager
def altered(mirror, key, old, new):
    """The mirror serves the file at ``key`` with ``old`` replaced by ``new`` meanwhile."""
    original = mirror.files[key]
    mirror.files[key] = original.replace(old, new)
    try:
        yield
    finally:
        mirror.files[key] = original


BUCHNER_P1_KEY = "/" + "/".join((sources.TRIXI, sources.TRIXI_PIN,
                                 sources.TRIXI_DIR + "exp_pressure_sensor_P1.csv"))


def _fetch(capsys, *names):
    rc = cli.main(["reference", "fetch", *names])
    out, err = capsys.readouterr()
    return rc, out, err


# ----------------------------------------------------------------- the registry itself

def test_registry_entries_are_complete_and_unique():
    names = [s.name for s in sources.SERIES]
    assert len(names) == len(set(names))
    for s in sources.SERIES:
        assert s.name.endswith(".csv") and len(s.commit) == 40, s.name
        assert all(c in "0123456789abcdef" for c in s.commit), s.name
        assert s.licence and s.units and s.title, s.name
        assert s.url().startswith(sources.RAW_BASE + "/" + s.repo + "/" + s.commit + "/")
        assert s.sha256 is None or len(s.sha256) == 64, s.name
    assert {"buchner2002_P1.csv", "buchner2002_P2.csv", "marrone2011_deltaSPH_P1.csv",
            "marrone2011_deltaSPH_P2.csv", "lobovsky2014_H300_sensor4.csv",
            "martin_moyce1952_surge_a1p125in.csv", "martin_moyce1952_surge_a2p25in.csv",
            "ghia1982_cavity_u_vertical_centreline.csv",
            "spheric_test6_moving_square_Re100.csv"} <= {s.name for s in PINNED}
    assert sources.BY_NAME["spheric_test10_lateral_water_1x.csv"].sha256 is None


def test_every_series_the_code_reads_is_registered():
    """The metrics, figures and studies read only series the registry can fetch (or the
    package's own)."""
    from sphbc import plots
    read = {n for pair in plots.REFS.values() for n in pair}
    read |= {n for n, _ in plots.SECOND_EXPERIMENT.values()}
    read |= {f"martin_moyce1952_surge_{k}.csv" for k in plots.MARTIN_MOYCE}
    read |= {f"lobovsky2014_H300_sensor{k}.csv" for k in "1234"}
    read |= {f"decourcy2024_SPH_P{k}.csv" for k in "1234"}
    own = {p.name for p in reference.PACKAGE_DIR.glob("*.csv")}
    assert read - own <= {s.name for s in PINNED}


@needs_shared
@pytest.mark.parametrize("series", PINNED, ids=lambda s: s.name)
def test_pins_are_the_shared_values(series):
    """Each pin is the checksum of the values in ../shared/reference, taken from the
    pinned source (its header names that repository and commit)."""
    columns, rows = shared_values(series.name)
    assert tuple(columns) == series.columns
    assert convert.values_sha256(columns, rows) == series.sha256
    head = (SHARED / series.name).read_text().split("\n", 3)[:3]
    assert series.repo in "".join(head) or series.name.startswith("decourcy"), head


@given(st.lists(st.lists(st.floats(-1e6, 1e6, allow_nan=False, width=32), min_size=3,
                         max_size=3), min_size=1, max_size=30))
def test_readers_read_back_what_each_format_holds(values):
    """Written in each upstream layout, a table reads back to the same values and pin."""
    import upstream_mirror as up
    rows = [[repr(float(v)) for v in r] for r in values]
    cols = ("a", "b", "c")
    pin = convert.values_sha256(cols, rows)
    csv_reader = convert.CsvColumns((("time", "a"), ("x", "b"), ("10,000", "c")), skip=1,
                                    decimal_comma=True)
    texts = {csv_reader: up._csv(csv_reader, list(cols), rows),
             convert.Table(cols, skip=1): up._table(convert.Table(cols, skip=1), rows),
             convert.Table(cols, skip="ZONE"): up._table(convert.Table(cols, skip="ZONE"),
                                                         rows),
             convert.PySPHBlock("blk", cols): up._pysph_module([("blk", rows)])}
    for reader, text in texts.items():
        got_cols, got = reader(text, "test")
        assert got_cols == cols and convert.values_sha256(got_cols, got) == pin, reader


def test_readers_refuse_a_file_not_in_their_layout():
    with pytest.raises(convert.FormatError, match="no column 'P1'"):
        convert.CsvColumns((("time", "t"), ("P1", "p")))("time,P2\n1,2\n", "f")
    with pytest.raises(convert.FormatError, match="row 2 has 1 values"):
        convert.Table(("t", "p"))("1 2\n3\n", "f")
    with pytest.raises(convert.FormatError, match="not a finite number"):
        convert.Table(("t", "p"))("1 nan\n", "f")
    with pytest.raises(convert.FormatError, match="no assignment to blk"):
        convert.PySPHBlock("blk", ("t", "p"))("other = '1 2'\n", "f")
    with pytest.raises(convert.FormatError, match="not a Python module"):
        convert.PySPHBlock("blk", ("t", "p"))("blk = u'''1 2\n", "f")


def test_the_pin_depends_on_values_not_their_writing():
    assert (convert.values_sha256(("t",), [["0.0280"]])
            == convert.values_sha256(("t",), [["0.028"]])
            != convert.values_sha256(("t",), [["0.0281"]]))
    assert convert.values_sha256(("t",), [["1"]]) != convert.values_sha256(("u",), [["1"]])


# ------------------------------------------------------------ fetch from the mirror

def test_fetch_writes_the_shared_values_and_a_second_fetch_downloads_nothing(
        fetched_env, mirror, capsys):
    rc, out, err = _fetch(capsys)
    assert rc == 0, err
    for s in PINNED:
        written = fetched_env / s.name
        got, want = reference.read_reference(written), reference.read_reference(SHARED / s.name)
        assert list(got) == list(want), s.name
        assert all(np.array_equal(got[c], want[c]) for c in want), s.name
        text = written.read_text()
        assert f"# Source: {s.repo} @ {s.commit}, path {s.path}" in text
        assert f"Licence (as the source states it): {s.licence}" in text
        assert fetch.verified(written, s)
    assert not os.path.exists(EXECUTED_MARKER)  # PySPH's module was parsed, not run
    assert not [p for p in fetched_env.iterdir() if p.name.startswith(".")]
    hits = sum(mirror.hits.values())
    rc, out, err = _fetch(capsys)
    assert rc == 0 and sum(mirror.hits.values()) == hits  # nothing downloaded again
    assert out.count("present, values verified") == len(PINNED)


def _dambreak_probe_dataset(resolution=40):
    """A run-shaped dataset whose P1 reads Buchner's curve (interpolated on a uniform t*
    grid) and whose other probes read zero."""
    g, H, rho0 = 9.81, 0.6, 1000.0
    ref = reference.read_reference(reference.reference_path("buchner2002_P1.csv"))
    tstar = np.linspace(0.0, 7.0, 3501)
    p1 = np.interp(tstar, ref["t_nd"], ref["p_nd"])
    probes = ["P1", "P2", "P3"]
    p = np.zeros((tstar.size, 3))
    p[:, 0] = p1 * rho0 * g * H
    ds = xr.Dataset({"probe_p": (("probe_time", "probe"), p)},
                    coords={"probe_time": tstar / math.sqrt(g / H), "probe": probes})
    ds.attrs.update(g=g, H=H, rho0=rho0, case="dambreak", resolution=resolution)
    return ds, tstar, p1


def test_after_fetch_the_buchner_metrics_read_numbers_without_the_checkout(
        fetched_env, capsys):
    """With ../shared out of reach, Buchner's and Lobovsky's P1 metrics are numbers once
    fetched: the RMS over t* [2, 5.6] computed here from the fetched files (small against
    Buchner, whose curve P1 follows; large against Lobovsky's sensor 4)."""
    assert reference.reference_path("buchner2002_P1.csv") is None
    assert _fetch(capsys, "buchner2002_P1", "lobovsky2014_H300_sensor4.csv")[0] == 0
    ds, tstar, p1 = _dambreak_probe_dataset()
    row = study._p1_metrics(ds, "probe_p", "P1_")

    def rms(name):
        ref = reference.read_reference(fetched_env / name)
        sel = (ref["t_nd"] >= 2.0) & (ref["t_nd"] <= 5.6)
        return math.sqrt(np.mean((np.interp(ref["t_nd"][sel], tstar, p1)
                                  - ref["p_nd"][sel]) ** 2))

    assert row["P1_rms_2_5.6"] == pytest.approx(rms("buchner2002_P1.csv"), rel=1e-12)
    assert row["P1_rms_lobovsky"] == pytest.approx(rms("lobovsky2014_H300_sensor4.csv"),
                                                   rel=1e-12)
    assert row["P1_rms_2_5.6"] < 0.01 < 0.05 < row["P1_rms_lobovsky"]


def test_a_tampered_file_is_refused(fetched_env, mirror, capsys):
    with altered(mirror, BUCHNER_P1_KEY, b"0.66239", b"0.66240"):
        rc, out, err = _fetch(capsys, "buchner2002_P1")
    assert rc == 2
    assert len(err.strip().splitlines()) == 1 and "do not match the pinned sha256" in err
    assert list(fetched_env.iterdir()) == []  # no file, no leftover download


def test_a_file_in_another_layout_is_refused(fetched_env, mirror, capsys):
    key = "/" + "/".join((sources.PYSPH, sources.PYSPH_PIN, sources.PYSPH_DATA))
    with altered(mirror, key, b"mm_data_1 =", b"mm_data_one ="):
        rc, out, err = _fetch(capsys, "martin_moyce1952_surge_a1p125in")
    assert rc == 2 and "no assignment to mm_data_1" in err and "refused" in err
    assert list(fetched_env.iterdir()) == []


def test_a_present_file_that_does_not_verify_is_fetched_again(fetched_env, mirror, capsys):
    """A file of the right columns but other values is downloaded again and replaced."""
    target = fetched_env / "buchner2002_P2.csv"
    target.write_text("t_nd,p_nd\n0,0\n")
    hits = sum(mirror.hits.values())
    rc, out, err = _fetch(capsys, "buchner2002_P2")
    assert rc == 0 and "fetched from" in out and sum(mirror.hits.values()) == hits + 1
    got, want = reference.read_reference(target), reference.read_reference(
        SHARED / "buchner2002_P2.csv")
    assert all(np.array_equal(got[c], want[c]) for c in want)


# ------------------------------------------------------------------ bad input, faults

def test_an_unknown_name_is_one_line_and_exit_2(no_reference, capsys):
    rc, out, err = _fetch(capsys, "buchner2002_P9")
    assert rc == 2 and err.count("\n") == 1
    assert "'buchner2002_P9': not a registered series" in err and "reference list" in err


def test_an_unpinned_series_is_refused_by_name(no_reference, capsys):
    rc, out, err = _fetch(capsys, "spheric_test10_lateral_water_1x")
    assert rc == 2 and "not pinned yet" in err and err.count("\n") == 1


def test_an_unwritable_target_is_one_line_and_exit_2(tmp_path, no_reference, monkeypatch,
                                                      capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv("SPHBC_REFERENCE_DIR", str(blocker / "sub"))
    rc, out, err = _fetch(capsys, "buchner2002_P1")
    assert rc == 2 and err.count("\n") == 1 and "cannot write there" in err
    assert str(blocker / "sub") in err


def test_a_server_that_does_not_answer_is_one_line_and_exit_1(no_reference, monkeypatch,
                                                               capsys):
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setenv("SPHBC_REFERENCE_MIRROR", f"http://127.0.0.1:{port}")
    rc, out, err = _fetch(capsys, "buchner2002_P1")
    url = sources.BY_NAME["buchner2002_P1.csv"].url(f"http://127.0.0.1:{port}")
    assert rc == 1 and err.count("\n") == 1 and f"could not download {url}" in err
    assert list(no_reference.iterdir()) == []


def test_a_server_that_accepts_and_stays_silent_times_out(no_reference):
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    held = []
    threading.Thread(target=lambda: held.append(listener.accept()), daemon=True).start()
    try:
        with pytest.raises(fetch.DownloadFailed, match="could not download http://127"):
            fetch.fetch(["buchner2002_P1"], base=f"http://127.0.0.1:"
                        f"{listener.getsockname()[1]}", timeout=0.5, retries=0,
                        say=lambda line: None)
    finally:
        listener.close()
    assert list(no_reference.iterdir()) == []


# ------------------------------------------------------------------ the lookup order

def test_lookup_order(tmp_path, no_reference, monkeypatch):
    """The package's own series first, then SPHBC_REFERENCE_DIR, the fetch cache, and
    last the checkout's ../shared/reference (off with SPHBC_REFERENCE_NO_CHECKOUT)."""
    name = "buchner2002_P1.csv"
    assert reference.reference_path(name) is None
    cache = reference.cache_dir()
    assert str(cache).startswith(str(tmp_path / "cache-home"))
    cache.mkdir(parents=True)
    (cache / name).write_text("t_nd,p_nd\n1,2\n")
    assert reference.reference_path(name) == cache / name
    (no_reference / name).write_text("t_nd,p_nd\n1,2\n")
    assert reference.reference_path(name) == no_reference / name
    own = "trixiparticles_WCSPH_H40_S4.csv"
    (no_reference / own).write_text("t_nd,p_nd\n1,2\n")
    assert reference.reference_path(own) == reference.PACKAGE_DIR / own
    assert reference.fetch_dir() == no_reference
    monkeypatch.delenv("SPHBC_REFERENCE_DIR")
    assert reference.fetch_dir() == cache
    if SHARED.is_dir():
        (cache / name).unlink()
        monkeypatch.setenv("SPHBC_REFERENCE_NO_CHECKOUT", "0")
        assert reference.reference_path(name) == SHARED / name


def test_absent_names_the_fetch_command(no_reference, caplog):
    import logging
    with caplog.at_level(logging.WARNING, logger="sphbc"):
        assert reference.reference_absent("buchner2002_P1.csv") == reference.ABSENT
    said, = [r.getMessage() for r in caplog.records]
    assert "`sphbc reference fetch buchner2002_P1.csv` downloads it" in said
    assert "SPHBC_REFERENCE_DIR" in said and "\n" not in said
    with pytest.raises(SystemExit, match="sphbc reference fetch marrone2011_deltaSPH_P1.csv"):
        reference.required_reference("marrone2011_deltaSPH_P1.csv")


def test_list_shows_source_licence_and_presence(no_reference, capsys):
    (no_reference / "buchner2002_P2.csv").write_text("t_nd,p_nd\n1,2\n")
    assert cli.main(["reference", "list"]) == 0
    out = capsys.readouterr().out
    for s in sources.SERIES:
        assert s.name in out and s.licence in out
    block = out.split("buchner2002_P2.csv  [")[1].split("\n")[0]
    assert block.startswith("present: " + str(no_reference))
    assert "buchner2002_P1.csv  [absent]" in out
    assert "spheric_test10_lateral_water_1x.csv  [absent (not pinned yet" in out


def test_the_pin_check_script(fetched_env, mirror, study_script, capsys, monkeypatch):
    """studies/check_reference_pins.py: a pin that holds, a changed source, an unpinned
    series (its sha256 printed), a source that cannot be read."""
    pins = study_script("check_reference_pins")
    assert pins.main(["buchner2002_P1", "ghia1982_cavity_v_horizontal_centreline.csv"]) == 0
    out = capsys.readouterr().out
    assert out.count("pin holds") == 2
    with altered(mirror, BUCHNER_P1_KEY, b"0.66239", b"0.66240"):
        assert pins.main(["buchner2002_P1"]) == 1
    assert "MISMATCH" in capsys.readouterr().out
    series = sources.BY_NAME["buchner2002_P2.csv"]
    monkeypatch.setitem(sources.BY_NAME, series.name, replace(series, sha256=None))
    monkeypatch.setattr(pins, "OUT", fetched_env.parent / "pins")
    assert pins.main(["buchner2002_P2"]) == 0
    assert f"not pinned; 47 rows, sha256 {series.sha256}" in capsys.readouterr().out
    assert pins.main(["spheric_test10_lateral_water_1x"]) == 1  # not on the mirror
    assert "FAILED: could not download" in capsys.readouterr().out


@needs_shared
def test_series_found_beside_the_checkout_are_not_downloaded(tmp_path, monkeypatch, capsys):
    """In a checkout with ../shared/reference beside it, `sphbc reference fetch` (README's
    first command) finds every pinned series there, verified, and downloads nothing (the
    sources' host here is a port nobody listens on)."""
    from sphbc import reference as ref
    monkeypatch.setenv("SPHBC_REFERENCE_DIR", str(tmp_path / "target"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("SPHBC_REFERENCE_NO_CHECKOUT", raising=False)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setenv("SPHBC_REFERENCE_MIRROR", f"http://127.0.0.1:{port}")
    if ref.checkout_dir() is None:
        pytest.skip("this package does not run from a checkout with ../shared beside it")
    rc, out, err = _fetch(capsys)
    assert rc == 0, err
    assert out.count("present, values verified -> " + str(ref.checkout_dir())) == len(PINNED)
    assert not any((tmp_path / "target").iterdir())
