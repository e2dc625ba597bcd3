"""Design maths: gains, P from the Lyapunov equation (mind the transpose), Table 1."""

import numpy as np
import pytest

from adaptfuzz import design


def test_gains_place_the_poles():
    for poles in ([-5, -5], [-1, -2, -3], [-2 + 1j, -2 - 1j]):
        k = design.gains_from_poles(poles)
        eig = np.linalg.eigvals(design.companion_matrix(k))
        np.testing.assert_allclose(np.sort_complex(eig), np.sort_complex(np.asarray(poles, complex)), atol=1e-6)
    np.testing.assert_allclose(design.gains_from_poles([-5, -5]), [25, 10])


def test_p_solves_the_lyapunov_equation_not_its_transpose():
    a = design.companion_matrix([25, 10])
    q = np.diag([100.0, 1.0])
    p = design.lyapunov_p(a, q)
    np.testing.assert_allclose(a.T @ p + p @ a, -q, atol=1e-10)
    np.testing.assert_allclose(p, p.T)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    # the paper's example values (derived by hand): p12 = q1 / (2 k1), p22 = (q2 + 2 p12) / (2 k2)
    assert p[0, 1] == pytest.approx(100 / 50)
    assert p[1, 1] == pytest.approx((1 + 4) / 20)


def test_lqr_gains_make_a_hurwitz():
    k = design.lqr_gains([100.0, 1.0], r=0.1)
    assert np.all(np.linalg.eigvals(design.companion_matrix(k)).real < 0)
    # scalar chain of two integrators: k1 = sqrt(q1 / r)
    assert k[0] == pytest.approx(np.sqrt(100 / 0.1), rel=1e-9)


@pytest.mark.parametrize("kw,msg", [
    (dict(poles=[1.0, -5.0]), "poles: must all have negative real parts"),
    (dict(poles=[-1.0]), "poles: must have 2 values"),
    (dict(poles=[-1, -2], q=[1.0, -1.0]), "q: Q must be positive definite"),
    (dict(poles=[-1, -2], q=[[1, 0.5], [0.4, 1]]), "q: must be symmetric"),
    (dict(lqr_q=[1.0, 1.0], lqr_r=0.0), "r: must be > 0"),
    (dict(poles=[-1 + 1j, -2]), "poles: complex poles must come in conjugate pairs"),
])
def test_design_errors(kw, msg):
    with pytest.raises(design.DesignError, match=msg):
        design.error_dynamics(2, **kw)


def test_table1_maps_to_minus_u_labels():
    th = design.table_to_theta(scale=2.0).reshape(5, 5)  # [i_e1, i_e2]
    # centre cell Z -> 0; e1 = PL, e2 = PL (label PL) -> u = -2 * 2
    assert th[2, 2] == 0
    assert th[4, 4] == -4.0
    # e1 = NL, e2 = NL -> NL -> u = +4: push back up
    assert th[0, 0] == 4.0
    # e1 = NL, e2 = PL -> Z (top-left of the printed table)
    assert th[0, 4] == 0.0
    with pytest.raises(design.DesignError, match="row 1, column 2: unknown label 'XX'"):
        design.table_to_theta([["Z", "XX"]], scale=1.0)
