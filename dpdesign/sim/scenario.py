"""A closed-loop verification scenario of the simulator (thesis 6.3, 7.4.2): the vessel and
plant, timing, environment, sensors, estimator, controller options, reference, allocation
and output, one typed section each.  Scenario files (``schema: dpdesign.scenario/1``) are
read by :mod:`dpdesign.files.scenario_spec`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from dpdesign.control.reference import SetPoint
from dpdesign.modelling.environment import Current, DriftCoefficient, Wind
from dpdesign.modelling.vessel import Vessel
from dpdesign.modelling.waves import SeaState, WaveResponse
from dpdesign.observer.linear import ObserverMatrices
from dpdesign.observer.spec import ObserverSpec
from dpdesign.sim.failures import FailureEvent
from dpdesign.sim.sensors import ImuSpec, PositionSensorSpec
from dpdesign.sim.thrusters import RateLimits

ESTIMATORS = ("perfect", "observer")
THRUST_INPUTS = ("commanded", "produced")
ALLOCATION_TYPES = ("thrusters", "ideal")
ACCELERATION_INPUTS = ("estimate", "imu")


@dataclass(frozen=True)
class PlantSettings:
    """``plant``: which model of the vessel is simulated (:func:`dpdesign.modelling.plant.plant_model`)."""

    kind: str = "truth"
    nonlinear: bool = True
    coriolis: bool = True


@dataclass(frozen=True)
class Timing:
    """``timing``: base step (plant RK4, IMU, estimator) and the control period in base steps."""

    step_s: float
    control_every: int = 1


@dataclass(frozen=True)
class Waves:
    """``waves``: the sea state (None: calm), its number of components and the motion RAOs."""

    sea: SeaState | None = None
    n_components: int = 0
    response: WaveResponse = field(default_factory=WaveResponse)


@dataclass(frozen=True)
class Sensors:
    """``sensors``: the position reference and the IMU."""

    position: PositionSensorSpec = field(default_factory=PositionSensorSpec)
    imu: ImuSpec = field(default_factory=ImuSpec)


@dataclass(frozen=True)
class EstimatorSettings:
    """``estimator``: perfect, or the linear observer designed from ``observer_spec`` or read
    from ``observer_gains`` (``observer``); the force it is fed (commanded or produced)."""

    kind: str = "perfect"
    observer: ObserverMatrices | None = None
    observer_spec: Path | None = None
    observer_gains: Path | None = None
    thrust_input: str = "commanded"
    #: the parsed ``observer_spec`` the pipeline designs ``observer`` from (None once designed, or for gains)
    observer_design: ObserverSpec | None = None

    @property
    def source(self) -> Path | None:
        return self.observer_spec or self.observer_gains


@dataclass(frozen=True)
class ControlSettings:
    """``controller``: where the acceleration feedback comes from; reference feed-forward."""

    acceleration_input: str = "estimate"
    feedforward: bool = False


@dataclass(frozen=True)
class Reference:
    """``reference``: set-points about a centre of rotation (5.8)-(5.10)."""

    cor_m: tuple[float, float] = (0.0, 0.0)
    setpoints: tuple[SetPoint, ...] = ()


@dataclass(frozen=True)
class AllocationConfig:
    """``allocation``: thrusters (chapter 7) or ideal; one variant per sector half-width."""

    kind: str = "thrusters"
    alpha_max_deg: tuple[float | None, ...] = (None,)
    r_o_mN: float = 1.5
    layout: str = "inward"
    rate_limits: RateLimits = field(default_factory=RateLimits)


@dataclass(frozen=True)
class OutputSettings:
    """``output``: the design the metrics are normalised to; every how many steps CSV rows go."""

    baseline: str | None = None
    csv_every: int = 1


@dataclass(frozen=True)
class Scenario:
    name: str
    path: Path
    vessel: Vessel
    duration_s: float
    analysis_start_s: float
    timing: Timing
    plant: PlantSettings = field(default_factory=PlantSettings)
    waves: Waves = field(default_factory=Waves)
    drift: DriftCoefficient | None = None
    current: Current = field(default_factory=Current)
    wind: Wind = field(default_factory=Wind)
    sensors: Sensors = field(default_factory=Sensors)
    estimator: EstimatorSettings = field(default_factory=EstimatorSettings)
    controller: ControlSettings = field(default_factory=ControlSettings)
    reference: Reference = field(default_factory=Reference)
    allocation: AllocationConfig = field(default_factory=AllocationConfig)
    output: OutputSettings = field(default_factory=OutputSettings)
    #: thruster failures (:mod:`dpdesign.sim.failures`), in time order
    events: tuple[FailureEvent, ...] = ()
    description: str = ""
    #: the thesis result the scenario reproduces (``thesis-table-6.3``, ``thesis-fig-7.14``) or None
    reproduces: str | None = None
    sha256: str = ""

    @property
    def step_s(self) -> float:
        return self.timing.step_s

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.timing.step_s))
