# The calibrated parameter set (docs/calibration.md, "The calibration"). Written by the
# workflow (rule calibration_tables: results/calibration/calibrated.yaml, from best.yaml);
# shipped by copying it here. Do not edit: tests/studies/calibration/test_shipped.py compares the two.
# Study 'calibration': stages substrate33 64, substrate21 40 (104 trials) from config/calibration_start3.yaml, 8 seeds per condition (10028-10035, search range).
# Trial 50: the best of the race's last level holding all 5 weighed parts by their bounds, feasible on the means (4 candidates on 24 new seeds 10004-10027, ranked by claims held, then summed margins).
# At the race's last level (seeds 10004-10027): 5 of 5 weighed parts held by their one-sided 95% bounds, feasible on the means:
#   claim1_top +1.42 (bound +0.93: held); claim2_top +3.31 (bound +2.82: held).
#   claim3_radial +0.61 (bound +0.13: held); claim3_piv +3.99 (bound +3.51: held).
#   claim4_top +5.55 (bound +5.07: held).
# Use: snakemake --cores 2 --configfile config/calibrated.yaml (merged into
# config/config.yaml); judged on held-out seeds by snakemake --cores 2
# robustness_calibrated; every such look is a row of docs/heldout_ledger.csv.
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
experiments:
  fmax_sweep:
    set:
      Fcable: 756.3950281418001
  fcable_sweep:
    set:
      Fmax: 1942.7726436302826
