# leadercells default configuration. Every key is documented in config/README.md.
# The model, substrates and analysis blocks are also shipped with the package
# (src/leadercells/data/config.yaml, the defaults of `leadercells simulate` without --config);
# keep the two equal (tests/config/test_params.py checks it).
# Units: um, h. Values are parsed with yaml.safe_load and type-checked; never evaluated.

# Model knobs shared by every substrate: the choices the paper leaves open (docs/model.md). A
# substrate block or an experiment's `set:`/`grid:` may override any of them. Numbers may be
# written as fractions 'a/b' (e.g. dt: 1/60); they are parsed, never evaluated.
model:
  neighbours: sectors          # sectors | delaunay
  sector_frame: random         # lab | velocity | random: where each cell's six sectors start (random: the variant study, docs/variants.md)
  r_cut: 45.0                  # um, neighbour cutoff (35 um at first; why 45: docs/model.md)
  symmetric: true              # symmetrise the sector-neighbour relation (true: the variant study, docs/variants.md)
  u1_sign: -1                  # -1: U1 term attractive (Table 2 label); +1: as printed
  F0: 0.0                      # um/h^2, Eq 6 force on concave border cells
  cable_direction: outward     # outward | inward
  cable_flat_eps: 0.0          # 1/um, cable also acts where |H| < eps
  curvature_method: circle     # circle | tangent
  curvature_stencil: 1         # loop cells each side for the circle through (i-k, i, i+k)
  curvature_smoothing: 0       # moving-average width over loop cells (0 = none)
  bending: true                # Eq 5 bending force on/off
  border_edge_max: 45.0        # um, alpha-shape edge length for border detection (= r_cut)
  division_distance: 5.0       # um, daughter separation
  clip_density_ratio: false    # clip rho/rho0 to [0, 1] inside sigma(rho)
  dt: 0.016666666666666666     # h (1 min)
  integrator: exponential      # exponential | euler_maruyama | heun
  record_interval: 0.08333333333333333   # h (5 min)
  checkpoint_interval: 1.0     # h between the checkpoints a run file keeps, to restart from (0 = none; docs/netcdf.md)
  max_step_fraction: 0.5       # guard: largest per-step displacement / equilibrium spacing
  density_method: grid         # grid | pairs
  density_grid: 8.0            # um, grid spacing for density_method: grid
  density_interval: 20         # steps between density refreshes (the numerics study: consistent, cheapest)
  border_interval: 5           # steps between border (alpha-shape) refreshes
  border_method: band          # band (triangulate the cells near an edge) | full
  neighbour_skin: 5.0          # um, Verlet skin for reusing the candidate pair list (0 = rebuild each step)
  seed_min_distance: 0.75      # RSA minimum distance as a fraction of the hexagonal spacing
  seed_relax_time: 0.0         # h of relaxation under F_int and friction after seeding

# Table 2 (read through its page break) and Table 1 seeding, one block per substrate.
substrates:
  9.4kPa: {diameter: 331.0, n_cells: 325, U0: 660.0, A0: 7.0, U1: 3.0, A1: 2.0, U2: 2.0, A2: 25.0,
           U3: 0.6, A3: 10.0, alpha: 21.3, tau: 1.39, beta: 30.0, T0: 28.0, kappa: 2.5,
           Fcable: 200.0, Fmax: 1600.0, Hmax: 0.045, sigma0: 200.0, sigma1: 240.0,
           rho0: 0.004, sigma_G: 35.0}
  21kPa:  {diameter: 356.0, n_cells: 444, U0: 660.0, A0: 7.0, U1: 3.0, A1: 2.0, U2: 2.0, A2: 25.0,
           U3: 2.0, A3: 10.0, alpha: 21.3, tau: 1.39, beta: 30.0, T0: 22.0, kappa: 2.5,
           Fcable: 800.0, Fmax: 1900.0, Hmax: 0.045, sigma0: 300.0, sigma1: 360.0,
           rho0: 0.004, sigma_G: 35.0}
  33kPa:  {diameter: 354.0, n_cells: 406, U0: 660.0, A0: 7.0, U1: 3.0, A1: 2.0, U2: 2.0, A2: 25.0,
           U3: 0.6, A3: 10.0, alpha: 21.3, tau: 1.39, beta: 50.0, T0: 28.0, kappa: 2.5,
           Fcable: 800.0, Fmax: 1900.0, Hmax: 0.045, sigma0: 250.0, sigma1: 400.0,
           rho0: 0.004, sigma_G: 35.0}

