"""The studies: each plans its runs from its config block, scores them and provides the
experiment blocks it derives (variants, robustness, sensitivity, calibration, numerics, leaders).
``search`` holds what the sensitivity screen and the calibration share (the parameter space, runs
evaluated in process)."""
