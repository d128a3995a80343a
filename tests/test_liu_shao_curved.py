"""liu-shao on circular arcs (plugins/liu_shao_arcs.py; docs/schemes/liu-shao.md, "Curved
walls"): the type-1 stations on the circle at equal steps of arc length with radial normals,
their windows adding up to one along a wall that runs smoothly from straight to curved;
seed eq. (1) from an arc station measured by the signed distance to the circle and the arc
length along it (the straight formula on a large radius, a hand computation on a small
one); the ghost rings behind the arc at the ghost depths, images mirrored across it, their
kernel sum beside a cylinder as flat as beside the floor; a turning cylinder's ghosts at
its surface speed; a radius below dx refused; a short still-cylinder run and arcs meeting
straight walls at sharp corners with no particle leaving."""
import math

import numpy as np
import pytest

from sphbc import api
from sphbc.analysis.metrics import behind_walls
from sphbc.errors import ConfigError
from sphbc.geometry import Wall, cylinder, round_tank
from sphbc.geometry.arcs import Arc
from sphbc.geometry.walls import nearest_segments
from sphbc.kernels import kernel_w
from sphbc.registry import hookimpl
from sphbc_plugins.liu_shao import GHOST, LiuShao, REPULSIVE, f_of_q, seed_force
from sphbc_plugins.liu_shao_arcs import arc_stations, carrier_offsets
from sphbc_plugins.liu_shao_layout import placed_carriers, placed_virtual

DX = 0.01


def scheme_of(case, resolution, **settings):
    """(sim, the LiuShao plugin) of ``case`` at t = 0, set up."""
    sim, _ = api.prepare(case=case, scheme="liu-shao", resolution=resolution,
                         settings={f"scheme.{k}": v for k, v in settings.items()})
    sim.hook.sphbc_boundary_setup(sim=sim)
    return sim, next(p for p in sim.pm.get_plugins() if isinstance(p, LiuShao))


@pytest.mark.parametrize("shape, radius", [(cylinder, 10.0), (cylinder, 3.3),
                                           (round_tank, 10.0), (round_tank, 1.7)])
def test_stations_lie_on_the_circle_at_the_spacing_with_radial_normals(shape, radius):
    """A circle of four quarter arcs is one run: n = round(2 pi r / dx) stations evenly
    round it (no seam, none twice), spacing 2 pi r / n, normals radial into the fluid (out
    of a cylinder, towards a tank's centre), tangents along the walk, curvature -1/r or
    +1/r, windows of one spacing on both sides."""
    cx, cy, r = 0.3, -0.2, radius * DX
    c, runs = arc_stations([shape(cx, cy, r)], DX, "face")
    n = round(2 * math.pi * r / DX)
    assert len(runs) == 1 and c["x"].size == n
    X, Y = c["x"] - cx, c["y"] - cy
    rho = np.hypot(X, Y)
    np.testing.assert_allclose(rho, r, rtol=1e-12)
    th = np.sort(np.arctan2(Y, X))
    np.testing.assert_allclose(np.diff(np.append(th, th[0] + 2 * math.pi)) * r,
                               2 * math.pi * r / n, rtol=1e-9)
    out = 1.0 if shape is cylinder else -1.0
    np.testing.assert_allclose(c["nx"], out * X / rho, atol=1e-12)
    np.testing.assert_allclose(c["ny"], out * Y / rho, atol=1e-12)
    np.testing.assert_allclose(c["nx"] * c["ty"] - c["ny"] * c["tx"], -1.0)  # n = (-t_y, t_x)
    np.testing.assert_allclose(c["ds"], 2 * math.pi * r / n)
    np.testing.assert_allclose(c["curv"], -out / r, rtol=1e-12)
    assert np.all(c["back"] == c["ds"]) and np.all(c["fwd"] == c["ds"])


def rounded_floor(R):
    """A floor from (-1, 0) to (0, 0), a quarter arc of radius R (fluid inside: concave)
    up to (R, R), a side up to (R, 1): smooth joints at both ends of the arc."""
    return Wall([(-0.5, 0.0), (0.0, 0.0), (R, R), (R, 0.5)],
                arcs=(None, (0.0, R, True), None))


def chi_sums(c, px, py):
    """sum over the carriers of seed eq. (1)'s chi at each point, with their windows."""
    out = np.zeros(px.size)
    for k in range(px.size):
        y, x = carrier_offsets(c, px[k], py[k])
        ok = (y > 0) & (np.abs(x) < c["ds"]) & (x > -c["back"]) & (x < c["fwd"])
        out[k] = np.sum(np.where(ok, 1.0 - np.abs(x) / c["ds"], 0.0))
    return out


