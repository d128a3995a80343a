"""Measurements on runs with moving walls (their files carry ``wall_motion``: each moving
wall's rigid motion as :mod:`sphbc.geometry.motion_spec` writes it, ``walls`` at t = 0 and
the ``frame`` wall)."""
import json
import math

import numpy as np
from numba import njit

from ..core.kernels import KERNELS, kernel_w
from ..geometry.motion_spec import rigid_from_spec
from ..geometry.walls import wall_from_spec


def motions_of(ds):
    """{wall name: RigidMotion} of the run's moving walls ({} without any)."""
    spec = json.loads(ds.attrs.get("wall_motion", "{}"))
    return {name: rigid_from_spec(s, f"wall_motion.{name}") for name, s in spec.items()}


def walls_at(ds, t):
    """The run's walls (its ``walls`` attribute, at t = 0) placed at time t."""
    motions = motions_of(ds)
    out = []
    for w in json.loads(ds.attrs["walls"]):
        wall = wall_from_spec(w)
        m = motions.get(wall.name)
        out.append(wall if m is None else wall.placed(m.pose(t)))
    return out


def frame_motion(ds):
    """The RigidMotion of the run's frame wall (the tank the water is in)."""
    return motions_of(ds)[ds.attrs["frame"]]


def _tank_residuals(ds, t0, t1):
    """(residuals (snapshots, particles), times) of the accelerated tank in the window
    (:func:`accelerated_tank_error`)."""
    g, H, rho0 = float(ds.attrs["g"]), float(ds.attrs["H"]), float(ds.attrs["rho0"])
    motion = frame_motion(ds)
    if t0 is None:
        t0 = motion.start + motion.y.ramp_time
    t1 = np.inf if t1 is None else t1
    times = ds["time"].values
    res, used = [], []
    for k in np.flatnonzero((times >= t0 - 1e-9) & (times <= t1 + 1e-9)):
        pose = motion.pose(float(times[k]))
        geff = g + pose.ay
        p = ds["p"].values[k].astype(float)
        y = ds["y"].values[k].astype(float) - pose.dy
        eta = float(np.mean(p / (rho0 * geff) + y))
        res.append((p - rho0 * geff * (eta - y)) / (rho0 * geff * H))
        used.append(float(times[k]))
    if not res:
        raise ValueError(f"no snapshot in the window [{t0:g}, {t1:g}] s")
    return np.array(res), np.array(used)


def accelerated_tank_error(ds, t0=None, t1=None):
    """(rms, per-snapshot rms, times) of the accelerated tank against hydrostatics with
    g + a: at each snapshot with t0 <= t <= t1 (default: from the ramp's end to the run's
    end), (p - rho0 (g + a) (eta - y')) / (rho0 (g + a) H) over the fluid, y' = y - d(t)
    the height above the moving floor, a = d''(t), eta the level that best fits the
    pressures (slope fixed); rms over the window's snapshots and particles together."""
    res, used = _tank_residuals(ds, t0, t1)
    per = np.mean(res ** 2, axis=1)
    return float(np.sqrt(np.mean(per))), np.sqrt(per), used


def accelerated_tank_split(ds, t0=None, t1=None):
    """(steady, ringing): the accelerated tank's error (:func:`accelerated_tank_error`)
    split into the RMS of each particle's residual averaged over the window and the RMS of
    the residuals about those averages (steady^2 + ringing^2 = rms^2) -- what the water
    holds once accelerated, and what oscillates in it (the column's acoustic modes)."""
    res, _ = _tank_residuals(ds, t0, t1)
    mean = res.mean(axis=0)
    return float(np.sqrt(np.mean(mean ** 2))), float(np.sqrt(np.mean((res - mean) ** 2)))


@njit(cache=True)
def _kernel_sums(qx, qy, x, y, vol, h, kernel_id, out):
    """out[a] = sum_j vol_j W(|q_a - x_j|, h) (the Shepard denominator: 1 inside the fluid)."""
    for a in range(qx.shape[0]):
        s = 0.0
        for j in range(x.shape[0]):
            rx = qx[a] - x[j]
            ry = qy[a] - y[j]
            s += vol[j] * kernel_w(math.sqrt(rx * rx + ry * ry), h, kernel_id)
        out[a] = s


