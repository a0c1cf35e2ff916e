# The calibrated parameter set (leadercells.search.calibration; docs/reproduction.md).
# Trial 75 of study 'calibration': the feasible trial with the smallest loss.
# loss 6.964 = claims loss 5.762 + 0.5 x log distance 2.404; seeds 10000-10002 (search range).
# Use: snakemake --cores 2 --configfile config/calibrated.yaml (merged into config/config.yaml).
# Shipped copy of results/calibration/best.yaml of the study run on 2026-12-17 (120 trials, 36 min).
substrates:
  9.4kPa:
    Fmax: 1175.620583903602
    Fcable: 381.6878398055856
    U1: 3.522852445120197
    U3: 0.58382432085763
    A3: 5.670927805741378
    beta: 49.42247788258902
    sigma0: 112.7653347265549
    sigma1: 322.54803508784505
    T0: 19.17519411999599
  21kPa:
    Fmax: 1212.5737638773815
    Fcable: 428.92419546942267
    U1: 1.7370630011982955
    U3: 2.225321992862536
    A3: 16.03535927542692
    beta: 49.42247788258902
    sigma0: 169.14800208983235
    sigma1: 483.8220526317676
    T0: 15.06622395142542
  33kPa:
    Fmax: 1321.4097246373028
    Fcable: 480.82782467074867
    U1: 1.833615694800386
    U3: 1.0393468643433148
    A3: 19.312999001117316
    beta: 82.3707964709817
    sigma0: 140.95666840819362
    sigma1: 537.5800584797418
    T0: 19.17519411999599
experiments:
  fmax_sweep:
    set:
      Fcable: 480.82782467074867
  fcable_sweep:
    set:
      Fmax: 1321.4097246373028
