"""The measurement functions of sphbc.metrics on synthetic data with known answers."""
import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given
from hypothesis import strategies as st

from conftest import needs_reference
from sphbc import metrics

G, H, RHO0, DX = 9.81, 0.6, 1000.0, 0.03


def synthetic(p_of, nx=20, ny=10, times=(0.0, 0.1)):
    """A still lattice offset dx/2 from the floor and left wall of a 1.2 m x 1.0 m tank."""
    gx, gy = np.meshgrid((np.arange(nx) + 0.5) * DX, (np.arange(ny) + 0.5) * DX)
    x, y = gx.ravel(), gy.ravel()
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny))
    p = p_of(x, y, ii.ravel(), jj.ravel())
    nt = len(times)
    ds = xr.Dataset(
        {"x": (("time", "particle"), np.tile(x, (nt, 1))),
         "y": (("time", "particle"), np.tile(y, (nt, 1))),
         "u": (("time", "particle"), np.zeros((nt, x.size))),
         "v": (("time", "particle"), np.zeros((nt, x.size))),
         "p": (("time", "particle"), np.tile(p, (nt, 1)))},
        coords={"time": np.array(times)})
    ds.attrs.update(g=G, H=H, rho0=RHO0, dx=DX, tank_length=1.2, tank_height=1.0)
    return ds


def test_hydrostatic_error_zero_for_exact_field_and_finds_eta():
    eta = 0.31
    ds = synthetic(lambda x, y, i, j: RHO0 * G * (eta - y))
    rms, fitted = metrics.hydrostatic_error(ds)
    assert rms < 1e-12 and fitted == pytest.approx(eta, abs=1e-12)


def test_hydrostatic_error_of_a_constant_offset_is_removed_by_eta():
    ds = synthetic(lambda x, y, i, j: RHO0 * G * (0.3 - y) + 100.0)
    rms, eta = metrics.hydrostatic_error(ds)
    assert rms < 1e-12 and eta == pytest.approx(0.3 + 100.0 / (RHO0 * G))


def test_roughness_zero_for_a_linear_field():
    ds = synthetic(lambda x, y, i, j: 5000.0 - 3000.0 * y + 700.0 * x)
    r, n = metrics.near_wall_roughness(ds, 0.0, 0.1)
    assert n > 0 and r < 1e-9


def test_roughness_scales_with_checkerboard_noise():
    """A checkerboard of amplitude e on a linear field: roughness is proportional to e."""
    def field(e):
        return lambda x, y, i, j: 5000.0 - RHO0 * G * y + e * (-1.0) ** (i + j)
    r1, n1 = metrics.near_wall_roughness(synthetic(field(50.0)), 0.0, 0.1)
    r2, n2 = metrics.near_wall_roughness(synthetic(field(100.0)), 0.0, 0.1)
    assert n1 == n2 > 0 and r1 > 50.0 / (RHO0 * G * H)
    assert r2 == pytest.approx(2.0 * r1, rel=1e-9)


def test_roughness_window_selects_snapshots():
    ds = synthetic(lambda x, y, i, j: np.zeros_like(x), times=(0.0, 0.1, 0.2))
    assert metrics.near_wall_roughness(ds, 0.15, 0.25)[1] * 3 == \
        metrics.near_wall_roughness(ds, 0.0, 0.2)[1]
    assert math.isnan(metrics.near_wall_roughness(ds, 0.5, 0.6)[0])


def test_impact_onset_window_max_and_rms():
    t = np.linspace(0.0, 10.0, 1001)
    p = np.where(t > 2.5, 0.5, 0.0)
    assert metrics.impact_onset(t, p) == pytest.approx(2.51)
    assert math.isnan(metrics.impact_onset(t, np.zeros_like(t)))
    peak, at = metrics.window_max(t, np.sin(t), 0.0, 3.0)
    assert peak == pytest.approx(1.0, abs=1e-4) and at == pytest.approx(math.pi / 2, abs=0.01)
    t_ref = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    assert metrics.rms_against(t, 0.1 * t + 0.2, t_ref, 0.1 * t_ref) == pytest.approx(0.2)


def test_crossing_time_interpolates_between_samples():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    x = np.array([1.0, 2.0, 4.0, 3.0])
    assert metrics.crossing_time(t, x, 3.0) == pytest.approx(1.5)
    assert metrics.crossing_time(t, x, 0.5) == 0.0
    assert math.isnan(metrics.crossing_time(t, x, 5.0))


