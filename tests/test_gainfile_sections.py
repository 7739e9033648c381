"""The gain file's sections (``lmi``, ``robust``, ``vessel`` ... ``closed_loop``, ``norms``, ``provenance``)
have one schema for the writer and the reader
(:class:`~dpdesign.files.gainfile.LmiSection`, :class:`~dpdesign.files.robust_section.RobustSection`):
a section written from a real result and read back gives the mapping that was written."""

import functools
from pathlib import Path

import pytest
import yaml

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.regions import half_plane
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.core.errors import GainFileError
from dpdesign.core.validate import Node
from dpdesign.files.controller_sections import (
    BacksteppingSection,
    ClosedLoopSection,
    FilterSection,
    GainsSection,
    ProvenanceSection,
    RmaxSection,
    VesselSection,
    norms_from_node,
    norms_to_dict,
)
from dpdesign.files.gainfile import LmiSection, load_gain_file
from dpdesign.files.robust_section import RobustSection
from dpdesign.files.serialise import dump_gain_document

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = sorted((ROOT / "tests" / "golden").glob("*.gains.yaml"))


@functools.cache
def _golden_text(path: Path) -> str:
    return path.read_text()


def _golden(path: Path) -> dict:
    """A committed gain file parsed (its text read once per module: the files are 0.1-0.2 MB of YAML)."""
    return yaml.load(_golden_text(path), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def _node(value) -> Node:
    return Node(value, "test.yaml", error=GainFileError)


def _through_yaml(section: dict) -> dict:
    """``section`` as a gain file stores it: dumped as the writer dumps it and parsed again."""
    return yaml.safe_load(dump_gain_document({"section": section}))["section"]


def test_lmi_section_of_a_synthesis_round_trips():
    """An LMI result of a general plant (H-inf with a decay rate): the ``lmi`` mapping written,
    read back by :meth:`LmiSection.from_node`, gives the same mapping and the same bounds."""
    r = LmiSynthesiser(random_plant(6), DesignGoals("hinf", region=(half_plane(0.05),))).solve()
    section = LmiSection.of_result(r)
    written = _through_yaml(section.to_dict())
    read = LmiSection.from_node(_node(written))
    assert read.to_dict() == written
    assert read.objective == "hinf" and read.objective_bound == pytest.approx(r.hinf_bound, rel=1e-15)
    assert read.requested.region[0].label == r.goals.region[0].label and read.performance is None


def test_robust_section_of_a_synthesis_round_trips(quick_synthesis):
    """The ``robust`` section ``dpdesign synth`` wrote for cs2-pid (loading set, common-P and
    parameter-dependent r_max, bracket, worst-case norms, grid check) read back gives the mapping
    written; the gain file's loading set and stored P(lambda) are the section's."""
    path = quick_synthesis.gains / "cs2-pid.gains.yaml"
    written = yaml.safe_load(path.read_text())["robust"]
    read = RobustSection.from_node(_node(written), 9)
    assert read.to_dict() == written
    assert read.rmax_parameter_dependent is not None and read.rmax_bracket is not None
    gf = load_gain_file(path)
    assert gf.robust is not None and gf.robust.to_dict() == written
    assert [v.name for v in gf.loading.vertices] == [v["name"] for v in written["vertices"]]
    assert gf.pdl.rmax_rad_s == written["rmax_parameter_dependent"]["rad_s"]


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.name)
def test_every_golden_section_reads_back_as_written(path):
    """Each committed gain file's ``lmi`` and ``robust`` mapping (DP designs with and without the
    robust LMI synthesis) is what its schema writes of what it read."""
    doc = _golden(path)
    if "lmi" in doc:
        assert LmiSection.from_node(_node(doc["lmi"])).to_dict() == doc["lmi"]
    if "robust" in doc:
        assert RobustSection.from_node(_node(doc["robust"])).to_dict() == doc["robust"]


def test_a_robust_section_naming_its_vertices_out_of_order_is_refused(quick_synthesis):
    written = yaml.safe_load((quick_synthesis.gains / "cs2-pid.gains.yaml").read_text())["robust"]
    Ps = written["rmax_parameter_dependent"]["certificate"]["P"]
    Ps[0], Ps[1] = Ps[1], Ps[0]
    with pytest.raises(GainFileError, match=r"rmax_parameter_dependent\.certificate\.P\[0\]\.vertex"):
        RobustSection.from_node(_node(written), 9)


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.name)
def test_every_golden_controller_core_section_reads_back_as_written(path):
    """``vessel``, ``gains``, ``acceleration_filter`` and ``rmax`` of each committed controller gain
    file are what their schemas (files/controller_sections.py) write of what they read."""
    doc = _golden(path)
    if doc.get("schema") != "dpdesign.gains/1" or doc.get("kind") == "lti-plant":
        pytest.skip("not a DP controller gain file")
    filt = FilterSection.from_node(_node(doc["acceleration_filter"]))
    # n_a = 0 writes empty matrices, which the reader does not read (no filter): the no-filter mapping
    assert filt.to_dict() == doc["acceleration_filter"] or filt.filter.n_a == 0
    assert GainsSection.from_node(_node(doc["gains"]), filt.filter.n_a).to_dict() == doc["gains"]
    assert VesselSection.from_node(_node(doc["vessel"])).to_dict() == doc["vessel"]
    assert RmaxSection.from_node(_node(doc["rmax"])).to_dict() == doc["rmax"]
    if "backstepping" in doc:
        assert BacksteppingSection.from_node(_node(doc["backstepping"])).to_dict() == doc["backstepping"]


