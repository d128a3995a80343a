"""Reading results: the measurements (:mod:`.metrics`), the figures (:mod:`.plots`) and
the ensemble statistics (:mod:`.ensemble`)."""
