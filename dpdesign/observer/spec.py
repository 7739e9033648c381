"""The typed observer spec (``schema: dpdesign.observer/1``, thesis chapter 4): what the
observer design of :mod:`dpdesign.observer.synth` takes.  The YAML keys, their units and the
validation are in :mod:`dpdesign.files.observer_spec`.
"""


from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.modelling.vessel import Vessel
from dpdesign.observer.model import SensorConfig
from dpdesign.observer.tuning import NotchSpec
from dpdesign.modelling.spectra import JonswapFit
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


@dataclass(frozen=True)
class ObserverSpec:
    """A validated observer spec."""

    path: Path
    sha256: str
    name: str
    description: str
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
