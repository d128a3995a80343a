"""Run output streamed to disk as it is made, safe after ``kill -9``, and resumable.

While a run goes, its file has the *streaming layout*: netCDF-3 (CDF5,
``NETCDF3_64BIT_DATA``) with every dimension fixed when the run starts -- the snapshot
times (``sim.output_times``) and the probe grid are known then -- so the header is
written once and never again, and each snapshot is written in place at a fixed offset.
A flush (every snapshot time) writes the snapshot and the probe samples since the last
one, ``sync()``\\ s, then advances the 0-d counters ``progress_*`` (snapshots and probe
samples written, steps, rate evaluations, wall time) and syncs again: the counters never
name data that has not reached the operating system, so a process killed at any moment
leaves a file that ``xarray.open_dataset`` opens, with every flushed snapshot.  HDF5
(the final format) gives no such guarantee for a file being appended to.  The file is
written without fill (unwritten snapshots are holes, read as 0; their ``time`` is NaN)
and its attributes are those of the start (``status = "running"``): netCDF-3 attributes
are not rewritten in data mode, the counters carry the progress.

At the end (completed, diverged, or stopped by SIGINT / SIGTERM: status ``interrupted``)
the standard file (:func:`sphbc.record.write_netcdf`'s variables, dims, dtypes and
attributes, plus ``config_hash``) is written beside it, copied chunk row by chunk row
(memory O(particles)), and ``os.replace``\\ d over it.  After each flush a checkpoint
``F.nc.checkpoint.npz`` (the run's ``Simulation.checkpoint_state`` and the recorder's
counters, float64) is written to a temporary file and renamed; ``--resume`` continues
from it (:func:`run_streamed`).  :func:`sphbc.io.runfile.open_run` reads either layout; the hash ``--resume`` checks is
:func:`sphbc.io.fingerprint.config_hash`.
"""
import json
import os
import shutil
import signal
import threading
import time

import numpy as np

from ..errors import SphbcError
from .attrs import output_attrs
from .fingerprint import config_hash, sources_hash  # noqa: F401  (re-exported)
from .runfile import PROGRESS, open_run, say_cut_off  # noqa: F401  (re-exported)
from .recorder import SNAPSHOT_FIELDS, coordinate_attrs, in_id_order, probe_attrs
from .load_series import define_loads, fill_bodies, load_attrs, read_loads, write_loads

FINISHED = ("completed", "diverged", "refused")  # a file's status that --resume skips
CHUNK_BYTES = 1 << 18  # final file: particle fields in chunks of about 256 KiB (whole snapshots)


class OutputError(SphbcError):
    """Writing the run's file or checkpoint failed; what was flushed before is kept."""


def checkpoint_path(path):
    return f"{path}.checkpoint.npz"


def _file_status(path):
    """(status, config_hash, t_end) of a run file of either layout."""
    import netCDF4
    try:
        with netCDF4.Dataset(path) as nc:
            status = "running" if "progress_snapshots" in nc.variables else nc.getncattr("status")
            get = lambda k: nc.getncattr(k) if k in nc.ncattrs() else None  # noqa: E731
            return status, get("config_hash"), get("t_end")
    except (OSError, RuntimeError, AttributeError) as exc:
        raise SphbcError(f"--resume: {path} is not a readable sphbc run file: {exc}") from None


