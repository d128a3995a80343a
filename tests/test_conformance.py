"""The conformance kit (:mod:`sphbc.testing`) itself: its findings mechanism, its catalogue,
that each property can fail (broken schemes), and findings reproduced without hypothesis.
The kit run against every registered scheme and the example plugin ``kajtar`` is split by
property over tests/test_conformance_*.py (cases, findings and helpers:
tests/conformance_common.py)."""
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sphbc
from sphbc import testing
from sphbc.geometry import Wall, cylinder

from conftest import Finding, KnownFinding, known_finding
from conformance_common import FACTORIES, FINDINGS, cases, kajtar


def test_known_finding_accepts_only_its_failure():
    """The strict xfail of a finding is met only by its message with the value in its band."""
    class Request:
        def applymarker(self, marker):
            self.marker = marker

    finding = Finding("test", r"^value (\S+) is high", (1.0, 2.0))
    for message, raised in [("value 1.5 is high\nassert 1.5 < 1", KnownFinding),
                            ("value 2.5 is high", AssertionError),
                            ("value nan is high", AssertionError),
                            ("another failure", AssertionError)]:
        request = Request()
        with pytest.raises(AssertionError) as info:
            with known_finding(request, finding):
                raise AssertionError(message)
        assert type(info.value) is raised, message
        assert request.marker.kwargs["raises"] is KnownFinding
        assert request.marker.kwargs["strict"] is True
    with known_finding(Request(), None):
        pass


def test_findings_name_real_cases():
    """Every FINDINGS entry refers to a parametrised case (no stale entries)."""
    known = {(s, p, lab) for s, p, lab, _ in cases()}
    assert set(FINDINGS) <= known, set(FINDINGS) - known


def test_every_registered_scheme_is_checked():
    """The built-in catalogue and the example plugin all take part."""
    assert set(sphbc.load_schemes()) | {"kajtar"} == {s for s, _, _, _ in cases()}
    for scheme in FACTORIES:
        assert {"no_crossing", "still_water", "reflection_symmetry", "permutation_invariance",
                "momentum", "fluid_untouched"} <= set(testing.default_properties(FACTORIES[scheme]))


# the geometries each scheme accepts (supported_kinds swallows the ConfigError of a refusal,
# so a scheme that starts refusing one would silently shrink its own kit)
KINDS = {name: testing.GEOMETRY_KINDS for name in FACTORIES}
KINDS["mirror"] = ("box",)  # refuses the step's and the block's sharp (convex) edges


@pytest.mark.parametrize("scheme", sorted(FACTORIES))
def test_supported_kinds_per_scheme(scheme):
    assert testing.supported_kinds(testing.scheme_under_test(FACTORIES[scheme])) == KINDS[scheme]


def test_supported_kinds_reports_a_scheme_that_refuses_everything():
    class Refusing:
        @sphbc.hookimpl
        def sphbc_boundary_setup(self, sim):
            raise sphbc.ConfigError("refuses every wall")

    with pytest.raises(AssertionError, match="refuses every test geometry"):
        testing.supported_kinds(testing.scheme_under_test(Refusing))


def test_repulsion_applies_to_force_schemes_only():
    assert "repulsion" in testing.default_properties(FACTORIES["monaghan"])
    assert "repulsion" in testing.default_properties(FACTORIES["kajtar"])
    assert "repulsion" not in testing.default_properties(FACTORIES["mirror"])


# ------------------------------------------------ the kit can fail (broken schemes)
class Attracting:
    """Pulls every particle within 2h of a wall towards the nearest wall point."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        f = sim.fluid
        px, py, dist = testing.nearest_wall_points(f.x, f.y, sim.walls)
        near = (dist > 0.0) & (dist < sim.support)
        ax[near] -= 10.0 * (f.x - px)[near] / dist[near]
        ay[near] -= 10.0 * (f.y - py)[near] / dist[near]


class LongRange:
    """Pushes every particle up, however far from the walls."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        ay += 1.0


