"""Shepard and first-order MLS interpolation from particles."""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphbc.interpolation import METHODS, MLS, SHEPARD, interpolate
from sphbc.kernels import CUBIC, SUPPORT, WENDLAND
from sphbc.neighbours import CellGrid
from sphbc.particles import ParticleSet

DX = 0.02
NX, NY = 12, 10
RHO0 = 1000.0


def source(jitter=0.0, seed=0, density_noise=0.0):
    """A (jittered) lattice of NX x NY particles of spacing DX, lower-left corner at 0."""
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid((np.arange(NX) + 0.5) * DX, (np.arange(NY) + 0.5) * DX)
    x = gx.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    y = gy.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    z = np.zeros_like(x)
    rho = RHO0 * (1 + density_noise * rng.uniform(-1, 1, x.size))
    m = RHO0 * DX * DX * (1 + density_noise * rng.uniform(-1, 1, x.size))
    return ParticleSet(x, y, z, z.copy(), rho, z.copy(), m)


def query_points(seed):
    """Interior points and points near (within 0.7 dx inside of) the fluid's edges."""
    rng = np.random.default_rng(seed + 1)
    L, Hh = NX * DX, NY * DX
    inner = np.c_[rng.uniform(0.3 * L, 0.7 * L, 20), rng.uniform(0.3 * Hh, 0.7 * Hh, 20)]
    edge = []
    for k in range(20):
        d = rng.uniform(0.2, 0.7) * DX
        t = rng.uniform(0.1, 0.9)
        edge += [(d, t * Hh), (L - d, t * Hh), (t * L, d), (t * L, Hh - d)]
    edge = np.array(edge)
    return inner, edge


def run(src, q, fields, h, kernel_id, method, **kw):
    nb = CellGrid(src.x, src.y, SUPPORT * h).query(q[:, 0], q[:, 1])
    return interpolate(q[:, 0], q[:, 1], nb, src, fields, h, kernel_id, method, **kw)


kernels = st.sampled_from([WENDLAND, CUBIC])
coef = st.floats(min_value=-1e3, max_value=1e3)


def test_method_table():
    assert METHODS == {"shepard": SHEPARD, "mls": MLS}


@given(value=coef, jitter=st.floats(0.0, 0.4), seed=st.integers(0, 1000), kernel_id=kernels,
       h_over_dx=st.floats(1.0, 2.0), method=st.sampled_from([SHEPARD, MLS]))
def test_constant_reproduced(value, jitter, seed, kernel_id, h_over_dx, method):
    """Both methods reproduce a constant at any point with neighbours (edges included)."""
    src = source(jitter, seed, density_noise=0.05)
    inner, edge = query_points(seed)
    q = np.vstack([inner, edge])
    vals, wsum, _ = run(src, q, [np.full(src.n, value)], h_over_dx * DX, kernel_id, method)
    assert np.all(wsum > 0)
    np.testing.assert_allclose(vals[0], value, rtol=1e-12, atol=1e-12)


@given(a=coef, b=coef, c=coef, jitter=st.floats(0.0, 0.4), seed=st.integers(0, 1000),
       kernel_id=kernels, h_over_dx=st.floats(1.2, 2.0))
def test_mls_reproduces_linear_field(a, b, c, jitter, seed, kernel_id, h_over_dx):
    """MLS gives a + b x + c y exactly (1e-9) at interior and near-edge points.

    The noise-gain guard is switched off (max_gain = inf): this checks MLS itself;
    the guard has its own test below."""
    src = source(jitter, seed, density_noise=0.05)
    inner, edge = query_points(seed)
    q = np.vstack([inner, edge])
    f = a + b * src.x + c * src.y
    vals, _, used = run(src, q, [f, 2.0 * f], h_over_dx * DX, kernel_id, MLS, max_gain=np.inf)
    assert used.all(), "MLS must not fall back to Shepard inside the fluid"
    exact = a + b * q[:, 0] + c * q[:, 1]
    scale = abs(a) + (abs(b) + abs(c)) * NX * DX + 1e-300
    assert np.abs(vals[0] - exact).max() < 1e-9 * scale
    assert np.abs(vals[1] - 2.0 * exact).max() < 2e-9 * scale