def test_time_mean_weights_time_not_points():
    # a digitised step: many points at 0 over [0, 1), two points at 1 over [1, 3]
    t = np.concatenate([np.linspace(0.0, 0.999, 50), [1.0, 3.0]])
    p = np.concatenate([np.zeros(50), [1.0, 1.0]])
    assert metrics.time_mean(t, p, 0.0, 3.0) == pytest.approx(2.0 / 3.0, abs=2e-3)
    assert metrics.time_mean(t, 2.0 * t + 1.0, 1.0, 2.0) == pytest.approx(4.0, abs=2e-3)
    assert math.isnan(metrics.time_mean(t, p, 2.0, 4.0))  # not covered to t = 4


def test_outside_count_and_wall_distance():
    ds = synthetic(lambda x, y, i, j: np.zeros_like(x))
    assert metrics.outside_count(ds).tolist() == [0, 0]
    assert metrics.min_wall_distance(ds) == pytest.approx(0.5)
    ds["x"][1, 0] = -0.001
    assert metrics.outside_count(ds).tolist() == [0, 1]


SHARED = ("buchner2002_P1.csv", "buchner2002_P2.csv", "marrone2011_deltaSPH_P1.csv",
          "marrone2011_deltaSPH_P2.csv", "lobovsky2014_H300_sensor4.csv",
          "martin_moyce1952_surge_a1p125in.csv", "decourcy2024_SPH_P4.csv")


def test_other_repositories_series_are_not_in_the_package():
    """The series taken from other repositories are never committed (none of them is in
    sphbc/reference): they are fetched (``sphbc reference fetch``) or read from
    ../shared/reference beside a checkout."""
    for name in SHARED:
        assert not (metrics.REFERENCE_DIR / name).exists(), name
    assert metrics.reference_path("no_such_series.csv") is None


@pytest.mark.parametrize("name", sorted(p.name for p in metrics.REFERENCE_DIR.glob("*.csv"))
                         + list(SHARED))
def test_reference_files_keep_their_provenance_and_parse(name):
    """Every reference curve starts with '#' lines naming its source, and reads as numbers."""
    path = needs_reference(name)
    header = [ln for ln in path.read_text().splitlines() if ln.startswith("#")]
    assert header and path.read_text().startswith("#"), f"{path.name}: no provenance header"
    assert any("source" in ln.lower() for ln in header), f"{path.name}: header names no source"
    data = metrics.read_reference(path)
    n = {len(col) for col in data.values()}
    assert len(n) == 1 and n.pop() >= 5, f"{path.name}: ragged or fewer than 5 rows"
    assert all(np.isfinite(col).all() for col in data.values()), f"{path.name}: non-numbers"


@given(seed=st.integers(0, 2 ** 31), n=st.integers(1, 40), collinear=st.booleans())
def test_plane_fit_equals_the_lstsq_of_the_plain_version(seed, n, collinear):
    """The jitted near-wall plane fit (normal equations, pivoting) gives the residual of
    numpy's lstsq fit particle by particle; collinear neighbours (a singular system) go to
    the lstsq fallback and fewer than three neighbours give NaN."""
    from sphbc.metrics import _plane_residual_lstsq, _plane_residuals
    from sphbc.neighbours import find_neighbours
    rng = np.random.default_rng(seed)
    dx = 0.01
    x = rng.uniform(0, 6 * dx, n)
    y = np.full(n, 0.5 * dx) if collinear else rng.uniform(0, 6 * dx, n)
    p = rng.normal(1e3, 1e2, n) + 5e3 * x
    near = np.arange(n)
    nb = find_neighbours(x, y, x, y, 2.0 * dx)
    flag = np.zeros(n, np.bool_)
    got = _plane_residuals(x, y, p, near, nb.start, nb.index, dx, np.empty(n), flag)
    for q in range(n):
        j = nb.of(q)
        j = j[j != q]
        if j.size < 3:
            assert np.isnan(got[q]) and not flag[q]
            continue
        want = _plane_residual_lstsq(x, y, p, q, j, dx)
        if flag[q]:
            assert np.isnan(got[q])
        else:
            assert got[q] == pytest.approx(want, rel=1e-9, abs=1e-9 * np.abs(p).max())
    if collinear:
        assert all(flag[q] for q in range(n) if (nb.of(q) != q).sum() >= 3)