class Meddling:
    """Changes the fluid in sphbc_boundary_update (the contract forbids it)."""

    @sphbc.hookimpl
    def sphbc_boundary_update(self, sim):
        sim.fluid.rho[:1] += 1.0


class ShuffledImages:
    """Mirror images across the floor that carry the wrong particle's id."""

    @sphbc.hookimpl
    def sphbc_boundary_sources(self, sim):
        f = sim.fluid
        return sphbc.ParticleSet(f.x, -f.y, f.u, -f.v, f.rho, f.p, f.m, id=np.roll(f.id, 1))


class Asymmetric:
    """Pushes every fluid particle near the walls to the right."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        ax[sim.fluid.y < sim.support] += 5.0


class OrderDependent:
    """A wall force that depends on the particle order."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        ay[:3] += 50.0


class Exploding:
    """Throws every particle near a wall up at 1e6 g (symmetric and order-free: both runs
    of a symmetry check blow up on step 1, identically)."""

    @sphbc.hookimpl
    def sphbc_boundary_forces(self, sim, ax, ay):
        ay[testing.nearest_wall_points(sim.fluid.x, sim.fluid.y, sim.walls)[2] < sim.support] += 1e7


class ScaledWallVelocity(FACTORIES["adami"]):
    """adami with every wall's surface velocity times ``factor`` (in its viscous and its
    continuity sums): 0 ignores the wall velocity (a moving plate is a wall at rest), -1
    drags the fluid the other way, 0.8 lets it lag."""

    factor = 0.0

    @sphbc.hookimpl
    def sphbc_boundary_setup(self, sim):
        super().sphbc_boundary_setup(sim)
        lat, vs = self.lattice, self.virtual
        lat.u, lat.v = self.factor * lat.u, self.factor * lat.v
        vs.uc, vs.vc = self.factor * vs.uc, self.factor * vs.vc


def adami_wall_velocity_times(factor):
    """:class:`ScaledWallVelocity` as a scheme under test declaring adami's features (the
    registry does not know the factory: the features are given)."""
    factory = type(f"AdamiWallVelocityTimes{factor:g}", (ScaledWallVelocity,),
                   {"factor": factor})
    return testing.scheme_under_test(factory, testing.scheme_under_test("adami").params,
                                     features=testing.WALL_VELOCITY_FEATURES)


@pytest.mark.parametrize("scheme,prop,message", [
    (Attracting, "repulsion", "towards the wall"),
    (Exploding, "reflection_symmetry", r"both runs diverged \(speed\) at step 1 "),
    (Exploding, "permutation_invariance", r"both runs diverged \(speed\) at step 1 "),
    (LongRange, "repulsion", "beyond 2h"),
    (LongRange, "momentum", "> 2h"),
    (Meddling, "fluid_untouched", "rho"),
    (ShuffledImages, "mirror_images", "no reflection"),
    (Asymmetric, "reflection_symmetry", "differs"),
    (OrderDependent, "permutation_invariance", "differs"),
    (lambda: object(), "no_crossing", "behind a wall"),
    (lambda: object(), "still_water", "RMS|diverged"),
    (lambda: object(), "constant_fields", "no virtual particle"),
    (adami_wall_velocity_times(0.0), "wall_velocity",
     r"does not follow the moving plate: the row next to it moves at -?0\.00\d U"),
    (adami_wall_velocity_times(-1.0), "wall_velocity",
     r"does not follow the moving plate: the row next to it moves at -0\.9\d\d U"),
    (adami_wall_velocity_times(0.8), "wall_velocity", r"misses the Couette series by 1\d\.\d+ %"),
])
def test_property_fails_for_a_broken_scheme(scheme, prop, message):
    """Each property rejects a scheme that breaks it, naming what went wrong."""
    with pytest.raises(AssertionError, match=message):
        testing.check_property(scheme, prop, max_examples=10)


