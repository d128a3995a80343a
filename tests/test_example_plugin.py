"""The example third-party plugin studies/example-plugin (scheme ``kajtar``): its package
metadata, that it uses only sphbc's public API, and that it takes part in discovery,
``sphbc schemes``, ``sphbc run`` and ``sphbc compare`` as an installed plugin would.

CI installs only sphbc, so the module is loaded from the source tree and announced through a
stand-in entry point; the real ``pip install ./studies/example-plugin`` is checked by hand
(docs/plugins.md, "Ship it")."""
import ast
import importlib
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import sphbc
from sphbc import api, cli, registry
from sphbc import testing

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE_PLUGIN = ROOT / "studies" / "example-plugin"
if str(EXAMPLE_PLUGIN) not in sys.path:
    sys.path.insert(0, str(EXAMPLE_PLUGIN))
kajtar = importlib.import_module("sphbc_kajtar")
PUBLIC_MODULES = {"sphbc", "sphbc.geometry", "sphbc.neighbours", "sphbc.kernels"}


def pyproject(path):
    return tomllib.loads(Path(path).read_text())


# ---------------------------------------------------------------- packaging
def test_entry_point_table_names_a_module_with_the_discovery_hook():
    meta = pyproject(EXAMPLE_PLUGIN / "pyproject.toml")
    eps = meta["project"]["entry-points"]["sphbc"]
    assert eps == {"kajtar": "sphbc_kajtar"}
    module_file = EXAMPLE_PLUGIN / (eps["kajtar"] + ".py")
    assert module_file.exists()
    assert meta["tool"]["setuptools"]["py-modules"] == ["sphbc_kajtar"]
    assert hasattr(kajtar.sphbc_register_schemes, "sphbc_impl")
    assert any(d.split(">")[0].split("=")[0].strip() == "sphbc"
               for d in meta["project"]["dependencies"])
    assert meta["project"]["name"] == "sphbc-kajtar"
    assert (EXAMPLE_PLUGIN / meta["project"]["readme"]).exists()


def test_main_package_build_does_not_pick_up_the_example():
    """The root project lists its packages explicitly (no discovery under studies/)."""
    setuptools = pyproject(ROOT / "pyproject.toml")["tool"]["setuptools"]
    assert "packages" in setuptools and isinstance(setuptools["packages"], list)
    assert not any(p.startswith(("studies", "sphbc_kajtar")) for p in setuptools["packages"])
    assert "py-modules" not in setuptools


def test_written_against_the_public_api_only():
    """Imports from sphbc are the documented public modules; no private names, no
    built-in plugin code."""
    tree = ast.parse((EXAMPLE_PLUGIN / "sphbc_kajtar.py").read_text())
    imported = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported += [(a.name, None) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            imported += [(node.module, a.name) for a in node.names]
    sphbc_imports = [(m, n) for m, n in imported if m.split(".")[0] in ("sphbc", "sphbc_plugins")]
    assert sphbc_imports, "the plugin should use sphbc"
    for module, name in sphbc_imports:
        assert module in PUBLIC_MODULES, module
        assert name is None or not name.startswith("_"), name
    used = {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)
            and isinstance(n.value, ast.Name) and n.value.id == "sphbc"}
    assert used <= set(sphbc.__all__), used - set(sphbc.__all__)


# ---------------------------------------------------------------- discovery
@pytest.fixture
def installed(monkeypatch):
    """The plugin as pip would install it: an entry point of another distribution."""
    class EntryPoint:
        name, value, dist = "kajtar", "sphbc_kajtar", None

        def load(self):
            return kajtar

    real = registry.entry_points
    monkeypatch.setenv("SPHBC_BUILTIN_ONLY", "0")
    monkeypatch.setattr(registry, "entry_points",
                        lambda group: [ep for ep in real(group=group)
                                       if ep.dist is not None and ep.dist.name == "sphbc"]
                        + [EntryPoint()])


def test_discovered_beside_the_builtins(installed):
    schemes = sphbc.load_schemes()
    assert {"monaghan", "liu-shao", "mirror", "kajtar"} <= set(schemes)
    assert schemes["kajtar"].provider == "kajtar"
    assert schemes["kajtar"].factory is kajtar.KajtarBoundary


