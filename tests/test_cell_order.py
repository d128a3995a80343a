"""``numerics.cell_order``: the fluid permuted into its pair lists' cell order at each
rebuild computes the plain run's sums to round-off, writes the same run file (particles in
id order), does not depend on the thread count, and resumes bit for bit."""
import numba
import numpy as np
import pytest

from sphbc import api
from sphbc.core.cellorder import sort_if_due
from sphbc.core.neighbours import CellGrid

FIELDS = ("x", "y", "u", "v", "rho", "p")


def _run(case, scheme, resolution, t_end, cell_order, **settings):
    sim, rec = api.prepare(case, scheme, resolution,
                           settings=dict(settings, cell_order=cell_order))
    sim.run(t_end, t_end / 3)
    assert sim.status == "completed", sim.status
    return sim, rec.dataset(sim, {})


@pytest.mark.parametrize("case, scheme, resolution, t_end, settings", [
    ("dambreak", "dbc", 12, 0.15, {}),
    ("dambreak", "adami", 12, 0.15, {"integrator": "leapfrog"}),
    ("poiseuille", "adami", 20, 2.0, {"nu": 0.01, "alpha": 0.0, "c0_factor": 10.0}),
    ("cavity", "mdbc", 20, 1.0, {"Re": 1000.0, "shifting": 4.0, "integrator": "leapfrog"}),
])
def test_a_run_in_cell_order_is_the_plain_run_to_round_off(case, scheme, resolution, t_end,
                                                          settings):
    """Dam break (pc and leapfrog, whose rates are kept from step to step), a periodic
    channel and the shifted cavity (studies/cavity_speed.py's fast setting): every snapshot
    field within 1e-9 of its scale of the plain run's, the file's particles in id order,
    while the run's own fluid ended permuted."""
    plain_sim, plain = _run(case, scheme, resolution, t_end, False, **settings)
    sim, ds = _run(case, scheme, resolution, t_end, True, **settings)
    assert sim.step_count == plain_sim.step_count
    assert np.array_equal(ds["particle"].values, np.arange(sim.fluid.n))
    assert not np.all(np.diff(sim.fluid.id) > 0), "the fluid was never permuted"
    assert np.all(np.diff(plain_sim.fluid.id) > 0)
    for k in FIELDS:
        a, b = plain[k].values, ds[k].values
        scale = max(np.abs(a).max(), 1e-300)
        assert np.abs(a - b).max() <= 1e-9 * scale, (k, np.abs(a - b).max() / scale)
    assert np.array_equal(plain["probe_p"].values.shape, ds["probe_p"].values.shape)
    assert np.allclose(plain["probe_p"].values, ds["probe_p"].values, rtol=1e-9, atol=1e-6)


def test_the_sort_puts_the_fluid_in_cell_order_and_moves_every_field():
    """sort_if_due on lists that are due: the fluid's cells non-decreasing in memory, each
    cell's particles in their order before (stable), every field and the leapfrog rates
    moved with the particles; on kept lists it does nothing."""
    sim, _ = api.prepare("dambreak", "dbc", 12, settings={"cell_order": True})
    f = sim.fluid
    rng = np.random.default_rng(3)
    f.permute(rng.permutation(f.n))
    f.u = rng.normal(size=f.n)
    before = {k: getattr(f, k).copy() for k in FIELDS + ("id",)}
    sim._rates = tuple(rng.normal(size=f.n) for _ in range(3))
    rates = [a.copy() for a in sim._rates]
    perm = sort_if_due(sim)
    assert perm is not None
    for k, a in before.items():
        assert np.array_equal(getattr(f, k), a[perm]), k
    for a, b in zip(sim._rates, rates):
        assert np.array_equal(a, b[perm])
    g = CellGrid(f.x, f.y, sim.pairs.radius)
    cells = ((f.y - g.y0) // g.radius).astype(int) * g.ncx + ((f.x - g.x0) // g.radius).astype(int)
    assert np.all(np.diff(cells) >= 0)
    same = np.diff(cells) == 0
    assert np.all(np.diff(perm)[same] > 0), "not stable within a cell"
    sim.pairs.update(f.x, f.y, sim.virtual.x, sim.virtual.y)
    assert np.array_equal(sim.pairs.order, np.arange(f.n)), "the lists' order is not memory's"
    assert sort_if_due(sim) is None


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two numba threads")
def test_cell_order_runs_do_not_depend_on_the_thread_count():
    before = numba.get_num_threads()
    out = []
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            sim, _ = _run("dambreak", "liu-shao", 12, 0.1, True)
            out.append([getattr(sim.fluid, k).copy() for k in FIELDS + ("id",)])
    finally:
        numba.set_num_threads(before)
    for a, b in zip(*out):
        assert np.array_equal(a, b)


def test_a_resumed_cell_order_run_is_bit_for_bit(tmp_path):
    """Interrupted mid-run, then resumed: the streamed file equals the uninterrupted run's."""
    from conftest import interrupted_and_resumed
    from test_stream import assert_same_run
    config = {"case": "dambreak", "scheme": "dbc", "resolution": 8, "t_end": 0.08,
              "dt_out": 0.01, "settings": {"cell_order": True}}
    assert_same_run(*interrupted_and_resumed(tmp_path, config, at=0.0305))
