"""The ghost schemes (mirror, marrone, liu-shao) read the case's slip condition and each
wall's surface velocity v_w: no slip 2 v_w - v, free slip v - 2 ((v - v_w) . n) n (the
tangential part kept relative to the wall), v being the mirrored particle's velocity
(mirror, Libersky et al. 1993), the MLS value at the ghost's node (marrone, Marrone et al.
2011) or the Shepard average at the virtual particle (liu-shao); v_w in continuity with
``continuity_velocity = wall``; a scheme's own ``slip`` over the case's, the paper's free
slip where the case sets none; the hydrostatic correction with the vector body
acceleration; and monaghan (no tangential wall force) refused on a no-slip or moving-wall
case.  Each run is a closed 1 m box at H/dx 10 whose lid slides at 1 m/s along +x, without
gravity (U_ref = 1 m/s), the fluid in a linear shear, set up through the sim's hooks and
checked against values computed here from the geometry."""
import numpy as np
import pytest

from sphbc.cases.case import Case
from sphbc.contract.registry import load_schemes
from sphbc.errors import ConfigError
from sphbc.geometry.walls import box
from sphbc.interpolation import MLS, interpolate
from sphbc.kernels import kernel_w
from sphbc.runner import execute
from sphbc.wall_particles import CORNER

GHOST_SCHEMES = ("mirror", "marrone", "liu-shao")
NUMERICS = {"nu": 0.01, "alpha": 0.0, "c0_factor": 10.0}
US, UA, VS, VA = 0.3, 0.4, 0.2, -0.1  # the shear u = US + UA y, v = VS x + VA


def lid_case(slip="no-slip", lid=1.0, g=0.0, body_force=(0.0, 0.0)):
    return Case(name="lid-box", params={}, H=1.0, tank_length=1.0, tank_height=1.0,
                walls=[box(1.0, 1.0, lid_velocity=lid)], blocks=[(0.0, 0.0, 1.0, 1.0)],
                probes={}, t_end=0.01, numerics=dict(NUMERICS), g=g,
                U_ref=1.0 if g == 0.0 else None, body_force=body_force, slip=slip)


def prepared(monkeypatch, scheme, case, settings=None):
    """(sim, virtual set, scheme object): ``case`` through
    :func:`sphbc.runner.execute.prepare` (its feature check included), the fluid in the
    shear, the scheme set up and updated through the sim's hooks."""
    monkeypatch.setattr(execute, "build_case", lambda name, given=None: case)
    sim, _ = execute.prepare("hydrostatic", scheme, 10, settings=settings)
    f = sim.fluid
    f.u = US + UA * f.y
    f.v = VS * f.x + VA
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.hook.sphbc_boundary_update(sim=sim)
    vs = sim.hook.sphbc_boundary_sources(sim=sim)
    return sim, vs, sim.pm.get_plugin(f"scheme:{scheme}")


def shear(x, y):
    return US + UA * y, VS * x + VA


# The box from the geometry: inward normals and surface velocities of its four walls.
FLOOR, RIGHT, LID, LEFT = ((0.0, 1.0), (0.0, 0.0)), ((-1.0, 0.0), (0.0, 0.0)), \
    ((0.0, -1.0), (1.0, 0.0)), ((1.0, 0.0), (0.0, 0.0))


def expected(u, v, n, w, no_slip):
    """2 v_w - v (no slip) or v - 2 ((v - v_w) . n) n (free slip), written out."""
    u, v = np.asarray(u, float), np.asarray(v, float)
    if no_slip:
        return 2.0 * w[0] - u, 2.0 * w[1] - v
    un = (u - w[0]) * n[0] + (v - w[1]) * n[1]
    return u - 2.0 * un * n[0], v - 2.0 * un * n[1]


def corner_expected(u, v, x, y, no_slip):
    """A corner's: -v under free slip (reflected across both walls); 2 v_c - v under no
    slip, v_c the mean of the two walls' (0.5 m/s along x at the lid's corners)."""
    if not no_slip:
        return -u, -v
    uc = np.where(y > 0.5, 0.5, 0.0)
    return 2.0 * uc - u, -v


def behind(x, y, tol=1e-9):
    """The wall a face point (x, y) outside the box lies behind (None: a corner's)."""
    out_x, out_y = (x < -tol) | (x > 1 + tol), (y < -tol) | (y > 1 + tol)
    if out_x and out_y:
        return None
    if out_y:
        return LID if y > 0.5 else FLOOR
    return RIGHT if x > 0.5 else LEFT


