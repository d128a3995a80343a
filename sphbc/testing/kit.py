"""Conformance kit for boundary schemes: hypothesis strategies and the standard properties.

Needs hypothesis (``pip install "sphbc[test]"`` or ``pip install hypothesis``).  A
scheme author gets every property with one test::

    from sphbc.testing import check_scheme

    def test_my_scheme_conforms():
        check_scheme("my-scheme")              # a registered scheme name ...
        # check_scheme(MyScheme, {"gain": 2})  # ... or a factory and its parameters

:func:`check_scheme` runs each property of :data:`PROPERTIES` that applies
(:func:`default_properties`) as a hypothesis test and raises one AssertionError
naming every property that failed, with its falsifying example.
:func:`check_property` runs one.  Examples are derandomised (the same on every
run) and their number follows the loaded hypothesis profile: a property's
``examples`` is its count at 25 ``max_examples`` (the suite's ``ci`` profile),
scaled with the profile; ``max_examples=`` overrides it.

Problems are small: water depth H = 0.6 m at H/dx = 10 (:data:`H`, :data:`DX`),
the core's default numerics, walls from :func:`wall_geometries` -- a box (an
open tank), a step in the floor (a concave and a sharp convex corner) or a tank
with a submerged sharp-edged block.  A scheme that refuses a geometry with
:class:`sphbc.errors.ConfigError` at setup (``mirror`` refuses sharp edges) is
tested on the others.

The strategies (:func:`wall_geometries`, :func:`particle_blocks`,
:func:`fluid_states`, :func:`launches`) are public, for an author's own
properties.
"""
import math
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

try:
    from hypothesis import HealthCheck, Phase, assume, given, settings
    from hypothesis import strategies as st
except ImportError as exc:  # pragma: no cover - the message is the documentation
    raise ImportError("sphbc.testing needs hypothesis: pip install 'hypothesis>=6.80' "
                      "(or sphbc[test])") from exc

from ..cases.builtin import build_case
from ..cases.case import Case
from ..core.constants import G, RHO0
from ..core.eos import density_array
from ..errors import ConfigError
from ..geometry.walls import CONCAVE, Wall, frame, rectangle, tank
from ..core.neighbours import CellGrid
from ..core.numerics import NUMERICS
from ..contract.params import resolve
from ..contract.particles import ParticleSet
from ..core.physics import fluid_rates
from ..contract.registry import boundary_hooks_of, load_schemes
from ..core.solver import Simulation

H = 0.6
RESOLUTION = 10
DX = H / RESOLUTION
V_REF = math.sqrt(G * H)
GEOMETRY_KINDS = ("box", "step", "block")
WALL_HEIGHT = 30 * DX  # high enough that nothing launched at 2 sqrt(gH) flies over a wall

# tolerances, stated once (the guide and the report quote them)
CROSSING_TOL = 1e-9 * DX          # a particle this far behind a wall line has crossed it
STILL_WATER_TSTAR = 5.0           # run length t* = t sqrt(g/H): 2 t* past the settling damping
STILL_WATER_RESOLUTIONS = (10, 20)  # H/dx of the still-water cases
STILL_WATER_RMS = 0.03            # RMS of (p - rho0 g (eta - y)) / (rho0 g H)
SYMMETRY_STEPS = 20
SYMMETRY_MIN_STEPS = 10           # a divergence at or before this step fails the symmetry checks
SYMMETRY_TOL = 1e-9               # in units of dx, sqrt(gH) and rho0
ROUND_OFF = 1e-10                 # relative, momentum sums and reproduced fields
# no shrinking: a failing multi-step example is reported as found (shrinking one costs
# minutes of simulation); derandomised, so the same examples run every time
PHASES = (Phase.explicit, Phase.generate)
RELAXED_GUARDS = {"max_density_change": 1.0, "max_speed_factor": 100.0}


# ------------------------------------------------------------------ the scheme
@dataclass
class SchemeUnderTest:
    """A scheme factory with resolved parameters; :meth:`make` returns a fresh plugin."""

    name: str
    factory: object
    params: dict = field(default_factory=dict)

    def make(self):
        return self.factory(**self.params)


def scheme_under_test(scheme, params=None):
    """A registered scheme name or a factory (+ its parameters) as a SchemeUnderTest."""
    if isinstance(scheme, SchemeUnderTest):
        return scheme
    if isinstance(scheme, str):
        schemes = load_schemes()
        if scheme not in schemes:
            raise ValueError(f"scheme {scheme!r} is not registered; known: "
                             + ", ".join(sorted(schemes)))
        info = schemes[scheme]
        return SchemeUnderTest(scheme, info.factory,
                               resolve(info.params, dict(params or {}), prefix="scheme."))
    if not callable(scheme):
        raise TypeError(f"scheme must be a registered name or a factory, not {scheme!r}")
    return SchemeUnderTest(getattr(scheme, "__name__", "scheme-under-test"), scheme,
                           dict(params or {}))


