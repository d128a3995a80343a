"""Measures of the curved-wall cases (:mod:`sphbc.cases.curved`)."""
import json
import math

import numpy as np

from ..cases.curved_flows import sangani_acrivos, solid_fraction


def cylinder_still(ds, window=0.5):
    """The still cylinder's errors, averaged over the last ``window`` seconds of probe
    samples: {"scheme": (per-probe (p - rho0 g (H - y)) / (rho0 g H), the vertical pressure
    force from those readings integrated round the arc over Archimedes' rho0 g pi R^2),
    "core": the same from the core's probe reading, "loads": the fluid's force on the
    cylinder from the pair sums (``load_fy``) over Archimedes, "angles": the probes' angles
    [rad]}.  The scheme's entry is None for a scheme without its own wall pressure, loads
    None without the load series.  The probes are evenly spaced, so the midpoint sum
    -sum_k p_k n_k (2 pi R / n) is exact for a pressure linear in y."""
    from ..cases.curved import surface_angles
    p = json.loads(ds.attrs["case_params"])
    H, rho0, g = float(ds.attrs["H"]), float(ds.attrs["rho0"]), float(ds.attrs["g"])
    R = p["radius_over_H"] * H
    cy = 0.5 * H if p["position"] == "mid-depth" else R
    ang = surface_angles(p["surface_probes"])
    exact = rho0 * g * (H - (cy + R * np.sin(ang)))
    t = ds["probe_time"].values
    sel = t >= t[-1] - window - 1e-12
    arch = rho0 * g * math.pi * R * R
    out = {"angles": ang, "scheme": None, "loads": None}
    for key, var in (("scheme", "probe_p_scheme"), ("core", "probe_p")):
        if var not in ds:
            continue
        pk = np.array([float(np.mean(ds[var].sel(probe=f"c{k}").values[sel]))
                       for k in range(ang.size)])
        fy = -float(np.sum(pk * np.sin(ang))) * (2.0 * math.pi * R / ang.size)
        out[key] = ((pk - exact) / (rho0 * g * H), fy / arch)
    if "load_fy" in ds:
        out["loads"] = float(np.mean(ds["load_fy"].sel(body="cylinder").values[sel])) / arch
    return out


def taylor_couette(ds, snapshots=5):
    """u_theta against circular Couette flow over the last ``snapshots`` snapshots: the
    fluid binned by radius in bins of width dx from R_i to R_o, each bin's mean u_theta
    against A r + B / r at the bin's mean radius; returns (L-infinity error over the bins /
    (omega R_i), the bins' radii, their u_theta, the exact values)."""
    from ..cases.curved import taylor_couette_exact
    p = json.loads(ds.attrs["case_params"])
    c, dx = p["outer_radius"], float(ds.attrs["dx"])
    x = ds["x"].values[-snapshots:].ravel() - c
    y = ds["y"].values[-snapshots:].ravel() - c
    u = ds["u"].values[-snapshots:].ravel()
    v = ds["v"].values[-snapshots:].ravel()
    ok = np.isfinite(x)
    x, y, u, v = x[ok], y[ok], u[ok], v[ok]
    r = np.hypot(x, y)
    ut = (x * v - y * u) / r
    edges = np.arange(p["inner_radius"], p["outer_radius"] + 0.5 * dx, dx)
    which = np.digitize(r, edges) - 1
    rs, us = [], []
    for k in range(edges.size - 1):
        sel = which == k
        if sel.any():
            rs.append(float(r[sel].mean()))
            us.append(float(ut[sel].mean()))
    rs, us = np.array(rs), np.array(us)
    exact = taylor_couette_exact(rs, p)
    err = float(np.abs(us - exact).max()) / (p["omega"] * p["inner_radius"])
    return err, rs, us, exact


