"""Linear wave models of first-order wave-induced motion, thesis (4.8)-(4.15),
(4.98)-(4.100) and (4.103)-(4.104).  The JONSWAP spectrum they are fitted to is
:mod:`dpdesign.modelling.spectra`.

A wave model of order m = 2p for n channels (n = 3 for the Earth-fixed
positions, n = n_y2 or n_y3 for body-fixed velocities / accelerations) is a
cascade of p second-order sections.  The state is stacked in n-blocks,
x = [x_1, ..., x_m] with x_k in R^n (so for positions every 3x3 block is a
diagonal matrix, which commutes with R(psi) when North and East share w0 and
zeta: Assumptions A2b / A3a)::

    section k (states x_{2k-1}, x_{2k}):  x_{2k-1}' = x_{2k}
                                          x_{2k}'   = -Omega x_{2k-1} - Lambda x_{2k} + x_{2k+2}

with Omega = diag(w0_i^2) (4.99), Lambda = diag(2 zeta_i w0_i) (4.100); the
last section is driven by the disturbance, and the output is the first state,
C = [I 0 ... 0].  For p = 2 this is exactly (4.103)-(4.104) (and the 4.3 model
(4.9) with C_p, C_v, C_a of (4.13)-(4.15)); for p = 1 the thesis's (4.98)
measures the second state instead, C = [0 I].  We use C = [I 0] for both
orders: the observer's transfer functions from a measurement to the low-
frequency estimates depend only on the wave model's characteristic polynomial
(see :mod:`dpdesign.observer.tuning`), so the choice changes only which state
is called "the wave motion", not the filter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WaveModel:
    """Wave model of ``n`` channels and order ``m`` (A, C of (4.98)/(4.103)-(4.104)).

    ``omega0_rad_s`` and ``zeta`` hold one value per channel.
    """

    omega0_rad_s: np.ndarray
    zeta: np.ndarray
    order: int

    @property
    def n(self) -> int:
        return int(self.omega0_rad_s.size)

    @property
    def p(self) -> int:
        """Number of second-order sections in cascade (p = m / 2)."""
        return self.order // 2

    @property
    def n_states(self) -> int:
        return self.n * self.order

    def channel(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(A, c) of channel ``i`` alone, an m x m matrix and a 1 x m row."""
        return cascade(float(self.omega0_rad_s[i]), float(self.zeta[i]), self.order)

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """A (nm x nm) and C (n x nm) in the n-block layout described in the module docstring."""
        n, m = self.n, self.order
        Om = np.diag(self.omega0_rad_s ** 2)
        La = np.diag(2.0 * self.zeta * self.omega0_rad_s)
        I = np.eye(n)
        A = np.zeros((n * m, n * m))
        for k in range(self.p):
            r1, r2 = 2 * k, 2 * k + 1
            A[r1 * n:(r1 + 1) * n, r2 * n:(r2 + 1) * n] = I
            A[r2 * n:(r2 + 1) * n, r1 * n:(r1 + 1) * n] = -Om
            A[r2 * n:(r2 + 1) * n, r2 * n:(r2 + 1) * n] = -La
            if k + 1 < self.p:
                nxt = 2 * (k + 1) + 1
                A[r2 * n:(r2 + 1) * n, nxt * n:(nxt + 1) * n] = I
        C = np.zeros((n, n * m))
        C[:, :n] = I
        return A, C

    def velocity_output(self) -> np.ndarray:
        """C_v = [0 I 0 0] of (4.14): the derivative of the first state."""
        n = self.n
        C = np.zeros((n, self.n_states))
        C[:, n:2 * n] = np.eye(n)
        return C

    def acceleration_output(self) -> np.ndarray:
        """C_a = C_v A_w (4.15): [-Omega, -Lambda, 0, I] for p = 2."""
        A, _ = self.matrices()
        return self.velocity_output() @ A


def cascade(omega0: float, zeta: float, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Single-channel cascade (4.103)-(4.104): A (m x m), c (1 x m), c = [1, 0, ..., 0]."""
    return WaveModel(np.array([omega0]), np.array([zeta]), order).matrices()


def section_polynomial(omega0: float, zeta: float, p: int) -> np.ndarray:
    """(s^2 + 2 zeta w0 s + w0^2)^p as numpy coefficients (highest power first)."""
    base = np.array([1.0, 2.0 * zeta * omega0, omega0 ** 2])
    out = np.array([1.0])
    for _ in range(p):
        out = np.polymul(out, base)
    return out


def make_wave_model(omega0, zeta, order: int, n: int) -> WaveModel:
    """A wave model of n channels (4.98)-(4.104): scalar or per-channel parameters broadcast to the
    channels; bad orders or values are refused.

    Parameters
    ----------
    omega0 : float or array_like
        The wave peak frequencies w0, rad/s (positive), one or one per channel.
    zeta : float or array_like
        The relative damping of the wave model (non-negative), one or one per channel.
    order : {2, 4}
        A cascade of one or two second-order sections.
    n : int
        The number of channels.

    Returns
    -------
    WaveModel
        ``omega0_rad_s`` and ``zeta`` per channel and the ``order``.

    Raises
    ------
    ValueError
        An order other than 2 or 4, a non-positive w0 or a negative zeta.

    Examples
    --------
    >>> w = make_wave_model(0.8, [0.1, 0.1, 0.05], order=4, n=3)
    >>> w.omega0_rad_s.tolist(), w.zeta.tolist(), w.order
    ([0.8, 0.8, 0.8], [0.1, 0.1, 0.05], 4)
    """
    if order not in (2, 4):
        raise ValueError(f"wave model order must be 2 or 4 (a cascade of 1 or 2 second-order "
                         f"sections, (4.98)-(4.104)); got {order}")
    w = np.broadcast_to(np.asarray(omega0, dtype=float), (n,)).copy()
    z = np.broadcast_to(np.asarray(zeta, dtype=float), (n,)).copy()
    if np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise ValueError(f"wave frequencies w0 must be positive; got {w.tolist()}")
    if np.any(~np.isfinite(z)) or np.any(z < 0):
        raise ValueError(f"wave damping zeta must be non-negative; got {z.tolist()}")
    return WaveModel(w, z, order)
