"""The module paths of sphbc before its subpackages, kept working: ``import sphbc.solver``
gives the module ``sphbc.core.solver`` itself (the same object, so that attributes set on
it are seen by its own code), and likewise for every name in :data:`MOVED`.  Plugins,
docs/plugins.md and user code written against the flat layout keep running; new code
imports the new paths."""
import importlib
import importlib.abc
import importlib.util
import sys

MOVED = {
    "sphbc.hookspecs": "sphbc.contract.hookspecs",
    "sphbc.registry": "sphbc.contract.registry",
    "sphbc.params": "sphbc.contract.params",
    "sphbc.particles": "sphbc.contract.particles",
    "sphbc.solver": "sphbc.core.solver",
    "sphbc.physics": "sphbc.core.physics",
    "sphbc.kernels": "sphbc.core.kernels",
    "sphbc.eos": "sphbc.core.eos",
    "sphbc.neighbours": "sphbc.core.neighbours",
    "sphbc.verlet": "sphbc.core.verlet",
    "sphbc.interpolation": "sphbc.core.interpolation",
    "sphbc.fieldscan": "sphbc.core.guards",
    "sphbc.numerics": "sphbc.core.numerics",
    "sphbc.wall_particles": "sphbc.geometry.wall_particles",
    "sphbc.casefile": "sphbc.cases.casefile",
    "sphbc.record": "sphbc.io.recorder",
    "sphbc.stream": "sphbc.io.streamed",
    "sphbc.export": "sphbc.io.vtk",
    "sphbc.fanout": "sphbc.runner.fanout",
    "sphbc.study": "sphbc.runner.study",
    "sphbc.sweep": "sphbc.runner.sweep",
    "sphbc.progress": "sphbc.runner.progress",
    "sphbc.bench": "sphbc.runner.bench",
    "sphbc.bench_loop": "sphbc.runner.bench_loop",
    "sphbc.metrics": "sphbc.analysis.metrics",
    "sphbc.plots": "sphbc.analysis.plots",
    "sphbc.ensemble": "sphbc.analysis.ensemble",
    "sphbc.python_api": "sphbc.api",
}


class MovedModules(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old module path and loads it as the module at its new path."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname in MOVED:
            return importlib.util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec):
        return None  # a placeholder, replaced in sys.modules by exec_module

    def exec_module(self, module):
        sys.modules[module.__name__] = importlib.import_module(MOVED[module.__name__])


def install():
    if not any(isinstance(f, MovedModules) for f in sys.meta_path):
        sys.meta_path.append(MovedModules())