# ------------------------------------------------------------------ geometry
@dataclass
class Geometry:
    """Walls of a test problem: ``walls[0]`` an open container (tank-like polyline from
    its top-left end down and round to its top-right end), the rest closed obstacles.
    The container spans 0 <= x <= ``length``."""

    kind: str
    walls: list
    length: float
    height: float

    def contains(self, x, y):
        """True where (x, y) is on the fluid side: inside the container (extended
        straight up beyond its open top) and outside every obstacle."""
        pts = self.walls[0].points
        top = 1e3 * self.height
        container = np.vstack([[pts[0, 0], top], pts, [pts[-1, 0], top]])
        inside = _in_polygon(x, y, container)
        for obstacle in self.walls[1:]:
            inside &= ~_in_polygon(x, y, obstacle.points)
        return inside

    def crossed(self, x, y):
        """True where a point below the container's top lies behind a wall by more than
        round-off (a particle thrown out over the top of the walls has not crossed one)."""
        _, _, dist = nearest_wall_points(x, y, self.walls)
        return ~self.contains(x, y) & (dist > CROSSING_TOL) & (np.asarray(y) < self.height)

    def reflected(self):
        """The left-right mirror image x -> length - x (point order reversed, so the
        normals still point into the fluid)."""
        walls = []
        for w in self.walls:
            pts = w.points[::-1].copy()
            pts[:, 0] = self.length - pts[:, 0]
            walls.append(Wall(pts, closed=w.closed, name=w.name))
        return Geometry(self.kind, walls, self.length, self.height)


def _in_polygon(x, y, pts):
    """Even-odd rule point-in-polygon test for arrays of points."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    inside = np.zeros(x.shape, bool)
    n = len(pts)
    for k in range(n):
        (x1, y1), (x2, y2) = pts[k], pts[(k + 1) % n]
        if y1 == y2:
            continue
        spans = (y1 > y) != (y2 > y)
        x_cross = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= spans & (x < x_cross)
    return inside


def nearest_wall_points(x, y, walls):
    """Nearest point on any wall segment to each point: (px, py, distance)."""
    x = np.atleast_1d(np.asarray(x, float))
    y = np.atleast_1d(np.asarray(y, float))
    best = np.full(x.shape, np.inf)
    px, py = np.zeros(x.shape), np.zeros(x.shape)
    for wall in walls:
        for a, b in wall.segments:
            t, _, length = frame(a, b)
            s = np.clip((x - a[0]) * t[0] + (y - a[1]) * t[1], 0.0, length)
            qx, qy = a[0] + s * t[0], a[1] + s * t[1]
            d = np.hypot(x - qx, y - qy)
            closer = d < best
            best = np.where(closer, d, best)
            px = np.where(closer, qx, px)
            py = np.where(closer, qy, py)
    return px, py, best


def box(length):
    """An open rectangular tank of the kit's wall height."""
    return Geometry("box", [tank(length, WALL_HEIGHT)], length, WALL_HEIGHT)


def step(length, x_step, step_height):
    """A tank whose floor steps up at ``x_step``: a concave corner at the foot of the
    riser and a sharp (convex) edge on top of it."""
    pts = [(0.0, WALL_HEIGHT), (0.0, 0.0), (x_step, 0.0), (x_step, step_height),
           (length, step_height), (length, WALL_HEIGHT)]
    return Geometry("step", [Wall(pts, name="step")], length, WALL_HEIGHT)


def block(length, x0, y0, width, height):
    """A tank with a submerged sharp-edged rectangular block (solid inside)."""
    return Geometry("block", [tank(length, WALL_HEIGHT),
                              rectangle(x0, y0, x0 + width, y0 + height, name="block")],
                    length, WALL_HEIGHT)


CANONICAL = {"box": box(12 * DX), "step": step(12 * DX, 5 * DX, 2 * DX),
             "block": block(12 * DX, 4 * DX, 3 * DX, 3 * DX, 2 * DX)}


# ------------------------------------------------------------------ strategies
@st.composite
def wall_geometries(draw, kinds=GEOMETRY_KINDS):
    """A box, a step or a block geometry (lengths not multiples of dx)."""
    kind = draw(st.sampled_from(tuple(kinds)))
    length = draw(st.floats(10.0, 16.0)) * DX
    if kind == "box":
        return box(length)
    if kind == "step":
        return step(length, draw(st.floats(3.0, length / DX - 3.0)) * DX,
                    draw(st.floats(1.5, 4.0)) * DX)
    return block(length, draw(st.floats(2.5, length / DX - 6.5)) * DX,
                 draw(st.floats(2.5, 5.0)) * DX, draw(st.floats(2.0, 4.0)) * DX,
                 draw(st.floats(1.5, 4.0)) * DX)


@st.composite
def particle_blocks(draw, max_side=4, max_jitter=0.3):
    """Offsets (s, d) [m] of a jittered nx x ny lattice block of spacing dx, nx, ny in
    1..max_side, lower-left particle at (0, 0) before jitter (+-max_jitter dx)."""
    nx = draw(st.integers(1, max_side))
    ny = draw(st.integers(1, max_side))
    jitter = draw(st.floats(0.0, max_jitter))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    gs, gd = np.meshgrid(np.arange(nx) * DX, np.arange(ny) * DX)
    s = gs.ravel() + jitter * DX * rng.uniform(-1, 1, gs.size)
    d = gd.ravel() + jitter * DX * rng.uniform(-1, 1, gs.size)
    return s - s.min(), d - d.min()