def shepard(sim, f, px, py, field):
    """sum_j field_j V_j W / sum_j V_j W at (px, py) (V_j = m_j / rho_j), and the sum."""
    r = np.hypot(px - f.x, py - f.y)
    w = np.array([kernel_w(q, sim.h, sim.kernel_id) for q in r]) * f.m / f.rho
    return (float(np.sum(field * w) / w.sum()) if w.sum() > 0.0 else 0.0), w.sum()


# ------------------------------------------------------------------ features, slip choice
def test_the_ghost_schemes_declare_both_conditions_and_wall_velocity_monaghan_free_slip():
    schemes = load_schemes()
    for name in GHOST_SCHEMES:
        assert {"no-slip", "free-slip", "wall-velocity", "periodic"} <= schemes[name].features, \
            name
        assert schemes[name].params["slip"].default == "case"
    assert schemes["monaghan"].features - {"moving-walls", "curved-walls"} == {"free-slip"}


@pytest.mark.parametrize("case, own", [(lid_case("no-slip"), "no-slip"),
                                       (lid_case("free-slip"), "free-slip"),
                                       (lid_case(None), "free-slip")])
def test_monaghan_refused_in_one_line_where_it_cannot_hold_the_wall(monkeypatch, case, own):
    """No tangential wall force: a no-slip wall or a sliding lid is refused before the run,
    in one line naming what it lacks."""
    monkeypatch.setattr(execute, "build_case", lambda name, given=None: case)
    with pytest.raises(ConfigError) as err:
        execute.prepare("hydrostatic", "monaghan", 10)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("scheme 'monaghan' cannot impose ")
    lacks = "no-slip at a wall" if own == "no-slip" else "a wall's own surface velocity"
    assert lacks in msg and "'lid-box'" in msg, msg


def test_monaghan_runs_a_still_free_slip_box(monkeypatch):
    sim, _, _ = prepared(monkeypatch, "monaghan", lid_case("free-slip", lid=0.0))
    assert sim.scheme_name == "monaghan"


# ------------------------------------------------------------------ mirror
def _mirror_expected(sim, vs, no_slip):
    f = sim.fluid
    index_of = {int(i): k for k, i in enumerate(f.id)}
    eu, ev, ew = np.empty(vs.n), np.empty(vs.n), np.empty(vs.n)
    for g in range(vs.n):
        k = index_of[int(vs.id[g])]
        wall = behind(vs.x[g], vs.y[g])
        if wall is None:  # the point image through a corner
            eu[g], ev[g] = corner_expected(f.u[k], f.v[k], vs.x[g], vs.y[g], no_slip)
            ew[g] = 0.5 if vs.y[g] > 0.5 else 0.0
        else:
            n, w = wall
            eu[g], ev[g] = expected(f.u[k], f.v[k], n, w, no_slip)
            ew[g] = w[0]
    return eu, ev, ew


