"""The paper's claims: the verdicts of claims.csv (``verdicts``), the calibration's continuous
margins (``margins``) and the variant study's scores (``variant_scores``)."""