def surface_height(x, y, rho, m, gauge_x, h, kernel, top, step=None):
    """The free surface's height at ``gauge_x`` [m]: the highest point of the vertical line
    x = gauge_x, 0 <= y <= ``top``, where the kernel sum sum_j (m_j / rho_j) W falls through
    0.5 (linear between samples ``step`` apart, default h / 20); NaN with no fluid there.
    The fluid (x, y, rho, m) of one snapshot; h and the kernel of the run."""
    near = np.abs(x - gauge_x) < 2.0 * h
    qy = np.arange(0.0, top + 1e-12, h / 20.0 if step is None else step)
    if not near.any():
        return math.nan
    s = np.zeros(qy.size)
    _kernel_sums(np.full(qy.size, float(gauge_x)), qy, np.ascontiguousarray(x[near], float),
                 np.ascontiguousarray(y[near], float),
                 np.ascontiguousarray(m[near] / rho[near], float), float(h),
                 KERNELS[kernel], s)
    wet = np.flatnonzero(s >= 0.5)
    if not wet.size:
        return math.nan
    k = wet[-1]
    if k + 1 >= qy.size:
        return float(qy[k])
    return float(qy[k] + (s[k] - 0.5) / (s[k] - s[k + 1]) * (qy[k + 1] - qy[k]))


def gauge_series(ds, gauge_x):
    """(times, surface height above the still level [m]) at ``gauge_x`` from every
    snapshot (:func:`surface_height`)."""
    num = json.loads(ds.attrs["numerics"])
    h, H, top = float(ds.attrs["h"]), float(ds.attrs["H"]), float(ds.attrs["tank_height"])
    m = float(ds.attrs["rho0"]) * float(ds.attrs["dx"]) ** 2
    times = ds["time"].values
    x, y, rho = ds["x"].values, ds["y"].values, ds["rho"].values
    eta = np.array([surface_height(x[k], y[k], rho[k], np.full(x.shape[1], m), gauge_x, h,
                                   num["kernel"], top) for k in range(times.size)])
    return times, eta - H


def wave_height(t, eta, t0, period, first=4, last=7):
    """Mean crest-to-trough height over periods ``first`` to ``last`` after ``t0``: in each
    period [t0 + (k - 1) T, t0 + k T] the highest minus the lowest surface."""
    heights = []
    for k in range(first, last + 1):
        sel = (t >= t0 + (k - 1) * period - 1e-9) & (t <= t0 + k * period + 1e-9)
        if sel.sum() < 4:
            raise ValueError(f"period {k} has {int(sel.sum())} snapshots: the run is too "
                             "short or its snapshots too sparse")
        heights.append(float(np.nanmax(eta[sel]) - np.nanmin(eta[sel])))
    return float(np.mean(heights)), heights


def piston_metrics(ds):
    """{gauge: (measured wave height / target, the heights of periods 4-7)} of a piston run,
    its case parameters from the file."""
    p = json.loads(ds.attrs["case_params"])
    from ..cases.moving import gauge_distances, wave_period
    d = float(ds.attrs["H"])
    T = wave_period(d, p["kd"])
    start = p["start_tstar"] * math.sqrt(d / float(ds.attrs["g"]))
    out = {}
    for g in gauge_distances(p):
        t, eta = gauge_series(ds, g * d)
        mean, heights = wave_height(t, eta, start, T)
        out[f"{g:g}d"] = (mean / (p["wave_height"] * d), heights)
    return out


SQUARE_REFERENCE = "spheric_test6_moving_square_Re100.csv"


def face_probes(ds, prefix):
    """The probes ``prefix0``, ``prefix1``, ... of the run in order of their index ([] when
    it has none)."""
    names = [str(n) for n in ds["probe"].values]
    found = sorted((int(n[len(prefix):]), n) for n in names
                   if n.startswith(prefix) and n[len(prefix):].isdigit())
    return [n for _, n in found]


def surface_drag(ds):
    """The moving square's pressure drag coefficient from its surface: (1 / (0.5 rho0 U^2
    D)) times the integral over y of the probed pressure on the leading face (probes
    ``lead*``) less that on the trailing face (``trail*``), by the trapezoidal rule over
    the probes' y at t = 0 (the square moves along x), at each probe time.  The faces
    parallel to the motion carry no x pressure force.  A uniform pressure adds the same to
    both faces and so nothing to this Cd, as in the continuum; the pair sums' load picks up
    a uniform pressure times a discrete residual (docs/physics.md, Loads on a body).  None
    when the run has no face probes."""
    lead, trail = face_probes(ds, "lead"), face_probes(ds, "trail")
    if len(lead) < 2 or len(trail) < 2:
        return None
    rho0, U, D = float(ds.attrs["rho0"]), float(ds.attrs["U_ref"]), float(ds.attrs["L_ref"])
    y = ds["probe_y"].values
    names = [str(n) for n in ds["probe"].values]

    def integral(face):
        cols = [names.index(n) for n in face]
        return np.trapezoid(ds["probe_p"].values[:, cols], y[cols], axis=1)
    return (integral(lead) - integral(trail)) / (0.5 * rho0 * U * U * D)