def _particles(x, y, u, v, p, c0):
    return ParticleSet(x, y, u, v, density_array(p, RHO0, c0), p, np.full(len(x), RHO0 * DX * DX))


@st.composite
def fluid_states(draw, geometry, max_speed=0.5, max_jitter=0.3, depth=(5.0, 9.0),
                 min_distance=0.2):
    """Water filling ``geometry`` to a random depth (``depth`` in dx): a jittered dx
    lattice (particles at least ``min_distance`` dx from every wall), velocities
    N(0, s sqrt(gH)) with s <= max_speed, hydrostatic pressure with particle-scale
    noise, Tait density, m = rho0 dx^2."""
    surface = draw(st.floats(*depth)) * DX
    jitter = draw(st.floats(0.0, max_jitter))
    speed = draw(st.floats(0.0, max_speed)) * V_REF
    noise = draw(st.floats(0.0, 1.0))
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    gx, gy = np.meshgrid(np.arange(0.5 * DX, geometry.length, DX), np.arange(0.5 * DX, surface, DX))
    x = gx.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    y = gy.ravel() + jitter * DX * rng.uniform(-1, 1, gx.size)
    _, _, dist = nearest_wall_points(x, y, geometry.walls)
    keep = geometry.contains(x, y) & (dist >= min_distance * DX)
    x, y = x[keep], y[keep]
    assume(x.size >= 4)
    n = x.size
    p = RHO0 * G * (surface - y) + noise * RHO0 * G * DX * rng.normal(0, 1, n)
    return _particles(x, y, speed * rng.normal(0, 1, n), speed * rng.normal(0, 1, n), p,
                      NUMERICS["c0_factor"].default * V_REF)


@dataclass
class Launch:
    """Fluid launched at a wall point: ``fluid`` moves with ``speed`` at ``angle`` (rad)
    from the wall's outward normal; its nearest particle starts ``distance`` off the wall."""

    fluid: ParticleSet
    target: tuple
    normal: tuple
    distance: float
    speed: float
    angle: float

    def describe(self):
        return (f"{self.fluid.n} particle(s) launched at ({self.target[0]:.4g}, "
                f"{self.target[1]:.4g}) m (wall normal {self.normal[0]:+.3f}, "
                f"{self.normal[1]:+.3f}) from {self.distance / DX:.3g} dx at "
                f"{self.speed / V_REF:.3g} sqrt(gH), {math.degrees(self.angle):+.1f} deg")


@st.composite
def launches(draw, geometry, max_speed=2.0):
    """A jittered block (:func:`particle_blocks`) launched at a random point of a wall
    segment (corners and sharp edges included; anywhere along it up to 8 dx above its
    lower end: the whole floor and every block face, the tank's side walls near the
    floor) from 0.25 to 3 dx off it, at up to ``max_speed`` sqrt(gH), at any angle within
    85 degrees of the wall normal, in still air (p = 0, rho = rho0)."""
    segments = [seg for wall in geometry.walls for seg in wall.segments]
    a, b = segments[draw(st.integers(0, len(segments) - 1))]
    t, n, length = frame(a, b)
    if a[1] > b[1]:  # measure along the segment from its lower end
        a, b = b, a
        t = -t
    rise = b[1] - a[1]  # height gained along the segment
    u = draw(st.floats(0.0, min(1.0, 8 * DX / rise) if rise > 0.0 else 1.0))
    target = a + u * length * t
    distance = draw(st.floats(0.25, 3.0)) * DX
    speed = draw(st.floats(0.0, max_speed)) * V_REF
    angle = draw(st.floats(-85.0, 85.0)) * math.pi / 180.0
    s, d = draw(particle_blocks())
    s = s - 0.5 * (s.max() + s.min()) if draw(st.booleans()) else s - s.min()
    x = target[0] + s * t[0] + (distance + d) * n[0]
    y = target[1] + s * t[1] + (distance + d) * n[1]
    _, _, dist = nearest_wall_points(x, y, geometry.walls)
    keep = geometry.contains(x, y) & (dist >= 0.2 * DX)
    assume(keep.any())
    x, y = x[keep], y[keep]
    vel = speed * (-math.cos(angle) * n + math.sin(angle) * np.array([n[1], -n[0]]))
    z = np.zeros(x.size)
    fluid = ParticleSet(x, y, z + vel[0], z + vel[1], z + RHO0, z.copy(),
                        np.full(x.size, RHO0 * DX * DX))
    return Launch(fluid, tuple(target), tuple(n), distance, speed, angle)


# ------------------------------------------------------------------ simulations
def simulation(sut, geometry, fluid, numerics=None):
    """A Simulation of ``fluid`` in ``geometry`` (H = 0.6 m, H/dx = 10) with the scheme,
    set up (``sphbc_boundary_setup`` and ``sphbc_run_start`` called)."""
    case = Case(name="conformance", params={}, H=H, tank_length=geometry.length,
                tank_height=geometry.height, walls=geometry.walls,
                blocks=[(0.0, 0.0, DX, DX)], probes={}, t_end=1.0,
                obstacles=[w.points for w in geometry.walls[1:]])
    sim = Simulation(case, resolve(NUMERICS, dict(numerics or {})), RESOLUTION, sut.name,
                     sut.make(), sut.params)
    sim.fluid = fluid.copy()
    _start(sim)
    return sim


