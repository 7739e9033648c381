"""Kinematics of the 3-DOF horizontal-plane model, thesis eq. (2.63), (4.1)-(4.2).

eta = [x, y, psi] (North, East, heading) in the Earth-fixed frame, nu = [u, v, r]
in the body frame, eta_dot = R(psi) nu and dR/dt = r S R.
"""

from __future__ import annotations

import numpy as np

#: Skew matrix with dR(psi)/dpsi = S R(psi) = R(psi) S, eq. (4.2).
S = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])


def R(psi: float) -> np.ndarray:
    """Rotation about the z axis by ``psi`` radians (body to Earth-fixed)."""
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def S_T(n_states: int, n_rotated_blocks: int = 2) -> np.ndarray:
    """Block matrix S_T = blkdiag(S^T, ..., S^T, 0) of Theorem 5.1 / eq. (5.25).

    The first ``n_rotated_blocks`` 3-blocks (xi and eta_e for the commutating
    PID) carry S^T, the remaining ``n_states - 3 n_rotated_blocks`` states zero.
    """
    if n_states < 3 * n_rotated_blocks:
        raise ValueError(f"n_states={n_states} is smaller than 3*{n_rotated_blocks}")
    out = np.zeros((n_states, n_states))
    for k in range(n_rotated_blocks):
        out[3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = S.T
    return out
