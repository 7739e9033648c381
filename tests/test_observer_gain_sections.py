"""The observer gain file has one schema per section for the writer and the reader
(:mod:`dpdesign.files.observer_sections`): a section written from a real synthesis and read back
gives the mapping that was written, every committed observer gain file reads back as it is stored
(section by section and byte for byte), and a missing or mistyped key is refused naming its path."""

import copy
import functools
from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.core.errors import GainFileError
from dpdesign.core.validate import Loaded, Node
from dpdesign.files.controller_sections import VesselSection
from dpdesign.files.observer_gains import load_observer_gain_file, observer_document, observer_gain_file
from dpdesign.files.observer_sections import (
    ConsistentObserverSection,
    GainMatricesSection,
    ObserverDocument,
    ObserverProvenanceSection,
    ObserverRmaxSection,
    SeaStateSection,
    SensorsSection,
    StateSpaceSection,
    TuningSection,
)
from dpdesign.files.serialise import dump_gain_document
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
OBSERVER_GOLDEN = sorted(p for p in (ROOT / "tests" / "golden").glob("*.gains.yaml")
                         if "dpdesign.observer-gains/1" in p.read_text().splitlines()[0])


@functools.cache
def _golden_text(path: Path) -> str:
    return path.read_text()


def _golden(path: Path) -> dict:
    return yaml.load(_golden_text(path), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def _node(value, path: str = "") -> Node:
    return Node(value, "test.yaml", path, error=GainFileError)


def _through_yaml(section):
    """``section`` as a gain file stores it: dumped as the writer dumps it and parsed again."""
    return yaml.safe_load(dump_gain_document({"section": section}))["section"]


#: each section's reader (``rmax`` needs the number of observer states)
READERS = {"vessel": VesselSection.from_node, "sensors": SensorsSection.from_node,
           "sea_state": SeaStateSection.from_node, "tuning": TuningSection.from_node,
           "gains": GainMatricesSection.from_node, "state_space": StateSpaceSection.from_node,
           "consistent_observer": ConsistentObserverSection.from_node,
           "provenance": ObserverProvenanceSection.from_node}


def _read(key: str, value, n: int):
    if key == "rmax":
        return ObserverRmaxSection.from_node(_node(value, key), n)
    return READERS[key](_node(value, key))


@pytest.fixture(scope="module")
def imu():
    """cs2-imu synthesised: accelerations measured, a sea state, the 4.3 observer with its
    certified structured P."""
    return synthesise_file(ROOT / "specs" / "observers" / "cs2-imu.yaml")


def test_the_shipped_observers_cover_every_section():
    """The golden files exercise what the round trips below compare: a loop design, a 4.3 observer
    with a structured P, measured accelerations (a non-empty Ka) and a gain without columns."""
    docs = {p.name: _golden(p) for p in OBSERVER_GOLDEN}
    assert len(docs) >= 6
    assert any("loop_design" in d for d in docs.values())
    assert any((d["consistent_observer"] or {}).get("structured_P") for d in docs.values())
    has_ka = [any(d["gains"]["Ka"][0]) if d["gains"]["Ka"] else False for d in docs.values()]
    assert any(has_ka) and not all(has_ka)
    assert any(d["gains"]["K62"] and not d["gains"]["K62"][0] for d in docs.values())   # [[], [], []]


def test_the_writer_writes_the_sections_of_a_synthesis(imu):
    """The document ``synth`` writes is :class:`ObserverDocument` of the result, and each section
    of it is that section's ``of(result).to_dict()``."""
    inner = imu.inner
    doc = ObserverDocument.of(inner.design, inner.rmax, inner.consistent, inner.structured)
    written = doc.to_dict()
    assert written == imu.document == observer_document(inner.design, inner.rmax, inner.consistent,
                                                        inner.structured)
    spec = inner.design.spec
    assert written["sensors"] == SensorsSection.of(spec.sensors).to_dict() == {"velocity": [],
                                                                               "acceleration": ["surge", "sway"]}
    assert written["rmax"]["rad_s"] == inner.rmax.rmax_rad_s
    assert written["rmax"]["upper_end"] == inner.rmax.upper_end.value
    assert written["tuning"]["position"][0]["order"] == 2 * inner.design.tuning.position[0].p
    assert written["consistent_observer"]["structured_P"]["status"] == inner.structured.status
    assert np.array_equal(written["state_space"]["A"], inner.design.system.A)


@pytest.mark.parametrize("key", ["vessel", "sensors", "sea_state", "tuning", "gains", "state_space", "rmax",
                                 "consistent_observer", "provenance"])
def test_each_section_of_a_synthesis_round_trips(imu, key):
    """Each section of cs2-imu's document, stored as YAML and read back by its ``from_node``,
    gives the mapping that was written."""
    written = _through_yaml(imu.document[key])
    n = imu.inner.design.system.A.shape[0]
    read = _read(key, written, n)
    assert read.to_dict() == written


def test_the_sections_read_back_hold_the_synthesis(imu):
    """The typed values read back are the synthesis' (not only the mapping)."""
    inner = imu.inner
    doc = ObserverDocument.from_node(_node(_through_yaml(imu.document)))
    sysm = inner.design.system
    assert np.array_equal(doc.state_space.A, sysm.A) and np.array_equal(doc.state_space.S_z, sysm.S_z)
    assert doc.state_space.inputs == tuple(sysm.inputs) and doc.state_space.states == tuple(sysm.states)
    assert np.array_equal(doc.rmax.P, inner.rmax.P) and doc.rmax.rad_s == inner.rmax.rmax_rad_s
    assert doc.rmax.upper_deg_s == inner.rmax.upper_deg_s
    assert np.array_equal(doc.gains.Ka, inner.design.tuning.gains.Ka) and doc.gains.Ka.size > 0
    assert doc.gains.matrices["K62"].shape == inner.design.tuning.gains.K62.shape
    assert doc.sea_state.omega0_rad_s == inner.design.spec.sea_state.omega0_rad_s
    assert doc.structured_P is not None and doc.structured_P.status == inner.structured.status
    assert np.array_equal(doc.structured_P.P, inner.structured.P)
    assert doc.provenance.spec_sha256 == inner.design.spec.sha256


@pytest.mark.parametrize("path", OBSERVER_GOLDEN, ids=lambda p: p.name)
def test_every_golden_observer_file_reads_back_as_written(path):
    """Each committed observer gain file: every section read back gives the file's mapping, the
    whole document read back and written again gives the file's bytes, and the gain file's typed
    attributes are the sections'."""
    data = _golden(path)
    n = len(data["state_space"]["A"])
    for key in ("vessel", "sensors", "sea_state", "tuning", "gains", "state_space", "rmax", "consistent_observer",
                "provenance"):
        if data[key] is not None:
            assert _read(key, data[key], n).to_dict() == data[key], key
    doc = ObserverDocument.from_node(_node(data))
    assert doc.to_dict() == data
    assert dump_gain_document(doc.to_dict()) == _golden_text(path)
    gf = load_observer_gain_file(path)
    assert gf.sections.to_dict() == data
    assert gf.name == data["name"] and gf.method == data["method"]
    assert gf.spec_sha256 == data["provenance"]["spec_sha256"]
    assert gf.rmax.deg_s == data["rmax"]["deg_s"] and gf.rmax.upper_deg_s == data["rmax"]["bracket_deg_s"][1]
    assert gf.has_acceleration_gain == any(len(row) for row in data["gains"]["Ka"])
    assert (gf.loop is None) == ("loop_design" not in data)
    if gf.loop is not None:
        assert gf.loop.outcome == data["loop_design"]["outcome"]
        assert len(gf.loop.explored) == len(data["loop_design"]["explored"])
        assert sum(gf.loop.statuses.values()) == len(data["loop_design"]["explored"])


def _refused(data: dict, path: str = "bad.gains.yaml") -> GainFileError:
    with pytest.raises(GainFileError) as err:
        observer_gain_file(Loaded(Path(path), data, "0" * 64, ""))
    return err.value


def _imu_golden() -> dict:
    return copy.deepcopy(_golden(ROOT / "tests" / "golden" / "cs2-imu.gains.yaml"))


@pytest.mark.parametrize(("where", "edit"), [
    ("rmax.certificate.P", lambda d: d["rmax"]["certificate"].pop("P")),
    ("rmax.rad_s", lambda d: d["rmax"].update(rad_s="fast")),
    ("rmax.rtol", lambda d: d["rmax"].update(rtol=0.5)),
    ("rmax.bracket_deg_s", lambda d: d["rmax"].update(bracket_deg_s=[1.0])),
    ("state_space.B", lambda d: d["state_space"]["B"].pop()),
    ("state_space.S_z", lambda d: d["state_space"].pop("S_z")),
    ("vessel.yaw_rate_limit_deg_s", lambda d: d["vessel"].pop("yaw_rate_limit_deg_s")),
    ("sensors.acceleration[1]", lambda d: d["sensors"]["acceleration"].__setitem__(1, "heave")),
    ("sea_state.omega0_rad_s", lambda d: d["sea_state"].update(omega0_rad_s=[8.4])),
    ("tuning.position[0].zeta", lambda d: d["tuning"]["position"][0].pop("zeta")),
    ("tuning.free_gains[2].k_b", lambda d: d["tuning"]["free_gains"][2].update(k_b=None)),
    ("gains.K11", lambda d: d["gains"]["K11"][0].append(1.0)),
    ("consistent_observer.structured_P.status", lambda d: d["consistent_observer"]["structured_P"].update(status=3)),
    ("consistent_observer.gains.K21", lambda d: d["consistent_observer"]["gains"].update(K21="diag")),
])
def test_a_missing_or_mistyped_key_is_refused_naming_it(where, edit):
    """A broken key of any section is refused (exit 2) naming the file and the key path."""
    data = _imu_golden()
    edit(data)
    err = _refused(data)
    assert err.key == where, str(err)
    assert err.exit_code == 2 and f"at '{where}'" in str(err) and "bad.gains.yaml" in str(err)


def test_a_broken_loop_design_is_refused_naming_the_key():
    """A loop-designed observer's ``loop_design`` explored point without a status is refused naming it."""
    data = copy.deepcopy(_golden(ROOT / "tests" / "golden" / "cs2-imu-loop.gains.yaml"))
    del data["loop_design"]["explored"][3]["status"]
    assert _refused(data).key == "loop_design.explored[3].status"


def test_a_file_with_only_the_required_sections_still_reads():
    """The sections other than name, vessel, state_space and rmax are optional (absent: None), as
    for the reader before the schema: a hand-trimmed file reads, with the defaults it always had."""
    data = _imu_golden()
    for key in ("kind", "description", "observer_law", "sensors", "bias_time_constant_inverse_1_s", "sea_state",
                "tuning", "method", "free_gain_synthesis", "gains", "consistent_observer", "provenance"):
        del data[key]
    for key in ("deg_s", "bracket_rad_s", "bracket_deg_s", "rtol", "upper_end"):
        del data["rmax"][key]
    gf = observer_gain_file(Loaded(Path("trimmed.gains.yaml"), data, "0" * 64, ""))
    assert gf.sections.tuning is None and gf.sections.gains is None and gf.omega0_rad_s is None
    assert gf.description == "" and gf.method is None and gf.spec_sha256 is None and not gf.has_acceleration_gain
    assert gf.rmax.deg_s is None and gf.rmax.upper_deg_s is None and gf.rmax.upper_end == ""
    assert gf.structured is None and gf.rtol == pytest.approx(1e-3)