def test_windows_add_up_to_one_along_a_smooth_joint():
    """Floor, rounded corner and side: at dx/2 off the wall, the chi of the stations (the
    straight ones by their tangent, the arc's by arc length) add up to one all along, past
    both smooth joints -- each piece's stations stop at the joint."""
    from types import SimpleNamespace

    from sphbc_plugins.liu_shao_layout import carrier_columns, wall_stations
    R = 0.1 + 0.3 * DX
    walls = SimpleNamespace(walls=[rounded_floor(R)], periodic=(None, None))
    c = carrier_columns(wall_stations(walls, DX), DX, "face")
    s = np.linspace(1e-4, 0.05, 41)  # not on a joint's own normal line
    floor = chi_sums(c, -s, np.full(s.size, 0.5 * DX))
    a = Arc.from_points((0.0, 0.0), (R, R), (0.0, R), True)
    ax, ay = a.point(np.linspace(0.01, 0.99, 41) * a.length)
    shrink = 1.0 - 0.5 * DX / R  # dx/2 off the arc, towards its centre (0, R)
    bend = chi_sums(c, ax * shrink, R + (ay - R) * shrink)
    side = chi_sums(c, np.full(s.size, R - 0.5 * DX), R + s)
    for name, got in (("floor", floor), ("bend", bend), ("side", side)):
        np.testing.assert_allclose(got, 1.0, atol=1e-12, err_msg=name)
    assert np.count_nonzero((c["back"] == 0.0) | (c["fwd"] == 0.0)) == 4  # both joints


def force(px, py, c, k, coef_c2, h, normal=False):
    """seed_force from carrier k of ``c`` on a particle at (px, py)."""
    return np.array(seed_force(px - c["x"][k], py - c["y"][k], c["nx"][k], c["ny"][k],
                               c["tx"][k], c["ty"][k], c["ds"][k], c["back"][k], c["fwd"][k],
                               coef_c2, h, normal, 1.0, 0.0, c["curv"][k]))


@pytest.mark.parametrize("normal", [False, True])
def test_repulsion_on_a_large_radius_is_the_straight_walls(normal):
    """A station on a cylinder of radius 1e4 dx pushes as a straight wall's station in its
    tangent line does (the arc's y and x differ from the line's by O(dx^2 / r), the normal
    at the particle's foot from the station's by an angle x / r <= 1e-4)."""
    R, h, coef_c2 = 1e4 * DX, 1.3 * DX, 4.0
    c, _ = arc_stations([cylinder(0.0, 0.0, R)], DX, "face")
    k = 0  # at the top (the circle's run starts there): normal +y, tangent +x (clockwise)
    turn = _turn(c, k)
    line = {key: v.copy() for key, v in c.items()}
    line["curv"][:] = 0.0
    rng = np.random.default_rng(1)
    for _ in range(40):
        y, x = rng.uniform(0.05, 1.9) * DX, rng.uniform(-0.95, 0.95) * c["ds"][k]
        px, py = turn(R + y, -x)
        got, want = force(px, py, c, k, coef_c2, h, normal), force(px, py, line, k, coef_c2, h,
                                                                  normal)
        assert np.linalg.norm(want) > 0.0
        np.testing.assert_allclose(got, want, rtol=1e-3, atol=2e-4 * np.linalg.norm(want))


@pytest.mark.parametrize("normal", [False, True])
def test_repulsion_on_a_small_radius_uses_the_normal_distance_and_the_arc_length(normal):
    """Cylinder of radius 2 dx: by hand, a particle at radius rho and angle -phi from the
    first station (walked clockwise; the frame turned so that the station is at angle 0)
    is pushed by coef c0^2 / y chi f(y / 0.75 h)
    with y = rho - r, chi = 1 - r phi / ds, along r_ij / |r_ij| (or the radius through it);
    none behind the circle, none past one spacing of arc length."""
    R, h, coef_c2 = 2.0 * DX, 1.3 * DX, 4.0
    c, _ = arc_stations([cylinder(0.0, 0.0, R)], DX, "face")
    ds = c["ds"][0]
    assert ds == pytest.approx(2 * math.pi * R / 13)
    turn = _turn(c, 0)
    for rho, phi in ((R + 0.4 * DX, 0.2), (R + 1.1 * DX, 0.35), (R + 0.7 * DX, -0.1)):
        qx, qy = rho * math.cos(-phi), rho * math.sin(-phi)
        y, x = rho - R, R * phi
        mag = coef_c2 / y * (1.0 - abs(x) / ds) * f_of_q(y / (0.75 * h))
        e = (np.array([math.cos(phi), -math.sin(phi)]) if normal
             else np.array([qx - R, qy]) / math.hypot(qx - R, qy))
        np.testing.assert_allclose(force(*turn(qx, qy), c, 0, coef_c2, h, normal),
                                   np.array(turn(*(mag * e))), rtol=1e-12, atol=1e-12 * mag)
    assert not force(*turn(0.9 * R, 0.0), c, 0, coef_c2, h, normal).any()  # inside it
    past = 1.01 * ds / R
    assert not force(*turn((R + 0.3 * DX) * math.cos(past), -(R + 0.3 * DX) * math.sin(past)),
                     c, 0, coef_c2, h, normal).any()


