"""Exact modal solution and the Laplace-domain modal system, against closed forms and each other."""
import mpmath
import numpy as np
import pytest
import scipy.integrate

from fsilib import beam
from fsilib.coupling import ModalSystem
from fsilib.excitations import Impulse, SineShock
from fsilib.fluids import InVacuo
from fsilib.modal import ModalSolution

N = 5


def test_in_vacuo_response_function_is_the_closed_form():
    # below Eq. (38): H_n(t) = -phi_n^0 sin(omega_n t) / omega_n
    W = 0.7
    t = np.linspace(0, 40, 401)
    H = ModalSolution(InVacuo(), N, W, 0.125).response_function(t)
    omega, phi0 = beam.frequencies(N, W), beam.phi0(N)
    expected = -phi0 * np.sin(np.outer(t, omega)) / omega
    assert np.max(np.abs(H - expected)) < 1e-14


def test_in_vacuo_sine_shock_matches_duhamel_quadrature():
    # x_n(t) = -phi_n^0/omega_n ∫_0^t sin(omega_n (t - tau)) xdd_i(tau) dtau, by adaptive quadrature
    W = 0.3
    sol = ModalSolution(InVacuo(), N, W, 0.125)
    exc = SineShock()
    omega, phi0 = beam.frequencies(N, W), beam.phi0(N)
    for t in (1.0, 2 * np.pi, 9.5, 31.0):
        x = sol.modal_response(exc, [t])[0]
        for n in range(N):
            f = lambda tau: np.sin(omega[n] * (t - tau)) * exc.acceleration(np.array([tau]))[0]
            quad, _ = scipy.integrate.quad(f, 0, min(t, 2 * np.pi), limit=400, epsabs=1e-15, epsrel=1e-12)
            assert abs(x[n] - (-phi0[n] / omega[n] * quad)) < 1e-12


def test_resonant_mode_is_exact():
    # omega_1 = 1 (the shock frequency): eta'' + eta = sin t from rest is (sin t - t cos t)/2
    W = 1 / beam.eigenvalue(1) ** 2
    sol = ModalSolution(InVacuo(), 1, W, 0.0)
    t = np.linspace(0, 2 * np.pi, 50)
    x = sol.modal_response(SineShock(), t)[:, 0]
    expected = -beam.phi0(1)[0] * 0.5 * (np.sin(t) - t * np.cos(t)) / 2
    assert np.max(np.abs(x - expected)) < 1e-13
    # and its time derivatives 1-4, differentiated by hand from (sin t - t cos t)/2, before the end
    # of the shock (at t = 2π the second piece starts: the jerk jumps there)
    t = t[:-1]
    eta = [(np.sin(t) - t * np.cos(t)) / 2, t * np.sin(t) / 2, (np.sin(t) + t * np.cos(t)) / 2,
           (2 * np.cos(t) - t * np.sin(t)) / 2, (-3 * np.sin(t) - t * np.cos(t)) / 2]
    for d in range(1, 5):
        xd = sol.modal_response(SineShock(), t, d)[:, 0]
        assert np.max(np.abs(xd + beam.phi0(1)[0] * 0.5 * eta[d])) < 1e-13, d


def test_derivatives_are_consistent():
    # velocity and acceleration against centred differences of the displacement
    sol = ModalSolution(InVacuo(), N, 0.5, 0.125)
    exc = SineShock()
    t = np.array([0.7, 3.0, 8.0, 15.0])
    h = 1e-4
    for d in (1, 2):
        num = (sol.modal_response(exc, t + h, d - 1) - sol.modal_response(exc, t - h, d - 1)) / (2 * h)
        assert np.max(np.abs(num - sol.modal_response(exc, t, d))) < 1e-6
    # derivatives 3 and 4 (the Newton refinement of the maxima uses them): relative to their size,
    # the centred difference is off by ~(h Ω_N)²/6 = 1.7e-5 here (Ω_5 = 100)
    for d in (3, 4):
        num = (sol.modal_response(exc, t + h, d - 1) - sol.modal_response(exc, t - h, d - 1)) / (2 * h)
        exact = sol.modal_response(exc, t, d)
        assert np.max(np.abs(num - exact)) < 1e-4 * np.max(np.abs(exact)), d


