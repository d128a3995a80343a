"""studies/paper_comparison.py: the options and sampling variants are valid and keep apart."""
from sphbc import api


def test_options_variants_write_distinct_files_and_are_accepted(study_script):
    """For every scheme of the options study, each variant has its own run file (no variant
    overwrites another's) and settings that the case, the numerics and the scheme accept."""
    study = study_script("paper_comparison")
    for scheme, variants in study.OPTIONS.items():
        slugs = [study._slug(label) for label, _ in variants]
        assert len(set(slugs)) == len(slugs), (scheme, slugs)
        assert all(slug and "/" not in slug and " " not in slug for slug in slugs)
        for _, settings in variants:
            sim, _ = api.prepare("dambreak", scheme, 8, settings)
            for key, value in settings.items():
                where = sim.scheme_params if key.startswith("scheme.") else sim.numerics
                assert where[key.removeprefix("scheme.")] == value


def test_sampling_variants_write_distinct_files_and_change_only_the_probe(study_script):
    """The sampling study's variants keep apart and set probe numerics only (the flow of
    every variant is the same run)."""
    study = study_script("paper_comparison")
    slugs = [study._slug(label) for label, _ in study.SAMPLING_VARIANTS]
    assert len(set(slugs)) == len(slugs)
    for _, settings in study.SAMPLING_VARIANTS:
        assert all(key.startswith("probe_") for key in settings)
        sim, _ = api.prepare("dambreak", "liu-shao", 8, settings)
        assert all(sim.numerics[key] == value for key, value in settings.items())
