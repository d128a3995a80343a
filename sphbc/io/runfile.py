"""Reading a run's file of either layout (the streaming layout of a run still going or
killed, or the standard file of a finished one, :mod:`sphbc.io.streamed`) as the standard
dataset."""
import math
import sys

# the 0-d counters of the streaming layout: what has been flushed
PROGRESS = ("progress_snapshots", "progress_probe_samples", "progress_steps",
            "progress_rate_evaluations", "progress_wall_time_s")


def open_run(path):
    """Open a run file of either layout as the standard dataset (lazily).

    A streaming-layout file (a run still going, or killed) is trimmed to what was flushed;
    its ``steps``, ``rate_evaluations``, ``wall_time_s`` come from the counters.  A file
    whose run did not finish (status ``running`` or ``interrupted``) gets ``cut_off = 1``.
    """
    import xarray as xr
    ds = xr.open_dataset(path)
    if "progress_snapshots" in ds.variables:
        counts = {k: ds[k].values.item() for k in PROGRESS}
        attrs = dict(ds.attrs)
        ds = ds.drop_vars(PROGRESS).isel(time=slice(0, int(counts["progress_snapshots"])),
                                         probe_time=slice(0, int(counts["progress_probe_samples"])))
        probe = ds["probe"]
        ds = ds.assign_coords(probe=("probe", probe.values.astype(str), probe.attrs))
        attrs.update(steps=int(counts["progress_steps"]),
                     rate_evaluations=int(counts["progress_rate_evaluations"]),
                     wall_time_s=round(float(counts["progress_wall_time_s"]), 3))
        attrs.pop("sphbc_layout", None)
        ds.attrs = attrs
    if ds.attrs.get("status") in ("running", "interrupted"):
        ds.attrs["cut_off"] = 1
    return ds


def say_cut_off(ds, path):
    """One line on stderr when ``ds`` (from :func:`open_run`) is a run that did not finish."""
    if ds.attrs.get("cut_off"):
        t = ds["time"].values
        upto = f"to t = {float(t[-1]):g} s" if t.size else "none"
        print(f"sphbc: note: {path} was cut off (status {ds.attrs.get('status')}): "
              f"{t.size} snapshots, {upto}, of t_end = {ds.attrs.get('t_end', math.nan):g} s",
              file=sys.stderr)
