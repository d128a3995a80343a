"""Output: what a run records (:mod:`.recorder`), the netCDF file written as the run goes,
its checkpoints and ``--resume`` (:mod:`.streamed`), and the VTK export (:mod:`.vtk`)."""
