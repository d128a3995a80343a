"""ParaView export: ``sphbc export FILE.nc --vtk DIR``.

Each snapshot becomes one VTK unstructured grid (``.vtu``, written by meshio):
the fluid particles as points (x, y, z = 0) with one vertex cell each and the point
data ``p`` [Pa], ``rho`` [kg m-3], ``velocity`` (u, v, 0) [m s-1] and ``id`` (the
particle id, constant along the series).  A ParaView collection file ``.pvd`` lists
the snapshots with their simulated times, so ParaView opens the series with a time
slider (meshio writes no .pvd; it is a small XML file written here).

A run file gives ``DIR/<stem>.pvd`` and ``DIR/<stem>_<k>.vtu``; a study file (with a
``scheme`` dimension) one such series per scheme in ``DIR/<scheme>/``; an ensemble study
one per scheme and member in ``DIR/<scheme>/m<k>/``.  Snapshots a
scheme did not reach (a diverged run in a study: all NaN) are left out of its series.
"""
import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import SphbcError
from .runfile import open_run, say_cut_off

POINT_FIELDS = ("p", "rho")


def export_vtk(nc_path, out_dir):
    """Write the VTK series of a run or study file; return the .pvd paths written."""
    nc_path = Path(nc_path)
    try:
        ds = open_run(nc_path)  # a cut-off run: what was flushed, said on stderr
    except (OSError, ValueError) as exc:
        raise SphbcError(f"file {str(nc_path)!r} is not a readable netCDF file: {exc}") from None
    say_cut_off(ds, nc_path)
    with ds:
        missing = [v for v in ("x", "y", "u", "v", "p", "rho") if v not in ds]
        if missing:
            raise SphbcError(f"file {str(nc_path)!r} has no particle snapshots (missing "
                             + ", ".join(missing) + ")")
        if "member" in ds["x"].dims:  # an ensemble study: a series per scheme and member
            return [write_series(ds.sel(scheme=s, member=k), Path(out_dir) / str(s) / f"m{k}",
                                 f"{s}-m{k}")
                    for s in ds["scheme"].values for k in ds["member"].values]
        if "scheme" in ds["x"].dims:
            return [write_series(ds.sel(scheme=s), Path(out_dir) / str(s), str(s))
                    for s in ds["scheme"].values]
        return [write_series(ds, Path(out_dir), nc_path.stem)]


def write_series(ds, out_dir, stem):
    """One .vtu per snapshot of the single-run dataset ``ds`` and ``<stem>.pvd``."""
    import meshio
    os.makedirs(out_dir, exist_ok=True)
    ids = ds["particle"].values.astype(np.int64)
    cells = [("vertex", np.arange(ids.size, dtype=np.int64).reshape(-1, 1))]
    times = ds["time"].values
    digits = max(4, len(str(len(times) - 1)))
    entries = []
    for k, t in enumerate(times):
        snap = ds.isel(time=k)
        x, y = snap["x"].values, snap["y"].values
        if np.all(np.isnan(x)):
            continue
        points = np.column_stack([x, y, np.zeros_like(x)])
        u, v = snap["u"].values, snap["v"].values
        point_data = {name: snap[name].values for name in POINT_FIELDS}
        point_data["velocity"] = np.column_stack([u, v, np.zeros_like(u)])
        point_data["id"] = ids
        name = f"{stem}_{k:0{digits}d}.vtu"
        meshio.write(out_dir / name, meshio.Mesh(points, cells, point_data=point_data))
        entries.append((float(t), name))
    pvd = out_dir / f"{stem}.pvd"
    pvd.write_text(pvd_text(entries))
    return pvd


def pvd_text(entries):
    """A ParaView collection listing (time [s], file name relative to the .pvd)."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    lines += [f'    <DataSet timestep="{t!r}" group="" part="0" file={quoteattr(name)}/>'
              for t, name in entries]
    lines += ["  </Collection>", "</VTKFile>", ""]
    return "\n".join(lines)
