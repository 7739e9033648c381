"""``analysis.robust_lyapunov``: the robust r_max certificate over a loading set with one P_i per vertex
(P(lambda), the default) or with one common P (quadratic stability, the documented option).  With
``common`` no P(lambda) is sought and the bracket is certified by the common P, whose value the default
never falls below (it starts from it: dpdesign/certify/pdl.py)."""

import pytest
from shipped import GOLDEN, PID

from dpdesign.certify.robust import robust_rmax
from dpdesign.control.design import RobustLyapunov
from dpdesign.control.robust import CertifiedBy, loop_at, robust_bracket
from dpdesign.core.errors import SpecError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.reader import SpecReader
from dpdesign.files.specs import read_spec


def _spec_with(tmp_path, value: str):
    text = PID.read_text().replace("vessel: ../vessels/", f"vessel: {PID.parents[1] / 'vessels'}/")
    path = tmp_path / "cs2-pid.yaml"
    path.write_text(text + f"analysis:\n  robust_lyapunov: {value}\n")
    return path


def test_the_spec_key_reaches_the_design_and_a_bad_value_names_the_key(tmp_path):
    spec = read_spec(_spec_with(tmp_path, "common"), SpecReader())
    assert spec.analysis.robust_lyapunov is RobustLyapunov.COMMON
    default = read_spec(PID, SpecReader())
    assert default.analysis.robust_lyapunov is RobustLyapunov.PARAMETER_DEPENDENT
    with pytest.raises(SpecError, match=r"analysis\.robust_lyapunov"):
        read_spec(_spec_with(tmp_path, "affine"), SpecReader())


def test_common_p_seeks_no_parameter_dependent_certificate():
    """robust_bracket with parameter_dependent False: the frozen-loading bound as with the default, no
    P(lambda) and no interior check; the common-P value is what the gain file's P(lambda) started from, so
    the stored parameter-dependent value is at least it."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    verts = list(g.loading.vertices)
    loops = [loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G) for v in verts]
    nominal = g.closed_loop()
    rr = robust_rmax([c.A for c in loops], [v.name for v in verts], nominal.S_T, 1e-2, nominal.mirror)
    pdl, frozen, ic = robust_bracket(g.loading, loops, [], [], nominal.S_T, nominal.mirror, 1e-2, rr,
                                     lambda v: loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G),
                                     parameter_dependent=False)
    assert pdl is None and ic is None
    assert frozen.upper_deg_s >= rr.rmax_deg_s
    stated = g.robust.rmax_bracket
    assert stated.certified_by == CertifiedBy.PARAMETER_DEPENDENT.value
    assert g.pdl.rmax_deg_s >= rr.rmax_deg_s * (1 - 1e-2)
