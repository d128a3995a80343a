"""Cell-linked-list neighbour search against brute force."""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sphbc.neighbours import AFTER, ALL, CellGrid, find_neighbours, scan_cells


def brute_force(qx, qy, sx, sy, radius, exclude_self=False):
    """Per query point, the sorted source indices strictly closer than radius."""
    qx, qy, sx, sy = (np.asarray(a, float) for a in (qx, qy, sx, sy))
    dx = qx[:, None] - sx[None, :]
    dy = qy[:, None] - sy[None, :]
    inside = dx * dx + dy * dy < radius * radius
    if exclude_self:
        k = min(len(qx), len(sx))
        inside[np.arange(k), np.arange(k)] = False
    return [np.nonzero(row)[0].tolist() for row in inside]


def as_lists(nb, n_query):
    """CSR -> per query point sorted index lists; checks the CSR layout on the way."""
    assert nb.start.dtype == np.int64 and nb.index.dtype == np.int64
    assert nb.start.shape == (n_query + 1,)
    assert nb.start[0] == 0 and nb.start[-1] == nb.index.size
    assert (np.diff(nb.start) >= 0).all()
    out = []
    for i in range(n_query):
        row = nb.of(i).tolist()
        assert len(row) == len(set(row)), "a neighbour listed twice"
        out.append(sorted(row))
    return out


@st.composite
def point_sets(draw, min_size=0, max_size=60):
    """Points in [-scale, scale]^2 (+ offset) with exact duplicates and tight clusters."""
    scale = draw(st.sampled_from([1e-3, 1.0, 37.0]))
    offset = draw(st.sampled_from([0.0, 0.0, 5.0, -1234.5])) * scale
    coord = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
    base = draw(st.lists(st.tuples(coord, coord), min_size=min_size, max_size=max_size))
    pts = list(base)
    if base:
        # exact duplicates of some points
        for k in draw(st.lists(st.integers(0, len(base) - 1), max_size=10)):
            pts.append(base[k])
        # a tight cluster around one point
        cx, cy = base[draw(st.integers(0, len(base) - 1))]
        tiny = st.floats(min_value=-1e-6, max_value=1e-6)
        for _ in range(draw(st.integers(0, 10))):
            pts.append((cx + draw(tiny), cy + draw(tiny)))
    order = draw(st.permutations(range(len(pts))))
    pts = [pts[k] for k in order]
    x = np.array([p[0] for p in pts], float) * scale + offset
    y = np.array([p[1] for p in pts], float) * scale + offset
    return x, y, scale


radii = st.floats(min_value=0.02, max_value=1.5)


@given(data=point_sets(), rfac=radii, exclude_self=st.booleans())
def test_self_query_matches_brute_force(data, rfac, exclude_self):
    """Query set = source set: same neighbours as brute force, with and without self."""
    x, y, scale = data
    radius = rfac * scale
    nb = find_neighbours(x, y, x, y, radius, exclude_self=exclude_self)
    assert as_lists(nb, len(x)) == brute_force(x, y, x, y, radius, exclude_self)


@given(src=point_sets(), rfac=radii, exclude_self=st.booleans(), data=st.data())
def test_other_query_set_matches_brute_force(src, rfac, exclude_self, data):
    """A query set different from the source (inside and outside its bounding box)."""
    sx, sy, scale = src
    radius = rfac * scale
    n_q = data.draw(st.integers(0, 30))
    coord = st.floats(min_value=-3.0, max_value=3.0)
    q = [data.draw(st.tuples(coord, coord)) for _ in range(n_q)]
    qx = np.array([p[0] for p in q], float) * scale
    qy = np.array([p[1] for p in q], float) * scale
    # some queries exactly on source points
    if len(sx):
        picks = data.draw(st.lists(st.integers(0, len(sx) - 1), max_size=5))
        qx = np.concatenate([qx, sx[picks]])
        qy = np.concatenate([qy, sy[picks]])
        qx[:n_q] += sx.mean()
        qy[:n_q] += sy.mean()
    nb = find_neighbours(qx, qy, sx, sy, radius, exclude_self=exclude_self)
    assert as_lists(nb, len(qx)) == brute_force(qx, qy, sx, sy, radius, exclude_self)


@given(data=point_sets(), rfac=radii)
def test_half_list_is_the_full_list_after_each_point(data, rfac):
    """The half list (AFTER, the fluid sums' each-pair-once list) holds, for the points in
    cell order, exactly the entries s > i of the full list, in the full list's order: its
    runs start at i + 1 instead of testing every candidate."""
    x, y, scale = data
    radius = rfac * scale
    grid = CellGrid(x, y, radius)
    qx, qy = np.ascontiguousarray(x[grid.order]), np.ascontiguousarray(y[grid.order])
    lists = {}
    for skip in (ALL, AFTER):
        start, index = scan_cells(qx, qy, qx, qy, grid.x0, grid.y0, grid.radius, grid.ncx,
                                  grid.ncy, grid.cell_start, grid.order, radius, skip, True)
        lists[skip] = [index[start[i]:start[i + 1]].tolist() for i in range(len(x))]
    assert lists[AFTER] == [[s for s in row if s > i] for i, row in enumerate(lists[ALL])]
    pairs = sum(len(row) for row in brute_force(x, y, x, y, radius, exclude_self=True))
    assert 2 * sum(len(row) for row in lists[AFTER]) == pairs


def test_radius_is_strict():
    """Points exactly one radius apart (unit lattice, radius 1) are not neighbours."""
    gx, gy = np.meshgrid(np.arange(5.0), np.arange(4.0))
    x, y = gx.ravel(), gy.ravel()
    nb = find_neighbours(x, y, x, y, 1.0, exclude_self=True)
    assert nb.index.size == 0
    nb = find_neighbours(x, y, x, y, 1.0 + 1e-9, exclude_self=True)
    # interior points have 4 lattice neighbours, edges 3, corners 2
    counts = np.diff(nb.start).reshape(4, 5)
    assert counts[1:-1, 1:-1].tolist() == [[4, 4, 4]] * 2
    assert counts[0, 0] == counts[-1, -1] == 2
    assert as_lists(nb, len(x)) == brute_force(x, y, x, y, 1.0 + 1e-9, True)


def test_empty_source_and_empty_query():
    """No source points: every query has no neighbours; no query points: empty CSR."""
    e = np.zeros(0)
    nb = find_neighbours(np.array([0.0, 1.0]), np.array([0.0, 2.0]), e, e, 0.5)
    assert nb.start.tolist() == [0, 0, 0] and nb.index.size == 0
    nb = CellGrid(np.array([0.0, 1.0]), np.array([0.0, 2.0]), 0.5).query(e, e)
    assert nb.start.tolist() == [0] and nb.index.size == 0


@pytest.mark.parametrize("offset", [0.0, 1.0, 1e3, -7.77e2])
def test_pairs_just_inside_radius(offset):
    """Pairs a hair closer than the radius (across cell boundaries) are found."""
    rng = np.random.default_rng(7)
    radius = 0.1
    n = 400
    sx = offset + rng.uniform(0, 2, n)
    sy = offset + rng.uniform(0, 2, n)
    ang = rng.uniform(0, 2 * np.pi, n)
    d = radius * (1 - 1e-9)
    qx, qy = sx + d * np.cos(ang), sy + d * np.sin(ang)
    nb = find_neighbours(qx, qy, sx, sy, radius)
    assert as_lists(nb, n) == brute_force(qx, qy, sx, sy, radius)
