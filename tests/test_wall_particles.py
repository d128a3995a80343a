"""The wall-particle lattice shared by adami, dbc, mdbc and marrone (sphbc.wall_particles)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphbc import api
from sphbc.geometry import distance_to_walls, inside_polygon, rectangle, tank
from sphbc.kernels import WENDLAND, kernel_dw
from sphbc.wall_particles import CORNER, FACE, wall_lattice

DX = 0.06
H = 1.3 * DX


def test_tank_lattice_continues_the_fluid_lattice():
    """In a tank whose floor is a multiple of dx every wall particle sits on the fluid's
    lattice continued into the wall ((i + 1/2) dx, (j + 1/2) dx), once, behind a wall, within
    the support, with unit volume dx^2; three rows at h = 1.3 dx (depths 0.5, 1.5, 2.5 dx)."""
    lat = wall_lattice([tank(1.2, 1.0)], DX, 2 * H)
    for c in (lat.x, lat.y):
        frac = c / DX - np.floor(c / DX)
        np.testing.assert_allclose(frac, 0.5, atol=1e-9)
    keys = np.round(np.stack([lat.x, lat.y], 1) / DX, 3)
    assert len(np.unique(keys, axis=0)) == lat.n
    assert ((lat.x < 0) | (lat.x > 1.2) | (lat.y < 0)).all()
    assert set(np.round(lat.depth[lat.kind == FACE] / DX, 6)) == {0.5, 1.5, 2.5}
    np.testing.assert_allclose(lat.volume, DX * DX)
    # floor rows 20 x 3, two corner blocks 3 x 3, side walls 3 x 17 (stations up to 0.99 m < 1.0 m)
    assert (lat.kind == CORNER).sum() == 18
    assert lat.n == 20 * 3 + 18 + 2 * 3 * 17


def test_images_mirror_across_the_wall_line():
    """A face particle's image is its mirror across its wall line, inside the fluid at the
    same depth; a corner particle's image is its point reflection through the corner."""
    lat = wall_lattice([tank(1.2, 1.0)], DX, 2 * H)
    face = lat.kind == FACE
    np.testing.assert_allclose((lat.ix - lat.x)[face], (2 * lat.depth * lat.nx)[face], atol=1e-12)
    np.testing.assert_allclose((lat.iy - lat.y)[face], (2 * lat.depth * lat.ny)[face], atol=1e-12)
    assert ((lat.ix > 0) & (lat.ix < 1.2) & (lat.iy > 0)).all()
    corner = ~face
    cx = np.where(lat.x[corner] < 0, 0.0, 1.2)
    np.testing.assert_allclose(lat.ix[corner], 2 * cx - lat.x[corner], atol=1e-12)
    np.testing.assert_allclose(lat.iy[corner], -lat.y[corner], atol=1e-12)


def test_first_row_kernel_gradient_sum_vanishes():
    """Lattice consistency: for a fluid particle of the first row above the floor (mid
    tank), sum_j V_j grad W over the fluid lattice and the wall particles is 0 (it would be
    -0.19/dx with an extra row on the wall line, docs/schemes/liu-shao.md)."""
    sim, _ = api.prepare(case="hydrostatic", scheme="adami", resolution=10)
    f = sim.fluid
    lat = wall_lattice(sim.walls, sim.dx, sim.support)
    i = int(np.argmin(np.abs(f.x - 0.63) + f.y))
    xs = np.concatenate([f.x, lat.x])
    ys = np.concatenate([f.y, lat.y])
    vol = np.concatenate([f.m / f.rho, lat.volume])
    rx, ry = f.x[i] - xs, f.y[i] - ys
    r = np.hypot(rx, ry)
    sel = (r > 0) & (r < sim.support)
    dw = np.array([kernel_dw(v, sim.h, WENDLAND) for v in r[sel]])
    gy = np.sum(vol[sel] * dw * ry[sel] / r[sel]) * sim.dx
    gx = np.sum(vol[sel] * dw * rx[sel] / r[sel]) * sim.dx
    assert abs(gx) < 1e-9 and abs(gy) < 2e-3, (gx, gy)


def test_block_solid_filled_once():
    """Behind a sharp-edged block's faces (thicker than the support) each lattice point of
    the solid within the support is filled once, by its nearest face; none lies in the
    fluid; corners of the block get no concave filling."""
    block = rectangle(0.3, 0.3, 0.6, 0.6)
    lat = wall_lattice([block], DX, 2 * H)
    assert inside_polygon(lat.x, lat.y, block.points).all()
    keys = np.round(np.stack([lat.x, lat.y], 1) / DX, 3)
    assert len(np.unique(keys, axis=0)) == lat.n
    face = lat.kind == FACE
    d = distance_to_walls(lat.x, lat.y, [block])
    np.testing.assert_allclose(d[face], lat.depth[face], atol=1e-9)  # none nearer another face
    # as near to two faces: the diagonals from the four edges (the centre, as near to all
    # four, stays a face particle), imaged through the nearest edge
    assert (~face).sum() == 8
    vx = np.where(lat.x[~face] < 0.45, 0.3, 0.6)
    vy = np.where(lat.y[~face] < 0.45, 0.3, 0.6)
    np.testing.assert_allclose(lat.ix[~face], 2 * vx - lat.x[~face], atol=1e-12)
    np.testing.assert_allclose(lat.iy[~face], 2 * vy - lat.y[~face], atol=1e-12)
    np.testing.assert_allclose(lat.depth[~face], np.hypot(lat.x[~face] - vx, lat.y[~face] - vy))
    # the rows reach 2.5 dx into a 5 x 5 dx block: all its 25 cells, each once
    assert lat.n == 25
    np.testing.assert_allclose(lat.volume, DX * DX)


