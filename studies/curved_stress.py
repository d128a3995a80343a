"""The wall stress each form of the laminar term carries on a straight wall, beside the
Taylor-Couette torques of studies/curved.py: plane Couette flow (the ``couette`` case at
20 across, adami) run to its end with the loads of both plates recorded, its mean viscous
load per unit length over mu U / W, for each ``laminar_form`` with the couette case's
kernel (cubic, h = 1.3 dx) and with Taylor-Couette's (Wendland, h = 1.5 dx).

Steady Couette flow is linear whatever the viscosity, so the profile cannot show a wrong
viscosity; the wall stress does.  The results are kept in
studies/out/curved/flat-couette-stress.json so that ``--tables`` reads them.
"""
import json

FORMS = ("lo-shao", "monaghan-cleary")
KERNELS = (("cubic", 1.3), ("wendland", 1.5))
RESOLUTION = 20


def _stress(form, kernel, h_over_dx):
    """The plates' mean viscous load over mu U L / W (L the channel's period)."""
    from sphbc import api
    sim, _ = api.prepare("couette", "adami", RESOLUTION,
                         settings={"laminar_form": form, "kernel": kernel,
                                   "h_over_dx": h_over_dx})
    sim.case.loads = tuple(w.name for w in sim.case.walls)
    status = sim.run(sim.case.t_end, sim.case.t_end)
    p = sim.case.params
    mu = sim.rho0 * sim.numerics["nu"]
    exact = mu * sim.case.U_ref / p["width"] * p["length"]
    bottom, top = (sim.loads[w][2] for w in sim.case.loads)  # fx_viscous: +, -
    return status, 0.5 * (bottom - top) / exact


def rows(cache, refresh):
    """[form, kernel, h/dx, H/dx, stress / (mu U / W), status], measured where ``refresh``
    and the cache lacks them."""
    known = json.loads(cache.read_text()) if cache.exists() else {}
    out = []
    for form in FORMS:
        for kernel, h in KERNELS:
            key = f"{form}-{kernel}-{h:g}"
            if key not in known and refresh:
                status, ratio = _stress(form, kernel, h)
                known[key] = {"status": status, "ratio": ratio}
                cache.write_text(json.dumps(known, indent=1))
            if key in known:
                out.append([form, kernel, h, RESOLUTION, known[key]["ratio"],
                            known[key]["status"]])
    return out


HEADER = ["laminar_form", "kernel", "h/dx", "W/dx", "wall stress / (mu U / W)", "status"]
