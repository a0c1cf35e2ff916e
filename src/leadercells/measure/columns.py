"""The names of a run's summary columns (summary.csv), apart from the code that measures them,
so that a module that only lists or checks them (the workflow at parse time, the searches) needs
none of the measurements' dependencies. What each column is (its labels, unit, format and the runs
it has a value in): ``measure.metadata``."""

#: The section-9 measurements that the statistics test (the other keys of `measure_run` are
#: bookkeeping: the frame used, areas, band and PIV sample sizes).
MEASUREMENTS = ("leader_pct_border", "leader_pct_all", "normalised_area", "radial_velocity",
                "piv_velocity", "n_cells", "n_detached", "detached_pct")
#: The other keys of `measure_run`: its bookkeeping (the frame used, the cell, border and leader
#: counts, the areas, the band's and the PIV's sample sizes and time step).
BOOKKEEPING = ("time_h", "n_border", "n_leaders", "area_um2", "area0_um2", "n_band", "n_piv_bins",
               "piv_dt_h")
#: The summary columns of `morphology.morphology_of_run`, in order.
MORPHOLOGY = ("n_fingers", "finger_mean_depth", "leader_finger_pct", "facet", "psi6",
              "off_sheet_pct", "border_spacing")
#: The finger measure's summary columns (`finger_run.fingers_of_run`, docs/morphology.md): fingers,
#: spikes and lobes by length, width and cells, the front's roughness and the velocity correlation
#: length, and the holes torn into the sheet (what a count of protrusions on the outer border
#: cannot see). Not among the OBSERVABLES a search reads (the sanity limit reads finger_count and
#: finger_length).
FINGER_COLUMNS = ("finger_count", "spike_count", "lobe_count", "fingers_per_mm", "finger_length",
                  "finger_width", "finger_cells", "finger_tip_speed_ratio",
                  "finger_leader_tip_pct", "front_roughness", "front_mode", "front_mode_amp",
                  "velocity_corr_length", "hole_pct")
#: The morphology columns the sweep statistics test (finger depth and leaders on fingers are
#: undefined in runs without fingers or leaders).
TESTED = ("n_fingers", "facet", "psi6", "off_sheet_pct", "border_spacing")
#: Every 16 h observable of summary.csv (the section-9 measurements, then the morphology): what a
#: search may read (the sensitivity screen, the calibration's margins).
OBSERVABLES = MEASUREMENTS + MORPHOLOGY
#: The measurements with a value in every run (no leader-free or detachment-free NaN): the
#: boxplots' panels and the numerics study's comparison.
IN_EVERY_RUN = ("leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity",
                "n_cells", "detached_pct")
#: What the time-step check compares: the measurements in every run and the tested morphology.
COMPARED = IN_EVERY_RUN + TESTED
#: The 16 h observables the documents quote per substrate, in their order: the summary table, the
#: held-out table (``reporting.tables``) and the race's means (``studies.calibration.summaries``).
QUOTED = ("leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity", "n_cells",
          "n_fingers", "off_sheet_pct", "psi6", "facet")
