# The correlated-noise extension (issue 32, part 5; docs/model.md section 3, "Extension") over the
# calibrated set: config/calibrated.yaml's values unchanged (substrates: and experiments:) plus, on
# every substrate, corr_noise_sigma 400 um h^-3/2 and corr_noise_length 50 um
# (tests/config/test_finger_extension.py holds it to exactly that). Chosen on search seeds only
# (docs/morphology.md, "The extension"): benchmarks/finger_extension.py over Table 2 (seeds
# 10500-10511) and over the calibrated set (10600-10611, 10 settings), then a race of five on 24
# new seeds (10612-10635) ranked by the finger search's objective (claims 1-4 held by a one-sided
# z > 1.645 of the seeds' means first, fingers next): 400 / 50 over the calibrated set won, claims
# 1, 2 and 4 held, claim 3 not (z -1.1), 1.00 / 1.33 / 1.54 fingers per sheet, L 102 um. Over
# Table 2 claim 1 is lost (as by Table 2 alone). An amplitude per substrate (c x Table 2's sigma1)
# did not keep claim 3 either.
# Use: snakemake --cores 2 --configfile config/finger_extension.yaml (merged into config/config.yaml);
# judged on held-out seeds as the robustness overlay finger_extension (snakemake --cores 2
# robustness_finger_extension) and the set `extension` of fingers_heldout, every look a row of
# docs/heldout_ledger.csv. The variant study's choice corr_noise is the same term over Table 2.
substrates:
  9.4kPa:
    Fmax: 1320.0368591648717
    Fcable: 243.12577459246026
    U1: 3.3713360630993083
    U3: 0.573054922029394
    A3: 12.092123633415895
    beta: 30.85821298926884
    sigma0: 142.18151532028722
    sigma1: 94.96757647734644
    T0: 26.785088916620484
    corr_noise_sigma: 400.0
    corr_noise_length: 50.0
  21kPa:
    Fmax: 2182.479006785053
    Fcable: 467.82403293208114
    U1: 3.4995384033716634
    U3: 1.3781502891380735
    A3: 8.60958483105111
    beta: 24.98772985864454
    sigma0: 228.274552668755
    sigma1: 410.717992316236
    T0: 22.90977294824575
    corr_noise_sigma: 400.0
    corr_noise_length: 50.0
  33kPa:
    Fmax: 1942.7726436302826
    Fcable: 756.3950281418001
    U1: 2.6398712992800966
    U3: 0.6158239698304636
    A3: 7.114293937225179
    beta: 37.68495708355397
    sigma0: 395.9044832335851
    sigma1: 503.9762082350031
    T0: 30.618498928225275
    corr_noise_sigma: 400.0
    corr_noise_length: 50.0
experiments:
  fmax_sweep:
    set:
      Fcable: 756.3950281418001
  fcable_sweep:
    set:
      Fmax: 1942.7726436302826