@pytest.mark.parametrize("slip", ["no-slip", "free-slip"])
def test_mirror_images_carry_the_velocity_mirrored_about_the_wall(monkeypatch, slip):
    """Each image (found by its particle's id, its wall by where it lies) carries 2 v_w - v_i
    (no slip: the lid's images 2 - u_i) or v_i with the normal part relative to the wall
    reversed; corner images -v_i or 2 v_c - v_i; continuity_velocity = wall: v_w there."""
    sim, vs, _ = prepared(monkeypatch, "mirror", lid_case(slip),
                          {"scheme.continuity_velocity": "wall"})
    eu, ev, ew = _mirror_expected(sim, vs, slip == "no-slip")
    lid = vs.y > 1.0
    assert lid.sum() > 10 and (vs.kind == 2).sum() > 0
    np.testing.assert_allclose(vs.u, eu, rtol=0, atol=1e-14)
    np.testing.assert_allclose(vs.v, ev, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(vs.uc, ew)
    np.testing.assert_array_equal(vs.vc, 0.0)


def test_mirror_own_slip_over_the_case_and_free_slip_where_the_case_sets_none(monkeypatch):
    for case, settings, no_slip in ((lid_case("no-slip"), {"scheme.slip": "free-slip"}, False),
                                    (lid_case(None), {}, False),
                                    (lid_case("free-slip"), {"scheme.slip": "no-slip"}, True)):
        sim, vs, _ = prepared(monkeypatch, "mirror", case, settings)
        eu, ev, _ = _mirror_expected(sim, vs, no_slip)
        np.testing.assert_allclose(vs.u, eu, rtol=0, atol=1e-14)
        np.testing.assert_allclose(vs.v, ev, rtol=0, atol=1e-14)


def test_mirror_tangential_continuity_is_the_wall_velocity_under_no_slip(monkeypatch):
    sim, vs, _ = prepared(monkeypatch, "mirror", lid_case("no-slip"),
                          {"scheme.continuity_velocity": "tangential"})
    _, _, ew = _mirror_expected(sim, vs, True)
    np.testing.assert_allclose(vs.uc, ew, rtol=0, atol=1e-14)
    np.testing.assert_allclose(vs.vc, 0.0, rtol=0, atol=1e-14)


# ------------------------------------------------------------------ marrone
def _node_velocity(sim, scheme):
    """The node k' velocity from the fluid: the shear itself where MLS is used (first-order
    MLS reproduces a linear field), the Shepard average written here where it falls back."""
    lat, f = scheme.lattice, sim.fluid
    nb = sim.fluid_grid.query(lat.ix, lat.iy)
    _, wsum, used = interpolate(lat.ix, lat.iy, nb, f, [f.p], sim.h, sim.kernel_id, MLS,
                                **scheme.mls)
    u, v = shear(lat.ix, lat.iy)
    for k in np.flatnonzero(~used & (wsum > 0)):
        u[k] = shepard(sim, f, lat.ix[k], lat.iy[k], f.u)[0]
        v[k] = shepard(sim, f, lat.ix[k], lat.iy[k], f.v)[0]
    return u, v, wsum > 0, used


def _ghost_expected(x, y, corner, u, v, no_slip):
    eu, ev = np.empty_like(u), np.empty_like(v)
    for k in range(u.size):
        if corner[k]:
            eu[k], ev[k] = corner_expected(u[k], v[k], x[k], y[k], no_slip)
        else:
            eu[k], ev[k] = expected(u[k], v[k], *behind(x[k], y[k]), no_slip)
    return eu, ev


@pytest.mark.parametrize("slip", ["no-slip", "free-slip"])
def test_marrone_ghosts_mirror_the_node_velocity_about_the_wall(monkeypatch, slip):
    sim, vs, scheme = prepared(monkeypatch, "marrone", lid_case(slip),
                               {"scheme.continuity_velocity": "wall"})
    lat = scheme.lattice
    u, v, wet, used = _node_velocity(sim, scheme)
    eu, ev = _ghost_expected(lat.x, lat.y, lat.kind == CORNER, u, v, slip == "no-slip")
    lid = wet & (lat.y > 1.0) & (lat.x > 0.0) & (lat.x < 1.0)
    assert lid.sum() >= 20 and used.sum() > 0.3 * lat.n
    np.testing.assert_allclose(vs.u[wet], eu[wet], rtol=0, atol=1e-9)
    np.testing.assert_allclose(vs.v[wet], ev[wet], rtol=0, atol=1e-9)
    # continuity: the wall's own velocity, 1 m/s behind the lid, 0.5 in its corners' squares
    uw = np.where((lat.y > 1.0) & (lat.x > 0.0) & (lat.x < 1.0), 1.0, 0.0)
    uw = np.where((lat.y > 1.0) & ((lat.x < 0.0) | (lat.x > 1.0)), 0.5, uw)
    np.testing.assert_array_equal(vs.uc, uw)
    np.testing.assert_array_equal(vs.vc, 0.0)


def test_marrone_hydrostatic_step_takes_the_body_acceleration_vector(monkeypatch):
    """p_k - p(k') = rho0 g . (x_k - x_k'), g = (bx, by - g); under gravity alone the bits
    of rho0 g (y_k' - y_k)."""
    sim, _, scheme = prepared(monkeypatch, "marrone", lid_case(None, 0.0, 9.81, (2.0, 0.5)))
    lat = scheme.lattice
    want = sim.rho0 * (2.0 * (lat.x - lat.ix) + (0.5 - 9.81) * (lat.y - lat.iy))
    np.testing.assert_allclose(scheme.dp_hydro, want, rtol=1e-12, atol=1e-9)
    assert np.abs(lat.x - lat.ix).max() > 0.1  # the side walls' steps see bx
    sim, _, scheme = prepared(monkeypatch, "marrone", lid_case(None, 0.0, 9.81))
    lat = scheme.lattice
    np.testing.assert_array_equal(scheme.dp_hydro, sim.rho0 * sim.g * (lat.iy - lat.y))


# ------------------------------------------------------------------ liu-shao
def _liu_shao_expected(sim, scheme, vs, no_slip):
    """Shepard v~ at each virtual particle, written here, mirrored about its wall's v_w."""
    f = sim.fluid
    u, v, wet = np.zeros(vs.n), np.zeros(vs.n), np.zeros(vs.n, bool)
    for k in range(vs.n):
        u[k], wsum = shepard(sim, f, vs.x[k], vs.y[k], f.u)
        v[k] = shepard(sim, f, vs.x[k], vs.y[k], f.v)[0]
        wet[k] = wsum > 0
    eu, ev = np.empty(vs.n), np.empty(vs.n)
    for k in range(vs.n):
        x, y = vs.x[k], vs.y[k]
        if scheme.vcorner[k]:  # corner fill and the type-1 particles at the vertices
            eu[k], ev[k] = corner_expected(u[k], v[k], x, y, no_slip)
            continue
        if abs(y - 1.0) < 1e-9 and 0.0 < x < 1.0:  # type-1 on the lid
            wall = LID
        elif abs(y) < 1e-9 and 0.0 < x < 1.0:
            wall = FLOOR
        elif abs(x) < 1e-9 and 0.0 < y < 1.0:
            wall = LEFT
        elif abs(x - 1.0) < 1e-9 and 0.0 < y < 1.0:
            wall = RIGHT
        else:  # a ghost row behind one wall; at a station end (x = 0 or 1 behind the lid)
            wall = LID if y > 1.0 and -1e-9 <= x <= 1.0 + 1e-9 else \
                FLOOR if y < 0.0 and -1e-9 <= x <= 1.0 + 1e-9 else \
                RIGHT if x > 1.0 else LEFT
        eu[k], ev[k] = expected(u[k], v[k], *wall, no_slip)
    return eu, ev, wet


@pytest.mark.parametrize("slip", ["no-slip", "free-slip"])
def test_liu_shao_virtual_particles_mirror_the_shepard_velocity_about_the_wall(monkeypatch,
                                                                               slip):
    sim, vs, scheme = prepared(monkeypatch, "liu-shao", lid_case(slip))
    eu, ev, wet = _liu_shao_expected(sim, scheme, vs, slip == "no-slip")
    lid = wet & (vs.y > 1.0 - 1e-9) & (vs.x > 0.0) & (vs.x < 1.0)
    assert lid.sum() >= 20 and (wet & scheme.vcorner).sum() > 4
    np.testing.assert_allclose(vs.u[wet], eu[wet], rtol=0, atol=1e-12)
    np.testing.assert_allclose(vs.v[wet], ev[wet], rtol=0, atol=1e-12)
    # continuity (default wall): the wall's own velocity, 1 m/s on and behind the lid
    on_lid = (vs.y > 1.0 - 1e-9) & (vs.x > 1e-9) & (vs.x < 1.0 - 1e-9) & ~scheme.vcorner
    np.testing.assert_array_equal(vs.uc[on_lid], 1.0)
    np.testing.assert_array_equal(vs.uc[vs.y < 1.0 - 1e-9], 0.0)
    np.testing.assert_array_equal(vs.vc, 0.0)


def test_liu_shao_own_slip_over_the_case(monkeypatch):
    sim, vs, scheme = prepared(monkeypatch, "liu-shao", lid_case("no-slip"),
                               {"scheme.slip": "free-slip"})
    eu, ev, wet = _liu_shao_expected(sim, scheme, vs, False)
    np.testing.assert_allclose(vs.u[wet], eu[wet], rtol=0, atol=1e-12)
    np.testing.assert_allclose(vs.v[wet], ev[wet], rtol=0, atol=1e-12)


def test_liu_shao_hydrostatic_step_takes_the_body_acceleration_vector(monkeypatch):
    settings = {"scheme.hydrostatic": True, "scheme.sample_at": "mirror"}
    sim, _, scheme = prepared(monkeypatch, "liu-shao", lid_case(None, 0.0, 9.81, (2.0, 0.5)),
                              settings)
    want = sim.rho0 * (2.0 * (scheme.vx - scheme.qx) + (0.5 - 9.81) * (scheme.vy - scheme.qy))
    np.testing.assert_allclose(scheme.dp_hydro, want, rtol=1e-12, atol=1e-9)
    assert np.abs(scheme.vx - scheme.qx).max() > 0.1
    sim, _, scheme = prepared(monkeypatch, "liu-shao", lid_case(None, 0.0, 9.81), settings)
    np.testing.assert_array_equal(scheme.dp_hydro,
                                  sim.rho0 * sim.g * (scheme.qy - scheme.vy))
