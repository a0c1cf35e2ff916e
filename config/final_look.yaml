# The final held-out look (docs/robustness.md, "Held-out seeds"): the robustness studies on
# seeds 2000-2023, a range of seed_ranges.verdict.robustness that no search, race or earlier look
# used (docs/heldout_ledger.csv lists every look). Run once, from a clean committed tree:
#   snakemake --cores 2 --configfile config/final_look.yaml robustness_calibrated
# then commit the ledger's new row. A second final look at this range is refused before any job.
robustness:
  first_seed: 2000
  final: true
