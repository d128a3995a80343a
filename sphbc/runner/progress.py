"""Progress bar in simulated time for the CLI (terminal) and the Python API (Jupyter).

tqdm.auto picks the notebook widget in Jupyter and the text bar elsewhere.
"""
import sys


class Progress:
    """One bar per run, in simulated seconds; ``start`` is called by the run with its end time.

    ``enabled`` None shows the bar only when stderr is a terminal (the CLI); True always
    (the API: a notebook's stderr is no terminal)."""

    def __init__(self, enabled=None):
        self.enabled = enabled
        self.bar = None

    def start(self, sim, t_end):
        from tqdm.auto import tqdm
        self.close()
        show = sys.stderr.isatty() if self.enabled is None else bool(self.enabled)
        self.bar = tqdm(total=round(t_end, 6), unit="s", desc=f"{sim.case.name}/{sim.scheme_name}",
                        disable=not show, bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s "
                        "simulated [{elapsed}<{remaining}]")
        self.last = 0.0

    def __call__(self, t):
        if self.bar is None:
            return
        if t >= self.bar.total:  # exactly full: summed increments may overshoot by rounding
            self.bar.n = self.bar.total
            self.bar.refresh()
        elif t - self.last > 1e-3:
            self.bar.update(t - self.bar.n)
            self.last = t

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None
