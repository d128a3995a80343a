"""The standard properties a boundary scheme is checked for (:data:`PROPERTIES`), each
a function of the scheme under test and hypothesis' ``data``, and which apply to a scheme
(:func:`default_properties`)."""
import math
from dataclasses import dataclass

import numpy as np

try:
    from hypothesis import assume
    from hypothesis import strategies as st
except ImportError as exc:  # pragma: no cover - the message is the documentation
    raise ImportError("sphbc.testing needs hypothesis: pip install 'hypothesis>=6.80' "
                      "(or sphbc[test])") from exc

from ..cases.builtin import build_case
from ..core.constants import RHO0
from ..core.eos import density_array
from ..geometry.walls import CONCAVE, frame
from ..core.numerics import NUMERICS
from ..contract.registry import boundary_hooks_of
from .couette import COUETTE_TVISC, couette_run
from .curved import cylinder_tanks, no_crossing_curved, still_water_curved
from .runs import RELAXED_GUARDS, STILL_WATER_TSTAR, hydrostatic_rms, launch_and_watch
from .problems import (advance, DX, fluid_fluid_rates, H, nearest_wall_points, _particles,
                       scheme_under_test, simulation, stage, _state,
                       supported_kinds, V_REF, wall_forces)
from .strategies import couette_starts, fluid_states, launches, wall_geometries

# tolerances, stated once (the guide and the report quote them)
STILL_WATER_RESOLUTIONS = (10, 20)  # H/dx of the still-water cases
STILL_WATER_RMS = 0.03            # RMS of (p - rho0 g (eta - y)) / (rho0 g H)
SYMMETRY_STEPS = 20
SYMMETRY_MIN_STEPS = 10           # a divergence at or before this step fails the symmetry checks
SYMMETRY_TOL = 1e-9               # in units of dx, sqrt(gH) and rho0
ROUND_OFF = 1e-10                 # relative, momentum sums and reproduced fields
WALL_VELOCITY_TOL = 0.02          # max |row-mean u - series| / |U| of the Couette start-up
WALL_VELOCITY_DRAG = 0.5          # the row next to the moving plate: u / U at least this
WALL_VELOCITY_FEATURES = frozenset({"no-slip", "wall-velocity", "periodic"})
CURVED_FEATURES = frozenset({"curved-walls"})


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


def still_water(sut, data):
    """Still water in a tank of length 2H (case ``hydrostatic`` as it is, velocities
    relaxed while t* < 3) at the fixed resolutions H/dx 10 and 20 keeps hydrostatic
    pressure: at t* = 5 the RMS of (p - rho0 g (eta - y)) / (rho0 g H) over the fluid is
    <= 3 % at both (twice the README's 1.5 % target at H/dx = 40), eta the fitted free
    surface mean(p / (rho0 g) + y).  Fixed cases, not drawn: every run measures the same."""
    errors = {}
    for resolution in STILL_WATER_RESOLUTIONS:
        case = build_case("hydrostatic", {"H": H, "tank_length": 2.0 * H})
        errors[resolution] = hydrostatic_rms(sut, case, {}, resolution, "still water")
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
    _reflected_runs(sut, data, wall_geometries(supported_kinds(sut)))


def reflection_symmetry_curved(sut, data):
    """:func:`reflection_symmetry` in a tank with a submerged cylinder (radius 1.5-4 dx,
    :func:`sphbc.testing.curved.cylinder_tanks`): the reflected circle is walked from
    another point, so the scheme's particles on it must not depend on where it starts."""
    _reflected_runs(sut, data, cylinder_tanks())


def _reflected_runs(sut, data, geometries):
    """The two runs of :func:`reflection_symmetry` in a geometry drawn from ``geometries``."""
    geometry = data.draw(geometries, label="geometry")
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


