"""Property-based tests (hypothesis): laws the model must obey for *every* admissible input.

Each property is a consequence of the physics or the mathematics, not of fsilib's output:

* finiteness of the design quantities and their error estimates;
* the added-mass matrix A of Eq. (46) is symmetric positive definite (it is the Gram matrix of the
  kinetic energy of the potential flow, ½ ẋᵀAẋ = ½∫|∇φ|² > 0);
* reciprocity: Ĉ_m^n = Ĉ_n^m (Eq. 36 kernels; Maxwell–Betti for the fluid) and C_m^n(t) = C_n^m(t);
* linearity and time-shift invariance of the response to the imposed acceleration (Eqs. 37–42 are
  linear with constant coefficients);
* conservation of the energy ½ẋᵀ(I + MA)ẋ + ½xᵀdiag(ω²)x after the shock (t > 2π) in vacuo and
  in potential flow (no dissipation, no forcing);
* passivity: the fluid impedance Z(s) = sĈ(s) (modal force −M Z v̂ for modal velocities v̂) is
  positive real: its Hermitian part is positive semi-definite on the imaginary axis for the viscous
  history term (the Basset term dissipates) and for Re s > 0 for the acoustic kernels (radiation);
* truncation errors shrink as Q (vertical fluid modes) and N (beam modes) grow.

Examples per property are set with ``settings(max_examples=...)`` (the budget of the whole file is
~40 s on two cores).
"""
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st

from fsilib import beam, fluids, kernels, responses
from fsilib.excitations import Excitation, Piece, SineShock
from fsilib.modal import ModalSolution, instantaneous_kernels

FAST = settings(deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow],
                phases=[Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink])

alphas = st.floats(1.05, 5.0)
gammas = st.floats(0.05, 2.0)
Ws = st.floats(0.3, 5.0)
Ms = st.floats(0.0, 2.0)
small_N = st.integers(1, 4)


def _quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kwargs)


# ---------------------------------------------------------------------------------------------- finiteness
@settings(FAST, max_examples=25)
@given(fluid=st.sampled_from(["vacuo", "potential"]), alpha=alphas, gamma=gammas, W=Ws, M=Ms, N=small_N)
def test_design_quantities_finite(fluid, alpha, gamma, W, M, N):
    model = fluids.InVacuo() if fluid == "vacuo" else fluids.Potential(alpha, gamma)
    res = responses.solve_shock(model, W, M, N=N)
    values = [res.max_tip_displacement, res.max_tip_acceleration_ratio, res.time_of_max_displacement,
              res.time_of_max_acceleration, *res.error_estimate.values()]
    assert all(math.isfinite(float(v)) for v in values)
    assert 0 <= float(res.time_of_max_displacement) <= float(res.t_max)
    # absolute acceleration ratio: at least the imposed acceleration's contribution can't vanish
    assert float(res.max_tip_acceleration_ratio) > 0


@settings(FAST, max_examples=3)
@given(beta=st.floats(200.0, 1e5), W=st.floats(0.5, 2.0))
def test_viscous_design_quantities_finite(beta, W):
    res = responses.solve_shock(fluids.Viscous(2.0, 0.2, beta), W, 0.125, N=2)
    assert all(math.isfinite(float(v)) for v in (res.max_tip_displacement, res.max_tip_acceleration_ratio,
                                                 *res.error_estimate.values()))


# ---------------------------------------------------------------------------------------------- added mass
@settings(FAST, max_examples=30)
@given(alpha=alphas, gamma=gammas, N=st.integers(1, 8), Q=st.one_of(st.none(), st.integers(1, 60)))
@example(alpha=1.5, gamma=1.0, N=2, Q=1)
def test_added_mass_symmetric_positive_definite(alpha, gamma, N, Q):
    A = fluids.Potential(alpha, gamma).added_mass(N, Q=Q)
    assert A.shape == (N, N) and np.all(np.isfinite(A))
    assert np.allclose(A, A.T, rtol=0, atol=1e-14 * np.abs(A).max())
    eig = np.linalg.eigvalsh(A)
    # a truncated sum of Q rank-one terms c_q phi^q phi^qT (c_q > 0) is only semi-definite when Q < N
    # (found by hypothesis: Q = 1, N = 2 is singular); with Q >= N or the full series it is definite
    assert eig.min() >= -1e-14 * eig.max(), eig
    if Q is None or Q >= N:
        assert eig.min() > 0, eig


