"""The study pages: one folder per study under studies/, each with a README whose numbers
come from the folder's own tables, an index that links them all, and no project history.

Rules, as checked here:

* A *study folder* is a folder directly under studies/ other than ``cases``,
  ``example-plugin``, ``sweeps`` and ``out`` (the built-in cases, the example plugin, shared
  sweep examples, the scripts' untracked run output).  Each has a README.md, and
  studies/RESULTS.md links it (``](<study>/)``).
* Its *tables* are its ``*.md`` files other than README.md.  A README *number* is a decimal
  literal in its text outside fenced code blocks, inline code spans (commands, option
  names, file names), link targets and HTML comments; not a number: digits that are part
  of a name (P1, rho0, S4), a citation year after an author's name ("Buchner 2002",
  "Lobovsky et al. (2014)") and a figure number ("Fig. 3").  A README number with d
  decimals matches a table when some number in the table's text (cells, headers, title, or
  the file's name) rounds to it at d decimals, or does so times 100 (a fraction printed as
  a percentage by studies/readmes.py).  Signs are ignored (ranges "2.5-3.4" read as two
  numbers).
* The generated blocks are what ``python studies/readmes.py`` writes from the tables.
* A *commit hash* is a word of 7 to 40 hexadecimal digits with at least one digit and one
  letter.  On a page (a ``*.md`` file) under studies/ or docs/ one is allowed only on a line
  that names another repository by its GitHub address (``github.com/owner/name``): the
  provenance of reference data.  Any other is taken for one of this project's commits (the
  git log keeps those).  Nor may a page carry a date (YYYY-MM-DD): that is a log entry.
"""
import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
STUDIES = ROOT / "studies"
NOT_STUDIES = {"cases", "example-plugin", "sweeps", "out", "__pycache__"}

NUMBER = re.compile(r"(?<![\w.])[-+]?(\d+(?:\.\d+)?)(?:e([-+]?\d+))?(?![\w])")
TABLE_NUMBER = re.compile(r"(?<![A-Za-z\d.])[-+]?(\d+(?:\.\d+)?(?:e[-+]?\d+)?)")
CITATION = re.compile(r"(?:[A-Z][\w-]+(?: et al\.)?(?:'s)?|&) \(?(?:18|19|20)\d\d\)?|Fig\. \d+")
HASH = re.compile(r"\b(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b")
DATE = re.compile(r"\b(?:19|20)\d\d-[01]\d-[0-3]\d\b")
PROVENANCE = re.compile(r"github\.com/[\w.-]+/[\w.-]+")


def study_folders():
    return sorted(p for p in STUDIES.iterdir()
                  if p.is_dir() and p.name not in NOT_STUDIES and not p.name.startswith("."))


def prose(text):
    """The text a reader reads as prose: no code blocks, code spans, link targets,
    comments or citations."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    text = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)
    text = re.sub(r"\]\([^)]*\)", "]", text)
    return CITATION.sub("", text)


def readme_numbers(text):
    """The numbers of a page's prose as printed (no sign)."""
    return [m.group(0).lstrip("+-") for m in NUMBER.finditer(prose(text))]


def table_values(folder):
    """Every number in the folder's tables (and their file names), as floats."""
    values = set()
    for table in folder.glob("*.md"):
        if table.name == "README.md":
            continue
        for text in (table.read_text(), table.stem):
            for m in TABLE_NUMBER.finditer(text):
                try:
                    values.add(abs(float(m.group(1))))
                except ValueError:
                    pass
    return values


def matches(printed, values):
    """Does a number printed as ``printed`` come from one of ``values`` (rounded to its
    decimals, or as a percentage)?"""
    mantissa = printed.split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    target = float(printed)
    for v in values:
        for candidate in (v, 100 * v):
            if "e" in printed:
                if abs(candidate - target) <= 0.5 * 10 ** (-decimals) * abs(target) + 1e-300:
                    return True
            elif f"{candidate:.{decimals}f}" == f"{target:.{decimals}f}":
                return True
    return False


