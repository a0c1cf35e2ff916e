"""leadercells.measure.events.runfile: frames must be evenly spaced."""

import numpy as np
import pytest

from leadercells.measure import events as ev


def test_uneven_frames_are_refused():
    with pytest.raises(ValueError, match="evenly spaced"):
        ev.even_spacing(np.array([0.0, 1.8333, 2.0]))