# ---------------------------------------------------------------------------------------------- reciprocity
s_right = st.builds(complex, st.floats(0.01, 5.0), st.floats(-20.0, 20.0))


@settings(FAST, max_examples=20)
@given(fluid=st.sampled_from(["viscous", "acoustic"]), alpha=alphas, gamma=st.floats(0.1, 1.0),
       param=st.floats(0.2, 3.0), s=st.lists(s_right, min_size=1, max_size=4), N=st.integers(2, 5))
def test_laplace_kernels_symmetric_in_m_n(fluid, alpha, gamma, param, s, N):
    model = (_quiet(fluids.Viscous, alpha, gamma, 1000 * param) if fluid == "viscous"
             else fluids.Acoustic(alpha, gamma, param))
    C = model.kernels(np.array(s), N).C
    assert np.all(np.isfinite(C))
    assert np.allclose(C, np.swapaxes(C, 1, 2), rtol=0, atol=1e-13 * np.abs(C).max())


@settings(FAST, max_examples=20)
@given(fluid=st.sampled_from(["potential", "viscous"]), m=st.integers(1, 5), n=st.integers(1, 5),
       t=st.lists(st.floats(0.01, 50.0), min_size=1, max_size=5))
def test_time_kernels_symmetric_in_m_n(fluid, m, n, t):
    model = fluids.Potential(2.0, 0.2) if fluid == "potential" else fluids.Viscous(2.0, 0.2, 1000.0)
    a = kernels.fluid_kernel(model, "C", t, m=m, n=n, N=5)
    b = kernels.fluid_kernel(model, "C", t, m=n, n=m, N=5)
    assert a.delta == pytest.approx(b.delta, rel=1e-13, abs=1e-15)
    assert np.allclose(a.regular, b.regular, rtol=1e-13, atol=0)


# ---------------------------------------------------------------------------------------------- linearity, time shift
@st.composite
def modal_systems(draw):
    fluid = draw(st.sampled_from(["vacuo", "potential"]))
    model = fluids.InVacuo() if fluid == "vacuo" else fluids.Potential(draw(alphas), draw(gammas))
    return ModalSolution(model, draw(small_N), draw(Ws), draw(Ms))


times = st.lists(st.floats(0.0, 40.0), min_size=1, max_size=8)


@settings(FAST, max_examples=25)
@given(sol=modal_systems(), kind=st.sampled_from(["sine", "delta", "step", "ramp"]), a1=st.floats(-3, 3), a2=st.floats(-3, 3),
       tau1=st.floats(0, 10), tau2=st.floats(0, 10), t=times, derivative=st.integers(0, 2))
def test_linearity_in_the_excitation(sol, kind, a1, a2, tau1, tau2, t, derivative):
    unit1 = sol.modal_response(Excitation((Piece(tau1, kind, 1.0),)), t, derivative)
    unit2 = sol.modal_response(Excitation((Piece(tau2, kind, 1.0),)), t, derivative)
    both = sol.modal_response(Excitation((Piece(tau1, kind, a1), Piece(tau2, kind, a2))), t, derivative)
    expected = a1 * unit1 + a2 * unit2
    scale = max(np.abs(unit1).max(), np.abs(unit2).max(), 1e-300) * (abs(a1) + abs(a2) + 1e-300)
    assert np.allclose(both, expected, rtol=0, atol=1e-12 * scale)


@settings(FAST, max_examples=25)
@given(sol=modal_systems(), kind=st.sampled_from(["sine", "delta", "step", "ramp"]), tau=st.floats(0.0, 10.0), t=times,
       derivative=st.integers(0, 2))