def _turn(c, k):
    """The rotation about the origin that takes the angle 0 to station k's angle."""
    a = math.atan2(c["y"][k], c["x"][k])
    ca, sa = math.cos(a), math.sin(a)
    return lambda x, y: (ca * x - sa * y, sa * x + ca * y)


def test_ghosts_lie_behind_the_arc_at_the_layer_depths_with_mirrored_images():
    """cylinder-still at H/dx 30 (radius 5 dx, h = 1.5 dx): behind the cylinder the ghosts
    are rings at depths 0.5, 1.5, 2.5 dx (down to 2h), evenly spaced round each, each with
    its annulus cell's mass (the rings hold rho0 pi ((r - d + dx/2)^2 - (r - d - dx/2)^2)
    each), the normal radial out of the cylinder, the image mirrored across the circle
    along it, its load shared by the two stations beside it; type 1 on the circle."""
    sim, s = scheme_of("cylinder-still", 30, **{"sample_at": "mirror"})
    dx, (cx, cy), R = sim.dx, sim.case.extra["centre"], sim.case.extra["radius"]
    k = s.arc_feet[0]
    X, Y = s.vx[k] - cx, s.vy[k] - cy
    rho = np.hypot(X, Y)
    depth = R - rho
    ghost = s.vkind[k] == GHOST
    assert np.all(np.abs(depth[~ghost]) < 1e-12) and np.all(s.vkind[k][~ghost] == REPULSIVE)
    levels = np.unique(np.round(depth[ghost] / dx, 9))
    np.testing.assert_allclose(levels, [0.5, 1.5, 2.5])
    for d in levels:
        ring = ghost & np.isclose(depth, d * dx)
        th = np.sort(np.arctan2(Y[ring], X[ring]))
        steps = np.diff(np.append(th, th[0] + 2 * math.pi))
        np.testing.assert_allclose(steps, steps[0], rtol=1e-9)
        r = R - d * dx
        area = math.pi * ((r + 0.5 * dx) ** 2 - (r - 0.5 * dx) ** 2)
        assert s.vmass[k][ring].sum() == pytest.approx(sim.rho0 * area, rel=1e-12)
    np.testing.assert_allclose(s.vnx[k], X / rho, atol=1e-12)
    np.testing.assert_allclose(s.vny[k], Y / rho, atol=1e-12)
    mx, my = s.qx[k] - cx, s.qy[k] - cy
    np.testing.assert_allclose(np.hypot(mx, my), R + depth, atol=1e-12)  # across the circle
    np.testing.assert_allclose(mx * Y - my * X, 0.0, atol=1e-12)  # on the same ray
    # each ghost's load goes to the two stations beside its foot, by the hat of arc length
    c, got = s.carriers, {}
    for st in range(c["x"].size):
        a, b = s.member_bounds[st], s.member_bounds[st + 1]
        for j, w in zip(s.members[a:b], s.member_share[a:b]):
            got.setdefault(j, []).append((st, w))
    for j in k[ghost]:
        shares = got[j]
        assert sum(w for _, w in shares) == pytest.approx(1.0, abs=1e-12)
        for st, w in shares:
            gap = abs(math.remainder(math.atan2(s.vy[j] - cy, s.vx[j] - cx)
                                     - math.atan2(c["y"][st] - cy, c["x"][st] - cx),
                                     2 * math.pi)) * R
            assert w == pytest.approx(1.0 - gap / c["ds"][st], abs=1e-9)


