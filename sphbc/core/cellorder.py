"""The fluid kept in the cell order of its pair lists (``numerics.cell_order``).

At the start of a step whose fluid pair lists are due for a rebuild, the fluid's particles
are permuted into the row-major order of the cells that rebuild bins them in (side 2h +
skin; within a cell in their order before, so the permutation is stable and depends on the
positions only, never on the thread count).  The sums then read the fluid's fields and
write its rates almost contiguously: without it they gather from the fluid in id order,
whose neighbours scatter in memory as the flow mixes.

Every field moves with its particle, ``id`` and ``kind`` included, and so does what the
core keeps per fluid particle between steps (the leapfrog rates); the kept candidate lists,
which index the fluid, are forgotten.  A scheme must not keep fluid indices from one step
to the next (docs/plugins.md).  The run's output, its probes and its checkpoint do not
depend on the permutation: the writers put every snapshot in id order
(:meth:`sphbc.contract.particles.ParticleSet.id_order`), and a resumed run sorts where the
uninterrupted one did (the lists are forgotten at every snapshot time).
"""
import numpy as np

from .neighbours import CellGrid


def lists_due(sim):
    """True when the next evaluation rebuilds the fluid pair lists (the test
    :meth:`sphbc.core.verlet.PairLists.update` makes; a periodic run's with its images)."""
    if sim._periodic is not None:
        return not sim._periodic.lists_kept()
    return not sim.pairs.fluid_kept(sim.fluid.x, sim.fluid.y)


def sort_if_due(sim):
    """Put ``sim.fluid`` in cell order when its lists are due (module docstring); returns
    the permutation applied (new position k holds old particle ``perm[k]``) or None."""
    if not sim.numerics["cell_order"] or sim.fluid.n == 0 or not lists_due(sim):
        return None
    f = sim.fluid
    perm = CellGrid(f.x, f.y, sim.pairs.radius).order
    f.permute(perm)
    if sim._rates is not None:
        sim._rates = tuple(np.ascontiguousarray(a[perm]) for a in sim._rates)
    sim.reset_lists()
    return perm
