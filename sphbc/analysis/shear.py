"""Measures of the wall-flow runs (cases ``poiseuille``, ``couette``, ``cavity`` and their
case files) against their references.

* Channels (:func:`channel_metrics`): the particles' u averaged over rows of height dx
  (:func:`sphbc.analysis.exact.row_profile`) against the series of Morris et al. (1997)
  at the snapshot's time -- the body-force drive's and the moving plate's, superposed (the
  unidirectional channel flow is linear in u) -- as the L-infinity and L2 error relative
  to the peak steady speed; and each wall's shear nu du/dy from a parabola through the
  three rows nearest to it, against the series' wall shear, relative to the steady one.
* The cavity (:func:`cavity_metrics`): u on the vertical and v on the horizontal centreline
  probe lines, averaged over the probe samples in [t0, t1], interpolated linearly to Ghia,
  Ghia & Shin's (1982) stations of Tables I and II at the run's Re, the lid and wall
  end points left out; the RMS of the difference in units of the lid speed.
"""
import json
import math

import numpy as np

from .exact import couette, poiseuille, profile_errors, row_profile
from ..reference import read_reference, reference_absent, reference_path

GHIA = {"u": "ghia1982_cavity_u_vertical_centreline.csv",
        "v": "ghia1982_cavity_v_horizontal_centreline.csv"}
WALL_ROWS = 3  # rows of the wall-shear fit


def is_cavity(ds):
    """A flow run whose probes include the cavity's centreline line ``vertical``."""
    return "U_ref" in ds.attrs and any(str(p).startswith("vertical[")
                                       for p in ds["probe"].values)


def channel_setup(ds):
    """(W, F, U0, nu) of a channel run: width (the run's H), body force along x, the top
    plate's speed (the moving wall's velocity along x; 0 when none moves) and nu."""
    W = float(ds.attrs["H"])
    F = float(json.loads(ds.attrs.get("body_force", "[0, 0]"))[0])
    moving = json.loads(ds.attrs.get("wall_velocity", "{}"))
    U0 = max((float(v[0][0]) for v in moving.values()), key=abs, default=0.0)
    nu = float(json.loads(ds.attrs["numerics"])["nu"])
    return W, F, U0, nu


def channel_exact(y, t, W, F, U0, nu):
    """The channel's u(y, t) from rest: Poiseuille's series for the drive F plus Couette's
    for the plate speed U0."""
    u = np.zeros(np.shape(y))
    if F:
        u = u + poiseuille(y, t, W, F, nu)
    if U0:
        u = u + couette(y, t, W, U0, nu)
    return u


def _steady(W, F, U0, nu):
    """(peak steady speed, steady wall shear magnitude / rho) of the channel."""
    y = np.linspace(0.0, W, 2001)
    u = F / (2.0 * nu) * y * (W - y) + U0 * y / W
    shear = max(abs(F * W / 2.0 + nu * U0 / W), abs(-F * W / 2.0 + nu * U0 / W))
    return float(np.max(np.abs(u))), shear


def _wall_gradient(yc, um, wall_y, sign):
    """du/dy at y = wall_y from a parabola through the WALL_ROWS rows nearest to it
    (``sign`` +1 for the floor, -1 for the top: the distance from the wall is sign (y -
    wall_y))."""
    order = np.argsort(sign * (yc - wall_y))[:WALL_ROWS]
    if order.size < WALL_ROWS:
        return math.nan
    coef = np.polyfit(yc[order] - wall_y, um[order], 2)
    return float(coef[1])


def channel_metrics(ds, time_index=-1):
    """{linf, l2, shear_bottom, shear_top, t_visc} of one snapshot of a channel run (module
    docstring); shear_* the signed error of nu du/dy at the wall over the steady wall
    shear, t_visc = t nu / W^2."""
    W, F, U0, nu = channel_setup(ds)
    snap = ds.isel(time=time_index)
    t = float(snap["time"])
    yc, um, _ = row_profile(snap["y"].values, snap["u"].values, float(ds.attrs["dx"]))
    inside = (yc > 0.0) & (yc < W)
    yc, um = yc[inside], um[inside]
    peak, shear = _steady(W, F, U0, nu)
    linf, l2 = profile_errors(um, channel_exact(yc, t, W, F, U0, nu), peak)
    out = {"t_visc": t * nu / W ** 2, "linf": linf, "l2": l2}
    eps = 1e-6 * W
    for name, wall_y, sign in (("bottom", 0.0, 1.0), ("top", W, -1.0)):
        y1 = wall_y + sign * eps
        exact = (channel_exact(np.array([y1]), t, W, F, U0, nu)[0]
                 - channel_exact(np.array([wall_y]), t, W, F, U0, nu)[0]) / (sign * eps)
        got = _wall_gradient(yc, um, wall_y, sign)
        out[f"shear_{name}"] = nu * (got - exact) / shear
    return out


CENTRELINES = {"u": ("vertical", "probe_y"), "v": ("horizontal", "probe_x")}


def centreline(ds, comp, t0, t1):
    """(positions along the line, mean velocity) of the cavity's centreline probe line for
    ``comp`` ("u": the vertical line, "v": the horizontal one), the samples in [t0, t1]
    averaged, in the run's units."""
    line, along = CENTRELINES[comp]
    t = ds["probe_time"].values
    sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    names = [p for p in ds["probe"].values if str(p).startswith(line + "[")]
    return (ds[along].sel(probe=names).values,
            ds[f"probe_{comp}"].sel(probe=names).values[sel].mean(axis=0))


def ghia_points(comp, re):
    """(stations, values) of Ghia et al.'s (1982) table for ``comp`` at Reynolds number
    ``re``; None when the reference or that Re is absent."""
    path = reference_path(GHIA[comp])
    if path is None:
        return None
    ref = read_reference(path)
    column = f"Re{int(round(re))}"
    if column not in ref:
        return None
    return ref["x" if comp == "v" else "y"], ref[column]


def ghia_rms(ds, t0, t1):
    """{u_rms, v_rms} of a cavity run against Ghia et al. (1982) at the run's Re (module
    docstring); the text of a missing reference where one is absent."""
    re = float(json.loads(ds.attrs["case_params"])["Re"])
    U = float(ds.attrs["U_ref"])
    L = float(ds.attrs.get("L_ref", ds.attrs["H"]))
    t = ds["probe_time"].values
    sampled = ((t >= t0 - 1e-9) & (t <= t1 + 1e-9)).any()
    out = {}
    for comp in CENTRELINES:
        if reference_path(GHIA[comp]) is None:
            out[f"ghia_{comp}_rms"] = reference_absent(GHIA[comp])
            continue
        points = ghia_points(comp, re)
        if points is None or not sampled:
            out[f"ghia_{comp}_rms"] = math.nan
            continue
        stations, values = points
        pos, mean = centreline(ds, comp, t0, t1)
        pos, mean = pos / L, mean / U
        order = np.argsort(pos)
        keep = (stations > 0.0) & (stations < 1.0)
        got = np.interp(stations[keep], pos[order], mean[order])
        out[f"ghia_{comp}_rms"] = float(np.sqrt(np.mean((got - values[keep]) ** 2)))
    return out


def cavity_metrics(ds):
    """Ghia RMS over the last unit of t U / L (t in [t_end - L/U, t_end]: [24, 25] for the
    case's 25)."""
    t_end = float(ds["probe_time"].values[-1])
    span = float(ds.attrs.get("L_ref", ds.attrs["H"])) / float(ds.attrs["U_ref"])
    return ghia_rms(ds, t_end - span, t_end)
