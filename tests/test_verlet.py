"""Verlet pair lists (sphbc.verlet) and the listed, pair-once sums (fluid_rates_listed):
the same rates as the formulas summed over every pair while a kept list is valid, the
lists kept and rebuilt when they should be, and runs that do not depend on the threads."""
import numba
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_physics import C0, DX, G, RHO0, all_pairs_rates, kernels, random_fluid, random_virtual

from sphbc import solver as solver_module
from sphbc.api import prepare
from sphbc.kernels import SUPPORT, WENDLAND
from sphbc.neighbours import CellGrid
from sphbc.physics import fluid_rates_listed
from sphbc.verlet import PairLists


def listed(pl, fl, vs, h, kernel_id, alpha, alpha_virtual, nu, delta, dh, wall_pushes_only,
           central=False):
    x, y, u, v, rho, p, m = fl
    vx, vy, vu, vv, vuc, vvc, vrho, vp, vm = vs
    pl.update(x, y, vx, vy)
    n = x.size
    drho, ax, ay = np.empty(n), np.empty(n), np.empty(n)
    fluid_rates_listed(x, y, u, v, rho, p, m, pl.order, pl.start, pl.index, pl.tstart,
                       pl.tentry, vx, vy, vu, vv, vuc, vvc, vrho, vp, vm, pl.vorder, pl.vstart,
                       pl.vindex, h, kernel_id, C0, RHO0, G, alpha, alpha_virtual, nu, delta,
                       dh, wall_pushes_only, drho, ax, ay, pl.work(vx.size), -1.0, central)
    return drho, ax, ay


def unit_steps(rng, n, length):
    """n displacements of length at most ``length``, random directions."""
    ang = rng.uniform(0, 2 * np.pi, n)
    r = length * rng.uniform(0, 1, n)
    return r * np.cos(ang), r * np.sin(ang)


@given(fluid=random_fluid(), kernel_id=kernels, alpha=st.floats(0.0, 2.0),
       nu=st.sampled_from([0.0, 1e-3]), delta=st.sampled_from([0.0, 0.1]), dh=st.booleans(),
       wall_pushes_only=st.booleans(), n_virtual=st.integers(0, 40),
       skin_h=st.floats(0.05, 1.0), share=st.floats(0.0, 1.0), seed=st.integers(0, 2 ** 31),
       central=st.booleans())
def test_kept_lists_give_the_all_pairs_sums(fluid, kernel_id, alpha, nu, delta, dh,
                                            wall_pushes_only, n_virtual, skin_h, share, seed,
                                            central):
    """Lists built, then every fluid particle moved by up to half the skin and every virtual
    one by up to what is left of it: the lists are kept (no rebuild) and the sums equal the
    formulas over every pair at the new positions, to round-off."""
    x, y, u, v, rho, p, m, h = fluid
    rng = np.random.default_rng(seed)
    vx, vy, vu, vv, vuc, vvc, vrho, vp, vm = random_virtual(rng, x, y, h, n_virtual)
    skin = skin_h * h
    pl = PairLists(SUPPORT * h, skin)
    pl.update(x, y, vx, vy)
    assert (pl.rebuilds, pl.virtual_rebuilds) == (1, 1)
    d_f = 0.5 * skin * share * (1 - 1e-9)
    ddx, ddy = unit_steps(rng, x.size, d_f)
    x2, y2 = x + ddx, y + ddy
    d_v = (skin - 2 * d_f) * (1 - 1e-9)  # d_f + d_v <= skin with d_f <= skin / 2
    vdx, vdy = unit_steps(rng, n_virtual, d_v)
    vx2, vy2 = vx + vdx, vy + vdy
    fl = (x2, y2, u, v, rho, p, m)
    vs = (vx2, vy2, vu, vv, vuc, vvc, vrho, vp, vm)
    got = listed(pl, fl, vs, h, kernel_id, alpha, alpha, nu, delta, dh, wall_pushes_only,
                 central)
    assert (pl.rebuilds, pl.virtual_rebuilds) == (1, 1), "a valid list was rebuilt"
    hydro = RHO0 * G / C0 ** 2 if dh else 0.0
    want = all_pairs_rates(fl, vs, h, kernel_id, alpha, alpha, nu, delta, hydro,
                           wall_pushes_only, central)
    for g_, w in zip(got, want):
        np.testing.assert_allclose(g_, w, rtol=0, atol=1e-10 * (np.abs(w).max() + 1e-300))