def square_drag(ds, t0=1.2, t1=8.0, body="square"):
    """The moving square's drag against SPHERIC 6's reference: Cd(t) = -F_x / (0.5 rho0 U^2
    D) from the loads on ``body`` (pressure and viscous parts), the reference Cd_p + Cd_v
    interpolated onto the probe times; over t0 <= t <= t1 the RMS difference over the
    reference's mean ("rms_over_mean"), the means ("mean", "ref_mean"), the viscous part's
    means ("viscous_mean", "ref_viscous_mean"), the amplitude spectrum of the difference
    there ("freqs" [Hz], "amplitude", Hann window, the mean removed) and the frequency of its
    largest peak ("peak_hz": a closed box's acoustic modes show at multiples of
    c0 / (2 L)), and the series ("t", "cd", "cd_ref").  With face probes, also Cd with its
    pressure part from the surface (:func:`surface_drag`) and its viscous part from the
    loads: "surface_rms_over_mean", "surface_mean" and the series "cd_surface".  Raises
    ValueError when the reference series is absent."""
    from ..reference import read_reference, reference_path
    path = reference_path(SQUARE_REFERENCE)
    if path is None:
        raise ValueError(f"reference absent: {SQUARE_REFERENCE}")
    ref = read_reference(path)
    rho0, U, D = float(ds.attrs["rho0"]), float(ds.attrs["U_ref"]), float(ds.attrs["L_ref"])
    t = ds["probe_time"].values
    cd = -ds["load_fx"].sel(body=body).values / (0.5 * rho0 * U * U * D)
    sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9) & np.isfinite(cd)
    if not sel.any():
        raise ValueError(f"no load sample in [{t0:g}, {t1:g}] s")
    cd_ref = np.interp(t, ref["t"], ref["Cd_p"] + ref["Cd_v"])
    diff = cd[sel] - cd_ref[sel]
    ref_mean = float(np.mean(cd_ref[sel]))
    viscous = -ds["load_fx_viscous"].sel(body=body).values[sel] / (0.5 * rho0 * U * U * D)
    amplitude = np.abs(np.fft.rfft((diff - diff.mean()) * np.hanning(diff.size))) \
        * 2.0 / diff.size
    freqs = np.fft.rfftfreq(diff.size, float(np.median(np.diff(t[sel]))))
    out = {}
    surface = surface_drag(ds)
    if surface is not None:  # the pressure part from the faces, the viscous from the sums
        cd_s = surface - ds["load_fx_viscous"].sel(body=body).values / (0.5 * rho0 * U * U * D)
        ok = sel & np.isfinite(cd_s)
        out = {"surface_rms_over_mean": float(np.sqrt(np.mean((cd_s[ok] - cd_ref[ok]) ** 2))
                                              / float(np.mean(cd_ref[ok]))),
               "surface_mean": float(np.mean(cd_s[ok])), "cd_surface": cd_s}
    return {**out, "rms_over_mean": float(np.sqrt(np.mean(diff ** 2)) / ref_mean),
            "mean": float(np.mean(cd[sel])), "ref_mean": ref_mean,
            "viscous_mean": float(np.mean(viscous)),
            "ref_viscous_mean": float(np.mean(np.interp(t[sel], ref["t"], ref["Cd_v"]))),
            "freqs": freqs, "amplitude": amplitude,
            "peak_hz": float(freqs[1:][np.argmax(amplitude[1:])]), "t": t, "cd": cd,
            "cd_ref": cd_ref}


def sloshing_peaks(ds, probe="sensor1", periods=4):
    """The largest pressure [Pa] at ``probe`` in each roll period after the first (the
    ramp's), periods 2, 3, ...; the first is the first impact peak."""
    T = json.loads(ds.attrs["case_params"])["period"]
    t = ds["probe_time"].values
    p = ds["probe_p"].sel(probe=probe).values
    out = []
    for k in range(1, periods + 1):
        sel = (t >= k * T) & (t < (k + 1) * T)
        out.append(float(p[sel].max()) if sel.any() else math.nan)
    return out


def first_impact(ds, probe="sensor1", periods=4):
    """(peak [Pa], its period) of the first roll period after the ramp whose largest
    pressure at ``probe`` exceeds 2 rho0 g H (twice the still water's pressure at the floor:
    a wave's impact, not its run-up); (NaN, 0) when none does."""
    level = 2.0 * float(ds.attrs["rho0"]) * float(ds.attrs["g"]) * float(ds.attrs["H"])
    for k, peak in enumerate(sloshing_peaks(ds, probe, periods), start=2):
        if peak > level:
            return peak, k
    return math.nan, 0


