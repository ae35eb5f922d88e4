"""The pseudo-inverse in plain arithmetic (the same bits on every machine) is LAPACK's to
rounding, and refuses dependent rows."""

import numpy as np
import pytest

from keepout.sim.exact import pseudo_inverse
from keepout.sim.robots import robot_kind


def test_pseudo_inverse_matches_lapack_to_rounding():
    rng = np.random.default_rng(0)
    for shape in ((3, 3), (2, 3), (1, 4), (2, 2)):
        a = rng.normal(size=shape)
        np.testing.assert_allclose(pseudo_inverse(a), np.linalg.pinv(a), rtol=0, atol=1e-12)
    for kind in ("omni", "diff"):
        w = robot_kind(kind).wheel_matrix
        np.testing.assert_allclose(robot_kind(kind).wheel_pinv, np.linalg.pinv(w), atol=1e-12)
        np.testing.assert_allclose(w @ robot_kind(kind).wheel_pinv, np.eye(w.shape[0]),
                                   atol=1e-12)


def test_dependent_rows_are_refused():
    with pytest.raises(ValueError, match="linearly dependent"):
        pseudo_inverse(np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]]))