@given(a=random_fluid(), b=random_fluid(), nva=st.integers(0, 40), nvb=st.integers(0, 40),
       seed=st.integers(0, 2 ** 31))
def test_kept_buffers_give_the_sums_of_fresh_ones(a, b, nva, nvb, seed):
    """One PairLists evaluates two unrelated states in turn (other particle and pair counts,
    other virtual sets): the second evaluation, on buffers kept from the first, gives the
    same bits as a PairLists made for it alone.  The lists are forgotten in between
    (``reset`` keeps the buffers): two states of one count lying within half the skin of
    each other would otherwise keep the first state's lists, whose order of additions is
    another (a valid reuse, tests above)."""
    rng = np.random.default_rng(seed)
    h = b[-1]
    kept = PairLists(SUPPORT * h, 0.3 * h)
    args = (h, WENDLAND, 0.1, 0.1, 1e-3, 0.1, True, True)
    for fl, nv in ((a, nva), (b, nvb)):
        vs = random_virtual(rng, fl[0], fl[1], h, nv)
        kept.reset()
        got = listed(kept, fl[:7], vs, *args)
    want = listed(PairLists(SUPPORT * h, 0.3 * h), b[:7], vs, *args)
    for g_, w in zip(got, want):
        assert np.array_equal(g_, w)


def test_lists_rebuilt_past_half_the_skin():
    """One fluid particle moved by just over half the skin rebuilds both lists; a virtual
    particle moved past the skin less the fluid's move rebuilds the virtual list only."""
    x, y = np.meshgrid(np.arange(6) * DX, np.arange(6) * DX)
    x, y = x.ravel(), y.ravel()
    vx, vy = np.arange(6) * DX, np.full(6, -DX)
    pl = PairLists(2.6 * DX, 0.4 * DX)
    pl.update(x, y, vx, vy)
    x2 = x.copy()
    x2[7] += 0.2 * DX * (1 + 1e-6)
    pl.update(x2, y, vx, vy)
    assert (pl.rebuilds, pl.virtual_rebuilds) == (2, 2)
    x3 = x2.copy()
    x3[7] += 0.1 * DX
    vx3 = vx.copy()
    vx3[2] += 0.31 * DX
    pl.update(x3, y, vx3, vy)
    assert (pl.rebuilds, pl.virtual_rebuilds) == (2, 3)
    pl.update(x3, y, vx3, np.append(vy, 0.0)[:6])  # same count, no move: kept
    assert (pl.rebuilds, pl.virtual_rebuilds) == (2, 3)
    pl.update(x3, y, np.append(vx3, 0.0), np.append(vy, 0.0))  # a new virtual particle
    assert (pl.rebuilds, pl.virtual_rebuilds) == (2, 4)


@pytest.mark.parametrize("integrator", ["pc", "leapfrog"])
@pytest.mark.parametrize("scheme", ["liu-shao", "mirror"])
def test_every_stage_of_a_run_sums_like_a_fresh_search(monkeypatch, scheme, integrator):
    """In a dam break in motion, at every rate evaluation of both stages, the listed sums
    (lists mostly kept) equal the plain cell-grid sums of a fresh search to round-off."""
    from fresh_search import checked_rates
    calls = []
    monkeypatch.setattr(solver_module, "fluid_rates_listed", checked_rates(calls))
    sim, _ = prepare("dambreak", scheme, 10, settings={"integrator": integrator})
    sim.run(0.15, 0.15)
    assert sim.status == "completed"
    assert len(calls) == sim.evaluations
    assert sim.pairs.rebuilds < sim.evaluations / 3, "the lists were not kept"
    assert sim.pairs.rebuilds > 1, "the lists were never rebuilt in motion"


