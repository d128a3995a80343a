"""The WCSPH core: the time step (:mod:`.solver`, top to bottom in one place), the
fluid-fluid sums (:mod:`.physics`), kernels, equation of state, neighbour search and pair
lists, interpolation, the numerics table and the state guards.  Nothing here knows any
boundary scheme."""