def unmatched(folder):
    values = table_values(folder)
    return [n for n in readme_numbers((folder / "README.md").read_text())
            if not matches(n, values)]


def pages():
    return sorted([*STUDIES.rglob("*.md"), *(ROOT / "docs").rglob("*.md")])


def history(page):
    """The lines of a page that carry a commit hash of this project or a date."""
    found = []
    for k, line in enumerate(page.read_text().splitlines(), 1):
        hashes = [] if PROVENANCE.search(line) else HASH.findall(line)
        dates = DATE.findall(line)
        if hashes or dates:
            found.append(f"{page.relative_to(ROOT)}:{k}: {' '.join(hashes + dates)}")
    return found


def test_every_study_folder_has_a_readme_and_tables():
    folders = study_folders()
    assert len(folders) >= 8, folders
    for folder in folders:
        assert (folder / "README.md").exists(), f"{folder.name}/ has no README.md"
        assert len(table_values(folder)) > 0, f"{folder.name}/ has no table"


@pytest.mark.parametrize("folder", [f.name for f in study_folders()])
def test_every_number_in_a_study_readme_is_in_its_tables(folder):
    bad = unmatched(STUDIES / folder)
    assert not bad, f"studies/{folder}/README.md: numbers in no table of the folder: {bad}"


def test_the_number_rule_reads_what_it_should():
    """The rule itself: names, citations, code and link targets are not numbers; rounding
    and percentages are the generated formats."""
    text = ("P1 at H/dx 40 (Buchner 2002, Lobovsky et al. (2014), Fig. 5): 0.342, 1.99 %, "
            "t* [2.5, 5.6] `--resolution 80` [x](a/dambreak-20.md)\n```\n123\n```\n")
    assert readme_numbers(text) == ["40", "0.342", "1.99", "2.5", "5.6"]
    assert matches("0.342", {0.3419}) and matches("1.99", {0.01986})
    assert not matches("0.343", {0.3419}) and not matches("2.00", {0.01986})


def test_generated_blocks_are_up_to_date():
    spec = importlib.util.spec_from_file_location("readmes", STUDIES / "readmes.py")
    readmes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(readmes)
    assert readmes.main(["--check"]) == 0, "run: python studies/readmes.py"


def test_the_index_links_every_study():
    index = (STUDIES / "RESULTS.md").read_text()
    missing = [f.name for f in study_folders() if f"]({f.name}/)" not in index]
    assert not missing, f"studies/RESULTS.md links no {missing}"
    for target in re.findall(r"\]\(([^)#:]+)\)", index):
        assert (STUDIES / target).exists(), target


def test_study_readme_links_exist():
    for folder in study_folders():
        text = (folder / "README.md").read_text()
        for target in re.findall(r"\]\(([^)#]+)\)", text):
            if "://" not in target:
                assert (folder / target).exists(), f"{folder.name}/README.md: {target}"


def test_no_project_history_on_the_pages():
    found = [line for page in pages() for line in history(page)]
    assert not found, "commit hashes or dates on a page:\n" + "\n".join(found)


def test_the_history_rule_keeps_provenance():
    line = "copied from https://github.com/trixi-framework/TrixiParticles.jl at 0428af1a"
    assert not HASH.findall(line) or PROVENANCE.search(line)
    assert HASH.findall("the speed work (496c172)") == ["496c172"]
    assert not HASH.findall("a run of 1234567 steps, decade, 0.602984")


def test_readme_results_in_brief_come_from_the_index():
    """README.md's "Results in brief" table carries the index's headline numbers (the same
    number rule, the headline block of studies/RESULTS.md as the table)."""
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Results in brief", 1)[1].split("\n## ", 1)[0]
    index = (STUDIES / "RESULTS.md").read_text()
    block = index.split("<!-- generated: headline -->", 1)[1].split("<!-- end: headline -->")[0]
    values = {abs(float(m.group(1))) for m in TABLE_NUMBER.finditer(block)}
    bad = [n for n in readme_numbers(section) if not matches(n, values)]
    assert not bad, f"README.md, Results in brief: numbers not in the index's headline: {bad}"