def _final_state(threads, integrator):
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        sim, _ = prepare("dambreak", "liu-shao", 12, settings={"integrator": integrator})
        sim.run(0.1, 0.1)
    finally:
        numba.set_num_threads(before)
    f = sim.fluid
    return sim.step_count, [a.copy() for a in (f.x, f.y, f.u, f.v, f.rho, f.p)]


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two numba threads")
@pytest.mark.parametrize("integrator", ["pc", "leapfrog"])
def test_one_and_two_threads_give_identical_runs(integrator):
    steps1, one = _final_state(1, integrator)
    steps2, two = _final_state(2, integrator)
    assert steps1 == steps2
    for a, b in zip(one, two):
        assert np.array_equal(a, b), "the sums depend on the thread count"


def _as_sets(nb):
    return [sorted(nb.of(i).tolist()) for i in range(nb.start.size - 1)]


@given(n_src=st.integers(0, 60), n_q=st.integers(0, 30), exclude_self=st.booleans(),
       skin=st.floats(0.01, 0.5), share=st.floats(0.0, 1.0), seed=st.integers(0, 2 ** 31))
def test_kept_query_finds_what_a_fresh_search_finds(n_src, n_q, exclude_self, skin, share,
                                                    seed):
    """Sources and queries moved by displacements that add up to at most the skin: the kept
    candidates answer (no new search) with exactly the neighbours of a fresh CellGrid
    search; moved further, the query searches again and still agrees."""
    from sphbc.verlet import KeptQuery
    rng = np.random.default_rng(seed)
    radius = 1.0
    sx, sy = rng.uniform(0, 4, n_src), rng.uniform(0, 4, n_src)
    if exclude_self:
        qx, qy = sx.copy(), sy.copy()
    else:
        qx, qy = rng.uniform(-1, 5, n_q), rng.uniform(-1, 5, n_q)
    kq = KeptQuery(radius, skin)
    assert _as_sets(kq.query(sx, sy, qx, qy, exclude_self)) == _as_sets(
        CellGrid(sx, sy, radius).query(qx, qy, exclude_self))
    ds = share * skin * (1 - 1e-9)
    dsx, dsy = unit_steps(rng, sx.size, 0.5 * ds)
    dqx, dqy = unit_steps(rng, qx.size, 0.5 * ds)
    sx2, sy2 = sx + dsx, sy + dsy
    qx2, qy2 = (sx2, sy2) if exclude_self else (qx + dqx, qy + dqy)
    got = kq.query(sx2, sy2, qx2, qy2, exclude_self)
    assert kq.searches == 1, "a valid candidate list was searched again"
    for i in range(qx2.size):  # the candidates closer than radius, in the candidates' order
        cand = kq.cand.index[kq.cand.start[i]:kq.cand.start[i + 1]]
        near = [j for j in cand if (qx2[i] - sx2[j]) * (qx2[i] - sx2[j])
                + (qy2[i] - sy2[j]) * (qy2[i] - sy2[j]) < radius * radius]
        assert list(got.index[got.start[i]:got.start[i + 1]]) == near
    assert _as_sets(got) == _as_sets(CellGrid(sx2, sy2, radius).query(qx2, qy2, exclude_self))
    if n_src:
        sx3 = sx2.copy()
        sx3[0] = sx[0] + 1.01 * skin  # more than the skin from where the candidates were made
        got = kq.query(sx3, sy2, qx2, qy2, exclude_self)
        assert kq.searches == 2
        assert _as_sets(got) == _as_sets(CellGrid(sx3, sy2, radius).query(qx2, qy2,
                                                                            exclude_self))
