"""Observer tuning of thesis 4.4.3: notch + roll-off pole placement, (4.101)-(4.110).

Per degree of freedom the desired transfer function from a measurement to its
low-frequency estimate is (4.101)

    h_d(s) = w_c (s^2 + 2 zeta w0 s + w0^2)^p / ((s^2 + 2 delta zeta w0 s + w0^2)^p (s + w_c)).

**Position and velocity channels.**  Take one channel: the wave model (A_w, c)
of order m = 2p with characteristic polynomial D_w(s) = (s^2 + 2 zeta w0 s +
w0^2)^p, and a low-frequency state with open-loop pole -a (a = 0 for the
position eta_i, whose derivative nu_i does not depend on y_1 when the bias and
velocity-from-position gains are zero; a = (M^-1 D)_ii for a velocity nu_i).
With the innovation y - c x_w - x_LF, wave gains k_w and low-frequency gain k,
the transfer function to the estimate is

    h(s) = k D_w(s) / ((s + a)(D_w(s) + N_w(s)) + k D_w(s)),   N_w / D_w = c (sI - A_w)^-1 k_w,

whatever (A_w, c) realises D_w.  The numerator already holds the notch.  The
characteristic polynomial is placed at D_d(s)(s + w_c), D_d = (s^2 + 2 delta
zeta w0 s + w0^2)^p; evaluating at s = -a gives

    k = D_d(-a)(w_c - a) / D_w(-a),   N_w = (D_d (s + w_c) - k D_w) / (s + a) - D_w

(an exact division), and k_w follows from the Markov parameters of N_w / D_w
(c A^j k_w, j < m).  For a = 0 this is k = w_c: the "k31,i = w_c,i" of
(4.106) is this eta gain (K21), and h = h_d exactly.  For a velocity channel
with damping (a > 0) the poles are exactly those of h_d but the gain is k / w_c
< 1: with no bias update from velocity the observer trusts its damped model at
low frequency, and no choice of K42, K62 can give h(0) = 1.  This replaces the
garbled closed form (4.105)-(4.108); the tests check the result by frequency
responses.

**Acceleration channels** (4.109)-(4.110): the filter T_f^-1 = w_c gives the
roll-off, and the wave gains place the innovation's notch, 1 + N_w / D_w =
D_d / D_w, i.e. N_w = D_d - D_w.  For p = 1 with the thesis's (4.98) output
[0 I] this is K53 = [0; 2 zeta w0 (delta - 1)], which is the "diag(delta_a)" of
(4.110) read as the added notch damping.  The weight K_f of (4.80) (K_a, 0..1)
sets how much the estimate follows the measured acceleration.

**Free gains** (bias K31, velocity from position K61): the thesis only asks
that A_z stay Hurwitz.  Rule used here ("critical-lf"), per DOF with
d = (M^-1 D)_ii, t = 1/T_b,i (0 for a pure integrator), m = 1/(M^-1)_ii: the
low-frequency loop of (eta_i, nu_i, b_i) driven by the position innovation
(wave model ignored) has characteristic polynomial

    (s + w_c)(s + d)(s + t) + k_v (s + t) + k_b / m ;

place it at (s + c)(s + w_b)^2 with c = w_c + d + t - 2 w_b (the s^2
coefficient is fixed by w_c).  Optionally (``zeta_b``, default 1) the pair is
s^2 + 2 zeta_b w_b s + w_b^2 instead: c = w_c + d + t - 2 zeta_b w_b,
k_v = 2 zeta_b c w_b + w_b^2 - (w_c d + w_c t + d t), k_b = m (c w_b^2 - w_c d t - k_v t)
(the same coefficient match; zeta_b > 1 splits the pair and lowers the
low-frequency overshoot of the measurement -> estimate gain).  The default w_b = (d + t) / 2 moves the two
slow open-loop poles -d and -t to a critically damped pair with the same sum;
then k_v = (d - t)^2 / 4 and k_b = m (w_c - t)(d - t)^2 / 4, small gains that
barely change the notch response above the wave frequency (within 1e-2 for
w >= w0 / 5 for the shipped specs).  K31 is Earth-fixed and must have equal
North and East entries (A3b / A5), so the two k_b of x and y are replaced by
their mean (:func:`harmonised_free_gains`); K61 is body-fixed and keeps the
per-DOF k_v.  A larger w_b speeds up bias estimation at
the cost of the notch shape and the certified r_max.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.observer.wave import WaveModel, section_polynomial

if TYPE_CHECKING:  # pragma: no cover - annotation only
    from dpdesign.observer.model import SimplifiedGains


@dataclass(frozen=True)
class ChannelDesign:
    """Gains of one channel and the polynomials they realise."""

    omega0_rad_s: float
    zeta: float
    delta: float
    omega_c_rad_s: float
    p: int
    lf_pole: float
    k_w: np.ndarray
    k_lf: float
    num: np.ndarray
    den: np.ndarray

    @property
    def dc_gain(self) -> float:
        return float(np.polyval(self.num, 0.0) / np.polyval(self.den, 0.0))


def desired_response(omega0: float, zeta: float, delta: float, omega_c: float, p: int) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator coefficients of h_d(s), eq. (4.101)."""
    num = omega_c * section_polynomial(omega0, zeta, p)
    den = np.polymul(section_polynomial(omega0, delta * zeta, p), [1.0, omega_c])
    return num, den