def test_cli_schemes_lists_it(installed, capsys):
    assert cli.main(["schemes", "--params"]) == 0
    out = capsys.readouterr().out
    line = next(ln for ln in out.splitlines() if ln.startswith("kajtar "))
    assert "Monaghan & Kajtar (2009)" in line and line.endswith("[kajtar]")
    assert "scheme.K_over_gH = 4.0" in out and "scheme.beta = 2.0" in out


def test_cli_run_with_it(installed, tmp_path, capsys):
    out = tmp_path / "h.nc"
    rc = cli.main(["run", "hydrostatic", "--scheme", "kajtar", "--resolution", "8",
                   "--t-end", "0.02", "--dt-out", "0.01", "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    assert "hydrostatic/kajtar: completed" in capsys.readouterr().out
    with xr.open_dataset(out) as ds:
        assert ds.attrs["scheme"] == "kajtar" and ds.attrs["scheme_provider"] == "kajtar"
        assert ds.attrs["kajtar_K"] == pytest.approx(4.0 * 9.81 * 0.6)
        assert ds.attrs["kajtar_boundary_particles"] > 0


def test_cli_compare_takes_it_in(installed, tmp_path, capsys):
    # serial (no --workers): the fixture's entry point is patched into this process only,
    # which spawned worker processes would not see
    rc = cli.main(["compare", "hydrostatic", "--schemes", "kajtar,mirror", "--resolution", "8",
                   "--t-end", "0.02", "--out", str(tmp_path / "c")])
    assert rc == 0
    assert "kajtar: completed" in capsys.readouterr().out
    with xr.open_dataset(tmp_path / "c" / "study.nc") as study:
        assert list(study["scheme"].values) == ["kajtar", "mirror"]


def test_bad_parameter_is_a_one_line_config_error(installed):
    with pytest.raises(sphbc.ConfigError, match=r"scheme.beta = 0.5: must be >= 1.0"):
        api.prepare(case="hydrostatic", scheme="kajtar", resolution=8,
                    settings={"scheme.beta": 0.5})


# ---------------------------------------------------------------- physics
def floor_forces(beta, height_over_dx):
    """Wall acceleration on particles height dx above the middle of a box floor, at 41
    positions over one dx along it."""
    xs = 6 * testing.DX + np.linspace(0.0, 1.0, 41) * testing.DX
    z = np.zeros(xs.size)
    fluid = sphbc.ParticleSet(xs, z + height_over_dx * testing.DX, z, z, z + 1000.0, z,
                              z + 3.6)
    sut = testing.scheme_under_test(kajtar.KajtarBoundary, {"beta": beta})
    return testing.wall_forces(testing.simulation(sut, testing.box(12 * testing.DX), fluid))


@pytest.mark.parametrize("height", [0.5, 1.0, 1.5])
def test_force_is_normal_and_smooth_with_half_spacing(height):
    """Monaghan & Kajtar's point: with boundary particles dx/2 apart (beta = 2) the force on
    a particle at least dx/2 off a straight wall is normal to it (tangential part < 1 %) and
    varies by < 2 % as it moves along the wall; at beta = 1 it does not (dx/2: 18 %, 36 %)."""
    ax, ay = floor_forces(2.0, height)
    assert ay.min() > 0
    assert np.abs(ax).max() < 0.01 * ay.mean()
    assert ay.max() - ay.min() < 0.02 * ay.mean()
    if height == 0.5:
        ax1, ay1 = floor_forces(1.0, height)
        assert ay1.max() - ay1.min() > 0.2 * ay1.mean()


def test_force_does_not_depend_on_beta():
    """K / beta per boundary particle times beta / dx particles per length: the summed
    force at dx from the wall is the same for beta = 2, 3, 4 to 0.1 %."""
    means = [floor_forces(beta, 1.0)[1].mean() for beta in (2.0, 3.0, 4.0)]
    assert np.ptp(means) < 1e-3 * np.mean(means)


def test_force_vanishes_beyond_the_kernel_support():
    ax, ay = floor_forces(2.0, 2.0 * 1.3 + 1e-6)
    assert not ax.any() and not ay.any()
