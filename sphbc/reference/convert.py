"""Readers that turn an upstream file into the project's CSV layout, and the checksum of
the values that pins a series.

Each reader takes the upstream file's text and returns ``(columns, rows)``: the output
column names and the rows as the source's number strings (rows in source order, values
unchanged; only the separators and the header change).  Nothing downloaded is imported or
executed: PySPH's Python data blocks are read with :func:`ast.literal_eval` on the string
literal alone.
"""
import ast
import csv
import hashlib
import io
import math
import re
from dataclasses import dataclass

import numpy as np


class FormatError(ValueError):
    """The upstream file is not in the layout its registry entry describes."""


def _numbers(rows, columns, what):
    """Check that every row has one number per column (finite floats); return the rows."""
    for k, row in enumerate(rows):
        if len(row) != len(columns):
            raise FormatError(f"{what}: row {k + 1} has {len(row)} values, expected "
                              f"{len(columns)} ({', '.join(columns)})")
        for v in row:
            try:
                ok = math.isfinite(float(v))
            except ValueError:
                ok = False
            if not ok:
                raise FormatError(f"{what}: row {k + 1}: {v!r} is not a finite number")
    if not rows:
        raise FormatError(f"{what}: no data rows")
    return rows


@dataclass(frozen=True)
class CsvColumns:
    """A comma-separated table whose header row (after ``skip`` title rows) names the
    columns; ``rename`` maps the source names kept, in output order, to the output names.
    ``decimal_comma``: a quoted value written with a decimal comma ("0,00000") is read
    with a point."""

    rename: tuple  # ((source name, output name), ...)
    skip: int = 0
    decimal_comma: bool = False

    @property
    def columns(self):
        return tuple(out for _, out in self.rename)

    def describe(self):
        kept = ", ".join(f"{s} -> {o}" if s != o else s for s, o in self.rename)
        extra = f"; {self.skip} title row(s) skipped" if self.skip else ""
        comma = "; a decimal comma read as a point" if self.decimal_comma else ""
        return f"CSV with a header row; columns {kept}{extra}{comma}"

    def __call__(self, text, what):
        table = [r for r in csv.reader(io.StringIO(text)) if any(c.strip() for c in r)]
        if len(table) <= self.skip:
            raise FormatError(f"{what}: no header row")
        header = [c.strip() for c in table[self.skip]]
        index = []
        for source, _ in self.rename:
            if source not in header:
                raise FormatError(f"{what}: no column {source!r} in the header {header}")
            index.append(header.index(source))
        rows = []
        for r in table[self.skip + 1:]:
            cells = [c.strip() for c in r]
            if len(cells) < len(header):
                raise FormatError(f"{what}: a row of {len(cells)} cells under a header of "
                                  f"{len(header)}")
            row = [cells[i] for i in index]
            if self.decimal_comma:
                row = [v.replace(",", ".") for v in row]
            rows.append(row)
        return self.columns, _numbers(rows, self.columns, what)


@dataclass(frozen=True)
class PySPHBlock:
    """A module-level string assignment ``variable = u\"\"\"...\"\"\"`` in a Python file,
    holding a whitespace-separated table; the module is parsed, never imported."""

    variable: str
    columns: tuple

    def describe(self):
        return (f"the string literal {self.variable} of a Python module (read with "
                f"ast.literal_eval, not imported): whitespace-separated columns "
                f"{', '.join(self.columns)}")

    def __call__(self, text, what):
        try:
            tree = ast.parse(text)
        except SyntaxError as exc:
            raise FormatError(f"{what}: not a Python module ({exc.msg})") from None
        for node in tree.body:
            if (isinstance(node, ast.Assign) and len(node.targets) == 1
                    and isinstance(node.targets[0], ast.Name)
                    and node.targets[0].id == self.variable):
                value = ast.literal_eval(node.value)
                if not isinstance(value, str):
                    raise FormatError(f"{what}: {self.variable} is not a string")
                rows = [ln.split() for ln in value.splitlines() if ln.strip()]
                return self.columns, _numbers(rows, self.columns, what)
        raise FormatError(f"{what}: no assignment to {self.variable}")


@dataclass(frozen=True)
class Table:
    """A numeric table separated by white space or commas after ``skip`` header lines
    (``skip="ZONE"``: after the first line starting with ZONE, a Tecplot header)."""

    columns: tuple
    skip: object = 0

    def describe(self):
        head = ("after the Tecplot header (through its ZONE line)" if self.skip == "ZONE"
                else f"after {self.skip} header line(s)")
        return f"numeric table {head}, columns {', '.join(self.columns)}"

    def __call__(self, text, what):
        lines = text.splitlines()
        if self.skip == "ZONE":
            starts = [k for k, ln in enumerate(lines) if ln.strip().upper().startswith("ZONE")]
            if not starts:
                raise FormatError(f"{what}: no Tecplot ZONE line")
            body = lines[starts[0] + 1:]
        else:
            body = lines[self.skip:]
        rows = [re.split(r"[,\s]+", ln.strip()) for ln in body if ln.strip()]
        return self.columns, _numbers(rows, self.columns, what)


def values_sha256(columns, rows):
    """The pin of a series: sha256 of its column names (comma-joined, then a newline)
    followed by every value as a little-endian float64, row by row.  It depends on the
    values only, not on how the numbers are written."""
    digest = hashlib.sha256((",".join(columns) + "\n").encode())
    digest.update(np.asarray([[float(v) for v in r] for r in rows], dtype="<f8").tobytes())
    return digest.hexdigest()


def read_csv_values(path):
    """(columns, rows as strings) of a project CSV: '#' lines skipped, then a header row."""
    with open(path) as fh:
        lines = [ln.strip() for ln in fh if ln.strip() and not ln.startswith("#")]
    if not lines:
        return (), []
    return (tuple(c.strip() for c in lines[0].split(",")),
            [[v.strip() for v in ln.split(",")] for ln in lines[1:]])