def h_d(w: np.ndarray, omega0: float, zeta: float, delta: float, omega_c: float, p: int) -> np.ndarray:
    """h_d(j w) of (4.101), evaluated in factored form (no polynomial expansion)."""
    s = 1j * np.asarray(w, dtype=float)
    nsec = s ** 2 + 2 * zeta * omega0 * s + omega0 ** 2
    dsec = s ** 2 + 2 * delta * zeta * omega0 * s + omega0 ** 2
    return omega_c * (nsec / dsec) ** p / (s + omega_c)


def markov_gain(A: np.ndarray, c: np.ndarray, num: np.ndarray) -> np.ndarray:
    """k with c (sI - A)^-1 k = num(s) / det(sI - A), num of degree < m."""
    m = A.shape[0]
    a = np.poly(A)  # monic, length m + 1
    nn = np.zeros(m)
    num = np.trim_zeros(np.asarray(num, dtype=float), "f")
    if num.size > m:
        raise ValueError("numerator degree must be below the state dimension")
    nn[m - num.size:] = num  # nn[i] = coefficient of s^(m-1-i)
    h = np.zeros(m)
    for j in range(m):
        h[j] = nn[j] - sum(a[i] * h[j - i] for i in range(1, j + 1))
    O = np.vstack([c @ np.linalg.matrix_power(A, j) for j in range(m)])
    return np.linalg.solve(O, h)


def _check_channel(omega0, zeta, delta, omega_c):
    if not (omega0 > 0 and np.isfinite(omega0)):
        raise ValueError(f"w0 must be positive; got {omega0}")
    if not (zeta >= 0 and np.isfinite(zeta)):
        raise ValueError(f"zeta must be non-negative; got {zeta}")
    if not (delta >= 1 and np.isfinite(delta)):
        raise ValueError(f"the notch width delta must be >= 1 (4.101); got {delta}")
    if not (delta * zeta > 0):
        raise ValueError("the notch denominator damping delta*zeta must be positive (a stable observer)")
    if not (omega_c > 0 and np.isfinite(omega_c)):
        raise ValueError(f"the roll-off frequency w_c must be positive; got {omega_c}")


def notch_channel(wave: WaveModel, i: int, delta: float, omega_c: float, lf_pole: float = 0.0) -> ChannelDesign:
    """Gains of a position (lf_pole = 0) or velocity (lf_pole = (M^-1 D)_ii) channel, (4.102)."""
    w0, z, p = float(wave.omega0_rad_s[i]), float(wave.zeta[i]), wave.p
    _check_channel(w0, z, delta, omega_c)
    a = float(lf_pole)
    if a < 0 or not np.isfinite(a):
        raise ValueError(f"the low-frequency open-loop pole must be -a with a >= 0; got a = {a}")
    Aw, c = wave.channel(i)
    Dw = section_polynomial(w0, z, p)
    Dd = section_polynomial(w0, delta * z, p)
    target = np.polymul(Dd, [1.0, omega_c])
    k = float(np.polyval(Dd, -a) * (omega_c - a) / np.polyval(Dw, -a))
    quot, rem = np.polydiv(np.polysub(target, k * Dw), [1.0, a])
    if np.max(np.abs(rem)) > 1e-9 * np.max(np.abs(target)):  # pragma: no cover - exact by construction
        raise ArithmeticError("internal: the notch placement division is not exact")
    Nw = np.polysub(quot, Dw)
    k_w = markov_gain(Aw, c[0], Nw)
    num = k * Dw
    return ChannelDesign(w0, z, float(delta), float(omega_c), p, a, k_w, k, num, target)


def acceleration_channel(wave: WaveModel, i: int, delta: float, omega_c: float) -> ChannelDesign:
    """Wave gains of an acceleration channel (the innovation notch D_w / D_d) and T_f^-1 = w_c (4.109)-(4.110)."""
    w0, z, p = float(wave.omega0_rad_s[i]), float(wave.zeta[i]), wave.p
    _check_channel(w0, z, delta, omega_c)
    Aw, c = wave.channel(i)
    Dw = section_polynomial(w0, z, p)
    Dd = section_polynomial(w0, delta * z, p)
    k_w = markov_gain(Aw, c[0], np.polysub(Dd, Dw))
    num, den = desired_response(w0, z, delta, omega_c, p)
    return ChannelDesign(w0, z, float(delta), float(omega_c), p, 0.0, k_w, float(omega_c), num, den)


