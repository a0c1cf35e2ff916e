# leadercells packaged defaults: the model, substrates and analysis blocks that
# `leadercells simulate` and `leadercells.simulate()` use when no --config / config is given.
# config/config.yaml (the workflow's config) carries the same three blocks plus the experiments
# and the numerics study; tests/config/test_params.py asserts that its blocks equal these.
# Units: um, h. Every key is documented in config/README.md; docs/model.md explains the model.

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
