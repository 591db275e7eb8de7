"""Time-domain responses of the potential and viscous models (paper §4.2–4.3, Figs. 2 and 3).

Each expected value has its own reason: a second inversion method (Talbot vs de Hoog), the exact
modal solution (potential flow), the order β^{-1/2} of the viscous correction (Eqs. 55–56), the
energy equation of the modal system, closed forms in vacuo, the paper's printed eigenvalue.
"""
import math

import mpmath
import numpy as np
import pytest

from fsilib import beam
from fsilib.coupling import ModalSystem
from fsilib.excitations import SineShock
from fsilib.fluids import InVacuo, Potential, Viscous
from fsilib.laplace import invert, invert_delayed
from fsilib.modal import ModalSolution
from fsilib.responses import InvertedSolution, solve_shock

ALPHA, GAMMA = 2.0, 0.2
#: small case for the high-precision inversions: omega_3 = 0.3 λ_3² ≈ 18.5, so Talbot's node count
#: 2.5 ω_max t stays ≤ ~370 for t ≤ 8; Q fixed so that the added mass at the raised working
#: precision of the samples (~90-105 digits) is cheap; both methods invert the same transform
SMALL = dict(N=3, W=0.3, M=0.125, Q=10)


# ------------------------------------------------------------------------- inversion methods
def test_talbot_and_dehoog_agree_on_viscous_tip_displacement_and_H1():
    """Two inversion methods with different error mechanisms: Talbot (mpmath, 20 digits, contour
    enclosing the poles |Im s| ≤ max(ω_N, 1) and the branch cut of √s) against de Hoog (double)."""
    fl = Viscous(ALPHA, GAMMA, 1000.0)
    t = np.array([0.5, 1.5, 3.0, 5.0, 7.0])  # 7.0 > 2π: includes the delayed piece of the shock
    tal = InvertedSolution(fl, SMALL["N"], SMALL["W"], SMALL["M"], 7.0, Q=SMALL["Q"], digits=20, method="talbot")
    hoo = InvertedSolution(fl, SMALL["N"], SMALL["W"], SMALL["M"], 7.0, Q=SMALL["Q"], method="dehoog")
    x_t, x_d = tal.tip_displacement(t), hoo.tip_displacement(t)
    H_t, H_d = tal.response_functions(t[:3]), hoo.response_functions(t[:3])
    omega_N = float(beam.frequencies(SMALL["N"], SMALL["W"])[-1])
    assert H_t.settings["singularities"] == "imaginary-axis"
    assert H_t.settings["poles_bound"] == pytest.approx(max(omega_N, 1.0))
    assert min(H_t.settings["nodes_per_t"]) >= 2.5 * omega_N * 0.5
    assert np.max(np.abs(x_t.values.astype(float) - x_d.values)) < 1e-10
    assert np.max(np.abs(H_t.values.astype(float)[:, 0] - H_d.values[:, 0])) < 1e-10
    # the two differ by de Hoog's double-precision floor, not by Talbot's (20-digit) error
    assert np.max(x_t.error_estimate) < 1e-15 and np.max(H_t.error_estimate) < 1e-15
    assert np.abs(x_d.values).max() > 0.1 and np.abs(H_d.values[:, 0]).max() > 0.1  # not a trivial zero


def test_talbot_30_digits_matches_exact_modal_solution_for_potential_flow():
    """Potential flow has an exact modal solution (generalised eigenproblem, Duhamel integrals)."""
    fl = Potential(ALPHA, GAMMA)
    N, W, M, Q = SMALL["N"], SMALL["W"], SMALL["M"], SMALL["Q"]
    t = np.array([0.5, 2.0, 5.0, 8.0])
    exact = ModalSolution(fl, N, W, M, Q=Q, digits=30)
    tal = InvertedSolution(fl, N, W, M, 8.0, Q=Q, digits=30, method="talbot")
    H_ex, x_ex = exact.response_function(t), exact.tip(exact.modal_response(SineShock(30), t))
    H_tal, x_tal = tal.response_functions(t).values, tal.tip_displacement(t).values
    with mpmath.workdps(30):
        err_H = max(abs(a - b) for a, b in zip(H_tal.ravel(), H_ex.ravel()))
        err_x = max(abs(a - b) for a, b in zip(x_tal, x_ex))
    assert err_H <= mpmath.mpf(10) ** -20
    assert err_x <= mpmath.mpf(10) ** -20
    assert max(abs(v) for v in x_ex) > 0.1


