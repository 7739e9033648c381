"""The certified H-inf bound over the loading hull (dpdesign/certify/pdl_brl.py) is stored with its
certificate (one P_i per vertex and the exact power-of-two channel scaling) in the gain file's
``robust.worst_case_norms.<channel>.hinf_upper_certificate``, and ``rmax check`` re-verifies it in
float64 without solving (dpdesign.pipeline.inputs.stored_hull_checks)."""

import json

import pytest
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.control.robust import check_hull_of
from dpdesign.files.gainfile import load_gain_file
from dpdesign.pipeline.inputs import stored_hull_checks

runner = CliRunner()


@pytest.fixture(scope="module")
def pid(quick_synthesis):
    return load_gain_file(quick_synthesis.gains / "cs2-pid.gains.yaml")


def test_every_stored_hull_bound_re_verifies_and_is_above_the_grid_maximum(pid):
    checks = stored_hull_checks(pid)
    assert set(checks) == set(pid.robust.worst_case_norms) and len(checks) == 6
    for label, (level, chk) in checks.items():
        w = pid.robust.worst_case_norms[label]
        assert chk.ok, label
        # the bound holds for every plant of the hull, so for the vertices and grid points whose Hamiltonian
        # H-inf norms the file's grid maximum is (an independent computation)
        assert level >= w.hinf, label
        assert [name for name, _ in w.hull.certificate.P] == [v.name for v in pid.loading.vertices]


def test_the_re_check_fails_below_the_worst_vertex_norm(pid):
    """At a level below the grid maximum no P_i can satisfy the bounded-real inequalities at the vertex
    attaining it (the lemma's converse), so the float64 re-check of the stored P_i must fail there: the check
    is not vacuous."""
    label = "w_surge->x"
    w = pid.robust.worst_case_norms[label]
    cert = w.hull.certificate
    Ps = [P for _, P in cert.P]
    assert check_hull_of(pid, pid.loading, ("w_surge", "x"), w.hull.hinf_upper, Ps, cert.io_scale).ok
    assert not check_hull_of(pid, pid.loading, ("w_surge", "x"), 0.99 * w.hinf, Ps, cert.io_scale).ok
    # the certificate of another channel does not prove this one
    other = pid.robust.worst_case_norms["w_sway->y"].hull.certificate
    assert not check_hull_of(pid, pid.loading, ("w_surge", "x"), w.hull.hinf_upper, [P for _, P in other.P],
                             other.io_scale).ok


def test_rmax_check_reports_the_re_verified_hull_bounds(quick_synthesis):
    res = runner.invoke(app, ["rmax", "check", str(quick_synthesis.gains / "cs2-pid.gains.yaml"), "--json"])
    assert res.exit_code == 0, res.output
    hull = json.loads(res.stdout)[0]["robust"]["hull_hinf"]
    assert len(hull) == 6 and all(h["certificate_ok"] for h in hull.values())