# Measurements (docs/model.md section 9).
analysis:
  measure_time: 16.0           # h
  band: [50.0, 100.0]          # um behind the border
  piv_interval: 0.16666666666666666   # h (10 min)
  piv_grid: 16.0               # um
  finger_depth: 20.0           # um, a finger reaches this far beyond the local front (about one cell)
  finger_window: 150.0         # um, width over which the border is smoothed into the local front
  finger_min_cells: 2          # interior cells a finger must hold (a spike of border cells is no finger)
  finger_cell_length: 20.0     # um, d of the finger measure: a finger is >= 2 d long and wide, holds >= 5 cells, longer than wide
  contact_distance: 35.0       # um, cells farther than this from the sheet count as off it
  events:                      # leader onsets and divisions of the substrates experiment (docs/events.md)
    leader_min_duration: 0.25  # h a cell must stay a leader for its first frame to be an onset
    origin_lag: 2.0            # h before onset at which the origin (border or interior) is read
    map_radius: 100.0          # um, radius of the event maps
    map_grid: 10.0             # um, spacing of the event-map points
    onset_lags_min: [-120, -60, -30, -15, 0]   # min from onset
    division_lags_min: [-60, -30, -15, 5]      # min from the last frame showing the mother
    controls_per_event: 3      # controls drawn (seeded) per event
    onset_control_window: 2.0  # h: an onset control does not lead within this either way
    division_control_window: 1.0   # h: a division control neither divides nor is born within this
    edge_width: 50.0           # um from the border: edge part of the map disc
    site_radius: 20.0          # um, the division site disc
    behind_width: 40.0         # um, width of the strip directly behind a cell (followers' density, claim 10)
    behind_depth: 80.0         # um, its depth along the inward normal
    flow_radius: 30.0          # um, cells within this of a division site give its grid-free divergence
    deep_interior: 100.0       # um from the border: the deep interior of the order by region (claim 8)
    region_interval: 0.5       # h between the frames of the order by region
    bootstrap: 1000            # resamples of whole runs for the 95 % intervals
    seed: 0                    # of the controls and the bootstrap (each its own stream)

# Experiments: each block fans out over substrate x grid x seeds.
experiments:
  substrates:
    substrate: [9.4kPa, 21kPa, 33kPa]
    seeds: 6
    hours: 20.0
    record: full
  fmax_sweep:
    substrate: 33kPa
    seeds: 6
    hours: 16.0
    record: snapshots
    # dt 2.5 min with the 5-min border and 20-min density refresh: the time-step check
    # (snakemake --cores 2 timestep) found every 16 h observable unchanged (docs/numerics.md)
    set: {Fcable: 800.0, dt: 1/24, border_interval: 2, density_interval: 8}
    grid: {Fmax: [1600.0, 1700.0, 1800.0, 1900.0, 2000.0, 2100.0, 2200.0, 2300.0, 2400.0, 2500.0]}
  fcable_sweep:
    substrate: 33kPa
    seeds: 6
    hours: 16.0
    record: snapshots
    set: {Fmax: 1900.0, dt: 1/24, border_interval: 2, density_interval: 8}   # as fmax_sweep
    grid: {Fcable: [100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0, 900.0]}

