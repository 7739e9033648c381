"""Actuator model for force allocation, thesis 7.2.1, eq. (7.1)-(7.13), and the
feasible domain of a propeller-rudder pair (Fig. 7.4).

Extended thrust (7.7)-(7.8): every *rotatable* device (a main propeller with a rudder
counts as one) contributes two decision variables ``u_k = [u_kx, u_ky]``, every *fixed*
device (a tunnel thruster, direction ``alpha_k``) one.  The columns of ``u`` are ordered
as the thrusters of the vessel spec.  With the extended-thrust matrix ``B`` of
(7.10)-(7.12) and the normalisation ``F_u = diag(F_kmax)`` the generalised force is
``tau = B F_u u = A u`` (7.9), (7.13).  ``F_kmax`` (7.2) is the thrust at the
largest shaft speed of the spec, ``k_Tp * max_shaft_speed_hz**2`` (eq. (E.5)).

The feasible domain ``D_k`` of a propeller-rudder pair is an inscribed circular
sector plus the negative x-axis (Fig. 7.4), in the frame translated by the
anti-chattering offset ``r_o`` (7.34)-(7.38) ("B-frame", Fig. 7.6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.core.errors import SpecError
from dpdesign.modelling.vessel import Thruster, Vessel

#: Device kinds of 7.2.1: a rotatable device has two extended-thrust entries (x, y).
ROTATABLE = "rotatable"
FIXED = "fixed"

_KIND_OF_TYPE = {"propeller-rudder": ROTATABLE, "tunnel": FIXED}
#: Direction alpha_k (rad) of a fixed device's thrust in the body frame, (7.12).
_FIXED_DIRECTION = {"tunnel": np.pi / 2}

#: Sector layouts (Fig. 7.4 and 7.4.2): ``symmetric`` = [-alpha_max, alpha_max];
#: ``inward`` = the lateral force points to the device's own side (port: y < 0), as in
#: the experiment of 7.4.2 ("inwards rudder deflection").
SECTOR_LAYOUTS = ("symmetric", "inward")


@dataclass(frozen=True)
class ActuatorModel:
    """Devices, extended-thrust matrix and normalisation of one vessel, (7.1)-(7.13).

    Built by :func:`actuator_model` from a vessel spec.

    Parameters
    ----------
    vessel_name : str
        The vessel's name.
    thrusters : tuple of Thruster
        The thrusters of the spec, in order.
    kinds : tuple of str
        ``"rotatable"`` (a propeller-rudder pair: two extended-thrust entries) or ``"fixed"``
        (a tunnel: one) per thruster.
    columns : tuple of tuple of int
        Per thruster, the indices of its entries in the extended thrust ``u``.
    B : ndarray, shape (3, n)
        The extended-thrust matrix (7.10)-(7.12); rows surge [N], sway [N], yaw [N m].
    F_max_N : ndarray, shape (p,)
        Per thruster, ``F_kmax`` of (7.2), N.
    F_u_diag : ndarray, shape (n,)
        The diagonal of ``F_u``, N.
    labels : tuple of str
        The name of every extended-thrust entry (``"port.x"``, ``"bow"``, ...).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> model = actuator_model(vessel)
    >>> model.labels, model.B.shape
    (('port.x', 'port.y', 'starboard.x', 'starboard.y', 'bow'), (3, 5))
    """

    vessel_name: str
    thrusters: tuple[Thruster, ...]
    kinds: tuple[str, ...]
    columns: tuple[tuple[int, ...], ...]
    B: np.ndarray
    F_max_N: np.ndarray
    F_u_diag: np.ndarray
    labels: tuple[str, ...]

    @property
    def n(self) -> int:
        """Number of decision variables n = n_r + n_f (7.2.1)."""
        return self.B.shape[1]

    @property
    def p(self) -> int:
        """Number of devices p = p_r + p_f."""
        return len(self.thrusters)

    @property
    def A(self) -> np.ndarray:
        """A = B F_u (7.13)."""
        return self.B * self.F_u_diag[None, :]

    @property
    def sector_devices(self) -> tuple[int, ...]:
        """Indices of the propeller-rudder pairs (sector-constrained rotatable devices)."""
        return tuple(i for i, t in enumerate(self.thrusters) if t.type == "propeller-rudder")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.thrusters)


def actuator_model(vessel: Vessel) -> ActuatorModel:
    """Build the actuator model of (7.1)-(7.13) from a vessel spec.

    Parameters
    ----------
    vessel : Vessel
        A vessel with propeller-rudder pairs and tunnels (``dpdesign.vessel/1``).

    Returns
    -------
    ActuatorModel
        The extended thrust u of (7.3): its layout (``columns``, ``labels``), the matrix B of
        (7.11) (3 x n), the devices' maximum forces F_kmax of (7.2) and the sector devices.

    Raises
    ------
    dpdesign.core.errors.SpecError
        The vessel has no thrusters, a thruster has no finite ``max_shaft_speed_hz`` (``F_kmax``
        of (7.2) needs it), or the thrusters cannot produce all three generalised forces
        (rank B < 3).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> model = actuator_model(vessel)
    >>> model.p, model.n, model.B.shape                 # 3 devices, 5 extended-thrust entries
    (3, 5, (3, 5))
    """
    file = str(vessel.source) if vessel.source else None
    if not vessel.thrusters:
        raise SpecError(file, "thrusters", "at least one thruster for thrust allocation", "none")
    cols, kinds, labels, blocks, fmax, fu = [], [], [], [], [], []
    j = 0
    for i, t in enumerate(vessel.thrusters):
        if not np.isfinite(t.max_shaft_speed_hz):
            raise SpecError(file, f"thrusters[{i}].max_shaft_speed_hz",
                            "a finite maximum shaft speed (rev/s) for F_kmax of (7.2)", "none given")
        lx, ly = (float(v) for v in t.position_m)
        kind = _KIND_OF_TYPE[t.type]
        F = t.k_Tp * t.max_shaft_speed_hz ** 2
        fmax.append(F)
        if kind == ROTATABLE:  # (7.11): columns [1, 0, -l_y] and [0, 1, l_x]
            blocks.append(np.array([[1.0, 0.0], [0.0, 1.0], [-ly, lx]]))
            cols.append((j, j + 1))
            labels += [f"{t.name}.x", f"{t.name}.y"]
            fu += [F, F]
            j += 2
        else:  # (7.12)
            a = _FIXED_DIRECTION[t.type]
            blocks.append(np.array([[np.cos(a)], [np.sin(a)], [-ly * np.cos(a) + lx * np.sin(a)]]))
            cols.append((j,))
            labels.append(t.name)
            fu.append(F)
            j += 1
        kinds.append(kind)
    B = np.hstack(blocks)
    B[np.abs(B) < 1e-15] = 0.0
    if np.linalg.matrix_rank(B) < 3:
        raise SpecError(file, "thrusters", "a thruster layout that produces surge, sway and yaw (rank B = 3)",
                        f"rank {np.linalg.matrix_rank(B)}")
    return ActuatorModel(vessel_name=vessel.name, thrusters=tuple(vessel.thrusters), kinds=tuple(kinds),
                         columns=tuple(cols), B=B, F_max_N=np.array(fmax), F_u_diag=np.array(fu),
                         labels=tuple(labels))


@dataclass(frozen=True)
class SectorDomain:
    """Feasible domain D_k of one propeller-rudder pair in normalised extended thrust (Fig. 7.4, 7.6):
    ``u_k - r_o`` lies in the circular sector ``theta_lo <= angle <= theta_hi`` or on the negative
    x-axis.  Built by :func:`sector_domain`.

    Parameters
    ----------
    theta_lo, theta_hi : float
        The sector's edges, rad; ``theta_lo <= 0 <= theta_hi`` always (the positive x-axis, zero
        rudder, is feasible).
    r_o : ndarray, shape (2,)
        The anti-chattering offset of (7.34)-(7.38) divided by F_kmax: the rudder is used only when
        the device's surge force exceeds ``r_o[0] * F_kmax``.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import math, numpy as np
    >>> d = sector_domain(actuator_model(vessel), 0, math.radians(30.0), "symmetric", (0.0, 0.0))
    >>> d.contains(np.array([[0.5, 0.1], [0.5, 0.5], [-0.3, 0.0]]))   # inside, outside, astern
    array([ True, False,  True])
    """

    theta_lo: float
    theta_hi: float
    r_o: np.ndarray

    @property
    def e_lo(self) -> np.ndarray:
        return np.array([np.cos(self.theta_lo), np.sin(self.theta_lo)])

    @property
    def e_hi(self) -> np.ndarray:
        return np.array([np.cos(self.theta_hi), np.sin(self.theta_hi)])

    def contains(self, u_k: np.ndarray, atol: float = 0.0) -> np.ndarray:
        """True where the rows of ``u_k`` (m x 2, O-frame) lie in D_k (up to ``atol``)."""
        z = np.atleast_2d(u_k) - self.r_o[None, :]
        e_lo, e_hi = self.e_lo, self.e_hi
        in_sector = ((e_lo[0] * z[:, 1] - e_lo[1] * z[:, 0] >= -atol)
                     & (z[:, 0] * e_hi[1] - z[:, 1] * e_hi[0] >= -atol)
                     & (z @ (e_lo + e_hi) >= -atol))
        on_ray = (np.abs(z[:, 1]) <= atol) & (z[:, 0] <= atol)
        return in_sector | on_ray


def sector_domain(model: ActuatorModel, device: int, alpha_max_rad: float, layout: str,
                  r_o_N: np.ndarray | tuple[float, float]) -> SectorDomain:
    """The domain D_k of propeller-rudder ``device`` for sector half-width ``alpha_max_rad``
    (Fig. 7.4, (7.56)).

    Parameters
    ----------
    model : ActuatorModel
        From :func:`actuator_model`.
    device : int
        The device's index in the model (a propeller-rudder pair).
    alpha_max_rad : float
        The sector's half-width, rad.
    layout : str
        One of :data:`SECTOR_LAYOUTS`: ``symmetric`` about the device's axis, or ``inward``
        (towards the centre line; a device on the centre line, l_y = 0, gets the symmetric one).
    r_o_N : array_like
        r_o of (7.56), N (the sector's origin offset).

    Returns
    -------
    SectorDomain
        The sector's edges (``theta_lo``, ``theta_hi``, unit vectors ``e_lo``, ``e_hi``), its origin
        and ``contains`` for membership.

    Raises
    ------
    ValueError
        ``device`` is not a propeller-rudder pair, ``alpha_max_rad`` is outside [0, pi/2) or
        ``layout`` is not one of :data:`SECTOR_LAYOUTS`.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import math
    >>> d = sector_domain(actuator_model(vessel), 0, math.radians(30.0), "symmetric", (0.5, 0.0))
    >>> round(math.degrees(d.theta_hi - d.theta_lo), 6)
    60.0
    """
    t = model.thrusters[device]
    if t.type != "propeller-rudder":
        raise ValueError(f"device {device} ({t.name}) is not a propeller-rudder pair")
    if not 0.0 <= alpha_max_rad < np.pi / 2:
        raise ValueError(f"alpha_max must be in [0, 90) deg; got {np.rad2deg(alpha_max_rad):g} deg")
    ly = float(t.position_m[1])
    lo, hi = -alpha_max_rad, alpha_max_rad
    if layout == "inward" and ly < 0:
        hi = 0.0
    elif layout == "inward" and ly > 0:
        lo = 0.0
    elif layout not in SECTOR_LAYOUTS:
        raise ValueError(f"sector layout must be one of {SECTOR_LAYOUTS}; got {layout!r}")
    r_o = np.asarray(r_o_N, dtype=float).reshape(2) / model.F_max_N[device]
    return SectorDomain(theta_lo=lo, theta_hi=hi, r_o=r_o)
