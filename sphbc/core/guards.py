"""One-pass reductions over the fluid state that the step needs (numba).

The time-step bound (largest speed and acceleration, docs/physics.md "Time step") and the
divergence guard read every particle once per step; as numpy expressions they would cost a
temporary array and a dispatch per operation.  The loops below do the same float operations
element by element (numba contracts no multiply-add), and a maximum does not depend on the
order it is taken in, so they return the numpy expressions' values to the bit
(tests/test_fieldscan.py).
"""
import numpy as np
from numba import njit

OK, NAN, SPEED, DENSITY = 0, 1, 2, 3
REASONS = {NAN: "nan", SPEED: "speed", DENSITY: "density"}


@njit(cache=True)
def max_norm(a, b):
    """sqrt(max(a^2 + b^2)) over the particles; 0 for none (``np.sqrt((a**2 + b**2).max())``)."""
    m = 0.0
    for k in range(a.shape[0]):
        s = a[k] * a[k] + b[k] * b[k]
        if s > m:
            m = s
    return np.sqrt(m)


@njit(cache=True)
def state_problem(x, y, u, v, rho, rho0, max_speed, max_density_change):
    """The divergence guard: NAN if any of x, y, u, v, rho is not finite, else SPEED if
    sqrt(u^2 + v^2) > max_speed for a particle, else DENSITY if |rho / rho0 - 1| >
    max_density_change for one, else OK (the order of :meth:`Simulation.check_state`)."""
    n = x.shape[0]
    for k in range(n):
        if not (np.isfinite(x[k]) and np.isfinite(y[k]) and np.isfinite(u[k])
                and np.isfinite(v[k]) and np.isfinite(rho[k])):
            return NAN
    if n and max_norm(u, v) > max_speed:
        return SPEED
    for k in range(n):
        if abs(rho[k] / rho0 - 1.0) > max_density_change:
            return DENSITY
    return OK
