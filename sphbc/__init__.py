"""sphbc: compare solid-wall boundary treatments in 2-D weakly compressible SPH."""
import os

__version__ = "0.1.0"

# numba's OpenMP threads sleep between parallel loops unless the user says otherwise:
# with any other process busy on the cores, spinning threads slow a step several times
# over (studies/RESULTS.md, Speed).  On a machine of one's own spinning is faster:
# docs/options.md says how (GOMP_SPINCOUNT).  Set before numba loads.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from .errors import ConfigError, PluginError, SphbcError  # noqa: E402
from .params import Param  # noqa: E402
from .particles import ParticleSet  # noqa: E402
from .registry import hookimpl, load_schemes, register_scheme, unregister_scheme  # noqa: E402

__all__ = ["ConfigError", "Param", "ParticleSet", "PluginError", "SphbcError", "__version__",
           "compare", "hookimpl", "load_schemes", "register_scheme", "run", "unregister_scheme"]


def __getattr__(name):
    """``run``, ``compare`` and the ``plots``/``metrics`` modules load on first use, so that
    ``import sphbc`` stays light (no solver, no matplotlib)."""
    import importlib
    if name in ("run", "compare"):
        return getattr(importlib.import_module(".python_api", __name__), name)
    if name in ("plots", "metrics", "study"):
        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module 'sphbc' has no attribute {name!r}")
