"""comply: the held point moves to where the palms are (x, and z unless the lift starts from
the reference's height, targets.lift_from_reference)."""

from types import SimpleNamespace

import numpy as np
import pytest

from wbc.control.phases import comply


@pytest.mark.parametrize("height", [True, False])
def test_comply_moves_the_held_point_to_the_palms(height):
    refs = SimpleNamespace(box_center=np.array([0.45, 0.0, 0.514]))
    comply(refs, np.array([0.43, 0.01, 0.522]), height=height)  # type: ignore[arg-type]
    assert refs.box_center[0] == pytest.approx(0.43)
    assert refs.box_center[1] == pytest.approx(0.0)  # across the palms: the box's own
    assert refs.box_center[2] == pytest.approx(0.522 if height else 0.514)