def test_time_shift_invariance(sol, kind, tau, t, derivative):
    t = np.asarray(t)
    delayed = sol.modal_response(Excitation((Piece(tau, kind, 1.0),)), t + tau, derivative)
    undelayed = sol.modal_response(Excitation((Piece(0.0, kind, 1.0),)), t, derivative)
    scale = max(np.abs(undelayed).max(), 1e-300)
    # t + tau - tau differs from t by rounding: the response moves by at most |d/dt| * eps * (t + tau)
    slope = np.abs(sol.modal_response(Excitation((Piece(0.0, kind, 1.0),)), t, derivative + 1)).max()
    assert np.allclose(delayed, undelayed, rtol=0, atol=1e-12 * scale + 4e-16 * (t.max() + tau) * slope)
    before = sol.modal_response(Excitation((Piece(tau + 1.0, kind, 1.0),)), np.minimum(t, tau + 0.999), derivative)
    assert np.all(before == 0)                             # causality: nothing before the excitation starts


# ---------------------------------------------------------------------------------------------- energy
@settings(FAST, max_examples=20)
@given(fluid=st.sampled_from(["vacuo", "potential"]), alpha=alphas, gamma=gammas, W=Ws, M=Ms, N=small_N,
       t=st.lists(st.floats(2 * math.pi, 60.0), min_size=2, max_size=8))
@example(fluid="potential", alpha=2.0, gamma=1.0, W=1.0, M=1.0, N=1, t=[7.0, 8.0])
# omega_1 = 11.0013 is nearly an odd integer: the two sine pieces nearly cancel (found by hypothesis in
# a CI run: relative ptp 1.2e-11; the 30-digit solution is constant to 2.8e-27, the double one is off
# it by 1.4e-11 — rounding amplified by the cancellation, whence the bound below)
@example(fluid="vacuo", alpha=2.0, gamma=1.0, W=3.12890625, M=0.0, N=1, t=[7.0, 48.0])
def test_energy_constant_after_the_shock(fluid, alpha, gamma, W, M, N, t):
    model = fluids.InVacuo() if fluid == "vacuo" else fluids.Potential(alpha, gamma)
    kern = instantaneous_kernels(model, N)
    sol = ModalSolution(model, N, W, M, kernels=kern)
    exc = SineShock()
    mass = np.eye(N) + M * np.real(kern.C[0])
    stiff = beam.frequencies(N, W) ** 2

    def energy(excitation):
        x, v = sol.modal_response(excitation, t, 0), sol.modal_response(excitation, t, 1)
        return 0.5 * np.einsum("ti,ij,tj->t", v, mass, v) + 0.5 * np.einsum("ti,i,ti->t", x, stiff, x)

    E = energy(exc)
    if fluid == "potential" and M == 1.0:  # b = (M - 1) phi^0 = 0: the shock does not move the beam
        assert np.all(E == 0)
        return
    assert np.all(E > 0)
    # after the shock the two pieces' responses cancel in part (fully for omega_n at an odd integer):
    # rounding is relative to the pieces, so the bound carries the cancellation factor
    # sqrt(E_piece / E) >= 1 (1 for a well-conditioned case: the bound is then 1e-11 relative)
    E_piece = max(energy(Excitation((p,))).max() for p in exc.pieces)
    cancellation = max(1.0, math.sqrt(E_piece / E.max()))
    assert np.ptp(E) <= 1e-11 * E.max() * cancellation


# ---------------------------------------------------------------------------------------------- passivity
@settings(FAST, max_examples=30)
@given(alpha=alphas, gamma=gammas, beta=st.floats(100.0, 1e6), omega=st.floats(1e-3, 1e3), N=st.integers(1, 6),
       sign=st.sampled_from([1, -1]))
