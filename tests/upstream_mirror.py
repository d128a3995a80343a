"""A loopback stand-in for the public repositories the reference series come from: the
registry's upstream files, written in each source's own format (TrixiParticles' CSV,
PySPH's Python data module, TNL-SPH's .dat, jax-sph's titled CSV, AQUAgpusph's Tecplot)
from the values of the converted series in ../shared/reference, and served over HTTP on
127.0.0.1 laid out as ``BASE/owner/name/commit/path`` (SPHBC_REFERENCE_MIRROR)."""
import threading
from collections import Counter, defaultdict
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import unquote

from sphbc.reference.convert import CsvColumns, PySPHBlock, Table, read_csv_values
from sphbc.reference.sources import SERIES

SHARED = Path(__file__).resolve().parents[2] / "shared" / "reference"
# a line of PySPH's data module that would leave this file behind if it were executed
EXECUTED_MARKER = "sphbc-upstream-module-was-executed"


def shared_values(name):
    """(columns, rows as strings) of a converted series in ../shared/reference."""
    return read_csv_values(SHARED / name)


def _csv(reader, columns, rows):
    """A CSV with the reader's source names: the kept columns after a decoy one, title
    rows and a quoted decimal-comma value where the reader expects them."""
    sources = [s for s, _ in reader.rename]
    order = [sources[0]] + sources[:0:-1]  # not the output order: the reader must pick
    by_source = {s: columns.index(out) for s, out in reader.rename}
    lines = ["title row,,," for _ in range(reader.skip)]
    lines.append(",".join(["pt. no."] + [f'"{s}"' if "," in s else s for s in order]))
    for k, row in enumerate(rows):
        cells = [row[by_source[s]] for s in order]
        if reader.decimal_comma and k == len(rows) - 1:
            cells[1] = '"' + cells[1].replace(".", ",") + '"'
        lines.append(",".join([str(k + 1)] + cells))
    return "\n".join(lines) + "\n"


def _table(reader, rows):
    head = ("VARIABLES = " + ",".join(reader.columns) + "\nZONE T=\"data\"\n"
            if reader.skip == "ZONE" else "# a header line\n" * reader.skip)
    sep = "  " if reader.skip == "ZONE" else "\t"
    return head + "".join(sep.join(r) + "\n" for r in rows)


def _pysph_module(blocks):
    """A data module like PySPH's: a docstring, imports, one string block per series,
    functions, and a statement that would mark this module as executed."""
    parts = ['"""Data extracted from plots."""\n', "import numpy as np\n",
             f"open({EXECUTED_MARKER!r}, 'w').close()\n",
             'decoy_block = u"""\n1.0\t2.0\n"""\n']
    for variable, rows in blocks:
        body = "".join("\t".join(r) + "\n" for r in rows)
        parts.append(f'\n# {variable}\n{variable} = u"""\n{body}"""\n')
    parts.append("\ndef get_data():\n    return np.loadtxt(decoy_block)\n")
    return "".join(parts)


def upstream_files(series=SERIES):
    """{(repo, commit, path): text} for every pinned series whose values ../shared holds."""
    files, blocks = {}, defaultdict(list)
    for s in series:
        if s.sha256 is None or not (SHARED / s.name).is_file():
            continue
        columns, rows = shared_values(s.name)
        key = (s.repo, s.commit, s.path)
        if isinstance(s.reader, PySPHBlock):
            blocks[key].append((s.reader.variable, rows))
        elif isinstance(s.reader, CsvColumns):
            files[key] = _csv(s.reader, list(columns), rows)
        elif isinstance(s.reader, Table):
            files[key] = _table(s.reader, rows)
        else:
            raise TypeError(f"no upstream writer for {type(s.reader).__name__}")
    for key, found in blocks.items():
        files[key] = _pysph_module(found)
    return files


def url_path(repo, commit, path):
    """The (unquoted) path a series' file is served at."""
    return f"/{repo}/{commit}/{path}"


class Mirror:
    """The upstream files served from 127.0.0.1 (``base``); ``hits`` counts requests per
    path; ``files`` ({url path: bytes}) may be changed while it runs."""

    def __init__(self, files):
        self.files = {url_path(*key): text.encode() for key, text in files.items()}
        self.hits = Counter()
        mirror = self

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self):
                path = unquote(self.path)
                mirror.hits[path] += 1
                body = mirror.files.get(path)
                if body is None:
                    self.send_error(404)
                    return
                self.send_response(200)
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args):
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.base = f"http://127.0.0.1:{self.server.server_port}"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.server.shutdown()
        self.server.server_close()
