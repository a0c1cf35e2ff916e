"""The paper's claims, each defined once (docs/reproduction.md).

``claims.definitions`` holds what each tested part of claims 1-6 is (experiment, observable,
kind, groups) and the sanity limits of the monolayer; the verdicts (``measure.claims``), the
calibration's margins (``search.margins``) and the variant study's scores (``variant_scores``)
are derived from it. ``claims.inputs`` builds the tables the verdicts read (``ClaimInputs``).
"""
