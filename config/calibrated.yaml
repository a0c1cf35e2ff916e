# The calibrated parameter set (leadercells.studies.calibration.study; docs/reproduction.md).
# Trial 59 of study 'calibration': the best of the race's last level (3 candidates on 24 new seeds 10003-10026, ranked by claims held, then summed margins).
# search: 5 of 10 claim margins held, loss 5.141, log distance 1.43 on seeds 10000-10002 (search range).
# race: 6 held, loss 15.31 on seeds 10003-10026; held by Table 2 and given up: claim5_flat.
# Use: snakemake --cores 2 --configfile config/calibrated.yaml (merged into config/config.yaml); judged on
# the held-out seeds by snakemake --cores 2 robustness_calibrated (robustness.overlays.calibrated).
# Shipped copy of results/calibration/best.yaml of the study run on 2026-12-23 (80 trials, race of 5 + 3).
substrates:
  9.4kPa:
    Fmax: 1734.0077170865611
    Fcable: 124.16126102025633
    U1: 3.0
    U3: 0.6
    A3: 10.0
    beta: 23.26646039150164
    sigma0: 104.34033217554368
    sigma1: 203.51383974992177
    T0: 28.482279623613792
  21kPa:
    Fmax: 1962.9795423940718
    Fcable: 422.26340157878593
    U1: 3.0
    U3: 2.0
    A3: 10.0
    beta: 33.670596001664805
    sigma0: 380.2981634608761
    sigma1: 327.22755330873713
    T0: 17.554768536591915
  33kPa:
    Fmax: 1940.1927551769434
    Fcable: 1255.6825238880103
    U1: 3.0
    U3: 0.6
    A3: 10.0
    beta: 50.03715865926065
    sigma0: 486.9992056111317
    sigma1: 543.0673987201209
    T0: 24.909611495539373
experiments:
  fmax_sweep:
    set:
      Fcable: 1255.6825238880103
  fcable_sweep:
    set:
      Fmax: 1940.1927551769434