# The variant study (docs/variants.md): every open choice of the model run through the same
# scenes and scored on claims 1-6 and 11 and on the monolayer's look at 16 h. Not part of the
# default run: `snakemake --cores 2 variants`. Each choice is a set of model overrides ({} = the
# defaults above); each (choice, scene) pair is an experiment variants/<choice>/<scene>.
variants:
  seeds: 3                     # from the search range of seed_ranges: (10000-10002), held out from the claims table's 0-5
  hours: 16.0
  record: snapshots
  set: {dt: 1/24, border_interval: 2, density_interval: 8}   # the sweeps' time step (docs/numerics.md)
  scenes:
    substrates: {substrate: [9.4kPa, 21kPa, 33kPa]}
    fmax: {substrate: 33kPa, set: {Fcable: 800.0}, grid: {Fmax: [1600.0, 2500.0]}}
    fcable: {substrate: 33kPa, set: {Fmax: 1900.0}, grid: {Fcable: [100.0, 900.0]}}
  choices:
    # Round 1 ran against sector_frame: lab, round 2 against sector_frame: random (directed); round 2's
    # best-scoring choice that passed every sanity check, symmetric: true, is the default now
    # (docs/variants.md). Each choice below changes the current defaults.
    default: {}                                  # sector_frame: random, symmetric: true
    directed: {symmetric: false}                 # round 2's default
    lab_frame: {sector_frame: lab, symmetric: false}   # the original default
    lab_symmetric: {sector_frame: lab}
    sectors_velocity: {sector_frame: velocity}
    delaunay: {neighbours: delaunay}
    cable_inward: {cable_direction: inward}
    u1_printed: {u1_sign: 1}
    stencil2: {curvature_stencil: 2}
    stencil3: {curvature_stencil: 3}
    tangent: {curvature_method: tangent}
    smooth3: {curvature_smoothing: 3}
    edge35_rcut35: {border_edge_max: 35.0, r_cut: 35.0}
    edge35_rcut45: {border_edge_max: 35.0}
    edge45_rcut35: {r_cut: 35.0}
    F0_400: {F0: 400.0}
    flat_eps_0.01: {cable_flat_eps: 0.01}
    parent: {parameter_set: parent}              # Table 2's ref 12 column (parameter_sets: below)
    corr_noise: {corr_noise_sigma: 400.0, corr_noise_length: 50.0}   # the correlated-noise extension (docs/model.md section 3) over Table 2; config/finger_extension.yaml lays it over the calibrated set
  score:                       # sanity limits (docs/variants.md gives their reasons)
    min_fingers: 1.0           # fingers per sheet (finger_count: L, W >= 2 d, N >= 5, L >= W), mean over seeds, on every substrate
    min_finger_length: 50.0    # um, the fingers' mean length L (finger_length) on every substrate; spikes count nothing
    max_off_sheet_pct: 2.0     # % of cells off the main sheet at analysis.contact_distance
    max_psi6: 0.10             # global |<psi6>|: 600 random points 0.020, lab-frame sheets about 0.3
    max_facet: 0.06            # six-fold facet measure: noisy circle 0.002, regular hexagon 0.058
    area_range: [1.3, 3.5]     # A(16 h)/A(0) on every substrate
    alpha: 0.05

# Seeds (leadercells.planning.seeds): inclusive ranges. Verdicts (the claims table reads the experiments:
# blocks above, seeds 0 .. seeds-1; the robustness study below draws from verdict.robustness) are
# made on seeds that no search uses: the variant study, the sensitivity screen and the calibration
# draw theirs from `search`, and the ranges must not overlap (checked before any job).
seed_ranges:
  verdict:
    experiments: {first: 0, last: 999}
    robustness: {first: 1000, last: 9999}
  search: {first: 10000, last: 19999}