def test_talbot_refuses_the_acoustic_singularities():
    """Infinitely many poles on the imaginary axis: no Talbot contour encloses them."""
    with pytest.raises(ValueError, match="dehoog"):
        invert(lambda s: 1 / (s * (1 + mpmath.e ** (-s))), [1.0], method="talbot", digits=20,
               singularities="imaginary-axis-infinite")
    try:
        from fsilib.fluids import Acoustic
    except ImportError:  # pragma: no cover - while the acoustic model is being built
        return
    sol = InvertedSolution(Acoustic(ALPHA, GAMMA, 1.0), 3, 0.3, 0.125, 5.0, digits=20, method="talbot")
    with pytest.raises(ValueError, match="dehoog"):
        sol.response_functions([1.0])
    with pytest.raises(ValueError, match="dehoog"):
        sol.tip_displacement([1.0])


# ------------------------------------------------------------------------- β → ∞
def test_viscous_responses_tend_to_potential_like_beta_to_the_minus_half():
    """Ĉ(s) − A = (2/√(βs))(I + A) (Eqs. 55–56): the responses differ from potential flow by O(β^{-1/2})."""
    N, W, M = 3, 1.0, 0.125
    pot = Potential(ALPHA, GAMMA)
    exact = ModalSolution(pot, N, W, M)
    t = np.linspace(0, 20, 401)
    x_pot = exact.tip(exact.modal_response(SineShock(), t))
    max_pot = solve_shock(pot, W, M, N=N).max_tip_displacement
    betas = np.array([1e3, 1e4, 1e5, 1e6, 1e7])
    d_hist, d_max = [], []
    for beta in betas:
        fl = Viscous(ALPHA, GAMMA, beta)
        x = InvertedSolution(fl, N, W, M, 20.0).tip_displacement(t).values
        d_hist.append(np.max(np.abs(x - x_pot)))
        d_max.append(abs(solve_shock(fl, W, M, N=N).max_tip_displacement - max_pot))
    for d in (np.array(d_hist), np.array(d_max)):
        slope = np.polyfit(np.log(betas), np.log(d), 1)[0]
        local = np.diff(np.log(d)) / np.diff(np.log(betas))
        assert abs(slope + 0.5) < 0.03, (slope, local)
        assert abs(local[-1] + 0.5) < 0.01, local   # the O(1/β) correction has died out
        assert d[-1] > 1e3 * 1e-12                  # far above the inversion floor


# ------------------------------------------------------------------------- energy
def _energy(x, v, mass, omega):
    """E = ½ ẋᵀ(I + MA)ẋ + ½ xᵀ diag(ω²) x per time (rows)."""
    return 0.5 * np.einsum("ti,ij,tj->t", v, mass, v) + 0.5 * np.einsum("ti,i,ti->t", x, omega**2, x)


@pytest.mark.parametrize("fluid", [InVacuo(), Potential(ALPHA, GAMMA)], ids=lambda f: f.name)
def test_energy_is_conserved_after_the_shock_without_memory(fluid):
    """(I + MA)ẍ + diag(ω²)x = b ẍ_i with ẍ_i = 0 for t > 2π: E is a first integral."""
    N, W, M = 6, 1.0, 0.125
    sol = ModalSolution(fluid, N, W, M)
    A = fluid.added_mass(N) if fluid.name == "potential" else np.zeros((N, N))
    mass = np.eye(N) + M * A
    omega = beam.frequencies(N, W)
    t = np.linspace(2 * np.pi, 40.0, 2001)
    E = _energy(sol.modal_response(SineShock(), t), sol.modal_response(SineShock(), t, 1), mass, omega)
    drift = (E.max() - E.min()) / E.mean()
    assert drift < 1e-12, drift
    # during the shock the imposed motion does work: E is not constant there (the check can fail)
    t_in = np.linspace(0.5, 2 * np.pi, 50)
    E_in = _energy(sol.modal_response(SineShock(), t_in), sol.modal_response(SineShock(), t_in, 1), mass, omega)
    assert (E_in.max() - E_in.min()) / E_in.mean() > 1e-2