def test_shepard_does_not_reproduce_gradient_at_an_edge():
    """Contrast: Shepard is biased by a one-sided support (so the MLS test above has teeth)."""
    src = source()
    h = 1.3 * DX
    q = np.array([[0.3 * DX, 0.5 * NY * DX]])
    vals_s, _, used_s = run(src, q, [src.x], h, WENDLAND, SHEPARD)
    vals_m, _, used_m = run(src, q, [src.x], h, WENDLAND, MLS)
    assert not used_s[0] and used_m[0]
    assert abs(vals_m[0, 0] - q[0, 0]) < 1e-12
    assert abs(vals_s[0, 0] - q[0, 0]) > 0.1 * DX


@pytest.mark.parametrize("kernel_id", [WENDLAND, CUBIC])
def test_mls_falls_back_to_shepard_with_one_neighbour(kernel_id):
    """One neighbour: the moment matrix is singular, MLS uses Shepard (the neighbour's value)."""
    h = 1.3 * DX
    src = ParticleSet([0.0], [0.0], [0.0], [0.0], [RHO0], [0.0], [RHO0 * DX * DX])
    q = np.array([[0.3 * DX, -0.2 * DX], [0.0, 0.0]])
    vals, wsum, used = run(src, q, [np.array([42.0])], h, kernel_id, MLS)
    assert not used.any()
    assert np.all(wsum > 0)
    np.testing.assert_allclose(vals[0], 42.0, rtol=1e-14)


def test_collinear_neighbours_fall_back_to_shepard():
    """Neighbours on one line (rank-2 moment matrix): fallback, constant still exact."""
    h = 1.3 * DX
    x = np.arange(5) * DX
    z = np.zeros(5)
    src = ParticleSet(x, z, z, z, np.full(5, RHO0), z, np.full(5, RHO0 * DX * DX))
    q = np.array([[2.1 * DX, 0.5 * DX]])
    vals, _, used = run(src, q, [np.full(5, 3.0), x], h, WENDLAND, MLS)
    assert not used[0]
    assert vals[0, 0] == pytest.approx(3.0, rel=1e-14)


def test_point_without_neighbours_gets_zero():
    """A point outside every support gets value 0 and kernel sum 0."""
    src = source()
    h = 1.3 * DX
    q = np.array([[10.0, 10.0], [0.5 * NX * DX, 0.5 * NY * DX]])
    vals, wsum, used = run(src, q, [np.full(src.n, 5.0)], h, WENDLAND, MLS)
    assert vals[0, 0] == 0.0 and wsum[0] == 0.0 and not used[0]
    assert vals[0, 1] == pytest.approx(5.0) and wsum[1] > 0


