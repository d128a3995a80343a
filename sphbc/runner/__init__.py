"""Running things: one run from a configuration (:mod:`.execute`), several side by side
(:mod:`.study`, ``sphbc compare``), grids of runs (:mod:`.sweep`), the dask fan-out
(:mod:`.fanout`), progress bars, and the step benchmark (:mod:`.bench`)."""
