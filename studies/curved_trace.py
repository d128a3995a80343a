"""Where the dam breaks against a cylinder stop: each diverged ``dambreak-*`` run of
studies/curved.py re-run to its stop, and the particle that stopped it placed against the
cylinder and the floor (``python studies/trace_divergence.py`` follows one step by step).

The traces are kept in studies/out/curved/dambreak-traces.json, keyed by run name and the
run's status, so ``--tables`` reads them and a run that stops elsewhere is traced again.
"""
import json
import math

import numpy as np



def _trace(config, stop):
    """The particle that stopped ``config``'s run, re-run to just past ``stop`` [s]: the
    fastest where the speed guard stopped it, else the one farthest from rho0; with its
    clearance from the cylinder and its height above the floor in dx."""
    from sphbc import api
    sim, _ = api.prepare(case=config["case"], scheme=config["scheme"],
                         resolution=config["resolution"], settings=config.get("settings", {}))
    status = sim.run(stop + 0.01, 0.01)
    f = sim.fluid
    change = f.rho / sim.rho0 - 1.0
    k = int(np.argmax(np.hypot(f.u, f.v) if "speed" in status else np.abs(change)))
    x, y = float(f.x[k]), float(f.y[k])
    neighbours = int((np.hypot(f.x - x, f.y - y) < sim.support).sum()) - 1
    cx, cy = sim.case.extra["centre"]
    R = sim.case.extra["radius"]
    return {"status": status, "t": sim.t, "id": int(f.id[k]), "change": float(change[k]),
            "x": x, "y": y, "speed": float(math.hypot(f.u[k], f.v[k])),
            "clearance_dx": (math.hypot(x - cx, y - cy) - R) / sim.dx, "height_dx": y / sim.dx,
            "gap_dx": (cy - R) / sim.dx, "neighbours": neighbours}


def traces(runs, configs, cache, refresh):
    """{run name: trace} for the diverged ``dambreak-`` runs of ``runs`` ({name: (path,
    why)}); traced anew where ``refresh`` and the cache lacks the run at its status."""
    from sphbc.io.runfile import open_run
    known = json.loads(cache.read_text()) if cache.exists() else {}
    by_name = dict(configs)
    out = {}
    for name, (path, _) in sorted(runs.items()):
        if path is None or not name.startswith("dambreak-"):
            continue
        status = open_run(path).attrs["status"]
        if not status.startswith("diverged"):
            continue
        if known.get(name, {}).get("run_status") != status and refresh:
            stop = float(status.rsplit("t=", 1)[1])
            known[name] = {"run_status": status, **_trace(by_name[name], stop)}
            cache.write_text(json.dumps(known, indent=1, default=float))
        if known.get(name, {}).get("run_status") == status:
            out[name] = known[name]
    return out


def trace_rows(found, label_of):
    """Rows: run, H/dx, traced stop [s], the status's stop [s], particle, rho/rho0 - 1,
    speed [m/s], x, y [m], clearance from the cylinder, height above the floor and the
    floor gap [dx], fluid neighbours."""
    rows = []
    for name, r in found.items():
        label, res = label_of(name)
        rows.append([label, res, r["t"], float(r["run_status"].rsplit("t=", 1)[1]), r["id"],
                     r["change"], r["speed"], r["x"], r["y"], r["clearance_dx"],
                     r["height_dx"], r["gap_dx"], r["neighbours"]])
    return sorted(rows, key=lambda row: (row[0], row[1]))


TRACE_HEADER = ["run", "H/dx", "traced stop s", "run's stop s", "particle", "rho/rho0 - 1",
                "speed m/s", "x m", "y m", "off cylinder dx", "above floor dx", "gap dx",
                "neighbours"]



def excursions(ds):
    """The particles of a dam-break run that are outside the tank or inside the cylinder in
    any snapshot: (count, deepest [dx], the walls crossed, snapshots with any, how many
    are still outside at the last snapshot)."""
    x, y = ds["x"].values, ds["y"].values
    dx, L = float(ds.attrs["dx"]), float(ds.attrs["tank_length"])
    p = json.loads(ds.attrs["case_params"])
    R, cx, cy = p["cylinder_radius"], p["cylinder_x"], p["cylinder_radius"] + p["floor_gap"]
    depth = {"floor": -y, "left wall": -x, "right wall": x - L,
             "cylinder": R - np.hypot(x - cx, y - cy)}
    out = np.zeros(x.shape, bool)
    walls = []
    deepest = 0.0
    for name, d in depth.items():
        d = np.where(np.isfinite(d), d, -np.inf)
        if (d > 0).any():
            walls.append(name)
            deepest = max(deepest, float(d.max()) / dx)
            out |= d > 0
    ids = np.flatnonzero(out.any(axis=0))
    last = np.flatnonzero(np.isfinite(x).all(axis=1))[-1]
    return (int(ids.size), deepest, ", ".join(walls) or "-", int(out.any(axis=1).sum()),
            int(out[last].sum()))


def excursion_rows(runs, label_of):
    """Rows: run, H/dx, particles ever outside, deepest [dx], walls crossed, snapshots with
    any, outside at the end, for the ``dambreak-`` runs with any."""
    from sphbc.io.runfile import open_run
    rows = []
    for name, (path, _) in sorted(runs.items()):
        if path is None or not name.startswith("dambreak-"):
            continue
        count, deepest, walls, snaps, end = excursions(open_run(path))
        if count:
            rows.append([*label_of(name), count, deepest, walls, snaps, end])
    return sorted(rows, key=lambda row: (row[0], row[1]))


EXCURSION_HEADER = ["run", "H/dx", "particles", "deepest dx", "walls", "snapshots",
                    "outside at the end"]