def test_viscous_history_term_passive(alpha, gamma, beta, omega, N, sign):
    model = _quiet(fluids.Viscous, alpha, gamma, beta)
    s = 1j * sign * omega
    C = model.kernels(np.array([s]), N).C[0]
    Z = s * C
    H = (Z + Z.conj().T) / 2
    eig = np.linalg.eigvalsh(H)
    assert eig.min() >= -1e-12 * np.abs(Z).max()
    # and it is the history term alone that dissipates: Re part = Re(2 sqrt(s/beta)) (I + A) (Eq. 55-56)
    A = model.added_mass(N)
    expected = np.real(2 * np.sqrt(s / beta)) * (np.eye(N) + A)
    assert np.allclose(H, expected, rtol=1e-10, atol=1e-14)


@settings(FAST, max_examples=20)
@given(alpha=alphas, gamma=st.floats(0.1, 1.0), Omega=st.floats(0.1, 3.0), sigma=st.floats(0.01, 2.0),
       omega=st.floats(-15.0, 15.0), N=st.integers(1, 4))
def test_acoustic_impedance_positive_real(alpha, gamma, Omega, sigma, omega, N):
    s = complex(sigma, omega)
    C = fluids.Acoustic(alpha, gamma, Omega).kernels(np.array([s]), N).C[0]
    Z = s * C
    eig = np.linalg.eigvalsh((Z + Z.conj().T) / 2)
    assert eig.min() >= -1e-12 * np.abs(Z).max()


# ---------------------------------------------------------------------------------------------- truncation
@settings(FAST, max_examples=15)
@given(alpha=st.floats(1.2, 4.0), gamma=st.floats(0.1, 1.0), N=st.integers(1, 4))
def test_q_truncation_error_shrinks(alpha, gamma, N):
    P = fluids.Potential(alpha, gamma)
    A = P.added_mass(N)                               # direct sum + closed-form tail (to double precision)
    Qs = (10, 20, 40, 80)
    errors = [np.abs(P.added_mass(N, Q=Q) - A).max() for Q in Qs]
    assert all(e2 < e1 for e1, e2 in zip(errors, errors[1:])), errors
    # once the exponentially small reflections e^{-2 q pi gamma (alpha-1)} are gone, the tail
    # falls like Q^-4 (phi_m^q ~ q^-2, c_q ~ q^-1): halving it from Q = 40 to 80 divides it by ~16
    if 2 * 40 * math.pi * gamma * (alpha - 1) > 40 and errors[-1] > 1e-13:
        assert 8 < errors[-2] / errors[-1] < 32, errors


@settings(FAST, max_examples=8)
@given(fluid=st.sampled_from(["vacuo", "potential"]), W=st.floats(0.3, 3.0), M=st.floats(0.0, 2.0))
@example(fluid="potential", W=1.0, M=1.0)   # found by hypothesis: the forcing (M - 1) phi^0 vanishes
def test_n_truncation_error_shrinks(fluid, W, M):
    model = fluids.InVacuo() if fluid == "vacuo" else fluids.Potential(2.0, 0.2)
    exc = SineShock()
    t = np.linspace(0.0, 3 * math.pi, 301)
    # reference: the static-correction series with 30 modes (see test_convergence.py)
    Nr = 30
    ref_sol = ModalSolution(model, Nr, W, M)
    factor = -1.0 if fluid == "vacuo" else M - 1.0
    b = factor * beam.phi0(Nr)
    tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, Nr + 1)])
    acc = exc.acceleration(t)
    ref = factor * acc / (8 * W**2) + (ref_sol.modal_response(exc, t, 0) - np.outer(acc, b / beam.frequencies(Nr, W) ** 2)) @ tip
    errors = []
    for N in (2, 4, 8, 16):
        sol = ModalSolution(model, N, W, M)
        errors.append(np.abs(sol.tip(sol.modal_response(exc, t, 0)) - ref).max())
    if fluid == "potential" and M == 1.0:  # buoyancy cancels inertia: b = (M - 1) phi^0 = 0, no motion at all
        assert max(errors) == 0 and np.all(ref == 0)
        return
    assert all(e2 < e1 for e1, e2 in zip(errors, errors[1:])), errors