def test_wall_standing_on_a_floor_fills_its_own_solid():
    """A wall standing on a floor that runs on behind it (the piston's paddle): the solid
    behind the paddle and above the floor's line is the paddle's, every lattice point of it
    within the support filled once -- none dropped as nearer to the floor, whose fluid side
    that is not -- and the floor's rows run on under it."""
    from sphbc.geometry import Wall
    paddle = Wall([(0.0, 0.6), (0.0, 0.0)], name="paddle")
    floor = Wall([(-0.3, 0.0), (1.2, 0.0), (1.2, 0.6)], name="floor")
    lat = wall_lattice([paddle, floor], DX, 2 * H)
    keys = {tuple(k) for k in np.round(np.stack([lat.x, lat.y], 1) / DX - 0.5).astype(int)}
    assert len(keys) == lat.n
    behind = {(-1 - i, j) for i in range(3) for j in range(9)}  # 3 rows, up to 0.54 m
    assert behind <= keys
    assert {(i, -1 - j) for i in range(-5, 20) for j in range(3)} <= keys
    paddle_rows = lat.body == 0
    assert (lat.x[paddle_rows] < 0).all() and (lat.y[paddle_rows] > 0).all()


@settings(max_examples=40, deadline=None)
@given(st.floats(3.0, 177.0).filter(lambda a: abs(a - 90.0) > 0.5))
def test_concave_corner_of_any_angle_fills_its_sector(turn_deg):
    """Behind a concave vertex where the wall turns by phi (not a right angle) the corner
    particles fill the sector of angle phi about the vertex out to the rows' depth: their
    volumes add up to phi (K dx)^2 / 2 (K rows), each lies in the sector, and no particle of
    the lattice stands within 0.3 dx of another (the faces' rows and the sector meet)."""
    from sphbc.geometry import Wall
    phi = np.radians(turn_deg)
    t_out = np.array([np.sin(phi), -np.cos(phi)])  # t_in = (0, -1) turned left by phi
    wall = Wall([(0.0, 10 * DX), (0.0, 0.0), tuple(10 * DX * t_out)])  # down, then turn left
    lat = wall_lattice([wall], DX, 2 * H)
    corner = lat.kind == CORNER
    rows = len(np.arange(0.5, 2 * H / DX, 1.0))
    assert np.isclose(lat.volume[corner].sum(), phi * (rows * DX) ** 2 / 2, rtol=1e-12)
    ang = np.arctan2(lat.y[corner], lat.x[corner])  # the sector runs from -n_in = -x by phi
    assert np.all((np.mod(ang - np.pi, 2 * np.pi) > 0) & (np.mod(ang - np.pi, 2 * np.pi) < phi))
    assert np.all(np.hypot(lat.x[corner], lat.y[corner]) < 2 * H)
    d = np.hypot(lat.x[:, None] - lat.x[None], lat.y[:, None] - lat.y[None])
    np.fill_diagonal(d, np.inf)
    assert d.min() > 0.3 * DX


def test_mirrored_geometry_gives_the_mirrored_lattice():
    """Reflecting the walls x -> L - x (point order reversed) reflects every wall particle,
    its normal and its image (the conformance kit's reflection symmetry needs it; a tie
    between two faces kept as the first face's would break it)."""
    from sphbc import testing
    geom = testing.block(0.75, 0.24, 0.18, 0.18, 0.12)
    a = wall_lattice(geom.walls, DX, 2 * H)
    b = wall_lattice(geom.reflected().walls, DX, 2 * H)
    ka = np.lexsort((np.round(a.y, 9), np.round(a.x, 9)))
    kb = np.lexsort((np.round(b.y, 9), np.round(0.75 - b.x, 9)))
    assert a.n == b.n
    for name, sign, shift in (("x", -1, 0.75), ("y", 1, 0), ("nx", -1, 0), ("ny", 1, 0),
                              ("ix", -1, 0.75), ("iy", 1, 0), ("depth", 1, 0),
                              ("volume", 1, 0)):
        np.testing.assert_allclose(getattr(a, name)[ka], shift + sign * getattr(b, name)[kb],
                                   atol=1e-12, err_msg=name)
    assert (a.kind == CORNER).sum() > 8  # the tank's corners and the block's edges