def _start(sim):
    sim.t_end = math.inf
    sim.output_times = [0.0]
    sim.hook.sphbc_boundary_setup(sim=sim)
    sim.hook.sphbc_run_start(sim=sim)


def advance(sim, dt=None):
    """One step as :meth:`Simulation.run` takes it (``dt`` default: the adaptive one).
    Returns the divergence reason or None."""
    dt = sim.next_dt() if dt is None else dt
    sim.step(dt)
    sim.t += dt
    reason = sim.check_state()
    if reason is None:
        sim.hook.sphbc_step_end(sim=sim)
    return reason


def stage(sim):
    """Refresh the scheme's virtual particles for the current fluid as the first part of
    a rate evaluation does; return the ParticleSet from ``sphbc_boundary_sources``."""
    f = sim.fluid
    sim.fluid_grid = CellGrid(f.x, f.y, sim.support)
    sim.hook.sphbc_boundary_update(sim=sim)
    sources = sim.hook.sphbc_boundary_sources(sim=sim)
    return ParticleSet.empty() if sources is None else sources


def wall_forces(sim):
    """Accelerations the scheme's ``sphbc_boundary_forces`` adds to zero arrays."""
    stage(sim)
    ax, ay = np.zeros(sim.fluid.n), np.zeros(sim.fluid.n)
    sim.hook.sphbc_boundary_forces(sim=sim, ax=ax, ay=ay)
    return ax, ay


def fluid_fluid_rates(sim):
    """(drho, ax, ay) of the fluid-fluid sums alone (no virtual particles, no gravity)."""
    f = sim.fluid
    n = sim.numerics
    empty = np.zeros(0)
    drho, ax, ay = np.empty(f.n), np.empty(f.n), np.empty(f.n)
    fluid_rates(f.x, f.y, f.u, f.v, f.rho, f.p, f.m, CellGrid(f.x, f.y, sim.support).arrays,
                empty, empty, empty, empty, empty, empty, empty, empty, empty,
                CellGrid(empty, empty, sim.support).arrays, sim.h, sim.kernel_id, sim.c0,
                sim.rho0, sim.g, n["alpha"], n["alpha"], n["nu"], n["delta"],
                n["delta_hydrostatic"], n["negative_pressure"] == "clip-wall", drho, ax, ay)
    return drho, ax, ay


def supported_kinds(sut, kinds=GEOMETRY_KINDS):
    """The geometry kinds whose setup the scheme accepts (ConfigError: refused)."""
    ok = []
    for kind in kinds:
        fluid = _particles(np.array([6.3 * DX]), np.array([8.5 * DX]), np.zeros(1),
                           np.zeros(1), np.zeros(1), NUMERICS["c0_factor"].default * V_REF)
        try:
            simulation(sut, CANONICAL[kind], fluid)
        except ConfigError:
            continue
        ok.append(kind)
    if not ok:
        raise AssertionError(f"scheme {sut.name!r} refuses every test geometry "
                             f"({', '.join(kinds)}) at setup")
    return tuple(ok)


def _state(sim):
    f = sim.fluid
    return {k: getattr(f, k).copy() for k in ("x", "y", "u", "v", "rho", "p", "m", "id")}


