"""Observers the core always registers: probe sampling (and the walls' loads of a case with
``Case.loads``, :mod:`sphbc.io.load_series`) and snapshot recording, and the netCDF output
contract (xarray -> netCDF4, CF-1.10)."""
import json
import math

import numpy as np

from ..geometry.walls import nearest_normals
from ..core.interpolation import SHEPARD, interpolate
from ..core.neighbours import CellGrid
from ..core.numerics import PROBE_METHOD
from .load_series import add_loads, load_row, load_values

# the velocity at a probe: the pressure's interpolation (PROBE_METHOD) without the clip
VELOCITY_METHOD = ("Shepard interpolation of fluid velocity, the weights of probe_p (simulation "
                   "kernel, smoothing length probe_h_factor h, virtual particles excluded, "
                   "at the probe point moved probe_offset dx along the nearest wall's inward "
                   "normal); probe_clip does not apply; 0 m s-1 with no fluid in the support")
from ..contract.registry import hookimpl

SNAPSHOT_FIELDS = {
    "x": ("m", "horizontal position", "projection_x_coordinate"),
    "y": ("m", "vertical position", "projection_y_coordinate"),
    "u": ("m s-1", "horizontal velocity", None),
    "v": ("m s-1", "vertical velocity", None),
    "rho": ("kg m-3", "density", None),
    "p": ("Pa", "pressure", None),
}


def fluid_values_at(sim, px, py, fields, method=SHEPARD, h_factor=1.0, **options):
    """Interpolate fluid fields (arrays over ``sim.fluid``) at points (px, py) from the
    current fluid positions, with smoothing length ``h_factor`` times the simulation's (a
    periodic run's images included)."""
    f, index = sim.fluid_images(sim.support * h_factor)
    if f is not sim.fluid:  # a periodic run: the fields of the images too
        fields = [np.asarray(a)[index] for a in fields]
    grid = CellGrid(f.x, f.y, sim.support * h_factor)
    return interpolate(px, py, grid.query(px, py), f, fields, sim.h * h_factor, sim.kernel_id,
                       method, **options)[0]


def shepard_pressure(sim, px, py):
    """The core's probe method: Shepard interpolation of fluid pressure at (px, py), with
    the numerics ``probe_h_factor`` (smoothing length / h) and ``probe_clip`` (negative
    pressure taken as 0)."""
    return shepard_probe(sim, px, py)[0]


def shepard_probe(sim, px, py):
    """(p, u, v) at (px, py) by the core's probe method (:func:`shepard_pressure`), in one
    interpolation: the same weights for the velocity, which ``probe_clip`` leaves alone.
    Each field is its own sum in the same order, so p is the bits of p alone."""
    f = sim.fluid
    p = f.p
    if sim.numerics["probe_clip"]:
        p = np.maximum(p, 0.0)
    return fluid_values_at(sim, px, py, [p, f.u, f.v], h_factor=sim.numerics["probe_h_factor"])


def in_id_order(f):
    """A function that returns a copy of a field of the particle set ``f`` in increasing
    id: what a run file holds, whatever order the core keeps the fluid in."""
    index = f.id_order()
    return (lambda a: a.copy()) if index is None else (lambda a: a[index])


def front_position(sim):
    """Surge front: largest x of fluid particles with y < 3 dx (NaN if none)."""
    f = sim.fluid
    low = f.y < 3.0 * sim.dx
    return float(f.x[low].max()) if low.any() else math.nan


def attached_probes(sim, names):
    """Per probe, the index in ``sim.walls`` of the moving wall it is attached to
    (``Case.probe_walls``), -1 for a probe fixed in space; None when none moves."""
    m, on = sim.wall_motion, sim.case.probe_walls
    if m is None or not on:
        return None
    index = {w.name: k for k, w in enumerate(m.reference)}
    return np.array([index[on[k]] if k in on else -1 for k in names], np.int64)


