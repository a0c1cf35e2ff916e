# The start of the shipped calibration (calibration.start): the winner of the first search,
# trial 119 of a staged CMA-ES from Table 2 (counts T0 6, velocities beta/sigma0/sigma1 30,
# border Fmax/Fcable 70, cohesion U1/U3/A3 24, joint 70 = 200 trials on seeds 10000-10003, the
# orders of claims 1-4 weighed, sanity on the means), raced on 12 and 24 new seeds (10004-10027):
# it holds 4 of the 5 orders there (claim 1 does not). docs/calibration.md, "The calibration",
# gives that search's block; the shipped search goes on from here, one substrate at a time.
substrates:
  9.4kPa:
    Fmax: 1600.0
    Fcable: 200.0
    U1: 4.249320710337594
    U3: 0.6303849101597535
    A3: 9.452740145509717
    beta: 26.81124634819961
    sigma0: 166.51868518663343
    sigma1: 126.55239075167648
    T0: 28.482279623613792
  21kPa:
    Fmax: 1900.0
    Fcable: 800.0
    U1: 3.4642430348985753
    U3: 1.4566846905563624
    A3: 8.99698907016227
    beta: 33.707758571882074
    sigma0: 266.5739315984084
    sigma1: 451.1843059264528
    T0: 17.554768536591915
  33kPa:
    Fmax: 1900.0
    Fcable: 800.0
    U1: 3.4375836739987946
    U3: 0.6730284060269158
    A3: 7.590340902332172
    beta: 39.74116918709779
    sigma0: 312.05012715979785
    sigma1: 559.5352288711875
    T0: 24.909611495539373
