"""The calibration study: ``study`` (the optuna search), ``racing`` (the race of the best trials on
more seeds), ``conflicts`` (which claims pull against each other)."""