def test_the_rmax_section_of_a_result_round_trips_and_a_partial_one_is_read(quick_synthesis):
    """The ``rmax`` section written from a Corollary 5.1 result reads back as written and gives the
    gain file's stated r_max; a hand-written file that states only r_max and its tolerance is read
    (the section is never trusted, ``rmax check`` recomputes it), every other field None."""
    path = quick_synthesis.gains / "cs2-pid.gains.yaml"
    written = yaml.safe_load(path.read_text())["rmax"]
    read = RmaxSection.from_node(_node(written))
    assert read.to_dict() == written
    gf = load_gain_file(path)
    assert gf.rmax.to_dict() == written and gf.stored_rmax_deg_s == written["deg_s"] and gf.rtol == written["rtol"]
    partial = RmaxSection.from_node(_node({"deg_s": 500.0, "rtol": 1e-3}))
    assert partial.stated_deg_s == 500.0 and partial.P is None and partial.bracket_deg_s is None
    assert RmaxSection.from_node(_node({"deg_s": float("inf")})).stated_deg_s is None
    with pytest.raises(GainFileError, match=r"rtol"):
        RmaxSection.from_node(_node({"rtol": 0.5}))


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.name)
def test_every_golden_closed_loop_norms_and_provenance_read_back_as_written(path):
    """``closed_loop``, ``norms`` and ``provenance`` of each committed controller gain file are what
    their schemas (:class:`ClosedLoopSection`, :class:`NormEntry`, :class:`ProvenanceSection`) write
    of what they read, and the gain file's typed ``norms`` and ``provenance`` are the file's."""
    doc = _golden(path)
    if doc.get("schema") != "dpdesign.gains/1" or doc.get("kind") == "lti-plant":
        pytest.skip("not a DP controller gain file")
    cl = ClosedLoopSection.from_node(_node(doc["closed_loop"]))
    assert cl.to_dict() == doc["closed_loop"] and len(cl.poles) == cl.n_states == len(cl.states)
    assert all(p.real < 0 for p in cl.poles)
    norms = norms_from_node(_node(doc["norms"]))
    assert norms_to_dict(norms) == doc["norms"] and norms
    prov = ProvenanceSection.from_node(_node(doc["provenance"]))
    assert prov.to_dict() == doc["provenance"] and prov.software and "numpy" in prov.software
    gf = load_gain_file(path)
    assert gf.provenance == prov and gf.spec_sha256 == doc["provenance"]["spec_sha256"]
    assert norms_to_dict(gf.norms) == doc["norms"]


def test_closed_loop_norms_and_provenance_of_a_synthesis_round_trip(quick_synthesis):
    """The sections ``synth`` wrote for cs2-pid, read back from the file, give the mappings written
    and the numbers of the analysis (every channel's H-inf norm stated and positive)."""
    path = quick_synthesis.gains / "cs2-pid.gains.yaml"
    doc = yaml.safe_load(path.read_text())
    for key, read in (("closed_loop", lambda v: ClosedLoopSection.from_node(_node(v)).to_dict()),
                      ("norms", lambda v: norms_to_dict(norms_from_node(_node(v)))),
                      ("provenance", lambda v: ProvenanceSection.from_node(_node(v)).to_dict())):
        assert read(_through_yaml(doc[key])) == doc[key], key
    gf = load_gain_file(path)
    assert set(gf.norms) == set(doc["norms"]) and all(e.hinf > 0 for e in gf.norms.values())
    assert gf.provenance is not None and gf.provenance.spec == "specs/controllers/cs2-pid.yaml"


@pytest.mark.parametrize(("section", "value", "where"), [
    ("closed_loop", {"n_states": 2, "states": ["x", "y"], "poles": [[-1.0, 0.0]]}, "closed_loop.poles"),
    ("closed_loop", {"n_states": 1, "states": ["x"], "poles": [[-1.0]]}, "closed_loop.poles[0]"),
    ("closed_loop", {"states": ["x"], "poles": [[-1.0, 0.0]]}, "closed_loop.n_states"),
    ("norms", {"w1->x": {"output": "x", "hinf": 1.0}}, "norms.w1->x.input"),
    ("norms", {"w1->x": {"input": "w1", "output": "x", "h2": "small"}}, "norms.w1->x.h2"),
    ("provenance", {"spec": "a.yaml", "spec_sha256": ["not", "text"]}, "provenance.spec_sha256"),
])
def test_a_broken_closed_loop_norms_or_provenance_key_is_refused_naming_it(section, value, where):
    read = {"closed_loop": ClosedLoopSection.from_node, "norms": norms_from_node,
            "provenance": ProvenanceSection.from_node}[section]
    with pytest.raises(GainFileError) as err:
        read(Node(value, "test.yaml", section, error=GainFileError))
    assert err.value.key == where, str(err.value)
