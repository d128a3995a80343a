"""Cases: the resolved :class:`~.case.Case`, the built-in cases (:mod:`.builtin`) and TOML
case files (:mod:`.casefile`); the names of both, and the shared constants G and RHO0,
re-exported here as ``sphbc.cases``."""
from ..core.constants import G, RHO0
from .case import Case
from .builtin import (HYDROSTATIC, DAMBREAK, DAMBREAK_OBSTACLE, CASES, is_case_file,
    case_label, build_case)
from .casefile import (RESOLUTION, CASE_KEYS, TABLES, ARRAYS, POSITIVE, FLOOR_TOL,
    key_lines, load_case, parse_case)

__all__ = ["G", "RHO0", "Case", "HYDROSTATIC", "DAMBREAK", "DAMBREAK_OBSTACLE", "CASES", "is_case_file", "case_label", "build_case", "RESOLUTION", "CASE_KEYS", "TABLES", "ARRAYS", "POSITIVE", "FLOOR_TOL", "key_lines", "load_case", "parse_case"]
