"""studies/trace_divergence.py: the traced particle is the one that stopped the run."""
import numpy as np

from sphbc import api

GUARD = 0.01  # 4 times the column's initial compression at H/dx 8 (0.23 %)


def test_trace_ends_on_the_particle_past_the_guard(capsys, study_script):
    """With the density guard lowered to 1 % the small dam break runs on (it starts 0.23 %
    compressed) until the surge tip hits the right wall at about t = 0.69 s (t* = 2.8); the
    last traced record is that particle, past the guard, within 2h of the right wall, and
    the status names the same time."""
    sim, _ = api.prepare("dambreak", "mirror", 8, settings={"max_density_change": GUARD})
    assert np.abs(sim.fluid.rho / sim.rho0 - 1.0).max() < GUARD / 2
    trace = study_script("trace_divergence")
    trace.main(["dambreak", "--scheme", "mirror", "--resolution", "8", "--t-end", "0.8",
                "--set", f"max_density_change={GUARD}", "--threshold", "0.005"])
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("dambreak/mirror H/dx 8: diverged: density at t=")
    stop_time = float(out[0].rsplit("t=", 1)[1])
    assert stop_time > 0.5  # the front reaches the right wall at t* ~ 2.3
    last = [c.strip() for c in out[-2].split("|")]
    assert abs(float(last[0]) - stop_time) < 1e-5
    assert abs(float(last[2])) > GUARD
    x = float(last[4].split(",")[0])
    assert sim.case.tank_length - x < sim.support
    assert out[-1].startswith("largest |rho/rho0 - 1| traced:")