@pytest.mark.parametrize("method", [SHEPARD, MLS])
def test_add_self_equals_including_self_in_the_list(method):
    """add_self with exclude_self lists == the plain lists that contain i itself."""
    src = source(jitter=0.3, seed=3, density_noise=0.05)
    h = 1.3 * DX
    grid = CellGrid(src.x, src.y, SUPPORT * h)
    f = np.sin(src.x / DX) + src.y
    a = interpolate(src.x, src.y, grid.query(src.x, src.y, exclude_self=True), src, [f], h,
                    WENDLAND, method, add_self=True)
    b = interpolate(src.x, src.y, grid.query(src.x, src.y), src, [f], h, WENDLAND, method)
    np.testing.assert_allclose(a[0], b[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(a[1], b[1], rtol=1e-12)
    assert (a[2] == b[2]).all()


def test_shepard_density_of_uniform_lattice():
    """Shepard density re-initialisation (sum m W / sum V W, self included) of a uniform
    lattice returns rho0 everywhere, edges included."""
    src = source()
    h = 1.3 * DX
    grid = CellGrid(src.x, src.y, SUPPORT * h)
    vals, _, _ = interpolate(src.x, src.y, grid.query(src.x, src.y, exclude_self=True), src,
                             [src.rho], h, WENDLAND, SHEPARD, add_self=True)
    np.testing.assert_allclose(vals[0], RHO0, rtol=1e-12)


def test_mls_gain_guard_falls_back_outside_the_cloud():
    """Outside its neighbour cloud MLS extrapolates with a noise gain sum|w| > 1: with
    max_gain just above 1 it falls back to Shepard (which still reproduces a constant);
    without the guard MLS is used there; inside a regular lattice the default keeps MLS."""
    src = source(0.0, 0, density_noise=0.0)
    h = 1.3 * DX
    inside = np.array([[src.x.mean(), src.y.mean()]])
    _, _, used_in = run(src, inside, [3.0 + 2.0 * src.x], h, WENDLAND, MLS)
    assert used_in.all()
    q = np.array([[src.x.min() - 0.5 * h, src.y.mean()]])
    const = [np.full(src.n, 5.0)]
    vals_g, _, used_g = run(src, q, const, h, WENDLAND, MLS, max_gain=1.0 + 1e-9)
    _, _, used_f = run(src, q, const, h, WENDLAND, MLS, max_gain=np.inf)
    assert used_f.all() and not used_g.any()
    np.testing.assert_allclose(vals_g[0], 5.0, rtol=1e-12)


def _plain_interpolate(qx, qy, nb, src, fields, h, kernel_id, method, add_self, min_det,
                       max_gain):
    """The sums of :func:`interpolate` in plain Python, each pass computing its kernel
    values afresh (the jitted version keeps the first pass's): same operations, same
    order, so the same bits."""
    from sphbc.kernels import kernel_w
    w_of = kernel_w.py_func
    vol = src.m / src.rho
    out = np.zeros((len(fields), qx.size))
    wsum = np.zeros(qx.size)
    used = np.zeros(qx.size, bool)
    for a in range(qx.size):
        js = list(nb.index[nb.start[a]:nb.start[a + 1]]) + ([a] if add_self else [])

        def w_r(j):
            rx, ry = qx[a] - src.x[j], qy[a] - src.y[j]
            return w_of(np.sqrt(rx * rx + ry * ry), h, kernel_id) * vol[j], rx, ry
        a00 = a01 = a02 = a11 = a12 = a22 = 0.0
        for j in js:
            w, rx, ry = w_r(j)
            a00 += w
            a01 += w * rx / h
            a02 += w * ry / h
            a11 += w * rx * rx / (h * h)
            a12 += w * rx * ry / (h * h)
            a22 += w * ry * ry / (h * h)
        wsum[a] = a00
        if a00 <= 0.0:
            continue
        b0, b1, b2 = 1.0 / a00, 0.0, 0.0
        if method == MLS:
            c00, c01, c02 = a11 * a22 - a12 * a12, a02 * a12 - a01 * a22, a01 * a12 - a02 * a11
            det = a00 * c00 + a01 * c01 + a02 * c02
            if det / (a00 * a00 * a00) > min_det:
                b0, b1, b2 = c00 / det, c01 / det, c02 / det
                used[a] = True
        gain = 0.0
        for j in js:
            w, rx, ry = w_r(j)
            wm = w * (b0 + b1 * rx / h + b2 * ry / h)
            gain += abs(wm)
            for f in range(len(fields)):
                out[f, a] += fields[f][j] * wm
        if used[a] and gain > max_gain * (1.0 + 1e-9):
            used[a] = False
            out[:, a] = 0.0
            for j in js:
                w = w_r(j)[0] * (1.0 / a00)
                for f in range(len(fields)):
                    out[f, a] += fields[f][j] * w
    return out, wsum, used


@pytest.mark.parametrize("method", [SHEPARD, MLS])
@pytest.mark.parametrize("add_self", [False, True])
def test_kept_kernel_values_give_the_plain_sums_bit_for_bit(method, add_self):
    """The jitted interpolation (kernel values kept between its passes) gives the plain
    sums to the bit, at interior and edge points, where MLS holds, falls back at the
    determinant guard and at the gain guard (max_gain 1.2 here, so both fallbacks occur)."""
    src = source(jitter=0.3, seed=5, density_noise=0.05)
    h = 1.3 * DX
    grid = CellGrid(src.x, src.y, SUPPORT * h)
    if add_self:
        qx, qy = src.x, src.y
    else:
        inner, edge = query_points(5)
        q = np.vstack([inner, edge, [[-0.9 * h, 0.5 * DX], [-1.9 * h, 0.5 * DX]]])
        qx, qy = q[:, 0].copy(), q[:, 1].copy()
    nb = grid.query(qx, qy, exclude_self=add_self)
    fields = [np.sin(src.x / DX) + src.y, src.rho]
    got = interpolate(qx, qy, nb, src, fields, h, WENDLAND, method, add_self=add_self,
                      max_gain=1.2)
    want = _plain_interpolate(qx, qy, nb, src, fields, h, WENDLAND, method, add_self, 1e-4, 1.2)
    for g, w in zip(got, want):
        assert np.array_equal(g, w)
    if method == MLS:
        assert 0 < got[2].sum() < got[2].size  # both branches taken
