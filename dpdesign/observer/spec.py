"""The typed observer spec (``schema: dpdesign.observer/1``, thesis chapter 4): what the
observer design of :mod:`dpdesign.observer.synth` takes.  The YAML keys, their units and the
validation are in :mod:`dpdesign.files.observer_spec`.
"""


from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.core.spec import TypedSpec
from dpdesign.modelling.spectra import JonswapFit
from dpdesign.modelling.vessel import Vessel
from dpdesign.observer.lmi_gains import LmiGainSpec
from dpdesign.observer.model import SensorConfig
from dpdesign.observer.tuning import NotchSpec
from dpdesign.observer.wave import WaveModel


@dataclass(frozen=True)
class WaveChannelSpec:
    wave: WaveModel
    notch: NotchSpec
    weight: np.ndarray | None = None


@dataclass(frozen=True)
class ConsistentSpec:
    Tb_inv: np.ndarray
    accel_weight: np.ndarray | None
    yaw_rate_range_rad_s: tuple[float, float]


@dataclass(frozen=True, kw_only=True)
class ObserverSpec(TypedSpec):
    """A validated observer spec."""

    vessel: Vessel
    sea_state: JonswapFit | None
    sensors: SensorConfig
    Tb_inv: np.ndarray
    position: WaveChannelSpec
    velocity: WaveChannelSpec | None
    acceleration: WaveChannelSpec | None
    omega_b: np.ndarray | None
    rmax_rtol: float
    consistent: ConsistentSpec | None
    #: ``free_gains: {rule: lmi}``: the free gains K31, K61 by the LMI of :mod:`dpdesign.observer.lmi_gains`
    #: (None: the critical-lf rule of :mod:`dpdesign.observer.tuning`)
    lmi: LmiGainSpec | None = None
    #: damping of the low-frequency pole pair of the free-gain rule (``free_gains.zeta_b``; 1: critical)
    zeta_b: float = 1.0