# ------------------------------------------------------------------ properties
def no_crossing(sut, data):
    """No fluid particle crosses a wall over a multi-step run in which it is launched at
    the wall (:func:`launches`: any geometry, any wall point, 0.25-3 dx off, up to
    2 sqrt(gH), any angle within 85 degrees of the normal).  The run lasts until the
    normal speed would have carried the particle 2 (distance + 2h), at most
    8 dx / sqrt(gH); checked after every step; divergence guards relaxed (density 100 %,
    speed 100 sqrt(gH)), a divergence is a failure."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    launch_and_watch(sut, geometry, data.draw(launches(geometry), label="launch"))


def launch_and_watch(sut, geometry, launch):
    """The run of :func:`no_crossing` for one launch; AssertionError at the first step that
    ends with a particle behind a wall, or at a divergence."""
    sim = simulation(sut, geometry, launch.fluid, RELAXED_GUARDS)
    v_normal = launch.speed * math.cos(launch.angle)
    t_end = min(2.0 * (launch.distance + sim.support) / max(v_normal, 1e-9), 8 * DX / V_REF)
    while sim.t < t_end:
        reason = advance(sim)
        assert reason is None, f"run diverged ({reason}) at t = {sim.t:.4g} s: {launch.describe()}"
        f = sim.fluid
        behind = geometry.crossed(f.x, f.y)
        if behind.any():
            k = int(np.argmax(behind))
            _, _, dist = nearest_wall_points(f.x[k:k + 1], f.y[k:k + 1], geometry.walls)
            raise AssertionError(
                f"particle {int(f.id[k])} is {dist[0] / DX:.3g} dx behind a wall of the "
                f"{geometry.kind}, at ({f.x[k]:.4g}, {f.y[k]:.4g}) m, after step "
                f"{sim.step_count} (t = {sim.t:.4g} s): {launch.describe()}")


def still_water(sut, data):
    """Still water in a tank of length 2H (case ``hydrostatic`` as it is, velocities
    relaxed while t* < 3) at the fixed resolutions H/dx 10 and 20 keeps hydrostatic
    pressure: at t* = 5 the RMS of (p - rho0 g (eta - y)) / (rho0 g H) over the fluid is
    <= 3 % at both (twice the README's 1.5 % target at H/dx = 40), eta the fitted free
    surface mean(p / (rho0 g) + y).  Fixed cases, not drawn: every run measures the same."""
    errors = {}
    for resolution in STILL_WATER_RESOLUTIONS:
        case = build_case("hydrostatic", {"H": H, "tank_length": 2.0 * H})
        sim = Simulation(case, resolve(NUMERICS, {}), resolution, sut.name, sut.make(),
                         sut.params)
        _start(sim)
        t_end = STILL_WATER_TSTAR * math.sqrt(H / G)
        while sim.t < t_end:
            reason = advance(sim)
            assert reason is None, (f"still water diverged ({reason}) at t = {sim.t:.4g} s "
                                    f"(H/dx = {resolution})")
        f = sim.fluid
        eta = np.mean(f.p / (RHO0 * G) + f.y)
        errors[resolution] = float(np.sqrt(np.mean(((f.p - RHO0 * G * (eta - f.y))
                                                    / (RHO0 * G * H)) ** 2)))
    worst = max(errors.values())
    assert worst <= STILL_WATER_RMS, (
        f"hydrostatic RMS error {100 * worst:.2f} % > {100 * STILL_WATER_RMS:g} % at t* = "
        f"{STILL_WATER_TSTAR:g} (" + ", ".join(f"{100 * e:.2f} % at H/dx {r}"
                                              for r, e in errors.items()) + ", tank 2H)")


def _compare(a, b, what, mirror_x=None):
    """Max differences of two runs' states (b reflected back when mirror_x is given)."""
    order = np.argsort(b["id"])[np.searchsorted(np.sort(b["id"]), a["id"])]
    bx = b["x"][order] if mirror_x is None else mirror_x - b["x"][order]
    bu = b["u"][order] if mirror_x is None else -b["u"][order]
    worst = {"x": np.abs(a["x"] - bx).max() / DX,
             "y": np.abs(a["y"] - b["y"][order]).max() / DX,
             "u": np.abs(a["u"] - bu).max() / V_REF,
             "v": np.abs(a["v"] - b["v"][order]).max() / V_REF,
             "rho": np.abs(a["rho"] - b["rho"][order]).max() / RHO0}
    key = max(worst, key=worst.get)
    assert worst[key] <= SYMMETRY_TOL, (
        f"{what}: after up to {SYMMETRY_STEPS} steps {key} differs by {worst[key]:.3g} "
        f"(units dx, sqrt(gH), rho0; tolerance {SYMMETRY_TOL:g}); all: "
        + ", ".join(f"{k} {v:.2g}" for k, v in worst.items()))


def _lockstep(sims):
    """Step both runs with the first one's dt; return their states after 20 steps, or
    after the last step before both diverged (they must diverge at the same step, and not
    in the first :data:`SYMMETRY_MIN_STEPS`: a scheme that blows up at once compares two
    initial states, equal by construction)."""
    for _ in range(SYMMETRY_STEPS):
        before = [_state(sim) for sim in sims]
        dt = sims[0].next_dt()
        reasons = [advance(sim, dt) for sim in sims]
        if any(reasons):
            assert reasons[0] == reasons[1], (f"only one run diverged at step "
                                              f"{sims[0].step_count}: {reasons}")
            assert sims[0].step_count > SYMMETRY_MIN_STEPS, (
                f"both runs diverged ({reasons[0]}) at step {sims[0].step_count} of "
                f"{SYMMETRY_STEPS}, nothing to compare")
            return before
    return [_state(sim) for sim in sims]


def reflection_symmetry(sut, data):
    """Reflecting the whole problem left-right (walls and a random fluid state at least
    dx/2 from the walls, x -> L - x, u -> -u) reflects the result: after 20 steps (the
    same dt in both runs; guards relaxed; if they diverge, at the same step after step 10
    and compared before it) positions, velocities and densities agree to 1e-9 (dx,
    sqrt(gH), rho0)."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    fluid = data.draw(fluid_states(geometry, min_distance=0.5), label="fluid")
    mirrored = fluid.copy()
    mirrored.x = geometry.length - fluid.x
    mirrored.u = -fluid.u
    sims = [simulation(sut, geometry, fluid, RELAXED_GUARDS),
            simulation(sut, geometry.reflected(), mirrored, RELAXED_GUARDS)]
    _compare(*_lockstep(sims), f"reflected {geometry.kind}", mirror_x=geometry.length)


def permutation_invariance(sut, data):
    """Permuting the fluid particles' order (a random state at least dx/2 from the
    walls) does not change the result: after 20 steps (same dt; guards relaxed; if they
    diverge, at the same step after step 10 and compared before it) every particle,
    matched by id, agrees to 1e-9 (dx, sqrt(gH), rho0)."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    fluid = data.draw(fluid_states(geometry, min_distance=0.5), label="fluid")
    seed = data.draw(st.integers(0, 2 ** 32 - 1), label="permutation seed")
    shuffled = fluid.subset(np.random.default_rng(seed).permutation(fluid.n))
    sims = [simulation(sut, geometry, fluid, RELAXED_GUARDS),
            simulation(sut, geometry, shuffled, RELAXED_GUARDS)]
    _compare(*_lockstep(sims), f"permuted fluid in a {geometry.kind}")


