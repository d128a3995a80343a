"""Figures of runs with moving walls: particles coloured by pressure with the walls where
they were at that time (one panel per run), and an animation of one run's pressure field
(matplotlib's own animation writer: a GIF through Pillow, which matplotlib requires)."""
import numpy as np

from .moving import walls_at


def _scale(ds):
    g, H, rho0 = float(ds.attrs["g"]), float(ds.attrs["H"]), float(ds.attrs["rho0"])
    if g > 0:
        return rho0 * g * H, "p / (rho0 g H)"
    return rho0 * float(ds.attrs["U_ref"]) ** 2, "p / (rho0 U^2)"


def _panel(ax, ds, k, vmax, size=2.0, box=None):
    t = float(ds["time"].values[k])
    scale, label = _scale(ds)
    art = ax.scatter(ds["x"].values[k], ds["y"].values[k], c=ds["p"].values[k] / scale, s=size,
                     cmap="viridis", vmin=0.0, vmax=vmax, linewidths=0)
    for wall in walls_at(ds, t):
        pts = wall.points if not wall.closed else np.vstack([wall.points, wall.points[:1]])
        ax.plot(pts[:, 0], pts[:, 1], "k-", lw=1.0)
    ax.set_aspect("equal")
    if box is not None:
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    return art, label


def snapshots_figure(runs, t, path, vmax=None, box=None, size=2.0):
    """One panel per run ({label: dataset}) at the snapshot nearest to t [s], coloured by
    the pressure over its scale (up to ``vmax``; None: the runs' 99th percentile there),
    the walls placed at that time; saved to ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(runs)
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    if box is None:  # the walls' extent at that time, for the panels' shape
        pts = np.vstack([w.points for w in walls_at(next(iter(runs.values())), t)])
        box = (pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max())
    aspect = (box[3] - box[2]) / max(box[1] - box[0], 1e-12)
    fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols + 1.0, (5.0 * aspect + 0.5) * rows),
                             squeeze=False)
    art = label = None
    if vmax is None:
        values = [ds["p"].values[int(np.argmin(np.abs(ds["time"].values - t)))] / _scale(ds)[0]
                  for ds in runs.values()]
        finite = np.concatenate([v[np.isfinite(v)] for v in values])
        vmax = float(np.percentile(finite, 99)) if finite.size else 1.0
    for ax, (name, ds) in zip(axes.ravel(), runs.items()):
        k = int(np.argmin(np.abs(ds["time"].values - t)))
        art, label = _panel(ax, ds, k, vmax, size, box)
        ax.set_title(f"{name}, t = {float(ds['time'].values[k]):.3g} s", fontsize=8)
        ax.tick_params(labelsize=6)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    if art is not None:
        fig.colorbar(art, ax=axes.ravel().tolist(), shrink=0.8, label=label)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def animation(ds, path, vmax=1.0, box=None, size=2.0, fps=10):
    """The run's pressure field over its snapshots as a GIF (matplotlib's PillowWriter)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    fig, ax = plt.subplots(figsize=(7, 3))

    def frame(k):
        ax.clear()
        _panel(ax, ds, k, vmax, size, box)
        ax.set_title(f"t = {float(ds['time'].values[k]):.3g} s", fontsize=8)
    anim = FuncAnimation(fig, frame, frames=ds.sizes["time"])
    anim.save(path, writer=PillowWriter(fps=fps), dpi=70)
    plt.close(fig)


def drag_figure(runs, path, t0=1.2, t1=8.0):
    """The moving square's Cd(t) of each run ({label: dataset}) against SPHERIC 6's reference:
    from the loads (top) and, for runs with face probes, with the pressure part from the
    surface (middle); the amplitude spectrum of each run's load Cd less the reference over
    [t0, t1] (bottom: a closed box's acoustic modes are peaks that move with c0); saved to
    ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .moving import square_drag
    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(9.0, 10.0))
    ref = None
    for label, ds in runs.items():
        d = square_drag(ds, t0, t1)
        top.plot(d["t"], d["cd"], lw=0.7, label=label)
        if "cd_surface" in d:
            middle.plot(d["t"], d["cd_surface"], lw=0.7, label=label)
        ref = (d["t"], d["cd_ref"]) if ref is None else ref
        bottom.semilogx(d["freqs"], d["amplitude"], lw=0.7, label=label)
    for ax, what in ((top, "Cd from the loads"), (middle, "Cd, pressure part from the faces")):
        if ref is not None:
            ax.plot(*ref, "k-", lw=1.5, label="reference (FDM)")
        ax.set(xlabel="t [s]", ylabel=what, ylim=(0.0, 6.0))
        ax.legend(fontsize=7)
    bottom.set(xlabel=f"frequency [Hz] of Cd (loads) - reference over [{t0:g}, {t1:g}] s",
               ylabel="amplitude")
    bottom.set_xlim(0.1, 50.0)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
