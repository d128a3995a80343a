"""An ensemble study's tables: ``members.csv`` (one row per member, its own metrics),
``metrics.csv`` (each metric's mean, std, min and max over a scheme's completed members) and
``overlap.md`` (whether two schemes' member ranges overlap), read back against each other."""
import csv
import math
import statistics as stats

import pytest

from sphbc.study import compare

METRIC = "hydrostatic_rms"


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("ensemble")
    compare("hydrostatic", ["mirror", "monaghan"], out, resolution=8, t_end=0.05,
            dt_out=0.05, threads=1, ensemble=3, runs_bar=False)
    return out


def read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_members_csv_has_one_row_per_member_with_its_own_metrics(study):
    rows = read(study / "members.csv")
    assert [(r["scheme"], int(r["member"])) for r in rows] == [
        (s, k) for s in ("mirror", "monaghan") for k in range(3)]
    assert all(r["status"] == "completed" for r in rows)
    for scheme in ("mirror", "monaghan"):
        values = [float(r[METRIC]) for r in rows if r["scheme"] == scheme]
        assert len(set(values)) == 3, values  # the members are other runs


def test_metrics_csv_spreads_the_members(study):
    members = read(study / "members.csv")
    table = {r["scheme"]: r for r in read(study / "metrics.csv")}
    assert set(table) == {"mirror", "monaghan"}
    for scheme, row in table.items():
        values = [float(r[METRIC]) for r in members if r["scheme"] == scheme]
        assert (int(row["members"]), int(row["completed"])) == (3, 3)
        assert float(row[f"{METRIC}_mean"]) == pytest.approx(stats.mean(values), rel=1e-12)
        assert float(row[f"{METRIC}_std"]) == pytest.approx(stats.stdev(values), rel=1e-12)
        assert float(row[f"{METRIC}_min"]) == min(values)
        assert float(row[f"{METRIC}_max"]) == max(values)
        assert METRIC not in row  # the per-member value is members.csv's


def test_overlap_md_says_whether_the_member_ranges_meet(study):
    members = read(study / "members.csv")
    text = (study / "overlap.md").read_text().splitlines()
    header = [c.strip() for c in text[2].strip("|").split("|")]
    row, = [ln for ln in text if ln.startswith("| mirror / monaghan |")]
    verdicts = dict(zip(header[1:], [c.strip() for c in row.strip("|").split("|")][1:]))
    assert header[0] == "schemes" and METRIC in verdicts
    checked = 0
    for metric, verdict in verdicts.items():
        ranges = []
        for scheme in ("mirror", "monaghan"):
            values = [float(r[metric]) for r in members if r["scheme"] == scheme
                      and r[metric] not in ("", "nan") and math.isfinite(float(r[metric]))]
            ranges.append((min(values), max(values)) if values else None)
        if None in ranges:
            assert verdict == "-", metric
            continue
        (lo_a, hi_a), (lo_b, hi_b) = ranges
        assert verdict == ("apart" if hi_a < lo_b or hi_b < lo_a else "overlap"), metric
        checked += 1
    assert checked >= 3
    # mirror's pressure is hydrostatic to about 1-3 %, monaghan's (no wall pressure) is not
    assert verdicts[METRIC] == "apart"
