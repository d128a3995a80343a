"""Time integration and the numerics options that change a step: free fall under every
integrator, density re-initialisation, the negative-pressure policies."""
import numpy as np
import pytest

from sphbc import api, hookimpl
from sphbc.eos import pressure_array
from sphbc.numerics import NUMERICS


@pytest.mark.parametrize("integrator", NUMERICS["integrator"].choices)
def test_lone_particle_falls_freely(integrator):
    """A lone particle far from every wall (1.5 m above the dam-break tank's floor, 1.6 m
    from its side walls) follows x0 + u0 t, y0 - g t^2 / 2 to round-off under each
    integrator: both are exact for a constant acceleration; its density stays rho0."""
    sim, _ = api.prepare("dambreak", "mirror", 8, settings={"integrator": integrator})
    sim.fluid = sim.fluid.subset(np.array([0]))
    f = sim.fluid
    x0, y0, u0 = 1.6, 1.5, 0.3
    f.x[:], f.y[:], f.u[:], f.v[:], f.rho[:], f.p[:] = x0, y0, u0, 0.0, sim.rho0, 0.0
    assert sim.run(0.2, 0.05) == "completed"
    t = sim.t
    assert t == pytest.approx(0.2, abs=1e-12) and sim.step_count > 100
    f = sim.fluid
    assert abs(f.y[0] - (y0 - 0.5 * sim.g * t * t)) <= 1e-12 * sim.step_count
    assert abs(f.v[0] + sim.g * t) <= 1e-12 * sim.step_count
    assert abs(f.x[0] - (x0 + u0 * t)) <= 1e-12 * sim.step_count
    assert f.u[0] == u0 and f.rho[0] == sim.rho0


def _steps(reinit, noise, steps=3):
    """The still tank (H/dx 8) with ``noise`` relative density noise, re-initialised
    (``reinit``) every third step: the density after each of ``steps`` steps of 0.5 ms."""
    sim, _ = api.prepare("hydrostatic", "mirror", 8, settings={"reinit": reinit,
                                                               "reinit_every": 3})
    f = sim.fluid
    f.rho = f.rho * (1.0 + noise * np.random.default_rng(1).normal(0.0, 1.0, f.n))
    f.p = pressure_array(f.rho, sim.rho0, sim.c0)
    sim.hook.sphbc_boundary_setup(sim=sim)
    out = []
    for _ in range(steps):
        sim.step(0.0005)
        sim.t += 0.0005
        out.append(sim.fluid.rho.copy())
    interior = ((f.x > 3 * sim.dx) & (f.x < sim.case.tank_length - 3 * sim.dx)
                & (f.y > 3 * sim.dx) & (f.y < sim.H - 3 * sim.dx))
    return out, interior


@pytest.mark.parametrize("method", ["shepard", "mls"])
def test_density_reinitialisation_smooths_on_its_steps_only(method):
    """reinit = shepard | mls, reinit_every = 3: the first two steps are bit for bit those
    without re-initialisation; the third replaces the density by its kernel average, which
    cuts 0.1 % particle noise in the interior (against the run without noise) by more than
    half (measured: to 26 % with either method), and leaves the smooth hydrostatic density
    there within 1e-5 rho0 (measured 1e-6)."""
    plain, interior = _steps("none", 1e-3)
    smoothed, _ = _steps(method, 1e-3)
    clean, _ = _steps("none", 0.0)
    clean_reinit, _ = _steps(method, 0.0)
    for k in range(2):
        np.testing.assert_array_equal(smoothed[k], plain[k], err_msg=f"step {k + 1}")
    assert not np.array_equal(smoothed[2], plain[2])
    noise_plain = np.std((plain[2] - clean[2])[interior])
    noise_reinit = np.std((smoothed[2] - clean[2])[interior])
    assert noise_reinit < 0.5 * noise_plain, (noise_reinit, noise_plain)
    assert np.abs(clean_reinit[2] - clean[2])[interior].max() < 1e-5 * 1000.0


class PressureWatch:
    """Observer: the smallest fluid and virtual pressures seen after any step."""

    def __init__(self):
        self.fluid_min = np.inf
        self.virtual_min = np.inf
        self.eos_mismatch = 0.0

    @hookimpl
    def sphbc_step_end(self, sim):
        f = sim.fluid
        self.fluid_min = min(self.fluid_min, float(f.p.min()))
        if sim.virtual.n:
            self.virtual_min = min(self.virtual_min, float(sim.virtual.p.min()))
        eos = pressure_array(f.rho, sim.rho0, sim.c0)
        if sim.numerics["negative_pressure"] == "clip":
            eos = np.maximum(eos, 0.0)
        self.eos_mismatch = max(self.eos_mismatch, float(np.abs(f.p - eos).max()))


@pytest.mark.parametrize("policy", ["keep", "clip"])
def test_negative_pressure_keep_and_clip(policy):
    """A short dam break (H/dx 8, 0.05 s, mirror, whose images carry the fluid's p): the
    fluid goes into tension near the free surface.  keep: negative fluid and image
    pressures occur; clip: no fluid pressure below 0 after any step; both: p is the EOS of
    rho (clipped at 0 for clip) to round-off."""
    watch = PressureWatch()
    sim, _ = api.prepare("dambreak", "mirror", 8, settings={"negative_pressure": policy},
                         observers=(watch,))
    assert sim.run(0.05, 0.01) == "completed"
    assert watch.eos_mismatch <= 1e-9 * sim.rho0 * sim.g * sim.H
    if policy == "keep":
        assert watch.fluid_min < 0.0 and watch.virtual_min < 0.0
    else:
        assert watch.fluid_min >= 0.0 and watch.virtual_min >= 0.0