def wall_velocity(sut, data):
    """The scheme imposes a wall's own velocity (schemes declaring no-slip, wall-velocity
    and periodic): a Couette start-up (the ``couette`` case cut down by
    :mod:`sphbc.testing.couette`: no gravity, no-slip, nu = 0.01 m^2/s, Re = 0.0125, the
    smallest period the core allows, 6 dx) -- the top or the bottom plate set sliding at
    +U or -U from rest, 8, 10 or 12 particles across, cubic spline or Wendland kernel --
    run to t nu / W^2 = 0.2 (243-546 steps).  There the row next to the moving plate moves
    the plate's way at >= 0.5 U (the series: 0.92-0.95 U; a scheme that ignores the wall
    velocity leaves the fluid at rest), and the particles' u averaged over rows of height
    dx is within 2 % of U of the series (sphbc.analysis.exact.couette) in every row.  Why
    2 %: adami, marrone, mirror and liu-shao miss the series by 0.19-0.51 % with the
    cubic spline and 0.85-1.12 % with Wendland (its viscous lattice sum is 3.7 % short);
    dbc and mdbc (the wall particles at v_w in the sums: a no-slip wall 0.57 dx behind the
    wall line) by 5.8-8.8 %, first order in dx: 2 % is twice the worst pass and a third of
    the least of those misses."""
    start = data.draw(couette_starts(), label="start")
    run = couette_run(sut, start, COUETTE_TVISC)
    where = f"at t nu / W^2 = {COUETTE_TVISC:g}: {start.describe()}"
    k = run.first
    follows = run.u[k] / run.U
    assert follows >= WALL_VELOCITY_DRAG, (
        f"the fluid does not follow the moving plate: the row next to it moves at "
        f"{follows:.3f} U (the series: {run.exact[k] / run.U:.3f} U, at least "
        f"{WALL_VELOCITY_DRAG:g} U the plate's way) {where}")
    errors = np.abs(run.errors)
    worst = int(np.argmax(errors))
    row = int(round(abs(run.y[worst] - run.y[k]) / run.dx)) + 1
    assert errors[worst] <= WALL_VELOCITY_TOL, (
        f"row-averaged u misses the Couette series by {100 * errors[worst]:.2f} % of U > "
        f"{100 * WALL_VELOCITY_TOL:g} % (in row {row} of {run.y.size} counted from the "
        f"moving plate; row 1 {100 * run.errors[k]:+.2f} %) {where}")


# ------------------------------------------------------------------ the catalogue
@dataclass(frozen=True)
class Property:
    """A conformance property: ``check(sut, data)`` draws from hypothesis ``data``."""

    name: str
    check: object
    examples: int          # at the ci profile's 25 max_examples
    default: bool = True   # part of default_properties (where ``needs_hook`` is met)
    needs_hook: str = ""
    needs_features: frozenset = frozenset()  # default only where the scheme declares them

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
    Property("wall_velocity", wall_velocity, 6, needs_features=WALL_VELOCITY_FEATURES),
    Property("no_crossing_curved", no_crossing_curved, 5, needs_features=CURVED_FEATURES),
    Property("still_water_curved", still_water_curved, 1, needs_features=CURVED_FEATURES),
    Property("reflection_symmetry_curved", reflection_symmetry_curved, 3,
             needs_features=CURVED_FEATURES),
)}


def default_properties(scheme, params=None, features=None):
    """Names of the properties :func:`check_scheme` runs by default for this scheme:
    every default one, ``repulsion`` only where the scheme implements
    ``sphbc_boundary_forces``, ``wall_velocity`` only where it declares the features
    no-slip, wall-velocity and periodic (a registered scheme's, or ``features``:
    :func:`scheme_under_test`).  ``mirror_images`` (image schemes), ``constant_fields`` and
    ``linear_fields`` (schemes interpolating fluid values) are opt-in."""
    sut = scheme_under_test(scheme, params, features)
    hooks = boundary_hooks_of(sut.make())
    return [p.name for p in PROPERTIES.values()
            if p.default and (not p.needs_hook or p.needs_hook in hooks)
            and p.needs_features <= sut.features]
