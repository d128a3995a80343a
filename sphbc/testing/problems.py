"""The kit's small problems: its sizes and tolerances, the scheme under test, the wall
geometries (box, step, block) and the simulations built on them."""
import math
from dataclasses import dataclass, field

import numpy as np

from ..cases.case import Case
from ..core.constants import G, RHO0
from ..core.eos import density_array
from ..errors import ConfigError
from ..geometry.walls import Wall, piece_foot, rectangle, tank
from ..core.neighbours import CellGrid
from ..core.numerics import NUMERICS, central_laminar
from ..contract.params import resolve
from ..contract.particles import ParticleSet
from ..core.physics import fluid_rates
from ..contract.registry import FEATURES, load_schemes
from ..core.solver import Simulation


H = 0.6
RESOLUTION = 10
DX = H / RESOLUTION
V_REF = math.sqrt(G * H)
GEOMETRY_KINDS = ("box", "step", "block")
WALL_HEIGHT = 30 * DX  # high enough that nothing launched at 2 sqrt(gH) flies over a wall

CROSSING_TOL = 1e-9 * DX          # a particle this far behind a wall line has crossed it


# ------------------------------------------------------------------ the scheme
@dataclass
class SchemeUnderTest:
    """A scheme factory with resolved parameters; :meth:`make` returns a fresh plugin.
    ``features``: the :data:`sphbc.contract.registry.FEATURES` it declares (the
    properties that need one apply only where it is declared)."""

    name: str
    factory: object
    params: dict = field(default_factory=dict)
    features: frozenset = frozenset()

    def make(self):
        return self.factory(**self.params)


def _features(features):
    features = frozenset(features)
    unknown = sorted(features - set(FEATURES))
    if unknown:
        raise ValueError(f"unknown feature {unknown[0]!r}; features are " + ", ".join(FEATURES))
    return features


def registered_features(factory):
    """The features the registry declares for ``factory`` (the entry, or entries, whose
    factory it is: where several, what all of them declare); none when it is not
    registered."""
    found = [info.features for info in load_schemes().values() if info.factory is factory]
    return frozenset.intersection(*found) if found else frozenset()


def scheme_under_test(scheme, params=None, features=None):
    """A registered scheme name or a factory (+ its parameters) as a SchemeUnderTest.
    Its features: ``features`` where given, else the registry's (a name's entry, or the
    entry whose factory it is: :func:`registered_features`); a factory the registry does
    not know declares none unless ``features`` names them."""
    if isinstance(scheme, SchemeUnderTest):
        if features is None:
            return scheme
        return SchemeUnderTest(scheme.name, scheme.factory, scheme.params, _features(features))
    if isinstance(scheme, str):
        schemes = load_schemes()
        if scheme not in schemes:
            raise ValueError(f"scheme {scheme!r} is not registered; known: "
                             + ", ".join(sorted(schemes)))
        info = schemes[scheme]
        return SchemeUnderTest(scheme, info.factory,
                               resolve(info.params, dict(params or {}), prefix="scheme."),
                               info.features if features is None else _features(features))
    if not callable(scheme):
        raise TypeError(f"scheme must be a registered name or a factory, not {scheme!r}")
    return SchemeUnderTest(getattr(scheme, "__name__", "scheme-under-test"), scheme,
                           dict(params or {}),
                           registered_features(scheme) if features is None
                           else _features(features))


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
        straight up beyond its open top) and outside every obstacle (an arc's inside by
        its exact circle)."""
        pts = self.walls[0].points
        top = 1e3 * self.height
        container = np.vstack([[pts[0, 0], top], pts, [pts[-1, 0], top]])
        inside = _in_polygon(x, y, container)
        for obstacle in self.walls[1:]:
            inside &= ~_inside_obstacle(x, y, obstacle)
        return inside

    def crossed(self, x, y):
        """True where a point below the container's top lies behind a wall by more than
        round-off (a particle thrown out over the top of the walls has not crossed one)."""
        _, _, dist = nearest_wall_points(x, y, self.walls)
        return ~self.contains(x, y) & (dist > CROSSING_TOL) & (np.asarray(y) < self.height)

    def reflected(self):
        """The left-right mirror image x -> length - x (point order reversed, so the
        normals still point into the fluid; an arc's centre mirrored, its sense kept: the
        mirror and the reversal each flip it)."""
        walls = []
        for w in self.walls:
            pts = w.points[::-1].copy()
            pts[:, 0] = self.length - pts[:, 0]
            arcs = None
            if w.arcs is not None:
                # segment k of the reversed wall is segment n - 1 - k of the original (a
                # closed wall's closing segment runs from its last point to its first)
                order = (list(range(len(w.arcs) - 2, -1, -1)) + [len(w.arcs) - 1]
                         if w.closed else list(range(len(w.arcs) - 1, -1, -1)))
                arcs = tuple(None if w.arcs[k] is None else
                             (self.length - w.arcs[k][0], w.arcs[k][1], w.arcs[k][2])
                             for k in order)
            walls.append(Wall(pts, closed=w.closed, name=w.name, arcs=arcs))
        return Geometry(self.kind, walls, self.length, self.height)


def _inside_obstacle(x, y, wall):
    """Inside the closed ``wall``, arcs by their exact circles: inside the polygon of its
    vertices, toggled (even-odd) in each arc's circular segment -- the disk on the arc's
    side of its chord, which the polygon lacks where the arc bulges out and has where it
    bows in."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    pieces = wall.pieces()
    inside = _in_polygon(x, y, np.array([np.asarray(a, float) for a, _, _ in pieces]))
    for a, b, arc in pieces:
        if arc is None:
            continue
        in_disk = (x - arc.cx) ** 2 + (y - arc.cy) ** 2 < arc.radius ** 2
        (ax, ay), (bx, by) = np.asarray(a, float), np.asarray(b, float)
        if math.hypot(bx - ax, by - ay) <= 1e-12 * arc.radius:  # a full circle
            inside ^= in_disk
            continue
        mx, my = (float(v) for v in arc.point(0.5 * arc.length))
        side = (bx - ax) * (my - ay) - (by - ay) * (mx - ax)
        inside ^= in_disk & (((bx - ax) * (y - ay) - (by - ay) * (x - ax)) * side > 0.0)
    return inside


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
    """Nearest point on any wall segment or arc to each point: (px, py, distance)."""
    x = np.atleast_1d(np.asarray(x, float))
    y = np.atleast_1d(np.asarray(y, float))
    best = np.full(x.shape, np.inf)
    px, py = np.zeros(x.shape), np.zeros(x.shape)
    for wall in walls:
        for a, b, arc in wall.pieces():
            qx, qy, d = piece_foot(x, y, a, b, arc)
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


def _particles(x, y, u, v, p, c0):
    return ParticleSet(x, y, u, v, density_array(p, RHO0, c0), p, np.full(len(x), RHO0 * DX * DX))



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
                n["delta_hydrostatic"], n["negative_pressure"] == "clip-wall", drho, ax, ay,
                -1.0, central_laminar(n))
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


