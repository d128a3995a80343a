"""Check every reference pin against the real public sources (needs network access; not
run in CI, which reaches only the package index).

    python studies/check_reference_pins.py            # every registered series
    python studies/check_reference_pins.py NAME ...   # some

For each series it downloads the file at its pinned commit, converts it with its reader
and compares the values' sha256 with the pin in sphbc/reference/sources.py.  A series not
pinned yet gets its sha256 printed, to be recorded in ``PINS`` after a look at the
converted values (written to studies/out/pins/).  Exit status 1 when any pin does not
hold or any source could not be read.  SPHBC_REFERENCE_MIRROR, when set, is read instead of
the sources' host (a mirror; the tests' loopback server).
"""
import os
import sys
import tempfile
from pathlib import Path

from sphbc.errors import SphbcError
from sphbc.reference.convert import FormatError, values_sha256
from sphbc.reference.fetch import MIRROR_ENV, download
from sphbc.reference.sources import BY_NAME, RAW_BASE, SERIES

OUT = Path(__file__).resolve().parent / "out" / "pins"


def check(series):
    """(ok, line) for one series."""
    with tempfile.TemporaryDirectory() as tmp:
        try:
            text = download(series.url(os.environ.get(MIRROR_ENV) or RAW_BASE), tmp)
            columns, rows = series.reader(text, series.name)
        except (SphbcError, FormatError) as exc:
            return False, f"{series.name}: FAILED: {exc}"
    got = values_sha256(columns, rows)
    if series.sha256 is None:
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / series.name).write_text(",".join(columns) + "\n"
                                       + "".join(",".join(r) + "\n" for r in rows))
        return True, (f"{series.name}: not pinned; {len(rows)} rows, sha256 {got} (values in "
                      f"{OUT / series.name})")
    if got != series.sha256:
        return False, f"{series.name}: MISMATCH: {got} against the pin {series.sha256}"
    return True, f"{series.name}: pin holds ({len(rows)} rows, {series.repo} @ {series.commit[:10]})"


def main(names):
    chosen = [BY_NAME[n if n.endswith(".csv") else n + ".csv"] for n in names] or SERIES
    results = [check(s) for s in chosen]
    for _, line in results:
        print(line)
    return 0 if all(ok for ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