def moving_metrics(ds):
    """The comparison table's measures of a moving-wall case (``sphbc compare``): the
    accelerated tank's error against g + a, the piston's wave height over Biesel's at each
    gauge, the moving square's Cd RMS over the reference mean, the rolled tank's first
    impact peak (:func:`first_impact`); NaN where a run is too short or a reference is
    absent."""
    case = ds.attrs["case"]
    try:
        if case == "accelerated-tank":
            return {"tank_error_g_plus_a": accelerated_tank_error(ds)[0]}
        if case == "piston":
            return {f"wave_height_{k}": v[0] for k, v in piston_metrics(ds).items()}
        if case == "moving-square":
            return {"cd_rms_over_mean": square_drag(ds)["rms_over_mean"]}
        if case == "sloshing":
            return {"sensor1_first_impact_Pa": first_impact(ds)[0]}
    except (ValueError, KeyError):
        return {}
    return {}


def standing_wave_frequency(ds):
    """The standing wave's frequency over linear theory's: the surface at the case's gauge
    (:func:`gauge_series`) fitted by least squares, over a scan of omega within +-20 % of
    the linear value (steps of 0.05 %), with a + b t + (c + d t) sin(omega t) + (e + f t)
    cos(omega t) (a slow drift of the level and a linearly changing amplitude); returns
    (omega / omega_linear, the amplitude at t = 0 over the case's a)."""
    from ..cases.waves import mode_omega
    p = json.loads(ds.attrs["case_params"])
    H, L = float(ds.attrs["H"]), float(p["tank_length"])
    w0 = mode_omega(H, L, float(ds.attrs["g"]))
    t, eta = gauge_series(ds, p["gauge_x"] * L)
    ok = np.isfinite(eta)
    t, eta = t[ok], eta[ok]
    best = None
    for w in np.linspace(0.8, 1.2, 801) * w0:
        s, c = np.sin(w * t), np.cos(w * t)
        A = np.column_stack([np.ones_like(t), t, s, t * s, c, t * c])
        coef = np.linalg.lstsq(A, eta, rcond=None)[0]
        r = float(np.sum((A @ coef - eta) ** 2))
        if best is None or r < best[0]:
            best = (r, w, coef)
    _, w, coef = best
    a0 = math.hypot(coef[2], coef[4]) / (p["amplitude"] * H * math.cos(math.pi * p["gauge_x"]))
    return w / w0, a0


def first_harmonic(ds, gauge_x, first=4, last=7):
    """(amplitude [m], phase [rad]) of the surface at ``gauge_x`` at the paddle's own
    frequency, least squares over periods ``first`` to ``last`` after the start (with the
    mean and the second harmonic fitted beside it)."""
    p = json.loads(ds.attrs["case_params"])
    from ..cases.moving import wave_period
    d = float(ds.attrs["H"])
    T = wave_period(d, p["kd"])
    w = 2.0 * math.pi / T
    t0 = p["start_tstar"] * math.sqrt(d / float(ds.attrs["g"]))
    t, eta = gauge_series(ds, gauge_x)
    sel = (t >= t0 + (first - 1) * T - 1e-9) & (t <= t0 + last * T + 1e-9) & np.isfinite(eta)
    t, eta = t[sel], eta[sel]
    A = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t), np.cos(2 * w * t),
                         np.sin(2 * w * t)])
    c = np.linalg.lstsq(A, eta, rcond=None)[0]
    return math.hypot(c[1], c[2]), math.atan2(c[2], c[1])


def piston_dispersion(ds, gauges=(1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0), near=(0.5, 1.0)):
    """The piston's wave against linear theory through its own wave number: (k d measured
    from the first harmonic's phase along the ``gauges`` [in d], least squares; twice the
    first harmonic's mean amplitude at the ``near`` gauges over the target height; Biesel's
    H/S at the measured k d over H/S at the case's k d -- the height a piston of the same
    stroke makes for a wave of that wave number)."""
    p = json.loads(ds.attrs["case_params"])
    d = float(ds.attrs["H"])
    fits = {g: first_harmonic(ds, g * d) for g in set(gauges) | set(near)}
    phases = np.unwrap([fits[g][1] for g in gauges])
    kd = abs(float(np.polyfit(np.asarray(gauges), phases, 1)[0]))
    height = 2.0 * np.mean([fits[g][0] for g in near]) / (p["wave_height"] * d)

    def ratio(k):
        return 2.0 * (math.cosh(2 * k) - 1.0) / (math.sinh(2 * k) + 2 * k)
    return kd, float(height), ratio(kd) / ratio(p["kd"])
