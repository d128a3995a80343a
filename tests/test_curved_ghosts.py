"""mirror and monaghan on curved walls (circular arcs): mirror's images of points near an arc
are the reflection across the tangent at the nearest point, only where that point lies in
the arc's range, one per particle at a smooth joint, and a particle behind an arc is put back
across it; the kernel sum its images give beside a cylinder and inside a round tank, against
a straight wall (measured); monaghan's wall particles lie on the circle at the spacing asked
with radial normals and its wall load reads on an arc; both run cylinder-still, mirror
Taylor-Couette, which the core refuses for monaghan (free slip only)."""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sphbc import api, metrics
from sphbc.cases.case import Case
from sphbc.cases.fill import Region
from sphbc.errors import ConfigError
from sphbc.geometry import Wall, cylinder, round_tank, tank
from sphbc.kernels import KERNELS, kernel_w
from sphbc.particles import ParticleSet
from sphbc_plugins.mirror import MirrorGhosts
from sphbc_plugins.monaghan import MonaghanRepulsive, wall_particles

TWO_PI = 2.0 * math.pi


def fluid(x, y, u=None, v=None):
    """Particles at (x, y) moving at (u, v) (default at rest), unit rho and mass."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    z = np.zeros(x.size)
    u = z.copy() if u is None else np.asarray(u, float)
    v = z.copy() if v is None else np.asarray(v, float)
    return ParticleSet(x, y, u, v, z + 1.0, z.copy(), z + 1.0)


def mirror_on(walls, f, reach, slip="free-slip", arc_slip="zero-stress"):
    """A mirror scheme set up on still ``walls`` with the fluid ``f``, its images built:
    (scheme, sim)."""
    sim = SimpleNamespace(fluid=f, walls=walls, support=reach, periodic=(None, None),
                          wall_motion=None, case=SimpleNamespace(loads=()), t=0.0, last_dt=0.0,
                          wall_slip=lambda own, default: slip)
    scheme = MirrorGhosts(slip=slip, reflect_crossing=True, continuity_velocity="image",
                          crossing_restitution=1.0, viscosity_factor=20.0, arc_slip=arc_slip)
    scheme.sphbc_boundary_setup(sim)
    scheme.sphbc_boundary_update(sim)
    return scheme, sim


def one_arc(cx, cy, r, theta0, sweep):
    """An open wall of one arc from the angle theta0 through ``sweep`` (> 0 counter-clockwise)."""
    a = (cx + r * math.cos(theta0), cy + r * math.sin(theta0))
    b = (cx + r * math.cos(theta0 + sweep), cy + r * math.sin(theta0 + sweep))
    return Wall([a, b], arcs=[(cx, cy, sweep > 0.0)])


@settings(max_examples=40, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(0.05, 5.0), st.floats(-math.pi, math.pi),
       st.floats(0.2, TWO_PI - 0.2), st.booleans(), st.sampled_from(["free-slip", "no-slip"]),
       st.sampled_from(["zero-stress", "tangent"]),
       st.lists(st.tuples(st.floats(0.0, TWO_PI), st.floats(0.5, 1.5), st.floats(-2, 2),
                          st.floats(-2, 2)), min_size=1, max_size=40))
def test_images_are_the_reflection_across_the_tangent_where_the_foot_is_on_the_arc(
        cx, cy, r, theta0, sweep, ccw, slip, arc_slip, points):
    """x_g = c + (2 r - |x - c|) (x - c) / |x - c| (the same ray, as far behind the circle as
    the particle is in front), for the particles 0 <= d < reach in front of the arc whose
    angle lies in its range, and none for the others; velocity reflected across the tangent
    (free slip; its tangential part times r_g / r_i with arc_slip = zero-stress: the image
    turns with the particle about the centre) or reversed (no slip)."""
    sweep = sweep if ccw else -sweep
    wall = one_arc(cx, cy, r, theta0, sweep)
    reach = 0.4 * r
    ang = np.array([p[0] for p in points])
    q = np.array([p[1] for p in points])
    x, y = cx + q * r * np.cos(ang), cy + q * r * np.sin(ang)
    u, v = np.array([p[2] for p in points]), np.array([p[3] for p in points])
    s = 1.0 if ccw else -1.0
    X, Y = x - cx, y - cy
    rho = np.hypot(X, Y)
    d = s * (r - rho)  # > 0 on the fluid's side
    walked = (s * (np.arctan2(Y, X) - theta0)) % TWO_PI
    # the measure-zero ties (on the range's end rays, on the circle, at the reach) are not drawn
    assume(np.all(np.minimum(np.abs(walked - abs(sweep)),
                             np.minimum(walked, TWO_PI - walked)) > 1e-9))
    assume(np.all((np.abs(d) > 1e-9 * r) & (np.abs(d - reach) > 1e-9 * r)))
    scheme, sim = mirror_on([wall], fluid(x, y, u, v), reach, slip, arc_slip)
    g = scheme.images
    want = np.flatnonzero((walked <= abs(sweep)) & (d >= 0.0) & (d < reach))
    src = np.searchsorted(sim.fluid.id, g.id)
    assert sorted(src.tolist()) == want.tolist()
    k = src
    scale = (2.0 * r - rho[k]) / rho[k]
    np.testing.assert_allclose(g.x, cx + scale * X[k], atol=1e-12 * (r + abs(cx)))
    np.testing.assert_allclose(g.y, cy + scale * Y[k], atol=1e-12 * (r + abs(cy)))
    n = -s * np.stack([X[k], Y[k]]) / rho[k]  # into the fluid
    un = u[k] * n[0] + v[k] * n[1]
    if slip == "free-slip":
        turn = scale if arc_slip == "zero-stress" else 1.0
        wu = turn * (u[k] - un * n[0]) - un * n[0]
        wv = turn * (v[k] - un * n[1]) - un * n[1]
    else:
        wu, wv = -u[k], -v[k]
    np.testing.assert_allclose(g.u, wu, atol=1e-12)
    np.testing.assert_allclose(g.v, wv, atol=1e-12)
    assert np.all(g.kind == 1) and np.all(g.rho == 1.0) and np.all(g.m == 1.0)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.05, 5.0), st.sampled_from([cylinder, round_tank]),
       st.sampled_from([0.0, 0.5, 1.0, 1.5]), st.floats(-1e-14, 1e-14),
       st.lists(st.floats(0.05, 0.35), min_size=1, max_size=10))
def test_a_circle_of_quarter_arcs_mirrors_each_particle_once(r, shape, joint, tilt, depths):
    """Round a circle drawn as four quarter arcs each particle within reach in front of it
    has exactly one image -- on the rays of the joints too (angle k pi / 2, and a hair
    either side): a smooth joint is given to one arc, and needs no corner image."""
    wall = shape(0.3, -0.2, r)
    s = -1.0 if shape is cylinder else 1.0
    a = joint * math.pi + tilt
    rho = r - s * np.array(depths) * r
    x, y = 0.3 + rho * math.cos(a), -0.2 + rho * math.sin(a)
    scheme, _ = mirror_on([wall], fluid(x, y), 0.4 * r)
    assert not scheme.corners
    assert np.array_equal(np.sort(scheme.images.id), np.arange(x.size))


def test_a_straight_wall_running_smoothly_into_an_arc_shares_the_joint():
    """A U tank: a straight side down to a half-circle floor (sweep pi) and up again.  A
    particle on the joint's ray gets one image (the straight side's, the same point), one
    in the middle of the floor the reflection across the circle."""
    wall = Wall([(0.0, 2.0), (0.0, 1.0), (2.0, 1.0), (2.0, 2.0)],
                arcs=[None, (1.0, 1.0, True), None])
    scheme, _ = mirror_on([wall], fluid([0.1, 1.0, 1.9], [1.0, 0.1, 1.0]), 0.3)
    assert not scheme.corners
    g = scheme.images
    assert sorted(g.id.tolist()) == [0, 1, 2]
    order = np.argsort(g.id)
    np.testing.assert_allclose(g.x[order], [-0.1, 1.0, 2.1], atol=1e-12)
    np.testing.assert_allclose(g.y[order], [1.0, -0.1, 1.0], atol=1e-12)


@pytest.mark.parametrize("arc_slip", ["zero-stress", "tangent"])
@pytest.mark.parametrize("shape", [cylinder, round_tank])
def test_a_particle_behind_an_arc_is_put_back_across_it(shape, arc_slip):
    """reflect_crossing on a circle: a particle 0.3 of the reach behind it (inside the
    cylinder, outside the tank), moving further in, comes back to the same distance in
    front along the same ray with its normal velocity reversed (its tangential velocity
    times the radii's ratio with arc_slip = zero-stress); one in front is left."""
    r, reach, a = 1.0, 0.2, 0.7
    s = -1.0 if shape is cylinder else 1.0  # d = s (r - rho)
    rho = np.array([r + s * 0.3 * reach, r - s * 0.3 * reach])  # behind, in front
    e = np.array([math.cos(a), math.sin(a)])
    n = -s * e  # into the fluid
    vel = -0.5 * n + 0.2 * np.array([-e[1], e[0]])  # towards the solid, and along the wall
    scheme, sim = mirror_on([shape(0.0, 0.0, r)], fluid(rho * e[0], rho * e[1],
                                                         np.full(2, vel[0]), np.full(2, vel[1])),
                            reach, arc_slip=arc_slip)
    scheme.sphbc_boundary_correct(sim)
    f = sim.fluid
    np.testing.assert_allclose(np.hypot(f.x, f.y), [r - s * 0.3 * reach, rho[1]], atol=1e-12)
    np.testing.assert_allclose(f.x * e[1] - f.y * e[0], 0.0, atol=1e-12)
    turn = (r - s * 0.3 * reach) / rho[0] if arc_slip == "zero-stress" else 1.0
    back = turn * (vel - (vel @ n) * n) - (vel @ n) * n
    np.testing.assert_allclose([f.u[0], f.v[0]], back, atol=1e-12)
    np.testing.assert_allclose([f.u[1], f.v[1]], vel, atol=0.0)
    assert scheme.reflections == 1


def kernel_sums(at, f, g, h):
    """sum_j m_j / rho_j W(|x_k - x_j|, h) over fluid and images at the fluid particles ``at``."""
    x, y = np.concatenate([f.x, g.x]), np.concatenate([f.y, g.y])
    vol = np.concatenate([f.m / f.rho, g.m / g.rho])
    out = np.empty(at.size)
    for n, k in enumerate(at):
        r = np.hypot(x - f.x[k], y - f.y[k])
        near = np.flatnonzero(r < 2.0 * h)
        out[n] = sum(vol[j] * kernel_w(r[j], h, KERNELS["wendland"]) for j in near)
    return out


def first_ring_sum(walls, f, d, h, dx):
    """The mean kernel sum (fluid and mirror images) over the fluid at distance d from its
    wall: the first ring, dx/2 off it."""
    scheme, _ = mirror_on(walls, f, 2.0 * h)
    sums = kernel_sums(np.flatnonzero(np.abs(d - 0.5 * dx) < 1e-3 * dx), f, scheme.images, h)
    assert sums.size > 8 and np.ptp(sums) < 1e-3 * sums.mean()
    return sums.mean()


def test_kernel_sum_beside_a_curve_is_off_by_its_curvature():
    """Still fluid on its starting rings beside a circle of radius 10 dx, h = 1.5 dx (as
    cylinder-still): the mirror images are one ring per ring, on the same rays, so behind a
    convex wall (a cylinder) they crowd in by (R - d) / (R + d) and behind a concave one (a
    round tank) they spread out by (R + d) / (R - d).  The first ring's kernel sum against
    the straight floor's first row (measured 1.0295 and 0.9710, first order in dx / R: 6.0 %
    at 5 dx, 1.5 % at 20 dx, 0.7 % at 40 dx; the floor's equals the interior's, 1.00514)."""
    dx, h = 0.01, 0.015
    R, L = 10 * dx, 0.6
    c = 0.5 * L
    floor = tank(L, L)
    f = Case("s", {}, L, L, L, [floor], [(0.0, 0.0, L, 0.2)], {}, 1.0).initial_fluid(
        dx, 1000.0, 25.0, 0.0)
    mid = np.abs(f.x - c) < 5 * dx
    straight = first_ring_sum([floor], f, np.where(mid, f.y, np.inf), h, dx)
    assert straight == pytest.approx(1.00514, abs=5e-5)
    walls = [tank(L, L), cylinder(c, c, R)]
    f = Case("c", {}, L, L, L, walls, [(0.0, 0.0, L, L - 2 * dx)], {}, 1.0,
             obstacles=[np.stack([c + R * np.cos(a), c + R * np.sin(a)], 1) for a in
                        [np.linspace(0.0, TWO_PI, 512, endpoint=False)]]).initial_fluid(
        dx, 1000.0, 25.0, 0.0)
    convex = first_ring_sum(walls, f, np.hypot(f.x - c, f.y - c) - R, h, dx) / straight
    walls = [round_tank(c, c, R)]
    f = Case("t", {}, L, L, L, walls, [], {}, 1.0,
             regions=[Region("circle", c, c, R)]).initial_fluid(dx, 1000.0, 25.0, 0.0)
    concave = first_ring_sum(walls, f, R - np.hypot(f.x - c, f.y - c), h, dx) / straight
    assert 1.025 < convex < 1.035, convex
    assert 0.965 < concave < 0.975, concave


@settings(max_examples=40, deadline=None)
@given(st.floats(0.05, 5.0), st.floats(0.02, 0.5), st.sampled_from([cylinder, round_tank]),
       st.floats(-3, 3), st.floats(-3, 3))
def test_monaghan_particles_lie_on_the_circle_at_the_spacing_with_radial_normals(
        r, rel, shape, cx, cy):
    """Each quarter arc of length L gets round(L / spacing) equal steps of arc length, the
    particles on the circle, normals radial into the fluid (out of a cylinder, into a tank's
    centre), the joints' particles once."""
    spacing = rel * r
    x, y, body, nx, ny, su, sv = wall_particles([shape(cx, cy, r)], spacing)
    X, Y = x - cx, y - cy
    rho = np.hypot(X, Y)
    np.testing.assert_allclose(rho, r, rtol=1e-12)
    n = max(1, round(0.5 * math.pi * r / spacing))
    assert x.size == 4 * n
    th = np.sort(np.arctan2(Y, X))
    steps = np.diff(np.append(th, th[0] + TWO_PI)) * r
    np.testing.assert_allclose(steps, 0.5 * math.pi * r / n, rtol=1e-9)
    s = 1.0 if shape is cylinder else -1.0
    np.testing.assert_allclose(nx, s * X / rho, atol=1e-12)
    np.testing.assert_allclose(ny, s * Y / rho, atol=1e-12)
    assert np.all(su == 0.0) and np.all(sv == 0.0)


def test_monaghan_normals_on_a_wall_of_segments_and_an_arc():
    """The U tank (sides running smoothly into a half-circle floor): the sides' particles
    keep their segment's normal, the floor's point at the centre, the joints' the common
    one."""
    wall = Wall([(0.0, 2.0), (0.0, 1.0), (2.0, 1.0), (2.0, 2.0)],
                arcs=[None, (1.0, 1.0, True), None])
    x, y, _, nx, ny, _, _ = wall_particles([wall], 0.05)
    side = y >= 1.0 - 1e-12
    np.testing.assert_allclose(nx[side], np.where(x[side] < 1.0, 1.0, -1.0), atol=1e-12)
    np.testing.assert_allclose(ny[side], 0.0, atol=1e-12)
    rho = np.hypot(x[~side] - 1.0, y[~side] - 1.0)
    np.testing.assert_allclose(rho, 1.0, rtol=1e-12)
    np.testing.assert_allclose(nx[~side], -(x[~side] - 1.0) / rho, atol=1e-12)
    np.testing.assert_allclose(ny[~side], -(y[~side] - 1.0) / rho, atol=1e-12)


def monaghan_load(walls, px, py, fx, fy, dx=0.01):
    """monaghan's own wall pressure at the probe (px, py) with one fluid particle at (fx, fy)."""
    scheme = MonaghanRepulsive(r0_over_dx=0.5, spacing_over_dx=0.25, D_over_gH=5.0, p1=12.0,
                               p2=4.0, wall_alpha=0.0)
    one = np.ones(1)
    sim = SimpleNamespace(dx=dx, walls=walls, rho0=1000.0, support=0.026, h=0.013, c0=50.0,
                          kernel_id=KERNELS["wendland"], wall_motion=None,
                          energy_scale=lambda k: k * 9.81 * 0.6,
                          fluid=ParticleSet(np.array([fx]), np.array([fy]), 0 * one, 0 * one,
                                            1000.0 * one, 0 * one, 0.1 * one))
    scheme.sphbc_boundary_setup(sim)
    return scheme.sphbc_wall_pressure(sim, np.array([px]), np.array([py]))[0]


@pytest.mark.parametrize("shape", [cylinder, round_tank])
def test_monaghan_wall_load_reads_on_an_arc(shape):
    """A particle pressed 0.3 dx in front of a probe on a circle of radius 10 dx, a wall
    particle at the probe as on the straight wall: the wall particles along the circle (not
    the tangent line) within dx of the probe load the wall along the radial normal, within
    5 % of the load on a straight wall; on a circle of radius 1000 dx to 0.1 %."""
    dx = 0.01
    flat = monaghan_load([Wall([(-1.0, 0.0), (1.0, 0.0)])], 0.0, 0.0, 0.0, 0.3 * dx)
    assert flat > 0.0
    for radius, tol in ((10 * dx, 0.05), (1000 * dx, 1e-3)):
        steps = round(0.5 * math.pi * radius / (0.25 * dx))  # a wall particle at the probe
        a = 0.5 * math.pi * (steps // 3) / steps
        e = np.array([math.cos(a), math.sin(a)])
        n = e if shape is cylinder else -e
        p = radius * e
        q = p + 0.3 * dx * n
        got = monaghan_load([shape(0.0, 0.0, radius)], p[0], p[1], q[0], q[1])
        assert got == pytest.approx(flat, rel=tol), (radius, got, flat)


@pytest.mark.parametrize("scheme", ["mirror", "monaghan"])
def test_both_run_cylinder_still_without_losing_a_particle(run_case, scheme):
    """cylinder-still at H/dx 20 (radius 3.3 dx) for 0.1 s: completed, no particle in the
    cylinder or out of the tank; mirror's images include the cylinder's."""
    sim, ds = run_case(case="cylinder-still", scheme=scheme, resolution=20, t_end=0.1)
    assert ds.attrs["status"] == "completed"
    assert metrics.outside_count(ds).max() == 0
    if scheme == "mirror":  # its last images: some inside the cylinder, none of its chords'
        m = next(p for p in sim.pm.get_plugins() if type(p).__name__ == "MirrorGhosts")
        (cx, cy), R = sim.case.extra["centre"], sim.case.extra["radius"]
        behind = np.hypot(m.images.x - cx, m.images.y - cy) < R
        assert behind.sum() > 20 and m._arcs.shape[0] == 4 and len(m.segments) == 3


def test_mirror_runs_taylor_couette_with_the_turning_cylinders_velocity():
    """taylor-couette at gap/dx 10 for 0.05 s: no particle leaves the annulus, and each image
    of the turning inner cylinder (no slip) carries 2 V - v, V the rigid velocity omega x r
    at its foot, which lies on the circle."""
    sim, _ = api.prepare(case="taylor-couette", scheme="mirror", resolution=10)
    assert sim.run(0.05, 0.05) == "completed"
    f = sim.fluid
    c, ri, ro = 1.0, 0.25, 1.0
    r = np.hypot(f.x - c, f.y - c)
    assert np.all((r > ri) & (r < ro))
    m = next(p for p in sim.pm.get_plugins() if type(p).__name__ == "MirrorGhosts")
    sim.hook.sphbc_boundary_update(sim=sim)
    g = m.images
    inner = np.hypot(g.x - c, g.y - c) < ri
    assert inner.sum() > 20
    src = np.searchsorted(f.id, g.id[inner])
    fx, fy = 0.5 * (f.x[src] + g.x[inner]) - c, 0.5 * (f.y[src] + g.y[inner]) - c
    np.testing.assert_allclose(np.hypot(fx, fy), ri, rtol=1e-12)
    omega = 1.0
    np.testing.assert_allclose(0.5 * (f.u[src] + g.u[inner]), -omega * fy, atol=1e-12)
    np.testing.assert_allclose(0.5 * (f.v[src] + g.v[inner]), omega * fx, atol=1e-12)


def test_monaghan_refuses_taylor_couette_in_one_line():
    """Free slip only: the core refuses the no-slip Taylor-Couette before the run."""
    with pytest.raises(ConfigError) as err:
        api.prepare(case="taylor-couette", scheme="monaghan", resolution=10)
    text = str(err.value)
    assert "'monaghan' cannot impose no-slip at a wall" in text and "taylor-couette" in text
    assert "\n" not in text