def test_viscous_energy_decays_by_the_history_dissipation():
    """Viscous model: dE/dt = −M ẋᵀ(I + A) g with g = L⁻¹[(2/√(βs)) s² x̂] (Eqs. 53, 55–56) after the shock.

    ẋ and g are inverted as s x̂ and (2/√(βs)) s² x̂ (the beam starts from rest), one de Hoog call
    for x, ẋ, g. The power ẋᵀ(I + A)g of a t^{-1/2} history kernel is positive only on average
    (for ẋ ∝ sin Ωt, D^{1/2}ẋ ∝ sin(Ωt + π/4): the product changes sign within each period), so
    E(t) itself is not monotone: checked are the energy balance, the positive dissipation over
    every coupled period, and the decay of the per-period maximum of E (the envelope).
    """
    N, W, M, beta = 3, 1.0, 0.125, 250.0
    fl = Viscous(ALPHA, GAMMA, beta)
    A = fl.added_mass(N)
    system = ModalSystem(fl, N, W, M)
    omega = beam.frequencies(N, W)
    IA = np.eye(N) + A

    def F(s):
        H = system.response_functions(s)
        hist = fl.history_factor(s)[:, None] * (s * s)[:, None] * (H @ IA.T)
        return np.concatenate([H, s[:, None] * H, hist], axis=1)

    pieces = [(p.delay, (lambda s, p=p: F(s) * p.transform(s)[:, None])) for p in SineShock().pieces]
    t = np.linspace(2 * np.pi, 40.0, 4001)
    res = invert_delayed(pieces, t, method="dehoog", max_frequency=max(float(omega[-1]), 1.0),
                         singularities="imaginary-axis", t_max=40.0)
    x, v, g = res.values[:, :N], res.values[:, N:2 * N], res.values[:, 2 * N:]
    assert np.max(res.error_estimate) < 1e-9
    E = _energy(x, v, np.eye(N) + M * A, omega)
    P = M * np.einsum("ti,ti->t", v, g)                  # dissipated power
    dt = t[1] - t[0]

    def cumtrapz(y, h):
        return np.concatenate([[0.0], np.cumsum((y[1:] + y[:-1]) / 2) * h])

    dissipated = cumtrapz(P, dt)
    coarse = cumtrapz(P[::2], 2 * dt)
    balance = np.max(np.abs(E - E[0] + dissipated)) / E[0]
    balance_coarse = np.max(np.abs(E[::2] - E[0] + coarse)) / E[0]
    # E(t) − E(2π) = −∫ P: the residual is the trapezoid rule's O(dt²) error (ratio 4 on halving dt),
    # and the Richardson-extrapolated integral closes the balance far better
    assert balance < 1e-5, balance
    assert 3.5 < balance_coarse / balance < 4.5, (balance, balance_coarse)
    richardson = (4 * dissipated[::2] - coarse) / 3
    assert np.max(np.abs(E[::2] - E[0] + richardson)) / E[0] < 1e-7
    assert E[-1] < 0.8 * E[0]                           # a real decay over ~16 periods
    assert np.min(P) < 0 < np.max(P)                    # pointwise, E is not monotone (see docstring)
    Omega1 = ModalSolution(Potential(ALPHA, GAMMA), N, W, M).coupled_frequencies[0]
    per = int(round(2 * np.pi / Omega1 / dt))
    work = [dissipated[k + per] - dissipated[k] for k in range(0, t.size - per, per)]
    assert min(work) > 0                                # every period dissipates
    envelope = [E[k:k + per].max() for k in range(0, t.size - per, per)]
    assert np.all(np.diff(envelope) < 0)


# ------------------------------------------------------------------------- Fig. 2 claims
def _zero_crossing_frequency(t, y):
    """Angular frequency from the mean spacing of sign changes (π per half period)."""
    idx = np.nonzero(np.sign(y[1:]) * np.sign(y[:-1]) < 0)[0]
    tz = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return np.pi * (len(tz) - 1) / (tz[-1] - tz[0])