def test_ghosts_behind_a_round_tank_lie_outside_it_with_images_inside():
    """taylor-couette's outer circle (fluid inside, h = 1.3 dx): its ghosts are rings at
    r + 0.5, 1.5, 2.5 dx, normals towards the centre, images at r - d on the same ray."""
    sim, s = scheme_of("taylor-couette", 10, sample_at="mirror")
    p, dx = sim.case.params, sim.dx
    c, ro = p["outer_radius"], p["outer_radius"]
    outer = next(b for b, wall in enumerate(sim.walls) if wall.name == "outer")
    k = np.flatnonzero((s.vbody == outer) & (s.vkind == GHOST))
    X, Y = s.vx[k] - c, s.vy[k] - c
    rho = np.hypot(X, Y)
    np.testing.assert_allclose(np.unique(np.round((rho - ro) / dx, 9)), [0.5, 1.5, 2.5])
    np.testing.assert_allclose(s.vnx[k], -X / rho, atol=1e-12)
    np.testing.assert_allclose(s.vny[k], -Y / rho, atol=1e-12)
    mx, my = s.qx[k] - c, s.qy[k] - c
    np.testing.assert_allclose(np.hypot(mx, my), 2 * ro - rho, atol=1e-12)
    np.testing.assert_allclose(mx * Y - my * X, 0.0, atol=1e-12)


def kernel_sums(at, x, y, vol, f, h, kernel_id):
    out = np.empty(at.size)
    for n, k in enumerate(at):
        r = np.hypot(x - f.x[k], y - f.y[k])
        near = np.flatnonzero(r < 2.0 * h)
        out[n] = sum(vol[j] * kernel_w(r[j], h, kernel_id) for j in near)
    return out


def test_kernel_sum_beside_the_cylinder_is_the_floors():
    """cylinder-still at H/dx 60 (radius 10 dx, h = 1.5 dx), at t = 0: the kernel sum of
    fluid and ghosts at each particle of the first fluid ring round the cylinder against
    its mean at the floor's first row (measured: mean +0.09 %, from +0.05 to +0.13 %; the
    floor's is 1.0033)."""
    sim, s = scheme_of("cylinder-still", 60)
    f, dx, h = sim.fluid, sim.dx, sim.h
    (cx, cy), R = sim.case.extra["centre"], sim.case.extra["radius"]
    x, y = np.concatenate([f.x, s.vx]), np.concatenate([f.y, s.vy])
    vol = np.concatenate([f.m / f.rho, s.vmass / sim.rho0])
    floor = kernel_sums(np.flatnonzero((np.abs(f.y - 0.5 * dx) < 1e-6 * dx) & (f.x > 0.4 * cx)
                                       & (f.x < 0.7 * cx)), x, y, vol, f, h, sim.kernel_id)
    assert floor.size > 10 and np.ptp(floor) < 1e-9
    d = np.hypot(f.x - cx, f.y - cy) - R
    ring = kernel_sums(np.flatnonzero(np.abs(d - 0.5 * dx) < 1e-3 * dx), x, y, vol, f, h,
                       sim.kernel_id) / floor.mean()
    assert ring.size > 60
    assert np.all(np.abs(ring - 1.0) < 2e-3), (ring.min(), ring.max())


def test_a_turning_cylinders_particles_move_with_it_at_its_surface_speed():
    """taylor-couette at gap/dx 10, its inner cylinder turning at omega: at t the inner
    circle's stations and ghosts are the ones of t = 0 turned by omega t about the centre
    (still on the circle, at their depths), their normals turned with them, and the wall
    velocity of every ghost behind it is omega x (its foot on the circle - the centre): the
    surface speed omega R_i, not the slower speed at its depth."""
    sim, s = scheme_of("taylor-couette", 10)
    c0 = s.carriers
    p = sim.case.params
    centre, ri, w = p["outer_radius"], p["inner_radius"], p["omega"]
    inner = next(b for b, wall in enumerate(sim.walls) if wall.name == "inner")
    t = 0.37
    sim.stage_time = t
    sim.wall_motion.at(t)
    c = placed_carriers(s.carriers, sim)
    on = c0["body"] == inner
    turn = w * t
    X0, Y0 = c0["x"][on] - centre, c0["y"][on] - centre
    np.testing.assert_allclose(c["x"][on] - centre, X0 * math.cos(turn) - Y0 * math.sin(turn),
                               atol=1e-12)
    np.testing.assert_allclose(np.hypot(c["x"][on] - centre, c["y"][on] - centre), ri,
                               rtol=1e-12)
    np.testing.assert_allclose(c["nx"][on], (c["x"][on] - centre) / ri, atol=1e-12)
    x, y, nx, ny, qx, qy, wu, wv, ru, rv, _ = placed_virtual(s, sim)
    k = np.flatnonzero((s.vbody == inner) & (s.vkind == GHOST))
    X, Y = x[k] - centre, y[k] - centre
    rho = np.hypot(X, Y)
    assert np.unique(np.round((ri - rho) / sim.dx, 9)).size >= 2
    np.testing.assert_allclose(nx[k], X / rho, atol=1e-12)
    np.testing.assert_allclose(wu[k], -w * ri * Y / rho, atol=1e-12)
    np.testing.assert_allclose(wv[k], w * ri * X / rho, atol=1e-12)