class Recorder:
    """Samples probes on the grid k*probe_dt and stores snapshots at k*dt_out: in memory,
    or, with a ``sink`` (:class:`sphbc.stream.StreamWriter`, set by :func:`sphbc.api.execute`),
    on disk at each snapshot time, keeping only the probe samples since the last one."""

    plugin_name = "core:recorder"

    def __init__(self, probes):
        self.probe_names = list(probes)
        self.px = np.array([probes[k][0] for k in self.probe_names], float)
        self.py = np.array([probes[k][1] for k in self.probe_names], float)
        self.snap_t, self.snaps = [], []
        self.probe_t, self.probe_p, self.probe_p_scheme, self.front_x = [], [], [], []
        self.probe_u, self.probe_v = [], []
        self.has_scheme_pressure = None
        self.load_names, self.probe_loads = [], []  # Case.loads and a (5, body) row a sample
        self.sink = None

    @hookimpl
    def sphbc_run_start(self, sim):
        self.probe_dt = sim.numerics["probe_dt"]
        self.load_names = list(sim.case.loads)
        offset = sim.numerics["probe_offset"] * sim.dx
        m = sim.wall_motion  # probe points are given at t = 0; attached ones move with walls
        self.attached = attached_probes(sim, self.probe_names)
        walls = sim.walls if m is None else m.reference
        if offset > 0.0 and len(self.px):
            n = nearest_normals(self.px, self.py, walls)
            self.sx, self.sy = self.px + offset * n[:, 0], self.py + offset * n[:, 1]
        else:
            self.sx, self.sy = self.px, self.py
        self.n_probe = int(math.floor(sim.t_end / self.probe_dt + 1e-9)) + 1
        self.next_k = 0
        if self.sink is not None and self.sink.restored(sim, self):
            return  # a resumed run: its t is a snapshot written before
        self._record(sim)

    @hookimpl
    def sphbc_step_end(self, sim):
        self._record(sim)
        if self.sink is not None:
            self.sink.step_end(sim)

    def _record(self, sim):
        self._sample_probes(sim)
        if sim.is_snapshot_time:
            if self.sink is not None:
                self.sink.flush(sim, self)
                return
            f, by_id = sim.fluid, in_id_order(sim.fluid)
            self.snap_t.append(sim.t)
            self.snaps.append({k: by_id(getattr(f, k)) for k in SNAPSHOT_FIELDS})

    def _sample_probes(self, sim):
        grid_time = self.next_k * self.probe_dt
        if self.next_k < self.n_probe and sim.t >= grid_time - 1e-12:
            px, py, sx, sy = self.px, self.py, self.sx, self.sy
            if self.attached is not None:  # where the probes' walls have taken them
                px, py = sim.wall_motion.place(self.attached, px, py)
                sx, sy = sim.wall_motion.place(self.attached, sx, sy)
            p, u, v = shepard_probe(sim, sx, sy) if len(px) else np.zeros((3, 0))
            ps = sim.hook.sphbc_wall_pressure(sim=sim, px=px, py=py)
            if self.has_scheme_pressure is None:
                self.has_scheme_pressure = ps is not None
            front = front_position(sim)
            loads = load_row(sim) if self.load_names else None
            # every grid time passed by this step gets this step's values
            while self.next_k < self.n_probe and sim.t >= self.next_k * self.probe_dt - 1e-12:
                self.probe_t.append(self.next_k * self.probe_dt)
                self.probe_p.append(p)
                self.probe_u.append(u)
                self.probe_v.append(v)
                if self.has_scheme_pressure:
                    self.probe_p_scheme.append(np.asarray(ps, float))
                self.front_x.append(front)
                if loads is not None:
                    self.probe_loads.append(loads)
                self.next_k += 1

    def dataset(self, sim, attrs):
        """The run (kept in memory) as an xarray Dataset following the output contract."""
        ids = in_id_order(sim.fluid)(sim.fluid.id)
        fields = {name: (np.stack([s[name] for s in self.snaps]) if self.snaps
                         else np.zeros((0, len(ids)))) for name in SNAPSHOT_FIELDS}
        shape = (len(self.probe_t), len(self.probe_names))
        return run_dataset(ids, np.array(self.snap_t, float), self.probe_names, self.px, self.py,
                           np.array(self.probe_t, float),
                           np.array(self.probe_p, float).reshape(shape),
                           np.array(self.probe_p_scheme, float).reshape(shape)
                           if self.has_scheme_pressure else None,
                           np.array(self.front_x, float), attrs, fields,
                           probe_u=np.array(self.probe_u, float).reshape(shape),
                           probe_v=np.array(self.probe_v, float).reshape(shape),
                           loads=(self.load_names, load_values(self.probe_loads,
                                                               len(self.load_names)))
                           if self.load_names else None)


