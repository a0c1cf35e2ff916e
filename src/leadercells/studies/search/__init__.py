"""What the searches (sensitivity screen, calibration) share: the parameter space (``space``) and
runs evaluated in process (``evaluate``)."""