def taylor_couette_torque(ds, window=0.5, body="inner"):
    """The fluid's moment on ``body`` ("inner" or "outer": ``load_mz`` about the common
    centre) averaged over the last ``window`` viscous times gap^2 / nu of the probe
    samples, over the exact torque on it: -4 pi rho0 nu omega R_o^2 kappa^2 / (1 - kappa^2)
    on the inner cylinder, kappa = R_i / R_o (per unit length; Bird, Stewart & Lightfoot),
    its opposite on the outer one.  NaN where the run recorded no load on ``body``."""
    p = json.loads(ds.attrs["case_params"])
    ri, ro, w, nu = p["inner_radius"], p["outer_radius"], p["omega"], p["viscosity"]
    kappa = ri / ro
    exact = -4.0 * math.pi * float(ds.attrs["rho0"]) * nu * w * ro * ro * kappa ** 2 \
        / (1.0 - kappa ** 2)
    if "load_mz" not in ds or body not in ds["body"].values:
        return math.nan
    t = ds["probe_time"].values
    sel = t >= t[-1] - window * (ro - ri) ** 2 / nu - 1e-12
    sign = 1.0 if body == "inner" else -1.0
    return float(np.mean(ds["load_mz"].sel(body=body).values[sel])) / (sign * exact)


def cylinder_array_drag(ds, window=0.2):
    """The drag on the cylinder of ``cylinder-array`` (:mod:`sphbc.cases.curved_flows`),
    averaged over the last ``window`` of the run (a fraction of its end time, in (0, 1]).

    F_x is the mean ``load_fx`` on the body "cylinder" over the probe samples in the
    window. U is the superficial velocity, the mean over the window's snapshots of
    (1 - phi) <u>, where <u> is the particles' mean u. That is the flux per unit width
    (1 / L^2) sum_j V_j u_j with every particle taken at the mean volume (1 - phi) L^2 / N
    (the ring particles beside the cylinder differ by a few per cent, where u is small).

    Returns {"F_x": [N/m], "U": [m/s], "C_D": F_x / (mu U) (Ellero & Adams' normalisation,
    mu = rho0 nu), "K": F_x / ((1 - phi) mu U), "reference": sangani_acrivos(phi),
    "balance": F_x / (rho0 f (1 - phi) L^2), "phi": phi}.  "K" is F / (mu U) as Sangani &
    Acrivos define it. Their F is the drive per cell under a mean pressure gradient, rho f
    L^2. A body force on the fluid alone loads the cylinder with rho f (1 - phi) L^2 at
    steady state, the same velocity field less the gradient's push on the cylinder's
    volume, so F = F_x / (1 - phi). "K" is what compares with "reference". "balance" is 1
    at steady state, when the cylinder takes the whole drive."""
    if not 0.0 < window <= 1.0:
        raise ValueError(f"window = {window!r}: must be in (0, 1] (a fraction of the run)")
    p = json.loads(ds.attrs["case_params"])
    R, L, f = p["radius"], p["cell"], p["body_force"]
    rho0 = float(ds.attrs["rho0"])
    mu = rho0 * p["viscosity"]
    phi = solid_fraction(R, L)
    t_end = float(ds.attrs["t_end"])
    start = t_end * (1.0 - window) - 1e-12
    t = ds["probe_time"].values
    fx = ds["load_fx"].sel(body="cylinder").values
    sel = (t >= start) & np.isfinite(fx)
    if not sel.any():
        raise ValueError(f"no load sample in the last {window:g} of the run")
    F = float(np.mean(fx[sel]))
    times = ds["time"].values
    snaps = np.flatnonzero(times >= start)
    if not snaps.size:
        raise ValueError(f"no snapshot in the last {window:g} of the run")
    u = ds["u"].values[snaps]
    U = float(np.mean([(1.0 - phi) * np.nanmean(row) for row in u]))
    return {"F_x": F, "U": U, "C_D": F / (mu * U), "K": F / ((1.0 - phi) * mu * U),
            "reference": sangani_acrivos(phi), "balance": F / (rho0 * f * (1.0 - phi) * L * L),
            "phi": phi}