def test_wall_velocity_needs_the_declared_features():
    """wall_velocity applies where the scheme declares no-slip, wall-velocity and periodic:
    a registered scheme's features come from its entry (by name or by its factory), a
    factory the registry does not know declares none unless given; a run of the property
    for a scheme that does not declare them is refused, naming what is missing."""
    adami = sphbc.load_schemes()["adami"]
    assert testing.scheme_under_test("adami").features == adami.features
    assert testing.scheme_under_test(adami.factory).features == adami.features
    assert testing.scheme_under_test(ScaledWallVelocity).features == frozenset()
    assert "wall_velocity" not in testing.default_properties(ScaledWallVelocity)
    assert "wall_velocity" in testing.default_properties(
        ScaledWallVelocity, features=testing.WALL_VELOCITY_FEATURES)
    assert "wall_velocity" not in testing.default_properties("monaghan")
    with pytest.raises(ValueError, match="does not declare no-slip, periodic, wall-velocity"):
        testing.check_property(ScaledWallVelocity, "wall_velocity")
    with pytest.raises(ValueError, match="scheme 'monaghan' does not declare no-slip, "
                                         "periodic, wall-velocity .its features: "
                                         "curved-walls, free-slip"):
        testing.check_property("monaghan", "wall_velocity")
    with pytest.raises(ValueError, match="unknown feature 'sliding'"):
        testing.scheme_under_test(ScaledWallVelocity, features=("sliding",))


def test_couette_start_up_is_the_smallest_channel():
    """The start-up's channel: the period the smallest the core accepts (6 dx at h = 1.3
    dx, skin 0.3 h: twice 2h + skin = 5.98 dx), the moving plate the drawn one, and its
    series the built-in couette case's."""
    for start in (testing.CouetteStart("top", 1, 8), testing.CouetteStart("bottom", -1, 12)):
        case, numerics = testing.couette_case(start, testing.COUETTE_TVISC)
        dx = case.H / start.resolution
        assert testing.smallest_period(numerics) == 6
        assert case.periodic[0] == (0.0, pytest.approx(6 * dx)) and case.g == 0.0
        moving = [w.name for w in case.walls if w.moving]
        assert moving == [f"{start.plate} plate"]
        assert case.demands() == testing.WALL_VELOCITY_FEATURES
        assert case.t_end * numerics["nu"] / case.H ** 2 == pytest.approx(0.2)


def test_check_scheme_lists_every_failing_property():
    """check_scheme runs the applicable properties and names each one that fails."""
    with pytest.raises(AssertionError) as err:
        testing.check_scheme(Attracting, properties=["repulsion", "fluid_untouched"],
                             max_examples=10)
    text = str(err.value)
    assert "1 of 2 properties" in text and "repulsion:" in text and "fluid_untouched" not in text


def test_check_scheme_by_factory_with_params():
    """A factory and its parameters stand for a registered scheme (what an author writes)."""
    testing.check_scheme(kajtar.KajtarBoundary, {"K_over_gH": 3.0, "beta": 3.0},
                         properties=["repulsion", "momentum"], max_examples=2)


def test_unknown_scheme_and_property_named():
    with pytest.raises(ValueError, match="no-such-scheme"):
        testing.check_property("no-such-scheme", "momentum")
    with pytest.raises(ValueError, match="no_such_property"):
        testing.check_property("mirror", "no_such_property")


def test_every_property_is_documented():
    """The catalogue's summaries are what docs/plugins.md and the report quote."""
    for prop in testing.PROPERTIES.values():
        assert len(prop.summary) > 80, prop.name


GENTLE = 0.5  # launch speed / sqrt(gH)


