"""What makes a leader: ``precursors`` (the features of each cell before an event), ``prediction``
(scores and paired differences), ``study`` (the config block and the models)."""
