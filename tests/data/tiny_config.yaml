# A tiny version of config/config.yaml for the end-to-end workflow test (tests/workflow/test_workflow.py):
# every experiment of the default config with 2 seeds, 2 levels per sweep, 2-2.5 simulated hours
# and about 120 cells per monolayer (discs shrunk to keep the Table 1 seeding density).
#
# It is an overlay: `substrates:` and `analysis:` are merged key by key into config/config.yaml
# (so the model and Table 2 values stay the default ones), `experiments:` replaces the default
# block whole. The test writes the merged file; by hand:
#   PYTHONPATH=tests python -c "from testkit.workflow import tiny_config; import yaml; print(yaml.safe_dump(tiny_config()))"
substrates:
  9.4kPa: {n_cells: 120, diameter: 201.0}
  21kPa:  {n_cells: 120, diameter: 185.0}
  33kPa:  {n_cells: 120, diameter: 192.5}

analysis:
  measure_time: 2.0            # h; the snapshots are then 0, 1.8333 and 2 h

experiments:
  substrates:
    substrate: [9.4kPa, 21kPa, 33kPa]
    seeds: 2
    hours: 2.5
    record: full
  fmax_sweep:
    substrate: 33kPa
    seeds: 2
    hours: 2.0
    record: snapshots
    set: {Fcable: 800.0}
    grid: {Fmax: [1600.0, 2500.0]}
  fcable_sweep:
    substrate: 33kPa
    seeds: 2
    hours: 2.0
    record: snapshots
    set: {Fmax: 1900.0}
    grid: {Fcable: [100.0, 900.0]}
    common_random_numbers: true  # one sweep of each design: its stats are blocked by seed

# The numerics study in miniature (merged key by key into the default block): one substrate, a
# 0.25 h pathwise window on five time steps, 2 seeds of 2 h for the statistics, one shortcut.
numerics:
  pathwise:
    substrates: [33kPa]
    seeds: 1
    window: 0.25
    dt: [1/600, 1/120, 1/60, 1/24, 1/12]
    shortcuts: [{border_interval: 20}]
  statistical:
    substrate: 33kPa
    seeds: 2
    seeds_per_job: 2
    hours: 2.0
    reference_dt: 1/120
    dt: {exponential: [1/60, 1/12], euler_maruyama: [1/24], heun: []}
    shortcuts: [{border_interval: 20}]
  order_fit: {min_ratio: 2}
  step_cost: {sizes: [100], repeats: 1, steps: 5}