# ---------------------------------------------------------------------------------------------- API fuzz
def _mixed(lo, hi):
    """Finite values across [lo, hi] (log-uniform-ish) and the values that break naive code."""
    return st.one_of(st.floats(lo, hi), st.sampled_from([0.0, -1.0, -0.0, float("nan"), float("inf"), -float("inf"),
                                                         1e300, 5e-324, 1.0, 2.0]),
                     st.floats(math.log(lo), math.log(hi)).map(math.exp))


@settings(FAST, max_examples=40)
@given(fluid=st.sampled_from(["vacuo", "potential"]), alpha=_mixed(1.0001, 1e7), gamma=_mixed(1e-6, 1e6),
       W=_mixed(1e-3, 10.0), M=_mixed(1e-3, 1e3), N=st.integers(-2, 4))
@example(fluid="vacuo", alpha=2.0, gamma=1.0, W=5e-324, M=1.0, N=1)           # found: the default window overflowed
@example(fluid="potential", alpha=6911.0, gamma=7065.0, W=1.0, M=1.0, N=1)   # found: NaN added mass (alpha gamma ~ 5e7)
def test_api_fuzz_finite_result_or_value_error(fluid, alpha, gamma, W, M, N):
    """No silent wrong answer: every call ends in finite design quantities or a ValueError that names
    one of the parameters — never NaN, never another exception (MemoryError, OverflowError ...)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)   # an overflow on the way is a failure too
            model = fluids.InVacuo() if fluid == "vacuo" else fluids.Potential(alpha, gamma)
            res = responses.solve_shock(model, W, M, N=N)
    except ValueError as exc:
        assert str(exc).split(" ")[0].split(",")[0] in ("alpha", "gamma", "W", "M", "N"), str(exc)
        return
    values = [res.max_tip_displacement, res.max_tip_acceleration_ratio, *res.error_estimate.values()]
    assert all(math.isfinite(float(v)) for v in values), (values, res)


@pytest.mark.parametrize("kind", ["sine", "delta", "step", "ramp"])
def test_piece_duhamel_derivatives_are_consistent(kind):
    # each derivative of the modal Duhamel integral is the central difference of the one below it
    piece = Piece(0.0, kind, 1.0)
    Omega, t, h = np.array([[0.3, 1.0, 7.0]]), np.array([[0.05], [1.0], [5.0], [20.0]]), 1e-6
    for d in range(4):
        fd = (piece.duhamel(Omega, t + h, d, None) - piece.duhamel(Omega, t - h, d, None)) / (2 * h)
        exact = piece.duhamel(Omega, t, d + 1, None)
        assert np.allclose(fd, exact, rtol=0, atol=1e-7 * (1 + np.abs(exact).max()))
    # and the time function's derivatives likewise, after t = 0
    tt = np.array([0.5, 2.0, 4.0])
    for d in range(3):
        fd = (piece.derivative(tt + h, d) - piece.derivative(tt - h, d)) / (2 * h)
        assert np.allclose(fd, piece.derivative(tt, d + 1), rtol=0, atol=1e-8)


def test_record_as_an_excitation_matches_record_response():
    from fsilib.records import make_record, record_response

    rec = make_record(np.linspace(0.0, 2 * np.pi, 33), 0.5 * np.sin(np.linspace(0.0, 2 * np.pi, 33)) + 0.1)
    t = np.linspace(0.0, 12.0, 61)
    assert np.allclose(rec.excitation.acceleration(t), rec.acceleration(t), rtol=0, atol=1e-14)
    fluid = fluids.Potential(2.0, 0.2)
    sol = ModalSolution(fluid, 3, 0.3, 0.125, digits=25).double()
    rr = record_response(fluid, 3, 0.3, 0.125, rec, t)
    assert np.allclose(sol.modal_response(rec.excitation, t, 0), rr.x, rtol=0, atol=1e-12)
    assert np.allclose(sol.modal_response(rec.excitation, t, 2), rr.acc, rtol=0, atol=1e-12)
