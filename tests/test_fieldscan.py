"""sphbc.fieldscan: the jitted reductions equal the numpy expressions they replace."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sphbc.fieldscan import DENSITY, NAN, OK, SPEED, max_norm, state_problem

RHO0 = 1000.0


def numpy_check(x, y, u, v, rho, max_speed, max_density_change):
    """Simulation.check_state as numpy expressions (the code before sphbc.fieldscan)."""
    if not all(np.isfinite(a).all() for a in (x, y, u, v, rho)):
        return NAN
    if x.size and np.sqrt((u ** 2 + v ** 2).max()) > max_speed:
        return SPEED
    if x.size and np.abs(rho / RHO0 - 1.0).max() > max_density_change:
        return DENSITY
    return OK


@settings(deadline=None)
@given(n=st.integers(0, 200), seed=st.integers(0, 2 ** 31), scale=st.floats(1e-3, 1e3),
       bad=st.sampled_from([None, np.nan, np.inf, -np.inf]), field=st.integers(0, 4),
       max_speed=st.floats(0.0, 5.0), max_density_change=st.floats(0.0, 0.2))
def test_reductions_equal_numpy(n, seed, scale, bad, field, max_speed, max_density_change):
    rng = np.random.default_rng(seed)
    x, y, u, v = (scale * rng.normal(size=n) for _ in range(4))
    rho = RHO0 * (1 + 0.1 * rng.normal(size=n))
    fields = [x, y, u, v, rho]
    if bad is not None and n:
        fields[field][rng.integers(n)] = bad
    x, y, u, v, rho = fields
    want = float(np.sqrt((u ** 2 + v ** 2).max())) if n else 0.0
    got = max_norm(u, v)
    if bad is None or field not in (2, 3):
        assert got == want  # to the bit
    assert state_problem(x, y, u, v, rho, RHO0, max_speed, max_density_change) == \
        numpy_check(x, y, u, v, rho, max_speed, max_density_change)