# The robustness study (docs/robustness.md; `snakemake --cores 2 robustness`, not part of the
# default run): the experiments the claims read, copied from the experiments: blocks above (their
# substrate, set: and record; of each sweep the ends and the middle), on `seeds` held-out seeds;
# every claim judged on all of them, and how often a set of `set_size` seeds gives each verdict.
robustness:
  seeds: 24                    # per condition, from seed_ranges.verdict.robustness (1000-1023)
  set_size: 6                  # the paper's six seeds per condition
  resampled_sets: 200          # random six-seed sets (without replacement) besides the 4 disjoint ones
  sets_seed: 0                 # of the resampled sets
  grid_levels: 3               # sweep levels kept: the ends and the middle (Fmax 1600, 2000, 2500; Fcable 100, 500, 900)
  processes: 2                 # worker processes of the set evaluations
  final: false                 # true: the final look at a fresh range (config/final_look.yaml), refused where docs/heldout_ledger.csv holds a look at any of its seeds
  overlays:                    # config overlays judged on the same seeds, each its own study and target
    calibrated: config/calibrated.yaml   # snakemake --cores 2 robustness_calibrated -> results/robustness_calibrated/
    finger_extension: config/finger_extension.yaml   # the calibrated set + the correlated-noise extension (issue 32): robustness_finger_extension

# The finger measure on parameter sets (docs/morphology.md, "Fingers on the shipped sets" and "Fingers
# on the held-out seeds"; leadercells.planning.finger_sets; not part of the default run): Table 2,
# the calibrated set (config/calibrated.yaml), the parent model and the extra `sets`, on every
# substrate. `snakemake --cores 2 fingers`: seeds 0 .. seeds-1 -> results/morphology/;
# `snakemake --cores 2 fingers_heldout`: heldout_seeds seeds from seed_ranges.verdict.robustness
# (1000-1023) -> results/fingers_heldout/, each set's look a row of docs/heldout_ledger.csv.
fingers:
  seeds: 6                     # fingers: seeds 0-5, as the experiments
  heldout_seeds: 24            # fingers_heldout: seeds 1000-1023 (1000-1011 first, at stop 36, under load: docs/morphology.md)
  hours: 24.0                  # one run per seed gives both frames
  times: [16.0, 24.0]          # h, the frames measured
  sets:                        # name -> {overlay: <file>} or {parameter_set: <name>}; the finger search's best set is
                               # config/calibrated.yaml unchanged (read at 24 h): its rows are the calibrated set's
    extension: {overlay: config/finger_extension.yaml}   # the calibrated set + the correlated-noise extension (docs/model.md section 3)

# The leader prediction study (docs/leader_study.md, "What makes a leader"; `snakemake --cores 2 leaders`,
# and `leaders_robustness` on the robustness study's substrate runs; not part of the default run):
# every border cell at every frame a sample, its label whether it becomes a leader within each
# horizon, models scored on held-out runs. The onset rule, the strip behind a cell and the map grid
# are analysis.events' (leader_min_duration, behind_width, behind_depth, map_grid).
leaders:
  horizons_min: [30, 60, 120]  # min
  change_horizons_min: [30, 60]  # min: the continuous outcome, the change of H over each
  history: 1.0                 # h back: the curvature an hour earlier, the change of the density behind
  radius: 100.0                # um, the followers' disc (Fig 6)
  folds: 6                     # GroupKFold by run (6 runs per substrate: leave one run out)
  bootstrap: 1000              # resamples of whole runs for the intervals
  confidence: 0.95
  seed: 0                      # of the bootstrap, the random feature and the boosted trees
  processes: 2
  reliability_bins: 10
  boosting: {max_iter: 100, learning_rate: 0.1, max_leaf_nodes: 15, min_samples_leaf: 50}
  # replay ensembles and the ceiling (docs/leader_study.md, "Replays"): K replicas from every `every` h
  # from `first` h (checkpoint frames), scored beside the study's models on the same rows
  replays: {replicas: 20, first: 1.0, every: 2.0, models: [single:H, logit:border, logit:all]}
  # interventions (docs/leader_interventions.md): arm -> doses (push um, force_out the
  # positive control's outward force on the target in um/h^2, noise_out and order_followers
  # stationary sd, own_density the factor on rho/rho0, remove_behind / add_behind cells), on
  # `cells` cells per frame sampled across curvature
  interventions:
    replicas: 6
    frames: [9.0]
    cells: 4
    arms: {push: [3.0, 6.0], force_out: [3000.0, 6000.0], noise_out: [2.0, 4.0],
           remove_behind: [2, 4], add_behind: [2, 4], order_followers: [2.0, 4.0],
           own_density: [0.7, 1.3]}
  # the held-out runs (leaders_robustness: 24 per substrate, 4 times the default 6), sized before the
  # look to cost about 1.3 times the default: every third replayed frame, 2 replicas per arm and cell
  heldout: {replays: {every: 6.0}, interventions: {replicas: 2}}