def test_an_arc_below_dx_is_refused_in_one_line():
    sim, _ = api.prepare(case="cylinder-still", scheme="liu-shao", resolution=10,
                         settings={"radius_over_H": 0.05})  # radius dx / 2
    with pytest.raises(ConfigError) as err:
        sim.hook.sphbc_boundary_setup(sim=sim)
    assert "wall 'cylinder' has an arc of radius" in str(err.value)
    assert "\n" not in str(err.value)


def test_still_cylinder_keeps_its_fluid():
    """cylinder-still at H/dx 20 (radius 3.3 dx) for 0.3 s: no fluid particle behind the
    tank or inside the cylinder at any step, and the scheme's own pressure is read at
    every surface probe."""
    sim, rec = api.prepare(case="cylinder-still", scheme="liu-shao", resolution=20)
    (cx, cy), R = sim.case.extra["centre"], sim.case.extra["radius"]
    worst = []

    class Watch:
        @hookimpl
        def sphbc_step_end(self, sim):
            f = sim.fluid
            worst.append(max(int(behind_walls(f.x, f.y, sim.walls).sum()),
                             int((np.hypot(f.x - cx, f.y - cy) < R).sum())))

    sim.pm.register(Watch())
    assert sim.run(t_end=0.3, dt_out=0.1) == "completed"
    assert len(worst) > 100 and max(worst) == 0
    px, py = zip(*[sim.case.probes[f"c{k}"] for k in range(16)])
    p = sim.hook.sphbc_wall_pressure(sim=sim, px=np.array(px), py=np.array(py))
    assert np.all(np.isfinite(p))


def test_arcs_meeting_straight_walls_at_sharp_corners_keep_the_fluid():
    """A half-cylinder bump on the floor (concave right angles at its feet: the square
    corner lattice) and a floating half-disc, flat side up (convex edges where the chord
    meets the arc, 5 dx above the floor), at the kit's H/dx 10: every ghost on the solid
    side of its nearest wall, the windows of the four stations at the edges trimmed, and 200
    steps of still water leave no particle behind a wall."""
    from sphbc.cases.case import Case
    from sphbc.testing.problems import Geometry, advance, scheme_under_test, simulation
    L, H, a, R = 1.2, 0.6, 0.78, 0.18  # the bump's feet on the floor's stations
    bump = Wall([(0.0, 1.0), (0.0, 0.0), (a - R, 0.0), (a + R, 0.0), (L, 0.0), (L, 1.0)],
                arcs=(None, None, (a, 0.0, False), None, None), name="tank")
    disc = Wall([(0.15, 0.45), (0.45, 0.45)], closed=True, arcs=(None, (0.3, 0.45, False)),
                name="half-disc")
    t = np.linspace(0.0, math.pi, 64)
    solid = [np.stack([a + R * np.cos(t), R * np.sin(t)], 1),
             np.stack([0.3 + 0.15 * np.cos(t), 0.45 - 0.15 * np.sin(t)], 1)]
    fluid = Case("bump", {}, H, L, 1.0, [bump, disc], [(0.0, 0.0, L, H)], {}, 1.0,
                 obstacles=solid).initial_fluid(H / 10, 1000.0, 20 * math.sqrt(9.81 * H), 9.81)
    sim = simulation(scheme_under_test("liu-shao"), Geometry("bump", [bump, disc], L, 1.0),
                     fluid)
    s = next(p for p in sim.pm.get_plugins() if isinstance(p, LiuShao))
    ghost = s.vkind == GHOST
    assert np.all(nearest_segments(s.vx[ghost], s.vy[ghost], sim.walls)[1] < 1e-9)
    assert s.vcorner.sum() > 0 and np.count_nonzero(s.carriers["fwd"] == 0.0) == 2
    assert np.count_nonzero(s.carriers["back"] == 0.0) == 2
    assert not behind_walls(sim.fluid.x, sim.fluid.y, sim.walls).any()
    for _ in range(200):
        assert advance(sim) is None
        assert not behind_walls(sim.fluid.x, sim.fluid.y, sim.walls).any()