def test_fig2a_fluid_lowers_amplitude_and_frequency_of_H1():
    from fsilib.figures import fig2a

    _, data = fig2a()
    t, H_pot, H_vac = data["t_dimensionless"], data["H1_potential_dimensionless"], data["H1_vacuo_dimensionless"]
    omega1 = 1.8751**2                                  # W λ₁², λ₁ as printed in the paper (§2)
    lam = 1.8751040687119611                            # 1 + cos λ cosh λ = 0, to double precision
    sigma = (math.sinh(lam) - math.sin(lam)) / (math.cosh(lam) + math.cos(lam))
    phi10 = 2 * sigma / lam                             # ∫₀¹ φ₁ dz in closed form
    # in vacuo: H₁ = −φ₁⁰ sin(ω₁t)/ω₁ (§4.2)
    assert np.allclose(H_vac, -phi10 * np.sin(lam**2 * t) / lam**2, atol=1e-12)
    assert abs(_zero_crossing_frequency(t, H_vac) - omega1) < 1e-4 * omega1
    Omega1 = ModalSolution(Potential(ALPHA, GAMMA), 6, 1.0, 0.125).coupled_frequencies[0]
    f_pot = _zero_crossing_frequency(t, H_pot)
    assert abs(f_pot - Omega1) < 1e-3 * Omega1          # the first coupled mode dominates H₁
    assert f_pot < 0.95 * omega1                        # lower frequency ...
    assert np.max(np.abs(H_pot)) < 0.95 * phi10 / lam**2  # ... and lower amplitude


def test_fig2b_viscous_H1_coincides_early_then_is_damped_faster_for_smaller_beta():
    from fsilib.figures import fig2b

    _, data = fig2b()
    t, H_pot = data["t_dimensionless"], data["H1_potential_dimensionless"]
    Omega1 = ModalSolution(Potential(ALPHA, GAMMA), 6, 1.0, 0.125).coupled_frequencies[0]
    early = t <= np.pi / Omega1                         # the first half period
    late = t >= 20.0
    peak = np.max(np.abs(H_pot))
    rates, late_amp = {}, {}
    for beta in (1000.0, 250.0):
        H = data[f"H1_viscous_beta{beta:g}_dimensionless"]
        assert np.max(data[f"H1_viscous_beta{beta:g}_error_estimate_dimensionless"]) < 1e-9
        d_early = np.max(np.abs(H - H_pot)[early])
        d_late = np.max(np.abs(H - H_pot)[late])
        # early: deviation below the size 2/√β of the viscous correction of Ĉ and ≪ later deviation
        assert d_early < 2 / math.sqrt(beta) * peak
        assert d_early < 0.1 * d_late
        late_amp[beta] = np.max(np.abs(H[late]))
        # decay rate of the envelope: log of the local maxima of |H| against t
        a = np.abs(H)
        k = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]) & (t[1:-1] > 5.0))[0] + 1
        rates[beta] = -np.polyfit(t[k], np.log(a[k]), 1)[0]
    assert late_amp[250.0] < late_amp[1000.0] < 0.9 * np.max(np.abs(H_pot[late]))
    # leading order: damping ∝ Re(2/√(β iΩ)) ∝ β^{-1/2}, so the rate doubles from β = 1000 to 250
    assert 1.9 < rates[250.0] / rates[1000.0] < 2.1, rates


# ------------------------------------------------------------------------- Fig. 3 claims
def test_fig3_shear_wave_moves_out_like_sqrt_t_with_no_slip_at_the_wall():
    """Eq. (51): no slip, Q_3(1, z, t) = −φ_3(z) (Eq. 32); the correction is a function of
    (r − 1)√(β/t) only (erfc), so the 1 % front moves like √t; beyond it the field is the potential one."""
    from fsilib.figures import fig3
    from fsilib.figures.fig3 import shear_front

    times = (0.5, 2.0)
    _, d = fig3(times=times, nr=41, nz=41, Q=50)
    n = 41 * 41
    assert all(v.shape == (2 * n,) for v in d.values())          # long format: one row per (t, r, z)
    wall = d["r_dimensionless"] == 1.0
    assert np.allclose(d["Q_viscous_dimensionless"][wall], -d["phi_m_dimensionless"][wall], atol=1e-12)
    assert np.allclose(d["phi_m_dimensionless"][:n], beam.mode_shape(3, d["z_dimensionless"][:n]), atol=1e-12)
    f0, f1 = (shear_front(d, t) for t in times)
    assert 1.0 < f0 < f1 < 1.5
    assert 1.6 < (f1 - 1) / (f0 - 1) < 2.4                         # √(2.0/0.5) = 2 (grid step 0.0125)
    outer = (d["r_dimensionless"] == 1.5) & (d["t_dimensionless"] == 0.5)
    rel = np.abs(d["Q_viscous_dimensionless"] - d["Q_potential_dimensionless"])[outer]
    assert np.max(rel) < 1e-12                  # erfc((r−1)/2·√(β/t)) = erfc(0.25·√1000) ≈ 1e-28
