"""A stand-in for the solver's listed sums that checks, at every rate evaluation, that they
equal the plain cell-grid sums of a fresh search to round-off (tests/test_verlet.py,
tests/test_moving_walls.py)."""
import numpy as np

from sphbc.core import solver as solver_module
from sphbc.core.kernels import SUPPORT
from sphbc.core.neighbours import CellGrid
from sphbc.core.physics import fluid_rates


def checked_rates(calls):
    """The listed sums wrapped: each call compared with a fresh search, ``calls`` appended."""
    inner = solver_module.fluid_rates_listed

    def checked(x, y, u, v, rho, p, m, order, start, index, tstart, tentry, vx, vy, vu, vv,
                vuc, vvc, vrho, vp, vm, vorder, vstart, vindex, *rest):
        inner(x, y, u, v, rho, p, m, order, start, index, tstart, tentry, vx, vy, vu, vv, vuc,
              vvc, vrho, vp, vm, vorder, vstart, vindex, *rest)
        *params, drho, ax, ay, _, nu_virtual, central = rest
        ref = [np.empty(x.size) for _ in range(3)]
        h = params[0]
        fluid_rates(x, y, u, v, rho, p, m, CellGrid(x, y, SUPPORT * h).arrays, vx, vy, vu, vv,
                    vuc, vvc, vrho, vp, vm, CellGrid(vx, vy, SUPPORT * h).arrays, *params, *ref,
                    nu_virtual, central)
        for got, want in zip((drho, ax, ay), ref):  # a floor for a field at rest (~1e-14)
            np.testing.assert_allclose(got, want, rtol=0,
                                       atol=1e-10 * np.abs(want).max() + 1e-11)
        calls.append(1)
    return checked