def momentum(sut, data):
    """The scheme exchanges momentum with the fluid only near its walls: its contribution
    to the rates (total rate + g minus the fluid-fluid sums, which get no input from the
    scheme and whose own conservation is the core's test) is zero, to 1e-12 of the local
    rate, for every particle further than 2h from all walls."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    sim = simulation(sut, geometry, data.draw(fluid_states(geometry), label="fluid"))
    f = sim.fluid
    _, ax, ay = sim.evaluate_rates()
    _, fx, fy = fluid_fluid_rates(sim)
    _, _, dist = nearest_wall_points(f.x, f.y, geometry.walls)
    far = dist >= sim.support
    assume(far.any())
    wall = np.hypot(ax - fx, ay + sim.g - fy)[far]
    limit = 1e-12 * (np.hypot(fx, fy)[far] + sim.g)
    if (wall > limit).any():
        k = int(np.argmax(wall / limit))
        raise AssertionError(f"the scheme accelerates a particle {dist[far][k] / DX:.3g} dx from "
                             f"the nearest wall (> 2h) by {wall[k]:.3g} m/s^2")


def fluid_untouched(sut, data):
    """``sphbc_boundary_update`` and ``sphbc_boundary_sources`` leave ``sim.fluid`` as it
    was (every array bit for bit), as the contract says."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    sim = simulation(sut, geometry, data.draw(fluid_states(geometry), label="fluid"))
    before = _state(sim)
    stage(sim)
    after = _state(sim)
    changed = [k for k in before if not np.array_equal(before[k], after[k])]
    assert not changed, "sphbc_boundary_update changed sim.fluid: " + ", ".join(changed)


def repulsion(sut, data):
    """Wall forces (``sphbc_boundary_forces`` alone) vanish beyond their range, 2h from
    every wall (exactly zero), and point away from the wall: a . e >= 0 with e the unit
    vector from the nearest wall point to the particle (1 to 6 particles anywhere in the
    fluid region of any geometry, 0.05 dx to 5 dx off the walls)."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    count = data.draw(st.integers(1, 6), label="particles")
    rng = np.random.default_rng(data.draw(st.integers(0, 2 ** 32 - 1), label="seed"))
    xs, ys = [], []
    while len(xs) < count:
        x, y = rng.uniform(0.0, geometry.length), rng.uniform(0.0, 10 * DX)
        _, _, d = nearest_wall_points(x, y, geometry.walls)
        if geometry.contains(np.array([x]), np.array([y]))[0] and 0.05 * DX <= d[0] <= 5 * DX:
            xs.append(x)
            ys.append(y)
    z = np.zeros(count)
    sim = simulation(sut, geometry, _particles(np.array(xs), np.array(ys), z, z, z,
                                               NUMERICS["c0_factor"].default * V_REF))
    ax, ay = wall_forces(sim)
    px, py, dist = nearest_wall_points(sim.fluid.x, sim.fluid.y, geometry.walls)
    for k in range(count):
        where = (f"particle at ({xs[k]:.4g}, {ys[k]:.4g}) m, {dist[k] / DX:.3g} dx from the "
                 f"{geometry.kind}'s nearest wall")
        if dist[k] >= sim.support:
            assert ax[k] == 0.0 and ay[k] == 0.0, f"force {ax[k]:.3g}, {ay[k]:.3g} beyond 2h: {where}"
            continue
        ex, ey = (xs[k] - px[k]) / dist[k], (ys[k] - py[k]) / dist[k]
        along = ax[k] * ex + ay[k] * ey
        mag = math.hypot(ax[k], ay[k])
        assert along >= -1e-12 * mag, (f"force points towards the wall: a.e = {along:.3g} "
                                       f"m/s^2 of |a| = {mag:.3g}: {where}")


def _segments(geometry):
    out = []
    for wall in geometry.walls:
        for a, b in wall.segments:
            t, n, length = frame(a, b)
            out.append((a, t, n, length))
    return out


def mirror_images(sut, data):
    """Image schemes (virtual particles carrying the id of the fluid particle they
    mirror): every image lies across a wall segment's line at the same distance as its
    particle (or is the point image through a tank corner), mirroring it again gives the
    particle back (position and velocity, the image velocity being the free-slip
    reflection or the negation), it carries the particle's rho, p, m; and every fluid
    particle within 2h of a segment (projection on it) has an image across it."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    sim = simulation(sut, geometry, data.draw(fluid_states(geometry), label="fluid"))
    images = stage(sim)
    f = sim.fluid
    index_of = {int(i): k for k, i in enumerate(f.id)}
    segments = _segments(geometry)
    corners = [c for wall in geometry.walls for c, kind, _, _ in wall.vertices() if kind == CONCAVE]
    tol = 1e-9 * DX
    covered = set()
    for g in range(images.n):
        assert int(images.id[g]) in index_of, f"image {g} has id {int(images.id[g])}: no such fluid particle"
        k = index_of[int(images.id[g])]
        src = np.array([f.x[k], f.y[k]])
        img = np.array([images.x[g], images.y[g]])
        vel, ivel = np.array([f.u[k], f.v[k]]), np.array([images.u[g], images.v[g]])
        found = None
        for j, (a, t, n, length) in enumerate(segments):
            d = float((src - a) @ n)
            if np.abs(src - 2 * d * n - img).max() <= tol:
                found = ("segment", j, a, n, d)
                break
        if found is None:
            for c in corners:
                if np.abs(2 * c - src - img).max() <= tol:
                    found = ("corner", None, c, None, None)
        assert found is not None, (f"image of particle {int(f.id[k])} at ({img[0]:.5g}, {img[1]:.5g}) "
                                   f"is no reflection of ({src[0]:.5g}, {src[1]:.5g}) across a wall")
        assert images.rho[g] == f.rho[k] and images.p[g] == f.p[k] and images.m[g] == f.m[k], \
            f"image of particle {int(f.id[k])} does not carry its rho, p, m"
        if found[0] == "segment":
            _, j, a, n, d = found
            d_img = float((img - a) @ n)
            assert 0.0 <= d < sim.support and abs(d_img + d) <= tol, \
                f"image distance {d_img / DX:.4g} dx for a particle {d / DX:.4g} dx off the wall"
            twice = img - 2 * d_img * n
            slip = ivel - 2 * (ivel @ n) * n
            covered.add((k, j))
        else:
            c = found[2]
            twice = 2 * c - img
            slip = -ivel
        assert np.abs(twice - src).max() <= tol, "mirroring the image again misses the particle"
        back = [slip, -ivel]
        assert any(np.abs(b - vel).max() <= 1e-12 * (np.abs(vel).max() + V_REF) for b in back), \
            (f"image velocity ({ivel[0]:.4g}, {ivel[1]:.4g}) mirrored again is not the particle's "
             f"({vel[0]:.4g}, {vel[1]:.4g})")
    for j, (a, t, n, length) in enumerate(segments):
        d = (f.x - a[0]) * n[0] + (f.y - a[1]) * n[1]
        s = (f.x - a[0]) * t[0] + (f.y - a[1]) * t[1]
        near = np.nonzero((d >= 0) & (d < sim.support) & (s >= 0) & (s <= length))[0]
        missing = [int(k) for k in near if (int(k), j) not in covered]
        assert not missing, (f"fluid particle {int(f.id[missing[0]])}, {d[missing[0]] / DX:.3g} dx "
                             f"from a wall segment, has no image across it")