# Named parameter sets (leadercells.config.parameter_sets): alternative Table 2 columns, for every
# substrate or per substrate, standing where the substrate block's values stand. parent: the ref
# 12 column of Table 2, the model this paper's model extends (docs/parent_model.md).
parameter_sets:
  parent: {U0: 2650.0, A0: 8.0, U1: 30.0, A1: 2.0, U2: 2.0, A2: 25.0, U3: 1.0, A3: 26.0,
           alpha: 1.42, tau: 1.39, beta: 60.0, T0: 35.0, kappa: 2.5, Fcable: 350.0, Fmax: 1250.0,
           Hmax: 0.05, sigma0: 150.0, sigma1: 300.0, rho0: 0.0022, sigma_G: 35.0}

# The sensitivity screen (docs/sensitivity.md; `snakemake --cores 2 sensitivity`, not part of the
# default run): Morris elementary effects of every 16 h observable on each substrate. factor:
# log-uniform between the two multiples of the substrate's Table 2 value; range: uniform between
# two values. Runs: trajectories x (parameters + 1) x substrates x seeds = 16 x 15 x 3 x 1 = 720.
sensitivity:
  substrates: [9.4kPa, 21kPa, 33kPa]
  seeds: 1                     # per design point, from the search range; the same for every point
  hours: 16.0
  trajectories: 16             # Morris r
  levels: 4                    # Morris p (grid levels per range)
  chunks: 8                    # jobs the runs are split into (a killed screen loses one chunk per core)
  design_seed: 0               # of the Morris design and the bootstrap
  bootstrap: 1000              # resamples of the trajectories for the interval of mu_star
  confidence: 0.95
  set: {}                      # dt stays 1 min: the screen's corners (Fmax x2, alpha x0.5) lie beyond what the time-step check tested
  observables: [leader_pct_border, normalised_area, radial_velocity, piv_velocity, n_cells,
                n_fingers, off_sheet_pct, psi6, facet]
  ranges:
    Fmax: {factor: [0.5, 2.0]}
    Fcable: {factor: [0.5, 2.0]}
    F0: {range: [0.0, 800.0]}
    U1: {factor: [0.5, 2.0]}
    U3: {factor: [0.5, 2.0]}
    A3: {factor: [0.5, 2.0]}
    U0: {factor: [0.5, 2.0]}
    beta: {factor: [0.5, 2.0]}
    sigma0: {factor: [0.5, 2.0]}
    sigma1: {factor: [0.5, 2.0]}
    T0: {factor: [0.5, 2.0]}
    alpha: {factor: [0.5, 2.0]}
    kappa: {factor: [0.5, 2.0]}
    Hmax: {factor: [0.5, 2.0]}

