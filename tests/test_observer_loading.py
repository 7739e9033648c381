"""The observer-controller loop over the loading set (dpdesign/control/observer_loading.py,
dpdesign/certify/quadratic.py): the certified quantities against independent computations.

Sources of the numbers: the committed gain files tests/golden/cs2-pid.gains.yaml (controller and its
loading set, specs/vessels/cybership2.yaml) and tests/golden/cs2-position.gains.yaml (observer);
the reference norms are Hamiltonian bisections (dpdesign/certify/norms.py), the Lyapunov checks
plain numpy eigenvalues.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dpdesign.api import load_gains
from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.certify.pdl_brl import BoundOutcome
from dpdesign.certify.quadratic import QuadraticOutcome, decoupled_blocks, quadratic_hinf_bound, quadratic_stability
from dpdesign.control.observer_loading import LoopStability, loop_at, observer_loading_analysis
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.modelling.loading import LoadingKind, LoadingRanges, LoadingSet, LoadingVertex, interior_points

GOLDEN = Path(__file__).parent / "golden"


@pytest.fixture(scope="module")
def pid():
    return load_gains(GOLDEN / "cs2-pid.gains.yaml")


@pytest.fixture(scope="module")
def position():
    return load_gains(GOLDEN / "cs2-position.gains.yaml").state_space


@pytest.fixture(scope="module")
def mass_set(pid):
    """Surge and sway mass +-25 % (2 vertices) of the Cybership II model: a small set that keeps the test fast."""
    return LoadingSet.from_ranges(pid.M, pid.D, LoadingRanges(mass=0.25))


def hinf(ch) -> float:
    return hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value


def test_nominal_plant_is_the_default(pid, position):
    a = output_feedback_loop(pid, position)
    b = output_feedback_loop(pid, position, (pid.M, pid.D))
    assert np.array_equal(a.A, b.A) and np.array_equal(a.B, b.B)
    e = a.error_channel()
    assert e.C.shape == (6, a.n) and not np.any(e.D)      # no feed-through into eta^, nu^ (thesis 4.4 observers)
    # separation: at the nominal model the loop's poles are the controller's and the observer's
    ref = np.sort_complex(np.r_[np.linalg.eigvals(pid.closed_loop().A), np.linalg.eigvals(position.A)])
    assert np.allclose(np.sort_complex(np.linalg.eigvals(a.A)), ref, rtol=1e-6, atol=1e-9)


def test_mismatch_only_moves_the_plant(pid, position):
    v = LoadingVertex("heavy", 1.25 * pid.M, pid.D)
    a, b = output_feedback_loop(pid, position), loop_at(pid, position, v)
    assert not np.allclose(a.A, b.A)
    assert np.array_equal(a.E_x, b.E_x) and np.array_equal(a.K_tau, b.K_tau)


def test_one_vertex_quadratic_bound_is_the_norm():
    """With one vertex the bound is the strict bounded-real lemma: the H-inf norm to the SDP tolerance."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((6, 6))
    A -= (np.max(np.linalg.eigvals(A).real) + 0.5) * np.eye(6)
    B, C, D = rng.standard_normal((6, 2)), rng.standard_normal((3, 6)), np.zeros((3, 2))
    ref = hinf_hamiltonian(A, B, C, D).value
    res = quadratic_hinf_bound([A], [B], [C], [D], lambda b: ref)
    assert res.outcome is BoundOutcome.CERTIFIED
    assert ref <= res.level <= ref * (1 + 1e-3)


def test_blocks_of_a_block_diagonal_system():
    rng = np.random.default_rng(4)
    A = np.zeros((5, 5))
    A[:2, :2] = -np.eye(2) + 0.3 * rng.standard_normal((2, 2))
    A[2:, 2:] = -2 * np.eye(3) + 0.3 * rng.standard_normal((3, 3))
    B = np.zeros((5, 2))
    B[0, 0], B[3, 1] = 1.0, 2.0
    C = np.zeros((2, 5))
    C[0, 1], C[1, 4] = 1.0, 1.0
    blocks = decoupled_blocks([A], [B], [C], [np.zeros((2, 2))])
    assert [b.states for b in blocks] == [(0, 1), (2, 3, 4)]
    assert [b.inputs for b in blocks] == [(0,), (1,)] and [b.outputs for b in blocks] == [(0,), (1,)]
    res = quadratic_hinf_bound([A], [B], [C], [np.zeros((2, 2))], lambda b: 1.0)
    ref = hinf_hamiltonian(A, B, C, np.zeros((2, 2))).value      # the whole system, independently
    assert res.ok and ref <= res.level <= ref * (1 + 1e-3)