@dataclass(frozen=True)
class FreeGainDesign:
    """Bias and velocity-from-position gains of one DOF by the critical-lf rule."""

    omega_b_rad_s: float
    c: float
    k_v: float
    k_b: float
    d: float
    t: float
    m: float
    zeta_b: float = 1.0


def free_gains(omega_c: float, d: float, t: float, m: float, omega_b: float | None = None,
               zeta_b: float = 1.0) -> FreeGainDesign:
    """The free gains of one DOF by the critical-lf rule: k_v (K61_ii, 1/s^2) and k_b (K31_ii,
    N/(m s)) placing the low-frequency poles at (s + c)(s^2 + 2 zeta_b w_b s + w_b^2) (module
    docstring; zeta_b = 1 is the critically damped pair (s + w_b)^2).

    Parameters
    ----------
    omega_c : float
        The roll-off frequency w_c of the position notch, rad/s.
    d : float
        The DOF's linear damping over its mass, D_ii / M_ii, 1/s.
    t : float
        The bias rate 1/T_b, 1/s (0: an integrating bias).
    m : float
        The DOF's mass or inertia M_ii (kg, kg m^2).
    omega_b : float, optional
        The low-frequency bandwidth w_b, rad/s (default (d + t) / 2).
    zeta_b : float
        The damping of the low-frequency pair.

    Returns
    -------
    FreeGainDesign
        ``omega_b_rad_s``, the third pole ``c``, ``k_v`` and ``k_b``, with the inputs.

    Raises
    ------
    ValueError
        w_b or zeta_b not positive, or w_b too large for w_c (the third pole c would not be
        stable); the message names the value.

    Examples
    --------
    >>> g = free_gains(omega_c=1.0, d=0.1, t=0.0, m=10.0)     # w_b = (d + t) / 2 = 0.05 rad/s
    >>> g.omega_b_rad_s, round(g.c, 6), round(g.k_v, 6), round(g.k_b, 6)
    (0.05, 1.0, 0.0025, 0.025)
    >>> free_gains(omega_c=1.0, d=0.1, t=0.0, m=10.0, omega_b=2.0)
    Traceback (most recent call last):
        ...
    ValueError: w_b = 2.0 is too large for w_c = 1.0: ...
    """
    if omega_b is None:
        omega_b = 0.5 * (d + t)
    if not (omega_b > 0 and np.isfinite(omega_b)):
        raise ValueError(f"the low-frequency bandwidth w_b must be positive; got {omega_b} "
                         "(the default (d + t)/2 is zero for a DOF without damping and with T_b infinite: "
                         "give omega_b_rad_s)")
    if not (zeta_b > 0 and np.isfinite(zeta_b)):
        raise ValueError(f"the low-frequency loop damping zeta_b must be positive; got {zeta_b}")
    c = omega_c + d + t - 2.0 * zeta_b * omega_b
    if c <= 0:
        raise ValueError(f"w_b = {omega_b} is too large for w_c = {omega_c}: the third pole c = {c:.4g} "
                         "would not be stable (need 2 zeta_b w_b < w_c + d + 1/T_b)")
    k_v = 2.0 * zeta_b * c * omega_b + omega_b ** 2 - (omega_c * d + omega_c * t + d * t)
    k_b = m * (c * omega_b ** 2 - omega_c * d * t - k_v * t)
    return FreeGainDesign(float(omega_b), float(c), float(k_v), float(k_b), float(d), float(t), float(m), float(zeta_b))


def harmonised_free_gains(omega_c: np.ndarray, d: np.ndarray, t: np.ndarray, m: np.ndarray,
                          omega_b: np.ndarray | None = None, zeta_b: float = 1.0) -> tuple[FreeGainDesign, ...]:
    """Per-DOF :func:`free_gains` with the North and East bias gains k_b set to their mean.

    Returns three designs (x, y, psi); their k_b give diag(K31), which then commutes
    with R(psi) as A3b / A5 require, and their k_v give diag(K61) (K41 for 4.3).
    """
    fg = [free_gains(float(omega_c[i]), float(d[i]), float(t[i]), float(m[i]),
                     None if omega_b is None else float(omega_b[i]), zeta_b) for i in range(3)]
    kb = 0.5 * (fg[0].k_b + fg[1].k_b)
    return tuple(FreeGainDesign(f.omega_b_rad_s, f.c, f.k_v, kb if i < 2 else f.k_b, f.d, f.t, f.m, f.zeta_b)
                 for i, f in enumerate(fg))