def _well_surrounded(sim, virtual):
    """Virtual particles with >= 6 fluid neighbours within 2h spread in both directions
    (smallest eigenvalue of their position covariance >= (0.2 dx)^2)."""
    nb = sim.fluid_grid.query(virtual.x, virtual.y)
    f = sim.fluid
    ok = np.zeros(virtual.n, bool)
    has_any = np.diff(nb.start) > 0
    for k in range(virtual.n):
        js = nb.of(k)
        if js.size < 6:
            continue
        cov = np.cov(np.vstack([f.x[js], f.y[js]]))
        ok[k] = np.linalg.eigvalsh(cov)[0] >= (0.2 * DX) ** 2
    return ok, has_any


def constant_fields(sut, data):
    """Interpolating schemes: with constant fluid rho and p every virtual particle that
    has fluid within 2h carries exactly those values (relative 1e-10): Shepard
    interpolation reproduces constants."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    fluid = data.draw(fluid_states(geometry), label="fluid")
    p0 = data.draw(st.floats(100.0, 1e4), label="p")
    fluid.p = np.full(fluid.n, p0)
    fluid.rho = density_array(fluid.p, RHO0, NUMERICS["c0_factor"].default * V_REF)
    sim = simulation(sut, geometry, fluid)
    virtual = stage(sim)
    _, has_any = _well_surrounded(sim, virtual)
    assert has_any.any(), "no virtual particle has fluid within 2h"
    err_p = np.abs(virtual.p[has_any] - p0).max() / p0
    err_rho = np.abs(virtual.rho[has_any] - fluid.rho[0]).max() / fluid.rho[0]
    assert max(err_p, err_rho) <= ROUND_OFF, (f"constant field not reproduced: max relative "
                                              f"error p {err_p:.3g}, rho {err_rho:.3g}")


def linear_fields(sut, data):
    """Interpolating schemes with first-order MLS: with p and rho linear in x, y over the
    fluid, every virtual particle with a well-spread fluid neighbourhood (>= 6 fluid
    particles within 2h, not on one line) carries the linear field at its own position
    to 1e-6 of the field's change over one h."""
    geometry = data.draw(wall_geometries(supported_kinds(sut)), label="geometry")
    fluid = data.draw(fluid_states(geometry), label="fluid")
    gx = data.draw(st.floats(-1e4, 1e4), label="dp/dx")
    gy = data.draw(st.floats(-1e4, 1e4), label="dp/dy")
    assume(abs(gx) + abs(gy) > 10.0)
    p0 = 1e4
    fluid.p = p0 + gx * fluid.x + gy * fluid.y
    fluid.rho = RHO0 + 1e-3 * (fluid.p - p0)
    sim = simulation(sut, geometry, fluid)
    virtual = stage(sim)
    ok, _ = _well_surrounded(sim, virtual)
    assert ok.any(), "no virtual particle has a well-spread fluid neighbourhood"
    exact = p0 + gx * virtual.x + gy * virtual.y
    err = np.abs(virtual.p - exact)[ok] / ((abs(gx) + abs(gy)) * sim.h)
    worst = int(np.argmax(err))
    bad = np.count_nonzero(err > 1e-6)
    assert bad == 0, (f"linear field not reproduced at {bad} of {ok.sum()} well-surrounded "
                      f"virtual particles: worst error {err[worst]:.3g} of the change over h, "
                      f"at ({virtual.x[ok][worst]:.4g}, {virtual.y[ok][worst]:.4g}) m")