def test_loop_over_a_loading_set(pid, position, mass_set):
    res = observer_loading_analysis(pid, position, mass_set)
    assert res.affine and res.frozen_stable
    assert res.stability is LoopStability.CERTIFIED
    assert res.bound_outcome is BoundOutcome.CERTIFIED
    # the certified bound is above the norm at every loading, computed independently
    pts = list(mass_set.vertices) + [v for v, _ in interior_points(mass_set, 6, seed=7)]
    norms = [hinf(loop_at(pid, position, v).error_channel()) for v in pts]
    assert max(norms) <= res.error_bound
    assert res.error_grid_max <= res.error_bound and res.ratio >= 1
    assert res.nominal_error_hinf == pytest.approx(hinf(output_feedback_loop(pid, position).error_channel()))
    d = res.as_dict()
    assert d["stability"] == "certified" and d["bound_outcome"] == "certified"


def test_lyapunov_certificate_rechecked_inside_the_set(pid, position, mass_set):
    loops = [loop_at(pid, position, v) for v in mass_set.vertices]
    qs = quadratic_stability([lp.A for lp in loops])
    assert qs.outcome is QuadraticOutcome.CERTIFIED
    P = qs.P
    assert np.linalg.eigvalsh(P)[0] > 0
    pts = list(mass_set.vertices) + [v for v, _ in interior_points(mass_set, 10, seed=11)]
    for v in pts:
        A = loop_at(pid, position, v).A
        L = A.T @ P + P @ A
        assert np.linalg.eigvalsh(0.5 * (L + L.T))[-1] < 0, v.name


def test_far_off_loading_is_not_certified(pid, position):
    light = LoadingSet(LoadingKind.CONDITIONS, (LoadingVertex("nominal", pid.M, pid.D),
                                                 LoadingVertex("a tenth of the mass", 0.1 * pid.M, pid.D)))
    res = observer_loading_analysis(pid, position, light, grid=False)
    assert res.stability is LoopStability.NOT_HURWITZ
    assert not res.frozen_stable
    assert res.bound is None and np.isnan(res.error_bound)
    qs = quadratic_stability([loop_at(pid, position, v).A for v in light.vertices])
    assert qs.outcome is QuadraticOutcome.NOT_HURWITZ and not qs.ok


def test_one_vertex_loop_bound_is_the_nominal_norm(pid, position):
    """A one-vertex loading set (the nominal model): the certified bound is the nominal loop's
    ||w -> e||_inf (independent Hamiltonian bisection) to the bounded-real lemma's tolerance (measured
    5e-5 relative, 2026-12-24)."""
    one = LoadingSet(LoadingKind.CONDITIONS, (LoadingVertex("nominal", pid.M, pid.D),))
    res = observer_loading_analysis(pid, position, one, grid=False)
    ref = hinf(output_feedback_loop(pid, position).error_channel())
    assert res.stability is LoopStability.CERTIFIED and res.bound_outcome is BoundOutcome.CERTIFIED
    assert ref <= res.error_bound <= ref * (1 + 1e-3)


def test_the_report_section_rounds_the_bound_up_and_says_when_it_is_loose(tmp_path):
    """report/observers.py: the certified error bound is written rounded UP to 4 significant digits (a bound
    stays a bound, also in observer_loading.csv at 8), and a bound more than LOOSE_RATIO times the grid
    maximum is called uninformative; rendered through the report's writer."""
    from types import SimpleNamespace

    from dpdesign.report.document import write_report
    from dpdesign.report.observers import LOOSE_RATIO

    def row(obs, bound, grid):
        return SimpleNamespace(observer=obs, design="cs2-pid", stability="certified", nominal_error_hinf=2.0,
                               error_bound=bound, error_grid_max=grid, ratio=bound / grid, bound_outcome="certified",
                               worst=SimpleNamespace(name="mass+25%"))

    rows = [row("tight", 2.3420218, 2.026), row("loose", 5.01e-3, 5.01e-3 / (2 * LOOSE_RATIO))]
    out = tmp_path / "r"
    write_report(None, out, observer_loading=rows)
    text = (out / "report.md").read_text()
    assert "| tight | cs2-pid | certified | 2 | 2.026 | 2.343 |" in text
    assert "`loose` with `cs2-pid`" in text and "`tight`" not in text.split("For ")[-1]
    csv = (out / "observer_loading.csv").read_text().splitlines()
    assert csv[1].split(",")[6] == "2.3420218" and float(csv[2].split(",")[6]) >= 5.01e-3
