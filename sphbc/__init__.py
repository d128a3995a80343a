"""sphbc: compare solid-wall boundary treatments in 2-D weakly compressible SPH."""
import os

__version__ = "0.1.0"

# numba's OpenMP threads sleep between parallel loops unless the user says otherwise:
# with any other process busy on the cores, spinning threads slow a step several times
# over (studies/speed/).  On a machine of one's own spinning is faster:
# docs/options.md says how (GOMP_SPINCOUNT).  Set before numba loads.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import _moved  # noqa: E402

_moved.install()  # the flat layout's module paths (sphbc.solver, ...) keep working

from .contract.params import Param  # noqa: E402
from .contract.particles import ParticleSet  # noqa: E402
from .contract.registry import (hookimpl, load_schemes, register_scheme,  # noqa: E402
                                unregister_scheme)
from .errors import ConfigError, PluginError, SphbcError  # noqa: E402

__all__ = ["ConfigError", "Param", "ParticleSet", "PluginError", "SphbcError", "__version__",
           "compare", "hookimpl", "load_schemes", "register_scheme", "run", "unregister_scheme"]


def __getattr__(name):
    """``run``, ``compare`` and the ``plots``/``metrics``/``study`` modules load on first use,
    so that ``import sphbc`` stays light (no solver, no matplotlib)."""
    import importlib
    if name in ("run", "compare"):
        return getattr(importlib.import_module(".api", __name__), name)
    if name in ("plots", "metrics", "study"):
        return importlib.import_module(_moved.MOVED[f"{__name__}.{name}"])
    raise AttributeError(f"module 'sphbc' has no attribute {name!r}")
