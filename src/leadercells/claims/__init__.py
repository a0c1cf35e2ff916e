"""The paper's claims, each defined once (docs/reproduction.md).

``definitions`` holds what each tested part of claims 1-6 is (experiment, observable, kind,
groups) and the sanity limits of the monolayer; the verdicts of claims.csv (``verdicts``), the
calibration's continuous margins (``margins``) and the variant study's scores
(``variant_scores``) are derived from it. ``inputs`` builds the tables the verdicts read
(``ClaimInputs``).
"""