def test_high_precision_agrees_with_double():
    sol = ModalSolution(InVacuo(), 3, 0.4, 0.125)
    sol30 = ModalSolution(InVacuo(), 3, 0.4, 0.125, digits=30)
    t = [0.5, 4.0, 12.0]
    a = sol.modal_response(SineShock(), t)
    b = sol30.modal_response(SineShock(30), t)
    assert np.max(np.abs(a - b.astype(float))) < 1e-13


def test_laplace_system_in_vacuo_is_the_closed_form():
    W = 0.8
    s = np.array([0.3 + 2j, 1e-2 + 40j, 5.0, -0.5 + 3j])
    H = ModalSystem(InVacuo(), N, W, 0.125).response_functions(s)
    omega, phi0 = beam.frequencies(N, W), beam.phi0(N)
    expected = -phi0[None, :] / (s[:, None] ** 2 + omega[None, :] ** 2)
    assert np.max(np.abs(H - expected) / np.abs(expected)) < 1e-13


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="W"):
        ModalSolution(InVacuo(), 3, -1.0, 0.1)
    with pytest.raises(ValueError, match="N"):
        ModalSystem(InVacuo(), 0, 1.0, 0.1)
    with pytest.raises(ValueError, match="M"):
        ModalSystem(InVacuo(), 3, 1.0, float("nan"))
    with pytest.raises(ValueError, match="t"):
        ModalSolution(InVacuo(), 3, 1.0, 0.1).response_function([-1.0])


def test_compiled_double_solve_against_30_digits():
    """The assembled systems s²(I + M Ĉ) + diag(ω²) solved by the compiled elimination (coupling._solve_double)
    against mpmath's LU at 30 digits: forward error within N²·ε·cond(A) (Gaussian elimination with partial
    pivoting, growth ~1 here), over samples near and away from the in vacuo poles; a zero leading pivot is
    exchanged."""
    from fsilib.coupling import _solve_double

    rng = np.random.default_rng(5)
    n, Nm, M = 40, 5, 0.125
    omega2 = beam.frequencies(Nm, 0.3) ** 2
    s = np.concatenate([rng.uniform(0.01, 1, n - 5) + 1j * rng.uniform(-200, 200, n - 5),
                        1e-6 + 1j * np.sqrt(omega2)])                     # next to ±iω_n of the beam alone
    C = rng.normal(size=(n, Nm, Nm)) + 1j * rng.normal(size=(n, Nm, Nm))
    C = 0.05 * (C + np.swapaxes(C, 1, 2))
    C_i = rng.normal(size=(n, Nm)) + 1j * rng.normal(size=(n, Nm))
    phi0 = beam.phi0(Nm)
    got = _solve_double(s, C, C_i, M, omega2, phi0)
    A = (s * s)[:, None, None] * (np.eye(Nm) + M * C) + np.diag(omega2)[None]
    rhs = M * C_i - phi0[None, :]
    cond = np.linalg.cond(A, p=np.inf)
    with mpmath.workdps(30):
        for k in range(n):
            ref = mpmath.lu_solve(mpmath.matrix(A[k].tolist()), mpmath.matrix(rhs[k].tolist()))
            ref = np.array([complex(v) for v in ref])
            err = np.abs(got[k] - ref).max() / np.abs(ref).max()
            assert err <= Nm**2 * 2.2e-16 * cond[k], (k, err, cond[k])
    # an exact zero in the first pivot position (s = i: s² = −1, and 1 + M C₀₀ = ω₁² exactly): only a row
    # exchange avoids the division by zero
    s1 = np.array([1j])
    C1 = 0.2 * np.eye(Nm)[None] + 0j
    C1[0, 0, 0] = (omega2[0] - 1) / M
    C1[0, 0, 1] = C1[0, 1, 0] = 1.0
    A1 = -(np.eye(Nm) + M * C1[0]) + np.diag(omega2)
    assert A1[0, 0] == 0
    rhs1 = M * np.ones(Nm) - phi0
    x = _solve_double(s1, C1, np.ones((1, Nm)) + 0j, M, omega2, phi0)[0]
    with mpmath.workdps(30):
        ref = np.array([complex(v) for v in mpmath.lu_solve(mpmath.matrix(A1.tolist()), mpmath.matrix(rhs1.tolist()))])
    assert np.abs(x - ref).max() <= 1e-14 * np.abs(ref).max()
