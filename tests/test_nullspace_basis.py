"""PartitionBasis on a plant given only by its constraint matrix A(q): S by hand, the refusal of
independent velocities the constraints do not determine, and S following q (it remembers the last
configuration's A and S)."""
import numpy as np
import pytest

from lagrangian_zoo.errors import ModelError
from lagrangian_zoo.nullspace import PartitionBasis


class MatrixPlant:
    """The two members PartitionBasis uses: nv and constraint_matrix(q) = [[1, 0, q0], [0, 1, q1]]."""
    nv = 3

    def constraint_matrix(self, q):
        return np.array([[1.0, 0.0, q[0]], [0.0, 1.0, q[1]]])


def test_basis_by_hand_and_following_q():
    plant, basis = MatrixPlant(), PartitionBasis([2])
    # v2 free, v0 = -q0 v2, v1 = -q1 v2 (A v = 0 by hand); exact for these small integers
    for q in ([2.0, 3.0], [5.0, -1.0], [2.0, 3.0]):
        S = basis.matrix(plant, np.array(q))
        np.testing.assert_allclose(S[:, 0], [-q[0], -q[1], 1.0], rtol=1e-15, atol=1e-15)
        S[:] = 0.0      # a caller's copy: changing it must not change the next answer
    np.testing.assert_allclose(basis.matrix(plant, np.array([2.0, 3.0]))[:, 0], [-2.0, -3.0, 1.0], rtol=1e-15)


def test_undetermined_velocities_are_refused():
    class OneRow(MatrixPlant):
        def constraint_matrix(self, q):
            return np.array([[1.0, 1.0, 0.0]])   # v0 + v1 = 0 leaves v0 - v1 free
    with pytest.raises(ModelError, match=r"do not determine the velocities \[0, 1\]"):
        PartitionBasis([2]).matrix(OneRow(), np.zeros(2))
