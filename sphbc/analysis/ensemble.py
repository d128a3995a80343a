"""Ensemble statistics: the spread of each metric over a scheme's members, and whether two
schemes' ranges overlap.

A dam break is chaotic at its probes: runs that differ by a displacement far below dx
(:func:`sphbc.api.perturb_member`) part after the impact.  A difference between two
schemes means something only where their members' ranges [min, max] do not overlap.
Statistics are over the *completed* members; a member that diverged is counted, not
averaged (its metrics cover a shorter run).
"""
import math

# the metrics an ensemble table spreads (the run's bookkeeping -- steps, wall time,
# speed -- is left out)
BOOKKEEPING = ("scheme", "member", "status", "steps", "wall_time_s", "particle_steps_per_s",
               "particle_evaluations_per_s")


def _numeric(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def statistics(rows):
    """One row per scheme from per-member metric rows: members, completed, diverged (and
    refused or failed) counts, and for every metric its mean, std (n - 1), min and max over
    the completed members."""
    by_scheme = {}
    for r in rows:
        by_scheme.setdefault(r["scheme"], []).append(r)
    metrics = [k for k in dict.fromkeys(k for r in rows for k in r) if k not in BOOKKEEPING]
    out = []
    for scheme, members in by_scheme.items():
        done = [r for r in members if r.get("status") == "completed"]
        row = {"scheme": scheme, "members": len(members), "completed": len(done),
               "diverged": sum(str(r.get("status", "")).startswith("diverged") for r in members),
               "not_run": sum(str(r.get("status", "")).startswith(("refused", "failed"))
                              for r in members)}
        for k in metrics:
            values = [r[k] for r in done if _numeric(r.get(k))]
            n = len(values)
            mean = sum(values) / n if n else math.nan
            std = (math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1
                   else math.nan)
            row.update({f"{k}_mean": mean, f"{k}_std": std,
                        f"{k}_min": min(values) if n else math.nan,
                        f"{k}_max": max(values) if n else math.nan})
        out.append(row)
    return out


def overlaps(stats, metrics=None):
    """For each pair of schemes and each metric (default: every metric with a range in
    ``stats``): (scheme a, scheme b, metric, "overlap" | "apart" | "-"), apart meaning the
    members' [min, max] ranges do not meet; "-" where either scheme has no completed
    member with that metric."""
    if metrics is None:
        metrics = [k[:-4] for k in (stats[0] if stats else {}) if k.endswith("_min")]
    result = []
    for i, a in enumerate(stats):
        for b in stats[i + 1:]:
            for m in metrics:
                lo_a, hi_a = a.get(f"{m}_min", math.nan), a.get(f"{m}_max", math.nan)
                lo_b, hi_b = b.get(f"{m}_min", math.nan), b.get(f"{m}_max", math.nan)
                if not all(map(_numeric, (lo_a, hi_a, lo_b, hi_b))):
                    verdict = "-"
                else:
                    verdict = "apart" if hi_a < lo_b or hi_b < lo_a else "overlap"
                result.append((a["scheme"], b["scheme"], m, verdict))
    return result


def overlap_markdown(stats, metrics=None):
    """The :func:`overlaps` as a markdown table: one row per pair of schemes, one column
    per metric."""
    pairs = overlaps(stats, metrics)
    names = list(dict.fromkeys(m for _, _, m, _ in pairs))
    table = {}
    for a, b, m, verdict in pairs:
        table.setdefault((a, b), {})[m] = verdict
    lines = ["| schemes | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    lines += [f"| {a} / {b} | " + " | ".join(v[m] for m in names) + " |"
              for (a, b), v in table.items()]
    return "\n".join(lines) + "\n"
