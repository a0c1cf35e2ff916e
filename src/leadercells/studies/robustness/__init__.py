"""The robustness study: ``study`` (its config block, the derived experiment blocks, the overlay),
``analysis`` (the seed sets, the verdicts on them, the tables)."""
