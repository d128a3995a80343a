"""pc against leapfrog at H/dx 80 (issue 18): is the one-evaluation integrator as accurate,
within the run-to-run spread?

    python studies/integrators.py [--workers 2] [--reuse]

Runs ``sphbc sweep studies/integrators/leapfrog-80.toml`` (liu-shao, the dam break at H/dx 80,
six members with each integrator) into studies/out/sweep-leapfrog-80 (``--reuse``: tabulates
the runs already there) and writes studies/integrators/integrators-80.md: each metric's mean,
standard deviation and range over the completed members, and whether pc's and leapfrog's
ranges overlap.
"""
import argparse
import csv
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
FOLDER = HERE / "integrators"  # the study: its sweep file and table
SWEEP = FOLDER / "leapfrog-80.toml"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    args = parser.parse_args(argv)
    out_dir = HERE / "out" / "sweep-leapfrog-80"
    if not (args.reuse and (out_dir / "sweep.csv").exists()):
        from sphbc.sweep import run_sweep
        run_sweep(str(SWEEP), out_dir, workers=args.workers)
    sys.path.insert(0, str(HERE))
    from ensembles import _float, stats_markdown
    from sphbc.ensemble import statistics
    with open(out_dir / "sweep.csv") as fh:
        rows = [{k: (v if k in ("status", "integrator") else _float(v)) for k, v in r.items()
                 if k not in ("scheme", "file")} for r in csv.DictReader(fh)]
    for r in rows:
        r["scheme"] = r.pop("integrator")  # statistics() groups by "scheme"
    intro = ("Dam break, liu-shao, H/dx 80, 6 members per integrator (initial positions moved "
             "by up to 0.05 dx; member 0 unperturbed): mean +- standard deviation [min, max] "
             "over the completed members.")
    target = FOLDER / "integrators-80.md"
    target.write_text(stats_markdown(statistics(rows), intro, label="integrator"))
    print(target.read_text())


if __name__ == "__main__":
    main()
