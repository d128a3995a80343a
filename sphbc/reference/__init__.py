"""Reference series: where they are looked up, how they are read, and what is said when one
is absent.

The series this project extracted itself (TrixiParticles' own validation runs) ship in
this folder as package data.  The experiments and published curves come from other public
repositories and are never redistributed: ``sphbc reference fetch`` downloads them from
their pinned sources (:mod:`sphbc.reference.sources`) and writes them in the project's CSV
layout.  Lookup order, first found wins:

1. the package's own series (this folder);
2. ``SPHBC_REFERENCE_DIR``, when set (also where ``fetch`` writes then);
3. the fetch cache, ``pooch.os_cache("sphbc")/reference`` (where ``fetch`` writes
   otherwise);
4. ``../shared/reference`` beside a source checkout, unless ``SPHBC_REFERENCE_NO_CHECKOUT``
   is set to a non-empty value other than 0.

Nothing is downloaded by a lookup, a run or the tests.
"""
import logging
import os
from importlib import resources
from pathlib import Path

import numpy as np

PACKAGE_DIR = Path(str(resources.files("sphbc") / "reference"))
REFERENCE_ENV = "SPHBC_REFERENCE_DIR"
NO_CHECKOUT_ENV = "SPHBC_REFERENCE_NO_CHECKOUT"
_CHECKOUT = Path(__file__).resolve().parents[2]
ABSENT = "reference absent"


def env_dir():
    """SPHBC_REFERENCE_DIR as a path, or None when unset or empty."""
    value = os.environ.get(REFERENCE_ENV)
    return Path(value).expanduser() if value else None


def cache_dir():
    """The fetch cache: the user cache folder of sphbc (pooch.os_cache), ``reference``."""
    import pooch
    return Path(pooch.os_cache("sphbc")) / "reference"


def checkout_dir():
    """../shared/reference beside the source checkout this package runs from, or None
    (not a checkout, no such folder, or disabled by SPHBC_REFERENCE_NO_CHECKOUT)."""
    if os.environ.get(NO_CHECKOUT_ENV, "") not in ("", "0"):
        return None
    beside = _CHECKOUT.parent / "shared" / "reference"
    return beside if (_CHECKOUT / "pyproject.toml").is_file() and beside.is_dir() else None


def fetch_dir():
    """Where ``sphbc reference fetch`` writes: SPHBC_REFERENCE_DIR, else the cache."""
    return env_dir() or cache_dir()


def search_dirs():
    """[(label, folder)] in lookup order, the absent ones left out."""
    found = [("the package", PACKAGE_DIR), (REFERENCE_ENV, env_dir()),
             ("the fetch cache", cache_dir()), ("the checkout's ../shared/reference",
                                                checkout_dir())]
    return [(label, folder) for label, folder in found if folder is not None]


def reference_path(name):
    """The file of reference series ``name``, the first in lookup order, or None."""
    for _, folder in search_dirs():
        if (folder / name).is_file():
            return folder / name
    return None


def _where():
    return ", ".join(f"{label} ({folder})" if label != "the package" else label
                     for label, folder in search_dirs())


def _fetch_hint(name):
    from .sources import BY_NAME
    if name in BY_NAME:
        return f"`sphbc reference fetch {name}` downloads it"
    return "it is not in the registry (`sphbc reference list`)"


_absent_said = set()


def reference_absent(name):
    """Say once per process, in one line on stderr, that series ``name`` was not found;
    return the text that stands in the metrics table instead of a number."""
    if name not in _absent_said:
        _absent_said.add(name)
        logging.getLogger("sphbc").warning(
            f"sphbc: {ABSENT}: {name} (looked in {_where()}): left out of metrics and "
            f"figures; {_fetch_hint(name)}")
    return ABSENT


def required_reference(name):
    """The series ``name`` read, for a study that cannot go on without it: a missing file
    stops the script with one line naming it, where it was looked for and the command
    that fetches it."""
    path = reference_path(name)
    if path is None:
        raise SystemExit(f"sphbc: error: {ABSENT}: {name} (looked in {_where()}); "
                         f"{_fetch_hint(name)}")
    return read_reference(path)


def read_reference(path):
    """Read a reference CSV with '#' provenance header lines; returns {column: array}."""
    with open(path) as fh:
        lines = [ln.strip() for ln in fh if ln.strip() and not ln.startswith("#")]
    names = [n.strip() for n in lines[0].split(",")]
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}