# The calibration (docs/calibration.md; `snakemake --cores 2 calibrate`, not part of the default
# run): an optuna study over the parameters the paper says it tuned. Each trial runs every scene
# on the same seeds (common random numbers) and scores the claims margins (loss), the sanity
# checks (constraints) and the log distance from Table 2. The shipped block (search 3) runs one
# scene, the three substrates, on 8 seeds: 24 runs per trial, of which a one-substrate stage's
# trial simulates 8 and re-uses the other 16 (the run cache).
calibration:
  seeds: 8                     # per condition, the same in every trial: a bound clears at ~0.9 pooled sd (4 seeds: ~1.4)
  first_seed: 10028            # seeds 10028-10035: new to every calibration so far (searches 1-2: 10000-10003, races 10004-10027)
  hours: 16.0
  trials: 104                  # complete search trials: the sum of the stages' trials
  workers: 1                   # optuna workers sharing the storage (1: resume = straight through)
  threads: 2                   # processes that run one trial's runs
  sampler: cmaes               # cmaes (from the start outward) | tpe | nsga2
  objective: held              # held: claims held first, then summed margins (loss: below); weighted; front
  cma_sigma: 0.2624            # CMA-ES's first step in ln factor: ln 1.3
  startup_trials: 10           # tpe only: random trials before TPE models the history
  population: 20               # nsga2 only
  sampler_seed: 0
  storage: results/calibration/study.journal   # optuna journal file (or a database URL)
  study_name: calibration
  set: {dt: 1/24, border_interval: 2, density_interval: 8}   # the sweeps' time step (docs/numerics.md)
  start: config/calibration_start3.yaml   # search 2's shipped set (that file's header); Table 2 still runs first
  stages:                      # the two substrates of the order search 2's set holds by its means only (33 above 21 kPa)
    - {name: substrate33, parameters: all, substrates: [33kPa], trials: 64}
    - {name: substrate21, parameters: all, substrates: [21kPa], trials: 40}
  # the best 6 and the references (Table 2, the start) on 12 seeds from 10004, the best 3 and the
  # references on 24 (10004-10027: the seeds search 2's race chose on); the shipped set is the best
  # at 24 seeds holding all five orders by their bounds, else the start stays (ship: all_held)
  race: {keep: [6, 3], seeds: [12, 24], first_seed: 10004, ship: all_held}
  scenes:                      # the calibrated values stand below a scene's set and grid
    substrates: {substrate: [9.4kPa, 21kPa, 33kPa]}
  parameters:                  # factor: multiples of Table 2 (searched in ln); every value per substrate, as Table 2 sets it
    Fmax: {factor: [0.25, 4.0], per_substrate: true}    # holds the paper's sweeps (Fmax 1600-2500, Fcable 100-900 on 33 kPa)
    Fcable: {factor: [0.125, 4.0], per_substrate: true}  # and its own 9.4 kPa move to Fcable 200 (x0.25)
    U1: {factor: [0.3333, 3.0], per_substrate: true}
    U3: {factor: [0.3333, 3.0], per_substrate: true}
    A3: {factor: [0.3333, 3.0], per_substrate: true}
    beta: {factor: [0.3333, 3.0], per_substrate: true}
    sigma0: {factor: [0.3333, 3.0], per_substrate: true}
    sigma1: {factor: [0.3333, 3.0], per_substrate: true}
    T0: {factor: [0.3333, 3.0], per_substrate: true}
  loss:                        # margins in pooled sd (config/README.md: held, weighted, front)
    alpha: 0.05                # held: a margin holds where its one-sided 95 % lower bound clears 0
    cap: 1.0                   # a claim holding by this many sd adds nothing more to the sums
    floor: 10.0                # held: a margin counts at least -floor in the sum (NaN: -floor)
    sanity: means              # held: the search reads the sanity checks on the seed means (bounds: one-sided test)
    tolerance: 1.0             # equivalence margin: sd a similar pair or a flat sweep may differ by
    distance_weight: 0.5       # weighted only: per unit of log distance (ln 2 = 0.69: one value doubled or halved)
    claims: [claim1_top, claim2_top, claim3_radial, claim3_piv, claim4_top]   # parts of leadercells.claims.definitions
  constraints:                 # the variant study's sanity checks (variants.score), every substrate
    min_fingers: 1.0           # fingers by the finger measure (finger_count), per sheet
    min_finger_length: 50.0    # um, their mean length (finger_length)
    max_off_sheet_pct: 2.0
    max_psi6: 0.10
    max_facet: 0.06
    area_range: [1.3, 3.5]