# ------------------------------------------------------------------ the catalogue
@dataclass(frozen=True)
class Property:
    """A conformance property: ``check(sut, data)`` draws from hypothesis ``data``."""

    name: str
    check: object
    examples: int          # at the ci profile's 25 max_examples
    default: bool = True   # part of default_properties (where ``needs_hook`` is met)
    needs_hook: str = ""

    @property
    def summary(self):
        return " ".join(self.check.__doc__.split())


PROPERTIES = {p.name: p for p in (
    Property("no_crossing", no_crossing, 20),
    Property("still_water", still_water, 1),
    Property("reflection_symmetry", reflection_symmetry, 10),
    Property("permutation_invariance", permutation_invariance, 10),
    Property("momentum", momentum, 15),
    Property("fluid_untouched", fluid_untouched, 10),
    Property("repulsion", repulsion, 25, needs_hook="sphbc_boundary_forces"),
    Property("mirror_images", mirror_images, 15, default=False),
    Property("constant_fields", constant_fields, 10, default=False),
    Property("linear_fields", linear_fields, 10, default=False),
)}


def default_properties(scheme, params=None):
    """Names of the properties :func:`check_scheme` runs by default for this scheme:
    every default one, ``repulsion`` only where the scheme implements
    ``sphbc_boundary_forces``.  ``mirror_images`` (image schemes), ``constant_fields`` and
    ``linear_fields`` (schemes interpolating fluid values) are opt-in."""
    hooks = boundary_hooks_of(scheme_under_test(scheme, params).make())
    return [p.name for p in PROPERTIES.values()
            if p.default and (not p.needs_hook or p.needs_hook in hooks)]


def _examples(prop, max_examples):
    if max_examples is not None:
        return int(max_examples)
    return max(1, round(prop.examples * settings.default.max_examples / 25))


@contextmanager
def module_independent_examples():
    """While the kit runs, hypothesis draws no constants from the loaded local modules.

    Hypothesis mixes into its draws, now and then, constants it finds in the source of
    every local module imported so far, so a derandomised property's examples depend on
    which modules (test files) were loaded before it: a finding measured with one test
    file failed to replay in the whole suite.  Without them the examples depend on the
    property and the scheme only.  (This reaches into hypothesis' internal providers
    module; if it moves, the examples are drawn as hypothesis draws them.)"""
    try:
        from hypothesis.internal.conjecture import providers
        local, cache, empty = (providers._get_local_constants, providers.CONSTANTS_CACHE,
                               providers.Constants())
    except (ImportError, AttributeError):
        yield
        return
    providers._get_local_constants = lambda: empty
    cache.cache.clear()
    try:
        yield
    finally:
        providers._get_local_constants = local
        cache.cache.clear()


def check_property(scheme, name, params=None, *, max_examples=None):
    """Run one property of :data:`PROPERTIES` against the scheme as a hypothesis test
    (derandomised, no deadline); raises the falsifying example's AssertionError."""
    if name not in PROPERTIES:
        raise ValueError(f"unknown property {name!r}; known: " + ", ".join(PROPERTIES))
    prop = PROPERTIES[name]
    sut = scheme_under_test(scheme, params)

    @settings(max_examples=_examples(prop, max_examples), deadline=None, derandomize=True,
              database=None, print_blob=False, phases=PHASES,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                     HealthCheck.data_too_large])
    @given(data=st.data())
    def run(data):
        prop.check(sut, data)

    run.__name__ = f"{name}[{sut.name}]"
    with module_independent_examples():
        run()


def check_scheme(scheme, params=None, *, properties=None, max_examples=None):
    """Run the conformance properties (default: :func:`default_properties`) against a
    registered scheme name or a factory with ``params``.  Raises one AssertionError
    listing every property that failed, each with its first line of explanation."""
    names = default_properties(scheme, params) if properties is None else list(properties)
    failures = []
    for name in names:
        try:
            check_property(scheme, name, params, max_examples=max_examples)
        except AssertionError as exc:
            failures.append(f"{name}: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}")
    if failures:
        raise AssertionError(f"scheme {scheme_under_test(scheme, params).name!r} fails "
                             f"{len(failures)} of {len(names)} properties: " + "; ".join(failures))
