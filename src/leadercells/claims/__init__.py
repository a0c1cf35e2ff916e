"""The paper's claims, each defined once, as data (docs/claims.md).

``definitions`` holds every claim (``CLAIMS``: its sentence, words and parts, each part's
experiment, observable, kind and groups; claims 7-11 name their own evaluator) and the sanity
limits of the monolayer. ``kinds`` is the one evaluator by kind: the calibration's continuous
margins (``margins``, made of ``effects``) and the evidence rows of the verdicts
(``evaluator``; claims.csv and evidence.csv from ``verdicts``), which the variant study's scores
(``variant_scores``) and the report's rows read too. ``inputs`` builds the tables the verdicts
read (``ClaimInputs``).
"""