# The search for fingers (docs/morphology.md, "Search for fingers"; leadercells.studies.finger_search):
# the calibration's study and race, arm by arm, claims 1-4 first and fingers next. Not part of the
# default run: `snakemake --cores 2 finger_search` (results/finger_search/; resumes from its journal).
# An arm is a setting of the knobs that are not numbers (the curvature's stencil with Hmax read at
# that scale, Hmax / k; its smoothing; the cable's direction; 24 h runs, twice the cost); within it
# CMA-ES moves the number knobs, factors shared by every substrate on the base set (the calibrated
# set). Runs cost 0.8 s (16 h) and 1.3 s (24 h), medians of six on a lightly loaded machine: a trial
# (3 substrates x 8 seeds) ~10 s on 2 processes, ~3,900 runs in all, about 35 min with the race.
finger_search:
  seeds: 8                     # per substrate and trial
  first_seed: 10100            # 10100-10107: new (the calibrations used 10000-10035, the knob exploration 10000-10003)
  hours: 16.0
  threads: 2
  sampler: cmaes
  cma_sigma: 0.4055            # ln 1.5
  sampler_seed: 0
  storage: results/finger_search/study.journal
  study_name: finger_search
  base: config/calibrated.yaml  # the factors multiply the shipped set; its first trial is the race's reference
  finger_cell_length: 25.0     # um: the search counts fingers >= 50 um long and wide, longer than wide, >= 5 cells
  length_target: 200.0         # um: a finger's reach in MDCK sheets (Petitjean et al. 2010)
  set: {dt: 1/24, border_interval: 2, density_interval: 8}   # the calibration's time step
  arms:                        # in order; each its own optuna study finger_search.<name>
    - {name: plain, trials: 14}
    - {name: stencil2, trials: 8, set: {curvature_stencil: 2, Hmax: 0.0225}}
    - {name: stencil3, trials: 8, set: {curvature_stencil: 3, Hmax: 0.015}}
    - {name: smooth3, trials: 4, set: {curvature_smoothing: 3}}
    - {name: inward, trials: 4, set: {cable_direction: inward}}
    - {name: plain24h, trials: 3, hours: 24.0}
    - {name: stencil3_24h, trials: 3, hours: 24.0, set: {curvature_stencil: 3, Hmax: 0.015}}
  # the best 4 of every arm's trials and the base set on 12 new seeds (10108-10119), the best 2 and the
  # base set on 24 (10108-10131); the best holding all five parts by their bounds, else the base set
  race: {keep: [4, 2], seeds: [12, 24], ship: all_held}
  scenes:
    substrates: {substrate: [9.4kPa, 21kPa, 33kPa]}
  parameters:                  # factors on the base set, one shared by every substrate (keeps their differences)
    Fmax: {factor: [0.5, 2.5]}
    Fcable: {factor: [0.25, 4.0]}
    kappa: {factor: [0.25, 4.0]}
    beta: {factor: [0.5, 4.0]}
    sigma0: {factor: [0.25, 2.0]}
    sigma1: {factor: [0.25, 2.0]}
  loss:                        # the calibration's: claims held by their one-sided 95 % bounds
    alpha: 0.05
    cap: 1.0
    floor: 10.0
    sanity: means
    tolerance: 1.0
    claims: [claim1_top, claim2_top, claim3_radial, claim3_piv, claim4_top]
  constraints:                 # fingers are the objective, not a constraint: min_fingers 0
    min_fingers: 0.0
    min_finger_length: 0.0     # (0 asks nothing, even of a substrate without fingers)
    max_off_sheet_pct: 2.0
    max_psi6: 0.10
    max_facet: 0.06
    area_range: [1.3, 3.5]