def coordinate_attrs():
    """Attributes of the coordinate variables of a run file."""
    return {"time": {"units": "s", "long_name": "simulated time of snapshot",
                     "standard_name": "time"},
            "particle": {"long_name": "fluid particle id"},
            "probe_time": {"units": "s", "long_name": "simulated time of probe sample"},
            "probe": {"long_name": "probe name"},
            "probe_x": {"units": "m", "long_name": "probe x position"},
            "probe_y": {"units": "m", "long_name": "probe y position"}}


def probe_attrs():
    """Attributes of the probe series of a run file."""
    return {"probe_p": {"units": "Pa", "long_name": "wall pressure at probe (core method)",
                        "method": PROBE_METHOD},
            "probe_u": {"units": "m s-1", "long_name": "horizontal fluid velocity at probe "
                        "(core method)", "method": VELOCITY_METHOD},
            "probe_v": {"units": "m s-1", "long_name": "vertical fluid velocity at probe "
                        "(core method)", "method": VELOCITY_METHOD},
            "probe_p_scheme": {"units": "Pa",
                               "long_name": "wall pressure at probe (scheme's own method)"},
            "front_x": {"units": "m", "long_name": "surge front position (largest x of fluid "
                        "with y < 3 dx)"}}


def run_dataset(ids, snap_t, probe_names, px, py, probe_t, probe_p, probe_p_scheme, front_x,
                attrs, fields, probe_u=None, probe_v=None, loads=None):
    """A run's xarray Dataset following the output contract; ``fields`` {name: (time,
    particle) array} of SNAPSHOT_FIELDS, or None to leave them out (sphbc.stream adds them
    chunk by chunk); ``probe_p_scheme`` None when the scheme has no wall pressure;
    ``probe_u``, ``probe_v`` (probe_time, probe) the fluid velocity at the probes (None:
    left out, as a file written before they existed); ``loads`` (body names, {variable:
    (probe_time, body) array}) the walls' loads (:mod:`sphbc.io.load_series`; None: none)."""
    import xarray as xr  # imported here: it costs a second at start-up
    ca = coordinate_attrs()
    ds = xr.Dataset(coords={
        "time": ("time", snap_t, ca["time"]),
        "particle": ("particle", ids, ca["particle"]),
        "probe_time": ("probe_time", probe_t, ca["probe_time"]),
        "probe": ("probe", np.array(probe_names, dtype=object), ca["probe"]),
        "probe_x": ("probe", px, ca["probe_x"]),
        "probe_y": ("probe", py, ca["probe_y"]),
    })
    for name, (units, long_name, std) in SNAPSHOT_FIELDS.items():
        if fields is None:
            break
        a = {"units": units, "long_name": f"fluid particle {long_name}"}
        if std:
            a["standard_name"] = std
        ds[name] = (("time", "particle"), fields[name], a)
    pa = probe_attrs()
    ds["probe_p"] = (("probe_time", "probe"), probe_p, pa["probe_p"])
    for name, values in (("probe_u", probe_u), ("probe_v", probe_v)):
        if values is not None:
            ds[name] = (("probe_time", "probe"), values, pa[name])
    if probe_p_scheme is not None:
        ds["probe_p_scheme"] = (("probe_time", "probe"), probe_p_scheme, pa["probe_p_scheme"])
    ds["front_x"] = (("probe_time",), front_x, pa["front_x"])
    ds = add_loads(ds, loads)
    ds.attrs.update(attrs)
    return ds


def write_netcdf(ds, path):
    """Write with float32 particle fields (compressed) and float64 everything else."""
    enc = {k: {"dtype": "float32", "zlib": True, "complevel": 1} for k in SNAPSHOT_FIELDS}
    ds.to_netcdf(path, engine="netcdf4", encoding=enc)


def json_attr(obj):
    return json.dumps(obj, sort_keys=True)
