"""Hypothesis strategies of the kit, public for a scheme author's own properties: wall
geometries, blocks of particles, fluid states and launches at a wall."""
import math
from dataclasses import dataclass

import numpy as np

try:
    from hypothesis import assume
    from hypothesis import strategies as st
except ImportError as exc:  # pragma: no cover - the message is the documentation
    raise ImportError("sphbc.testing needs hypothesis: pip install 'hypothesis>=6.80' "
                      "(or sphbc[test])") from exc

from ..core.constants import G, RHO0
from ..geometry.walls import frame
from ..core.numerics import NUMERICS
from ..contract.particles import ParticleSet
from .couette import COUETTE_KERNELS, COUETTE_RESOLUTIONS, CouetteStart, PLATES
from .problems import (block, box, DX, GEOMETRY_KINDS, nearest_wall_points, _particles, step,
                       V_REF)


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
    return launched(geometry, target, n, t, distance, s, d, speed, angle)


def launched(geometry, target, n, t, distance, s, d, speed, angle):
    """The :class:`Launch` of the block offsets (s along ``t``, d along ``n``) placed
    ``distance`` off the wall point ``target`` (unit normal ``n`` into the fluid, tangent
    ``t``), its particles in the fluid and 0.2 dx clear of every wall (hypothesis assumes
    one is), moving at ``speed`` ``angle`` off -n towards the wall, in still air."""
    x = target[0] + s * t[0] + (distance + d) * n[0]
    y = target[1] + s * t[1] + (distance + d) * n[1]
    _, _, dist = nearest_wall_points(x, y, geometry.walls)
    keep = geometry.contains(x, y) & (dist >= 0.2 * DX)
    assume(keep.any())
    x, y = x[keep], y[keep]
    vel = speed * (-math.cos(angle) * np.asarray(n) + math.sin(angle) * np.array([n[1], -n[0]]))
    z = np.zeros(x.size)
    fluid = ParticleSet(x, y, z + vel[0], z + vel[1], z + RHO0, z.copy(),
                        np.full(x.size, RHO0 * DX * DX))
    return Launch(fluid, tuple(target), tuple(n), distance, speed, angle)


@st.composite
def couette_starts(draw, resolutions=COUETTE_RESOLUTIONS, kernels=COUETTE_KERNELS):
    """A Couette start-up (:class:`sphbc.testing.couette.CouetteStart`): the top or the
    bottom plate set sliding, along +x or -x, at one of ``resolutions`` particles across,
    with one of ``kernels``."""
    return CouetteStart(draw(st.sampled_from(PLATES)), draw(st.sampled_from((1, -1))),
                        draw(st.sampled_from(tuple(resolutions))),
                        draw(st.sampled_from(tuple(kernels))))