# The numerics study (docs/numerics.md): speed against accuracy of the time step, the integrator
# and the step shortcuts, planned like the experiments; outputs in results/numerics/ and
# results/figures/{speed_accuracy,stability}.png. Time steps are hours, as numbers or fractions
# 'a/b'. On the dt ladders the border and density refresh intervals are held at the model's
# physical interval (border_interval x dt = 5 min), converted to whole steps.
numerics:
  schemes: [exponential, euler_maruyama, heun]
  reference_scheme: exponential
  pathwise:                    # same seeding and the same OU noise path for every run; division off
    substrates: [9.4kPa, 21kPa, 33kPa]
    seeds: 1
    window: 1.0                # h
    dt:                        # h, per scheme; the smallest is the reference dt and the noise grid
      exponential: [1/1200, 1/600, 1/300, 1/120, 1/60, 1/40, 1/30, 1/24, 1/12, 1/6, 1/5]
      euler_maruyama: &explicit [1/600, 1/300, 1/120, 1/60, 1/40, 1/30, 1/24, 1/12, 1/6, 1/5]
      heun: *explicit
    full_scene: {border_interval: 1, border_method: full, density_interval: 1, density_method: pairs}   # the no-shortcut reference
    jump_um: 1.0               # a cell off by more than this counts as a jump (n_jump)
    shortcuts:                 # variants of the defaults at model.dt, model.integrator
      - {border_interval: 1}
      - {border_interval: 10}
      - {border_interval: 20}
      - {border_method: full}
      - {density_interval: 1}
      - {density_interval: 5}
      - {density_method: pairs}
      - {neighbour_skin: 0.0}
      - {bending: false}
  statistical:                 # measurements at analysis.measure_time over seeds vs a reference ensemble
    substrate: 33kPa
    seeds: 6
    seeds_per_job: 6
    hours: 16.0
    reference_dt: 1/240
    dt: {exponential: [1/60, 1/24, 1/12, 1/6], euler_maruyama: [1/60], heun: [1/60]}
    shortcuts:                 # the pathwise runs show border_method full, neighbour_skin 0 and bending off change nothing
      - {border_interval: 1}
      - {border_interval: 10}
      - {border_interval: 20}
      - {density_interval: 1}
      - {density_interval: 5}
      - {density_method: pairs}
    measurements: [leader_pct_border, normalised_area, radial_velocity, piv_velocity, n_cells, detached_pct]
    significance: 0.05         # Bonferroni over the measurements
  timestep:                    # the time-step check, on demand: snakemake --cores 2 timestep (docs/numerics.md)
    substrates: [9.4kPa, 21kPa, 33kPa]
    seeds: 35                  # per arm and substrate: a difference of 1 sd at 80 % power, alpha 0.05 / 33
    first_seed: 12000          # seeds 12000-12034, in the search range (seed_ranges), drawn by no other study
    seeds_per_job: 12
    hours: 16.0
    reference: {}              # the model's defaults: exponential integrator, dt 1 min
    candidates:                # each with the refresh intervals that keep the physical ones (5 min, 20 min)
      dt2.5min: {dt: 1/24, border_interval: 2, density_interval: 8, record_interval: 1/12}
      dt5min: {dt: 1/12, border_interval: 1, density_interval: 4, record_interval: 1/12}
    alpha: 0.05                # family-wise, Bonferroni over observables x substrates
    power: 0.8
    effect_sd: 1.0             # the difference, in run-to-run sd, every test must be able to see
  order_fit: {min_ratio: 4, max_dt: 1/24}    # dt range of the observed-order fits (x smallest dt, h)
  step_cost: {sizes: [400, 1000, 3000], repeats: 3, steps: 30}   # leadercells.studies.numerics.cost (benchmarks/step_cost.py)

# The supplementary videos (results/videos/<name>.mp4), each one run of the substrates experiment
# (seed: default its first seed); quantity: a field of leadercells.measure.fields.field_frame.
videos:
  video1: {substrate: 21kPa, quantity: vorticity, arrows: true, fps: 12}
  video2: {substrate: 33kPa, quantity: order, leaders: true, fps: 12}
  video3: {substrate: 9.4kPa, quantity: density_rel, leaders: true, fps: 12}