# --------------------------------------------------------------------------- full design
@dataclass(frozen=True)
class NotchSpec:
    """Per-channel notch parameters delta and w_c (one value per channel)."""

    delta: np.ndarray
    omega_c_rad_s: np.ndarray


@dataclass(frozen=True)
class SimplifiedTuning:
    """The result of :func:`tune_simplified`: gains plus every channel's design record."""

    gains: SimplifiedGains
    position: tuple[ChannelDesign, ...]
    velocity: tuple[ChannelDesign, ...]
    acceleration: tuple[ChannelDesign, ...]
    free: tuple[FreeGainDesign, ...]
    weights: np.ndarray


def _place(wave: WaveModel, designs, n: int) -> np.ndarray:
    """Stack per-channel wave gains into the n-block layout: row k n + i, column i."""
    K = np.zeros((wave.n_states, n))
    for i, dsg in enumerate(designs):
        for k in range(wave.order):
            K[k * n + i, i] = dsg.k_w[k]
    return K


def tune_simplified(model, position: NotchSpec, velocity: NotchSpec | None = None,
                    acceleration: NotchSpec | None = None, accel_weight: np.ndarray | None = None,
                    omega_b: np.ndarray | None = None, free: bool = True,
                    zeta_b: float = 1.0) -> SimplifiedTuning:
    """Gains of the simplified observer by the tuning of 4.4.3 (module docstring).

    ``model`` is a :class:`~dpdesign.observer.model.SimplifiedModel`;
    ``accel_weight`` the diagonal of K_f (K_a), one weight per measured
    acceleration (default 1); ``omega_b`` the low-frequency bandwidth per DOF
    of the free-gain rule (default (d + t)/2) and ``zeta_b`` the damping of its pole pair
    (default 1, critically damped); ``free=False`` sets K31 = K61 = 0.
    """
    from dpdesign.observer.model import SimplifiedGains

    sens = model.sensors
    Minv = np.linalg.inv(model.M)
    MinvD = Minv @ model.D
    pos = tuple(notch_channel(model.wave_p, i, position.delta[i], position.omega_c_rad_s[i]) for i in range(3))
    K11 = _place(model.wave_p, pos, 3)
    K21 = np.diag([d.k_lf for d in pos])
    K31, K61 = np.zeros((3, 3)), np.zeros((3, 3))
    fg: tuple[FreeGainDesign, ...] = ()
    if free:
        fg = harmonised_free_gains(np.array([p.omega_c_rad_s for p in pos]), np.diag(MinvD),
                                   np.asarray(model.Tb_inv, dtype=float), 1.0 / np.diag(Minv), omega_b, zeta_b)
        K61 = np.diag([f.k_v for f in fg])
        K31 = np.diag([f.k_b for f in fg])
    n2, n3 = sens.n_y2, sens.n_y3
    vel: tuple[ChannelDesign, ...] = ()
    K42, K62 = np.zeros((0, 0)), np.zeros((3, 0))
    if n2:
        if velocity is None:
            raise ValueError("velocity is measured but no velocity notch parameters were given")
        vel = tuple(notch_channel(model.wave_v, k, velocity.delta[k], velocity.omega_c_rad_s[k],
                                  lf_pole=max(float(MinvD[i, i]), 0.0))
                    for k, i in enumerate(sens.velocity))
        K42 = _place(model.wave_v, vel, n2)
        K62 = np.zeros((3, n2))
        for k, i in enumerate(sens.velocity):
            K62[i, k] = vel[k].k_lf
    acc: tuple[ChannelDesign, ...] = ()
    K53, Ka, Tf_inv = np.zeros((0, 0)), np.zeros((3, 0)), np.zeros((0, 0))
    weights = np.zeros(0)
    if n3:
        if acceleration is None:
            raise ValueError("acceleration is measured but no acceleration notch parameters were given")
        acc = tuple(acceleration_channel(model.wave_a, k, acceleration.delta[k], acceleration.omega_c_rad_s[k])
                    for k in range(n3))
        K53 = _place(model.wave_a, acc, n3)
        Tf_inv = np.diag([a.omega_c_rad_s for a in acc])
        weights = np.ones(n3) if accel_weight is None else np.asarray(accel_weight, dtype=float).copy()
        if weights.shape != (n3,) or np.any(weights < 0) or np.any(weights > 1):
            raise ValueError(f"acceleration weights K_f must be {n3} numbers in [0, 1]; got {weights.tolist()}")
        Ka = np.zeros((3, n3))
        for k, i in enumerate(sens.acceleration):
            Ka[i, k] = weights[k]
    gains = SimplifiedGains(K11, K21, K31, K42, K53, K61, K62, Ka, Tf_inv)
    return SimplifiedTuning(gains, pos, vel, acc, fg, weights)
