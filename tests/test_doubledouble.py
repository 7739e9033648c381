"""Double-double matrix arithmetic (dpdesign/core/doubledouble.py) against exact rational arithmetic
(Python's fractions): the error-free transformations are exact, and every product's exact value lies
within its stated entrywise bound, which is of the order u^2 of the terms (not u)."""

from fractions import Fraction

import numpy as np

from dpdesign.core.doubledouble import DD, U, two_prod, two_sum


def _exact_matmul(A, B):
    return [[sum(Fraction(A[i, k]) * Fraction(B[k, j]) for k in range(A.shape[1])) for j in range(B.shape[1])]
            for i in range(A.shape[0])]


def _distance(exact, d: DD):
    return np.array([[abs(float(exact[i][j] - Fraction(d.hi[i, j]) - Fraction(d.lo[i, j])))
                      for j in range(d.hi.shape[1])] for i in range(d.hi.shape[0])])


def test_error_free_transformations_are_exact():
    rng = np.random.default_rng(7)
    a = rng.standard_normal(200) * 10.0 ** rng.integers(-8, 8, 200)
    b = rng.standard_normal(200) * 10.0 ** rng.integers(-8, 8, 200)
    s, e = two_sum(a, b)
    p, f = two_prod(a, b)
    for i in range(200):
        assert Fraction(s[i]) + Fraction(e[i]) == Fraction(a[i]) + Fraction(b[i])
        assert Fraction(p[i]) + Fraction(f[i]) == Fraction(a[i]) * Fraction(b[i])


def test_product_chain_within_its_bound_and_the_bound_is_double_double():
    rng = np.random.default_rng(3)
    # ill-scaled operands with cancellation: A B - A B' where B' differs from B in the last bits
    A = rng.standard_normal((6, 9)) * 1e4
    B = rng.standard_normal((9, 5))
    B2 = B * (1 + 2 * U * rng.integers(-3, 4, B.shape))
    C = DD.of(A) @ DD.of(B)
    D = (DD.of(A) @ DD.of(B)) - (DD.of(A) @ DD.of(B2))
    exC = _exact_matmul(A, B)
    exD = [[exC[i][j] - e for j, e in enumerate(row)] for i, row in enumerate(_exact_matmul(A, B2))]
    terms = np.abs(A) @ np.abs(B)
    for exact, d in ((exC, C), (exD, D)):
        dist = _distance(exact, d)
        assert np.all(dist <= d.err)
        # the bound is of the order u^2 (1e-32) of the terms: a float64 product would be u (1e-16)
        assert np.max(d.err / terms) < 1e-28
    # the cancelled difference (exact values ~1e-11, terms ~3e4) is resolved to ~1e-26, where float64 would
    # return noise of the order of the values themselves (u |A||B| ~ 1e-11)
    D64, E64 = D.value()
    ex = np.array([[float(x) for x in row] for row in exD])
    assert np.all(np.abs(D64 - ex) <= E64) and np.max(E64) < 1e-20
    assert np.max(U * terms) > 1e-12


def test_scale_and_transpose():
    rng = np.random.default_rng(5)
    A = rng.standard_normal((4, 4))
    c = 1.0 / 3.0
    S = (DD.of(A) @ DD.of(A.T)).scale(c)
    ex = [[x * Fraction(c) for x in row] for row in _exact_matmul(A, A.T)]
    assert np.all(_distance(ex, S) <= S.err)
    assert np.array_equal(S.T.hi, S.hi.T)


def test_chained_products_with_operand_errors_stay_within_their_bound():
    """The bound carries the operands' own errors: (A B) C and c (W W^T) - the shapes of the bounded-real
    residual of dpdesign/certify/brl.py - against exact rational values."""
    rng = np.random.default_rng(11)
    A = rng.standard_normal((5, 6)) * 1e3
    B = rng.standard_normal((6, 4))
    C = rng.standard_normal((4, 5)) * 1e-2
    AB = DD.of(A) @ DD.of(B)
    ABC = AB @ DD.of(C)
    assert np.all(AB.err > 0)                      # the inner product's error enters the outer one
    ex = _exact_matmul(A, B)
    exABC = [[sum(ex[i][k] * Fraction(C[k, j]) for k in range(4)) for j in range(5)] for i in range(5)]
    assert np.all(_distance(exABC, ABC) <= ABC.err)
    W = AB
    c = 1.0 / 7.0
    R = W.scale(c) @ W.T
    exR = [[sum(ex[i][k] * Fraction(c) * ex[j][k] for k in range(4)) for j in range(5)] for i in range(5)]
    # two chained products: the bound is still ~1e-27 relative (float64 would give ~1e-16)
    assert np.all(_distance(exR, R) <= R.err) and np.max(R.err / np.abs(R.hi)) < 1e-26
