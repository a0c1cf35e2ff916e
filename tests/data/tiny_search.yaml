# The searches in miniature, for tests/workflow/test_search_workflow.py and by hand: merged key by key into
# config/config.yaml together with tests/data/tiny_config.yaml (120-cell discs, measure_time 2 h).
# The sensitivity screen: 3 parameters, 2 trajectories, 2 substrates, 1 seed: 2 x 4 x 2 = 16 runs
# of 2 h in 2 chunks. The calibration: 4 dimensions, 3 trials in two stages (Fmax, then all), 2
# seeds, 3 scenes: 3 x 14 runs; then a race of the best trial and Table 2 on 2 new seeds.
sensitivity:
  substrates: [21kPa, 33kPa]
  hours: 2.0
  trajectories: 2
  chunks: 2
  bootstrap: 50
  ranges:
    Fmax: {factor: [0.5, 2.0]}
    Fcable: {factor: [0.5, 2.0]}
    F0: {range: [0.0, 800.0]}

calibration:
  seeds: 2
  hours: 2.0
  trials: 3
  threads: 1                   # the worker leaves a core to the screen's jobs
  startup_trials: 2
  storage: results/calibration/study.journal
  stages:
    - {name: border, parameters: [Fmax], trials: 2}
    - {name: joint, parameters: all, trials: 1}
  race: {keep: [1], seeds: [2]}
  scenes:
    substrates: {substrate: [9.4kPa, 21kPa, 33kPa]}
    fmax: {substrate: 33kPa, grid: {Fmax: [1600.0, 2500.0]}}
    fcable: {substrate: 33kPa, grid: {Fcable: [100.0, 900.0]}}
  loss:                        # every kind of margin (the shipped block weighs claims 1-4 only)
    claims: [claim1_top, claim1_similar, claim3_piv, claim5_area, claim6_flat]
  parameters:
    Fmax: {factor: [0.5, 2.0], per_substrate: true}
    U3: {factor: [0.5, 2.0]}