# ------------------------------------------------------------------ the writer
class StreamWriter:
    """The run's file in the streaming layout and its checkpoint; the Recorder's sink.

    Created at the first flush (t = 0) or, resuming, when the run starts (copying what the
    checkpoint covers from the old file).  Every write error becomes one
    :class:`OutputError`."""

    def __init__(self, path, chash, resume=None, stop=None):
        self.path = str(path)
        self.chash = chash
        self.resume = resume  # the checkpoint dict of a resumed run, or None
        self.stop = stop
        self.nc = None
        self.n_snap = self.n_probe = 0
        self.wall_before = float(resume["recorder/wall_time"]) if resume else 0.0
        self.started = time.perf_counter()
        self.t_flushed = None

    # hooks the Recorder calls
    def restored(self, sim, rec):
        """Recorder.sphbc_run_start: on resume, set the recorder's counters, make the new
        streaming file from the old one and return True (t is a snapshot written already)."""
        if self.resume is None:
            return False
        r = self.resume
        rec.next_k = int(r["recorder/next_k"])
        rec.has_scheme_pressure = bool(r["recorder/has_scheme_pressure"])
        self._create(sim, rec, copy_from=self.path, n_snap=int(r["recorder/n_snap"]),
                     n_probe=int(r["recorder/n_probe"]))
        return True

    def flush(self, sim, rec):
        """Write the snapshot at sim.t and the probe samples since the last flush, then the
        counters, then the checkpoint."""
        if self.nc is None:
            self._create(sim, rec)
        k = self.n_snap
        try:
            f, by_id = sim.fluid, in_id_order(sim.fluid)
            for name in SNAPSHOT_FIELDS:
                self.nc[name][k, :] = by_id(getattr(f, name))
            self._write_probes(rec)
            self.nc.sync()
            self.nc["time"][k] = sim.t
            self.n_snap = k + 1
            self._write_progress(sim)
            self.nc.sync()
        except (OSError, RuntimeError) as exc:
            raise self._error(exc, sim.t) from None
        self.t_flushed = sim.t
        self._write_checkpoint(sim, rec)

    def step_end(self, sim):
        """After every step: a pending SIGINT / SIGTERM asks the run to stop here (the step
        and its flush are done; :meth:`Simulation.request_stop`), status ``interrupted``."""
        if self.stop is not None and self.stop.signum is not None:
            sim.request_stop()

    # at the end
    def finish(self, sim, rec, attrs):
        """Flush the last probe samples, then write the standard file over the streaming one."""
        if self.nc is None:
            self._create(sim, rec)
        try:
            self._write_probes(rec)
            self._write_progress(sim)
            self.nc.sync()
            self.nc.close()
        except (OSError, RuntimeError) as exc:
            raise self._error(exc, sim.t) from None
        self.nc = None
        tmp = f"{self.path}.final.tmp"
        try:
            finalise(self.path, tmp, dict(attrs, config_hash=self.chash))
            os.replace(tmp, self.path)
        except (OSError, RuntimeError) as exc:
            _remove(tmp)
            raise OutputError(f"writing the final file {self.path} failed: {_why(exc)}; it keeps "
                              f"all {self.n_snap} snapshots in the streaming layout "
                              "(sphbc.stream.open_run reads it; --resume finishes it)") from None
        except BaseException:
            _remove(tmp)
            raise

    def close(self):
        if self.nc is not None:
            try:
                self.nc.close()
            except (OSError, RuntimeError):
                pass  # a failed write was reported already; what was synced is on disk
            self.nc = None

    # internals
    def _create(self, sim, rec, copy_from=None, n_snap=0, n_probe=0):
        import netCDF4
        f = sim.fluid
        dims = {"time": len(sim.output_times), "particle": f.n, "probe_time": rec.n_probe,
                "probe": len(rec.probe_names)}
        names = [s.encode() for s in rec.probe_names]
        dims["probe_strlen"] = max([1] + [len(s) for s in names])
        _check_space(self.path, 4 * dims["time"] * f.n * len(SNAPSHOT_FIELDS)
                     + 2 * 8 * 12 * f.n)
        tmp = f"{self.path}.part"
        attrs = dict(_start_attrs(sim), config_hash=self.chash, sphbc_layout="streaming")
        try:
            nc = netCDF4.Dataset(tmp, "w", format="NETCDF3_64BIT_DATA")
            nc.set_fill_off()
            for k, n in dims.items():
                nc.createDimension(k, n)
            for k in PROGRESS:  # small variables first, the particle fields last
                nc.createVariable(k, "f8" if k.endswith("_s") else "i8", ())
                if k == PROGRESS[0]:
                    _reserve_header(nc, attrs, rec)
            ca = coordinate_attrs()
            for k, dt, d in (("time", "f8", ("time",)), ("particle", "i8", ("particle",)),
                             ("probe_time", "f8", ("probe_time",)),
                             ("probe", "S1", ("probe", "probe_strlen")),
                             ("probe_x", "f8", ("probe",)), ("probe_y", "f8", ("probe",))):
                nc.createVariable(k, dt, d).setncatts(ca[k])
            nc["probe"].setncattr("_Encoding", "utf-8")
            pa = probe_attrs()
            probe_vars = [k for k in pa if k != "probe_p_scheme" or rec.has_scheme_pressure]
            for k in probe_vars:
                d = ("probe_time",) if k == "front_x" else ("probe_time", "probe")
                nc.createVariable(k, "f8", d).setncatts(
                    dict(pa[k], **({"coordinates": "probe_x probe_y"} if len(d) == 2 else {})))
            probe_vars += define_loads(nc, rec)  # the walls' loads (Case.loads), on probe_time
            for k, a in _field_attrs().items():
                nc.createVariable(k, "f4", ("time", "particle")).setncatts(a)
            nc.setncatts(attrs)
            nc["time"][:] = np.full(dims["time"], np.nan)
            nc["probe_time"][:] = np.full(dims["probe_time"], np.nan)
            for k in probe_vars:
                nc[k][:] = np.full(nc[k].shape, np.nan)
            nc["particle"][:] = in_id_order(f)(f.id)
            pv = nc["probe"]
            pv.set_auto_chartostring(False)
            L = dims["probe_strlen"]
            pv[:] = np.frombuffer(b"".join(s.ljust(L, b"\0") for s in names),
                                  "S1").reshape(len(names), L)
            nc["probe_x"][:] = rec.px
            nc["probe_y"][:] = rec.py
            fill_bodies(nc, rec)
            self.nc = nc
            if copy_from is not None:
                _copy_flushed(copy_from, nc, n_snap, n_probe, probe_vars)
            self.n_snap, self.n_probe = n_snap, n_probe
            self._write_progress(sim)
            nc.sync()
            os.replace(tmp, self.path)
        except (OSError, RuntimeError) as exc:
            self.close()
            _remove(tmp)
            raise OutputError(f"cannot write {self.path}: {_why(exc)}") from None
        except BaseException:
            self.close()
            _remove(tmp)
            raise

    def _write_probes(self, rec):
        n = len(rec.probe_t)
        if not n:
            return
        a, b = self.n_probe, self.n_probe + n
        nc = self.nc
        nc["probe_time"][a:b] = np.asarray(rec.probe_t, float)
        shape = (n, len(rec.probe_names))
        for k in ("probe_p", "probe_u", "probe_v"):
            nc[k][a:b] = np.asarray(getattr(rec, k), float).reshape(shape)
        if rec.has_scheme_pressure:
            nc["probe_p_scheme"][a:b] = np.asarray(rec.probe_p_scheme, float).reshape(shape)
        nc["front_x"][a:b] = np.asarray(rec.front_x, float)
        write_loads(nc, rec, a, b)
        for lst in (rec.probe_t, rec.probe_p, rec.probe_u, rec.probe_v, rec.probe_p_scheme,
                    rec.front_x):
            lst.clear()
        self.n_probe = b

    def _wall_time(self):
        return self.wall_before + time.perf_counter() - self.started

    def _write_progress(self, sim):
        nc = self.nc
        for k, v in (("progress_snapshots", self.n_snap), ("progress_probe_samples", self.n_probe),
                     ("progress_steps", sim.step_count),
                     ("progress_rate_evaluations", sim.evaluations),
                     ("progress_wall_time_s", self._wall_time())):
            nc[k].assignValue(v)

    def _write_checkpoint(self, sim, rec):
        state = sim.checkpoint_state()
        state.update({"recorder/next_k": rec.next_k, "recorder/n_snap": self.n_snap,
                      "recorder/n_probe": self.n_probe,
                      "recorder/has_scheme_pressure": bool(rec.has_scheme_pressure),
                      "recorder/wall_time": self._wall_time(), "meta/config_hash": self.chash})
        path = checkpoint_path(self.path)
        tmp = f"{path}.tmp"
        try:
            with open(tmp, "wb") as fh:
                np.savez(fh, **state)
            os.replace(tmp, path)
        except OSError as exc:
            _remove(tmp)
            raise self._error(exc, sim.t) from None

    def _error(self, exc, t):
        kept = (f"{self.n_snap} snapshots to t = {self.t_flushed:g} s are kept"
                if self.t_flushed is not None else "nothing was flushed")
        return OutputError(f"writing {self.path} failed at t = {t:.6g} s: {_why(exc)}; {kept} "
                           "(sphbc run ... --resume continues)")


