"""The simulation core: the state's integrators, one pure step, the simulation loop, the recorder,
run files (``io``) and the command that reproduces a run. Uses ``leadercells.model`` (the forces)
and ``leadercells.config``; never imports planning, measurements or studies."""
