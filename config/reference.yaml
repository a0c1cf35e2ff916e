# Experimental reference values for the figures (the paper's red markers).
#
# Rao, Dey & Gundiah ("Density fluctuations and border forces direct leader cell
# plasticity during collective epithelial migrations") show the experimental values of Balcioglu et al. (2020)
# only as red markers in Figs 2-4; the text gives NO numbers for them. Every figure value below is
# therefore null. To compare against the experiment, read the markers off the paper's figures and
# fill in mean (and sd, if an error bar is drawn). Non-null values are drawn as red markers labelled
# "experiment (paper)"; while a panel has none, it says "no experimental values transcribed
# (config/reference.yaml)" and prints the paper's qualitative claim instead.
#
# Read with yaml.safe_load and validated by leadercells.measure.reference.load_reference: every leaf
# is a number or null (n_cells a whole number; sd and Table 1 values >= 0); unknown keys are errors.
# Units: um, h.

# Who transcribed what, from which figure (free text or null).
source: null

# Table 1, "Cell Seeding Parameters on the Substrates": numbers printed in the paper (claim 11:
# the model's seeding statistics at t = 0 must match these, as fitted normal distributions, Fig 1b-c).
seeding:
  9.4kPa: {diameter_um: 331.0, n_cells: 325, distance_mean_um: 19.56, distance_sd_um: 4.84,
           angle_mean_deg: 60.0, angle_sd_deg: 19.48}
  21kPa:  {diameter_um: 356.0, n_cells: 444, distance_mean_um: 17.69, distance_sd_um: 3.99,
           angle_mean_deg: 60.05, angle_sd_deg: 18.65}
  33kPa:  {diameter_um: 354.0, n_cells: 406, distance_mean_um: 18.50, distance_sd_um: 4.26,
           angle_mean_deg: 60.03, angle_sd_deg: 18.93}

# Per substrate at 16 h (Figs 3 and 4).
experiment:
  # Fig 3a, leader cells (% of border cells).
  # Claim 1: highest on 21 kPa; 9.4 and 33 kPa do not differ significantly.
  leader_pct_border:
    9.4kPa: {mean: null, sd: null}
    21kPa:  {mean: null, sd: null}
    33kPa:  {mean: null, sd: null}
  # Fig 3b, monolayer area at 16 h over the area at 0 h (ratio).
  # Claim 2: greatest on 33 kPa; 9.4 and 21 kPa are similar.
  normalised_area:
    9.4kPa: {mean: null, sd: null}
    21kPa:  {mean: null, sd: null}
    33kPa:  {mean: null, sd: null}
  # Fig 4a, radial velocity 50-100 um behind the border (um/h).
  # Claim 3: highest on 33 kPa, lowest on 9.4 kPa.
  radial_velocity:
    9.4kPa: {mean: null, sd: null}
    21kPa:  {mean: null, sd: null}
    33kPa:  {mean: null, sd: null}
  # Fig 4a, PIV velocity 50-100 um behind the border (um/h).
  # Claim 3: highest on 33 kPa, lowest on 9.4 kPa.
  piv_velocity:
    9.4kPa: {mean: null, sd: null}
    21kPa:  {mean: null, sd: null}
    33kPa:  {mean: null, sd: null}
  # Fig 4b, number of cells at 16 h.
  # Claim 4: highest on 21 kPa.
  n_cells:
    9.4kPa: {mean: null, sd: null}
    21kPa:  {mean: null, sd: null}
    33kPa:  {mean: null, sd: null}

# Fig 2: the 33 kPa experiment drawn beside the sweeps (a horizontal red line). If null, the figure
# falls back to experiment.leader_pct_border.33kPa.
sweeps:
  # Fig 2a, Fmax 1600-2500 um/h^2 at Fcable 800 (33 kPa).
  # Claim 5: leader percentage rises with Fmax until cells detach at high Fmax; the differences are
  # not significant (ANOVA, Bonferroni). Higher Fmax gives faster expansion.
  fmax_sweep:
    leader_pct_border: {mean: null, sd: null}
  # Fig 2b, Fcable 100-900 um/h^2 at Fmax 1900 (33 kPa).
  # Claim 6: no significant change in leader percentage.
  fcable_sweep:
    leader_pct_border: {mean: null, sd: null}
