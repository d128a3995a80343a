"""``sphbc reference fetch`` and ``list``: download a series from its pinned source,
convert it to the project's CSV layout, check its values against the pin, write it.

Downloads go through pooch (retries, a progress bar on a terminal, a temporary file that
only becomes the download once complete) into a temporary folder inside the target, so
that an interrupted or refused fetch leaves no file behind.  A series the lookup already
finds (the target, the cache, ../shared beside a checkout: :mod:`sphbc.reference`) whose
values match its pin is not downloaded again.  ``SPHBC_REFERENCE_MIRROR``
replaces the host part of every source URL (a mirror of the repositories' raw files, laid
out as ``BASE/owner/name/commit/path``).
"""
import os
import sys
import tempfile
from pathlib import Path

from .. import __version__
from ..errors import SphbcError
from . import fetch_dir, reference_path
from .convert import FormatError, read_csv_values, values_sha256
from .sources import BY_NAME, RAW_BASE, SERIES

MIRROR_ENV = "SPHBC_REFERENCE_MIRROR"


class ReferenceRefused(SphbcError):
    """A download was refused: its values do not match the pin, or it is not in the
    layout its registry entry describes (exit status 2)."""


class DownloadFailed(SphbcError):
    """A source could not be downloaded (no answer, an HTTP error): exit status 1."""

    exit_status = 1


def resolve(names):
    """The registry entries for ``names`` (file names, the ``.csv`` optional); all pinned
    series when ``names`` is empty.  An unknown name raises SphbcError."""
    if not names:
        return [s for s in SERIES if s.sha256 is not None]
    chosen = []
    for name in names:
        key = name if name.endswith(".csv") else name + ".csv"
        if key not in BY_NAME:
            raise SphbcError(f"reference {name!r}: not a registered series; "
                             "`sphbc reference list` names them")
        series = BY_NAME[key]
        if series.sha256 is None:
            raise SphbcError(f"reference {key}: its values are not pinned yet (no sha256 "
                             "in sphbc/reference/sources.py); `python "
                             "studies/check_reference_pins.py` prints it where a network "
                             "is reachable")
        chosen.append(series)
    return chosen


def verified(path, series):
    """True when the CSV at ``path`` holds exactly the series' pinned values."""
    try:
        columns, rows = read_csv_values(path)
        return (tuple(columns) == tuple(series.columns)
                and values_sha256(columns, rows) == series.sha256)
    except (OSError, ValueError):
        return False


def _writable(folder):
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise SphbcError(f"reference folder {str(folder)!r}: cannot write there "
                         f"({exc.strerror or exc}); set {'SPHBC_REFERENCE_DIR'} to a "
                         "writable folder") from None


def download(url, folder, timeout=30.0, retries=2):
    """The text of ``url``, downloaded by pooch into ``folder`` (the file is removed)."""
    import pooch
    import requests
    pooch.get_logger().setLevel("WARNING")
    fname = "download"
    fetcher = pooch.create(path=folder, base_url="", registry={fname: None},
                           urls={fname: url}, retry_if_failed=retries)
    downloader = pooch.HTTPDownloader(progressbar=sys.stderr.isatty(), timeout=timeout)
    try:
        path = Path(fetcher.fetch(fname, downloader=downloader))
    except (requests.exceptions.RequestException, OSError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DownloadFailed(f"could not download {url}: {reason}") from None
    try:
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise FormatError(f"{url}: not a UTF-8 text file") from None
    finally:
        path.unlink(missing_ok=True)


def header(series, url):
    """The '#' provenance lines written above a fetched series."""
    lines = [series.title,
             f"Source: {series.repo} @ {series.commit}, path {series.path} ({url})",
             f"Licence (as the source states it): {series.licence}",
             f"Read as: {series.reader.describe()}; rows in source order, values unchanged",
             f"Units: {series.units}"]
    if series.note:
        lines.append(f"Note: {series.note}")
    lines += [f"sha256 of the values (sphbc.reference.convert.values_sha256): "
              f"{series.sha256}", f"Written by sphbc reference fetch, sphbc {__version__}"]
    return "".join(f"# {ln}\n" for ln in lines)


def fetch_one(series, target, base=None, timeout=30.0, retries=2):
    """Fetch one series into ``target``; returns ("present", where the lookup found it)
    or ("fetched", the file written)."""
    out = target / series.name
    found = reference_path(series.name)
    if found is not None and verified(found, series):
        return "present", found
    url = series.url(base or os.environ.get(MIRROR_ENV) or RAW_BASE)
    with tempfile.TemporaryDirectory(dir=target, prefix=".sphbc-fetch-") as tmp:
        text = download(url, tmp, timeout=timeout, retries=retries)
        try:
            columns, rows = series.reader(text, f"{series.name} from {url}")
        except FormatError as exc:
            raise ReferenceRefused(f"{exc}: refused, nothing written") from None
        got = values_sha256(columns, rows)
        if got != series.sha256:
            raise ReferenceRefused(
                f"{series.name}: the values downloaded from {url} do not match the pinned "
                f"sha256 (got {got[:12]}..., pinned {series.sha256[:12]}...): refused, "
                "nothing written")
        staged = Path(tmp) / series.name
        with open(staged, "w", newline="\n") as fh:
            fh.write(header(series, url))
            fh.write(",".join(columns) + "\n")
            fh.writelines(",".join(r) + "\n" for r in rows)
        os.replace(staged, out)
    return "fetched", out


def fetch(names=(), target=None, base=None, timeout=30.0, retries=2, say=print):
    """Fetch ``names`` (all pinned series when empty) into ``target`` (default: the fetch
    folder, SPHBC_REFERENCE_DIR or the cache); ``say`` gets one line per series.
    Returns {name: "present" | "fetched"}."""
    chosen = resolve(names)
    target = Path(target) if target is not None else fetch_dir()
    _writable(target)
    done = {}
    for series in chosen:
        done[series.name], where = fetch_one(series, target, base, timeout, retries)
        verb = ("present, values verified" if done[series.name] == "present"
                else f"fetched from {series.repo} @ {series.commit[:10]}")
        say(f"{series.name}: {verb} -> {where}")
    return done


def listing():
    """One block per series: name, what it is, its source and licence, where it is."""
    blocks = []
    for s in SERIES:
        path = reference_path(s.name)
        if path is None:
            state = "absent" + ("" if s.sha256 else " (not pinned yet: not fetchable)")
        else:
            state = f"present: {path}"
        blocks.append(f"{s.name}  [{state}]\n    {s.title}\n"
                      f"    source: {s.repo} @ {s.commit[:10]}, {s.path}\n"
                      f"    licence: {s.licence}")
    return "\n".join(blocks)