def _why(exc):
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


def _check_space(path, need):
    """Refuse, before the first step, a disk without room for the streaming file."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return
    if free < need:
        raise OutputError(f"cannot write {path}: the run needs about {need / 1e6:.0f} MB, "
                          f"{free / 1e6:.0f} MB are free there")


def _reserve_header(nc, attrs, rec):
    """Make room for the whole header once: netCDF4-python ends define mode after every
    definition, and netCDF-3 moves (writes out) all data defined so far whenever the
    header outgrows the space before it.  A large attribute set and deleted after the
    first variable leaves that space (netCDF-C keeps the start of the data where it was)."""
    text = (json.dumps(attrs, default=str) + json.dumps(probe_attrs()) + "".join(rec.probe_names)
            + (json.dumps(load_attrs()) + "".join(rec.load_names) if rec.load_names else ""))
    pad = 8192 + 2 * len(text.encode())
    nc.setncattr("sphbc_header_space", " " * pad)
    nc.delncattr("sphbc_header_space")


def _field_attrs():
    out = {}
    for name, (units, long_name, std) in SNAPSHOT_FIELDS.items():
        a = {"units": units, "long_name": f"fluid particle {long_name}"}
        if std:
            a["standard_name"] = std
        out[name] = a
    return out


def _start_attrs(sim):
    attrs = output_attrs(sim)
    return {k: v for k, v in attrs.items() if v is not None}


def _copy_flushed(src_path, nc, n_snap, n_probe, probe_vars):
    """Copy the first n_snap snapshots and n_probe probe samples of a run file (either
    layout) into the new streaming file ``nc``, one snapshot at a time."""
    import netCDF4
    with netCDF4.Dataset(src_path) as src:
        src.set_auto_mask(False)
        have = (int(src["progress_snapshots"][...]) if "progress_snapshots" in src.variables
                else src.dimensions["time"].size)
        if have < n_snap or src.dimensions["particle"].size != nc.dimensions["particle"].size:
            raise OutputError(f"--resume: {src_path} holds {have} snapshots, its checkpoint "
                              f"{n_snap}; run without --resume")
        for k in range(n_snap):
            for name in SNAPSHOT_FIELDS:
                nc[name][k, :] = src[name][k, :]
        nc["time"][:n_snap] = src["time"][:n_snap]
        for k in ["probe_time", *probe_vars]:
            nc[k][:n_probe] = src[k][:n_probe]


def finalise(src_path, dst_path, attrs):
    """Write the standard run file ``dst_path`` (NETCDF4, float32 zlib particle fields) from
    a streaming-layout file, chunk row by chunk row."""
    import netCDF4
    import xarray as xr
    from .recorder import run_dataset
    with xr.open_dataset(src_path) as src:
        n = int(src["progress_snapshots"].values)
        m = int(src["progress_probe_samples"].values)
        ds = run_dataset(src["particle"].values, src["time"].values[:n],
                         [str(s) for s in src["probe"].values], src["probe_x"].values,
                         src["probe_y"].values, src["probe_time"].values[:m],
                         src["probe_p"].values[:m],
                         src["probe_p_scheme"].values[:m] if "probe_p_scheme" in src else None,
                         src["front_x"].values[:m], attrs, fields=None, loads=read_loads(src, m),
                         **{k: src[k].values[:m] for k in ("probe_u", "probe_v") if k in src})
        ds.to_netcdf(dst_path, engine="netcdf4")
    n_particle = ds.sizes["particle"]
    ct = max(1, min(n, CHUNK_BYTES // (4 * max(n_particle, 1))))
    cache = netCDF4.get_chunk_cache()
    netCDF4.set_chunk_cache(0, 0, 1.0)  # whole chunks go straight to disk: memory O(chunk)
    try:
        with netCDF4.Dataset(src_path) as s, netCDF4.Dataset(dst_path, "a") as d:
            s.set_auto_mask(False)
            d.set_auto_mask(False)
            for name, a in _field_attrs().items():
                v = d.createVariable(name, "f4", ("time", "particle"), zlib=True, complevel=1,
                                     shuffle=True, fill_value=np.float32(np.nan),
                                     chunksizes=(ct, max(n_particle, 1)) if n else None)
                v.setncatts(a)
                for t0 in range(0, n, ct):
                    v[t0:t0 + ct, :] = s[name][t0:min(t0 + ct, n), :]
    finally:
        netCDF4.set_chunk_cache(*cache)


# ------------------------------------------------------------------ signals
class StopSignals:
    """While a run goes: the first SIGINT or SIGTERM is noted (the run stops after the
    step under way, :meth:`StreamWriter.step_end`), a second raises KeyboardInterrupt at
    once (the loop ends at once, status ``interrupted``).  Installed only in the main thread; the previous handlers come back on exit."""

    def __enter__(self):
        self.signum = None
        self.saved = {}
        if threading.current_thread() is threading.main_thread():
            for s in (signal.SIGINT, signal.SIGTERM):
                self.saved[s] = signal.signal(s, self._handle)
        return self

    def _handle(self, signum, frame):
        if self.signum is not None:
            raise KeyboardInterrupt
        self.signum = signum

    def __exit__(self, *exc):
        for s, h in self.saved.items():
            signal.signal(s, h)
        return False


# ------------------------------------------------------------------- the run
def _resume_from(out, chash, t_end, dt_out):
    """The checkpoint to resume ``out`` from; None when the run is finished (nothing to do).
    Refuses, in one line, a file of another configuration or code."""
    status, file_hash, file_t_end = _file_status(out)
    if file_hash != chash:
        raise SphbcError(f"--resume: {out} was made by a different case, scheme, settings, "
                         "dt_out or code; run without --resume to start again")
    extend = status == "completed" and file_t_end is not None and t_end > file_t_end + 1e-12
    if status.split(":")[0] in FINISHED and not extend:
        return None
    ckpt = checkpoint_path(out)
    try:
        with np.load(ckpt, allow_pickle=False) as z:
            state = {k: z[k] for k in z.files}
    except (OSError, ValueError) as exc:
        raise SphbcError(f"--resume: no readable checkpoint {ckpt} ({_why(exc)}); run without "
                         "--resume to start again") from None
    if str(state.get("meta/config_hash")) != chash:
        raise SphbcError(f"--resume: {ckpt} belongs to another run; run without --resume")
    t = float(state["t"])
    if t > t_end + 1e-12:
        raise SphbcError(f"--resume: the checkpoint is at t = {t:g} s, after --t-end {t_end:g}")
    k = t / dt_out
    if t < t_end and abs(k - round(k)) > 1e-9:
        raise SphbcError(f"--resume: the run ended at t = {t:g} s, not a multiple of dt_out = "
                         f"{dt_out:g}; it cannot be continued to t = {t_end:g} s")
    return state


def run_streamed(sim, recorder, out, t_end, dt_out, progress=None, resume=False):
    """Run ``sim`` writing ``out`` as it goes (module docstring); return False when
    ``resume`` finds ``out`` finished already (nothing run), else True.

    ``resume`` without a file at ``out`` starts the run afresh.  Sets ``sim.stop_signal``
    (the SIGINT / SIGTERM that stopped the run, or None)."""
    chash = config_hash(sim, recorder, dt_out)
    state = None
    if resume and os.path.exists(out):
        state = _resume_from(out, chash, t_end, dt_out)
        if state is None:
            return False
    _check_writable(out)
    with StopSignals() as stop:
        writer = StreamWriter(out, chash, resume=state, stop=stop)
        recorder.sink = writer
        sim.status = "running"
        if progress is not None and hasattr(progress, "start"):
            progress.start(sim, t_end)
        try:
            sim_state = None if state is None else {
                k: v for k, v in state.items() if not k.startswith(("recorder/", "meta/"))}
            sim.run(t_end, dt_out, progress=progress, restore=sim_state)
            sim.wall_time += writer.wall_before
            sim.stop_signal = stop.signum
            writer.finish(sim, recorder, output_attrs(sim))
        finally:
            writer.close()
            recorder.sink = None
    return True


def _check_writable(out):
    """Refuse an output path that cannot be written, before anything runs."""
    import tempfile
    if os.path.isdir(out):
        raise OutputError(f"cannot write {out}: it is a directory")
    folder = os.path.dirname(out) or "."
    try:
        if os.path.exists(folder) and not os.path.isdir(folder):
            raise NotADirectoryError(20, f"{folder} is not a directory")
        os.makedirs(folder, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".sphbc-write-check-")
        os.close(fd)
        os.remove(probe)
    except OSError as exc:
        raise OutputError(f"cannot write {out}: {_why(exc)}") from None


__all__ = ["open_run", "run_streamed", "finalise", "config_hash", "sources_hash",
           "checkpoint_path", "OutputError"]