@settings(max_examples=max(1, settings.default.max_examples * 2 // 5), deadline=None,
          derandomize=True, database=None, phases=testing.PHASES,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_mirror_holds_gentle_launches_without_its_repair(data):
    """mirror puts back every particle it finds behind a wall after a step (its
    reflect_crossing repair), so no_crossing alone tests the repair.  For gentle launches
    (up to 0.5 sqrt(gH), the no_crossing property's launches otherwise) its images must hold
    the fluid by themselves: no particle crosses and the repair is never used."""
    made = []

    def factory(**params):
        made.append(FACTORIES["mirror"](**params))
        return made[-1]

    sut = testing.SchemeUnderTest("mirror", factory, testing.scheme_under_test("mirror").params)
    geometry = data.draw(testing.wall_geometries(testing.supported_kinds(sut)), label="geometry")
    launch = data.draw(testing.launches(geometry, max_speed=GENTLE), label="launch")
    testing.launch_and_watch(sut, geometry, launch)
    assert made[-1].reflections == 0, (f"mirror reflected {made[-1].reflections} crossing "
                                       f"particle(s) back: {launch.describe()}")


# ------------------------------------------------ findings reproduced without hypothesis
OLD_EDGES = {"edge_ghosts": "both-faces", "edge_repulsion": "both-sides"}


def _block_geometry(length, block):
    tank = Wall([(0.0, testing.WALL_HEIGHT), (0.0, 0.0), (length, 0.0),
                 (length, testing.WALL_HEIGHT)], name="tank")
    (x0, y0), (x1, y1) = block
    solid = Wall([(x0, y0), (x0, y1), (x1, y1), (x1, y0)], closed=True, name="block")
    return testing.Geometry("block", [tank, solid], length, testing.WALL_HEIGHT)


def _fluid(x, y, u, v):
    z = np.zeros(len(x))
    return sphbc.ParticleSet(np.array(x), np.array(y), z + u, z + v, z + 1000.0, z,
                             z + 1000.0 * testing.DX ** 2)


def _edge_launch():
    """The launch that crossed liu-shao's sharp edge: four particles in still air at 0.74
    sqrt(gH), 53.5 deg off the normal, down onto a submerged block from 0.33 dx."""
    geometry = _block_geometry(0.6010744298263738, ((0.16664290831528053, 0.3),
                                                    (0.37931896276053484, 0.3936823244877726)))
    fluid = _fluid([0.2865520810848001, 0.3526558422128255, 0.4060801660563168,
                    0.4662677842053052],
                   [0.42776766304015357, 0.4136823244877726, 0.4264562292132342,
                    0.4182434871791175], -1.4443894724971555, -1.0689936409136955)
    launch = testing.Launch(fluid, (0.2865520810848001, 0.3936823244877726), (0.0, 1.0),
                            0.02, 1.7969441706893763, -0.9336609405481096)
    return geometry, launch


def _holds(params, geometry, launch):
    testing.launch_and_watch(testing.scheme_under_test(FACTORIES["liu-shao"], params),
                             geometry, launch)


def test_liu_shao_holds_the_launch_that_crossed_at_a_sharp_edge():
    """Hypothesis found this launch with liu-shao's previous sharp-edge layout (both faces'
    ghost rows behind the edge, the edge station's repulsion on both sides): four particles
    launched at 0.74 sqrt(gH), 53.5 deg off the normal, down onto a submerged block from
    0.33 dx; one ended 0.037 dx inside it beside its top-right sharp edge.  The old layout
    still lets it through; the defaults hold it (each of the two fixes alone does), as
    kajtar and monaghan do."""
    geometry, launch = _edge_launch()
    for name in ("kajtar", "monaghan"):
        testing.launch_and_watch(testing.scheme_under_test(FACTORIES[name]), geometry, launch)
    for params in ({}, {"edge_ghosts": "both-faces"}, {"edge_repulsion": "both-sides"}):
        _holds(params, geometry, launch)
    with pytest.raises(AssertionError, match=LET_THROUGH) as err:
        _holds(OLD_EDGES, geometry, launch)
    assert_within_spread(str(err.value), EDGE_LAUNCH_DEPTH_SPREAD)


# The trajectories after a crossing are chaotic: the same launch with its positions scaled
# by 1 + k 1e-13 (k = 0..5) ends with particle 0 0.0368 / 0.0294 / 0.0515 / 0.0711 dx or
# particle 2 0.0089 dx behind the block, or diverges (speed) on the way.  So the message is
# matched by its form and the depth compared with that run-to-run spread (half its least,
# twice its largest), not pinned to one trajectory's particle and digits.
LET_THROUGH = (r"^particle \d+ is \S+ dx behind a wall of the block|"
               r"^run diverged \(speed\) at t = \S+ s: ")
EDGE_LAUNCH_DEPTH_SPREAD = (0.0089 / 2, 0.0711 * 2)
# the edge station's launch below: 0.196 dx for every k (the kick is decided before any
# chaos sets in): -+ 25 %
EDGE_STATION_DEPTH_SPREAD = (0.196 * 0.75, 0.196 * 1.25)


def assert_within_spread(message, spread):
    """A crossing's depth (``particle N is D dx behind``) within ``spread``; a divergence
    (the other outcome of the spread) passes as it is."""
    found = re.search(r"^particle \d+ is (\S+) dx behind", message)
    if found is not None:
        depth = float(found.group(1))
        assert spread[0] <= depth <= spread[1], (
            f"crossing depth {depth:g} dx outside its run-to-run spread {spread}: {message}")


def test_liu_shao_edge_station_does_not_push_beyond_its_face():
    """Found by the dev profile once the ghosts were fixed: two particles resting 0.59 dx
    above the floor are thrown up by the seed's repulsion to just under a floating block's
    bottom-left edge.  With the edge station of the block's left face pushing on both sides
    (the seed's chi), its 1/y force reaches particles beyond the face's end, 0.78 dx below
    the edge and 0.004 dx beside the face's line, and kicks one down through the floor at
    80 m/s.  With ``edge_repulsion = "face"`` (default) it holds."""
    geometry = _block_geometry(0.8816917688346213, ((0.18851609417488857, 0.2771011843894822),
                                                    (0.4155827916167951, 0.42021683414794775)))
    fluid = _fluid([0.1482191297461015, 0.20842815304635762],
                   [0.03545836207140006, 0.0351483373813692], 0.0, 0.0)
    launch = testing.Launch(fluid, (0.1482191297461015, 0.0), (0.0, 1.0),
                            0.0351483373813692, 0.0, 0.0)
    _holds({}, geometry, launch)
    with pytest.raises(AssertionError, match=r"^particle \d+ is \S+ dx behind a wall") as err:
        _holds({"edge_repulsion": "both-sides"}, geometry, launch)
    assert_within_spread(str(err.value), EDGE_STATION_DEPTH_SPREAD)


def _small_block_launch():
    """Three particles thrown at the tank's left wall at 0.91 sqrt(gH) that bounce off it and
    fly to a small floating block (2 dx by 1.9 dx)."""
    geometry = _block_geometry(0.8330816640088717, ((0.3830816640088718, 0.19436843122523978),
                                                    (0.5030816640088718, 0.3105996184621578)))
    fluid = _fluid([0.019481800431071835, 0.0205985917828355, 0.022822098149434436],
                   [0.06890488933761688, 0.12686180165854746, 0.1846961091722433],
                   -2.2057750439643016, -2.29466182443498e-09)
    launch = testing.Launch(fluid, (0.0, 0.1268004992549301), (1.0, 0.0), 0.019481800431071835,
                            2.2057750439643016, 1.0402973008122024e-09)
    return geometry, launch


SMALL_BLOCK_CROSSING = Finding(
    "a finding of the dev profile with the current defaults: of three particles thrown at "
    "the tank's left wall at 0.91 sqrt(gH) that bounce off it and fly to a small floating "
    "block (2 dx by 1.9 dx), one ends 0.016 dx inside its left face, 0.48 dx above its "
    "bottom edge; on the way the lone particle's density swings by +-10 % (p +-30 rho0 g H) "
    "beside the block's face.  negative_pressure = clip (no tension anywhere) holds it, "
    "clip-wall crosses earlier; monaghan's run diverges (speed) on it", r"behind a wall")


def test_liu_shao_holds_the_launch_beside_a_small_blocks_edge(request):
    """Strict xfail (it fails the day liu-shao's defaults hold this launch): see
    SMALL_BLOCK_CROSSING."""
    with known_finding(request, SMALL_BLOCK_CROSSING):
        _holds({}, *_small_block_launch())


def test_liu_shao_previous_edge_ghosts_hold_the_launch_beside_a_small_blocks_edge():
    """The previous edge ghosts (both faces' rows behind the edge, twice the mass there)
    hold the small-block launch (by chance of the trajectory)."""
    _holds({"edge_ghosts": "both-faces"}, *_small_block_launch())


@pytest.mark.parametrize("scheme", ["adami", "dbc", "mdbc", "marrone"])
def test_pressure_walls_hold_a_skimming_particle(scheme, request):
    """A finding of the kit run on its own (``testing.check_property(scheme,
    'no_crossing')``, or this file alone, whose no_crossing cases for these four schemes then
    fail; in the whole suite hypothesis draws other examples), kept as a strict xfail on the
    call that should hold: the launch that once crossed liu-shao's sharp edge (four
    particles in still air at 0.74 sqrt(gH), 53.5 deg off the normal, down onto a submerged
    block from 0.33 dx) -- one skims along the block's top face and ends a few thousandths
    of dx inside it, 0.0065 / 0.0045 / 0.0030 / 0.0039 dx for adami / dbc / mdbc / marrone,
    at steps 97-125 (band: up to 0.01 dx).  These walls hold the fluid by the pressure of
    their particles only; a lone particle at p ~ 0 sliding over them is barely compressed.
    The repulsive schemes (liu-shao, monaghan, kajtar) hold it."""
    geometry, launch = _edge_launch()
    finding = Finding("a lone particle skimming a pressure wall sinks a few thousandths of dx "
                      "into it", r"particle \d is (\S+) dx behind a wall of the block",
                      (0.0, 0.01))
    with known_finding(request, finding):
        testing.launch_and_watch(testing.scheme_under_test(FACTORIES[scheme]), geometry, launch)


def _pacman(r):
    """A disk of radius r about the origin less its upper-left quadrant, walked clockwise
    (fluid outside): a concave corner at the centre, a 270-degree arc."""
    return Wall([(0.0, 0.0), (0.0, r), (-r, 0.0)], closed=True, name="pacman",
                arcs=(None, (0.0, 0.0, False), None))


@settings(deadline=None, max_examples=30)
@given(st.floats(0.5, 3.0), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.booleans())
def test_kit_obstacle_inside_is_the_exact_circle(r, cx, cy, pacman):
    """The kit's geometry tells a point inside an obstacle by its exact arcs (the crossing
    test of ``no_crossing_curved`` reads it): a cylinder and a 270-degree sector against
    their analytic insides, at points 1e-6 of r or more off the outline."""
    obstacle = _pacman(r) if pacman else cylinder(0.0, 0.0, r)
    rng = np.random.default_rng(7)
    x, y = rng.uniform(-1.5 * r, 1.5 * r, (2, 4000))
    rr = np.hypot(x, y)
    inside = rr < r
    near = np.abs(rr - r) < 1e-6 * r
    if pacman:
        quadrant = (x < 0.0) & (y > 0.0)
        inside &= ~quadrant
        near |= (rr < r) & ((np.abs(x) < 1e-6 * r) & (y > 0.0) | (np.abs(y) < 1e-6 * r) & (x < 0.0))
    got = testing.problems._inside_obstacle(x + cx, y + cy, _shifted(obstacle, cx, cy))
    assert np.array_equal(got[~near], inside[~near])


def _shifted(wall, dx, dy):
    """``wall`` translated by (dx, dy), its arcs' centres with it."""
    arcs = tuple(None if a is None else (a[0] + dx, a[1] + dy, a[2]) for a in wall.arcs)
    return Wall(wall.points + [dx, dy], closed=wall.closed, name=wall.name, arcs=arcs)
