"""Acoustic flow: the wave equation (35) in the Laplace domain, ĉ_i(r, s) and ĉ_q(r, s) (paper §3.3, §4.4; Eqs. 57–62).

Steps (each asserted in :func:`checks`):

1. :func:`wave_separated` — ∇²φ − Ω²∂²φ/∂t² = 0 (Eq. 35), z renormalised by L, Laplace
   transformed with zero initial state, φ̂ = c(r) cos(qπz) cos θ: the modified Bessel equation of
   order 1 with κ² = (Ωs)² + (qπγ)², i.e. k_q = iκ of Eq. (58).
2. Boundary conditions (Eq. 25 with x̂ the transforms of velocities, Eq. 57): ĉ_i'(1) = ĉ_i'(α) = 1
   (the whole system moves: only q = 0, κ = Ωs) and ĉ_q'(1) = −Δ_q, ĉ_q'(α) = 0 (Δ_q multiplies the
   whole bracket of Eq. 58). Solved in the I₁/K₁ basis with
   :func:`derivations.potential.neumann_combination`; equal to the J₁/Y₁ form of Eq. (58) by
   basis invariance (:func:`derivations.potential.basis_invariance`).
3. **Branch.** The ODE depends on κ only through κ², I₁(−κr) and K₁(−κr) are again a basis, and the
   solution is basis-independent: ĉ(κ) = ĉ(−κ) (:func:`evenness`). Hence any square root may be
   used; the runtime takes the principal one (Re κ ≥ 0 for every s, also Re s < 0 on Talbot
   contours and on the imaginary axis), where the scaled form has only decaying exponentials.
4. Limits: κ → qπγ as Ω → 0 (ĉ_q → c_q of Eq. 45); ĉ_i → r as κ → 0 (numerical check);
   for κ → ∞ (Re κ > 0) the exponentially small reflections drop out and
   ĉ_q(1, s) → Δ_q K₁/(κK₀ + K₁) ~ +Δ_q/κ ~ +Δ_q/(Ωs),   ĉ_i(1, s) → −K₁/(κK₀ + K₁) ~ −1/(Ωs):
   plane-wave radiation (the force opposes the wall velocity, impedance ρc); c_i(t) starts at −1/Ω.
5. Scaled form (only e^{−κP}, P ≥ 0 on 1 ≤ r ≤ α), printed for mpmath and numpy.
"""
from __future__ import annotations

import mpmath
import sympy as sp

from derivations import potential as pot
from derivations.codegen import Kernel, ScaledBesselI, ScaledBesselK, to_unscaled

r, alpha, kappa, z, theta = pot.r, pot.alpha, pot.kappa, pot.z, pot.theta
gamma, Delta = pot.gamma, pot.Delta
Omega = sp.Symbol("Omega", positive=True)
s = sp.Symbol("s")                       # complex Laplace variable
q = sp.Symbol("q", integer=True, nonnegative=True)
t = sp.Symbol("t", positive=True)


def wave_separated():
    """Eq. (35) in the Laplace domain for φ̂ = c(r) cos(qπz) cos θ; returns (ode, c) (ode = 0)."""
    c = sp.Function("c")
    phi = c(r) * sp.cos(q * sp.pi * z) * sp.cos(theta)
    lap = sp.diff(phi, r, 2) + sp.diff(phi, r) / r + sp.diff(phi, theta, 2) / r**2 + gamma**2 * sp.diff(phi, z, 2)
    # L{∂²φ/∂t²} = s² φ̂ for a fluid initially at rest
    ode = sp.simplify((lap - Omega**2 * s**2 * phi) / (sp.cos(q * sp.pi * z) * sp.cos(theta)))
    return sp.expand(ode), c


def kappa_of_s():
    """κ_q(s) = √((Ωs)² + (qπγ)²), k_q = iκ_q (Eq. 58)."""
    return sp.sqrt((Omega * s) ** 2 + (q * sp.pi * gamma) ** 2)


def ci_IK(k=kappa):
    """ĉ_i(r, s) with ĉ_i'(1) = ĉ_i'(α) = 1, I₁/K₁ basis, κ = Ωs (Eq. 58, first line)."""
    num, den = pot.unit_IK(k, 1, 1)
    return num / den


def ci_JY(k):
    """Eq. (58), first line, as printed (k = k_0 = iΩs)."""
    dJ = lambda x: sp.besselj(0, x) - sp.besselj(1, x) / x  # noqa: E731
    dY = lambda x: sp.bessely(0, x) - sp.bessely(1, x) / x  # noqa: E731
    num = (dY(k * alpha) - dY(k)) * sp.besselj(1, k * r) - (dJ(k * alpha) - dJ(k)) * sp.bessely(1, k * r)
    den = dJ(k) * dY(k * alpha) - dJ(k * alpha) * dY(k)
    return num / (k * den)


def evenness():
    """I₁(−κr), K₁(−κr) solve the same ODE as I₁(κr), K₁(κr) (κ² unchanged): returns the residuals."""
    return [sp.simplify(sp.besselsimp(pot.bessel_ode(f))) for f in (sp.besseli(1, -kappa * r), sp.besselk(1, -kappa * r))]


def _drop_reflections(expr):
    """Set every e^{−κP} with P > 0 at r = 1 to zero (Re κ → +∞)."""
    return expr.replace(lambda e: isinstance(e, sp.exp), lambda e: sp.Integer(0))


def checks():
    ode, c = wave_separated()
    target = sp.expand(sp.diff(c(r), r, 2) + sp.diff(c(r), r) / r - c(r) / r**2
                       - ((Omega * s) ** 2 + (q * sp.pi * gamma) ** 2) * c(r))
    assert sp.simplify(ode - target) == 0, "wave equation does not separate into the Bessel ODE"
    assert all(v == 0 for v in evenness()), "kernels are not even in kappa"

    ci = ci_IK()
    assert sp.simplify(sp.besselsimp(pot.bessel_ode(ci))) == 0
    dci = sp.diff(ci, r)
    assert sp.simplify(sp.besselsimp(dci.subs(r, 1) - 1)) == 0
    assert sp.simplify(sp.besselsimp(dci.subs(r, alpha) - 1)) == 0

    cis, _ = pot.scaled(*pot.unit_IK(kappa, 1, 1))
    ci1s, _ = pot.scaled(*pot.unit_IK(kappa, 1, 1), at_r=1)
    cqs1, _ = pot.scaled(*pot.unit_IK(kappa, -Delta, 0), at_r=1)

    # large-κ limits with the reflections dropped: the radiation values
    Kt0, Kt1 = ScaledBesselK(0, kappa), ScaledBesselK(1, kappa)
    g_expr = Kt1 / (kappa * Kt0 + Kt1)
    assert sp.simplify(_drop_reflections(ci1s) + g_expr) == 0, "c_i(1, s) is not -g(kappa) at large s"
    assert sp.simplify(_drop_reflections(cqs1) - Delta * g_expr) == 0, "c_q(1, s) is not Delta g(kappa) at large s"
    # g(κ) = 1/κ + O(κ⁻²): the first Hankel coefficient
    assert pot.asymptotic_coefficients(2)[0] == 1

    with mpmath.workdps(40):
        # J/Y form = I/K form = scaled form at complex κ (k = iκ), both signs of κ (evenness)
        mp = lambda e: sp.lambdify((kappa, alpha, r), to_unscaled(e), "mpmath")  # noqa: E731
        f_ik, f_sc = mp(ci), mp(cis)
        f_jy = sp.lambdify((kappa, alpha, r), ci_JY(sp.I * kappa), "mpmath")
        for kv in (mpmath.mpc("0.8", "0.6"), mpmath.mpc("2.5", "-1.5"), mpmath.mpc("0.3", "4")):
            av, rv = mpmath.mpf("1.7"), mpmath.mpf("1.25")
            ref = f_ik(kv, av, rv)
            for other in (f_jy(kv, av, rv), f_ik(-kv, av, rv), f_sc(kv, av, rv)):
                assert abs(other - ref) < mpmath.mpf(10) ** -30 * abs(ref)
        # κ → 0: ĉ_i → r (the potential limit of the imposed-motion field)
        assert abs(f_sc(mpmath.mpf("1e-15"), mpmath.mpf(2), mpmath.mpf("1.5")) - mpmath.mpf("1.5")) < 1e-12
    return True


def generate():
    """Checks, then the kernels printed into ``fsilib/_generated/acoustic.py``."""
    checks()
    kq = kappa_of_s()
    k0 = sp.sqrt((Omega * s) ** 2)       # principal branch: Re κ ≥ 0 (the kernels are even in κ)
    Dq = sp.Piecewise((1, sp.Eq(q, 0)), (2, True))
    cis, _ = pot.scaled(*pot.unit_IK(kappa, 1, 1))
    ci1s, _ = pot.scaled(*pot.unit_IK(kappa, 1, 1), at_r=1)
    cqs, _ = pot.scaled(*pot.unit_IK(kappa, -Delta, 0))
    cqs1, _ = pot.scaled(*pot.unit_IK(kappa, -Delta, 0), at_r=1)
    f = sp.exp(-kappa * (alpha - 1))
    den, _ = pot._collect_exponentials(pot._to_scaled(pot.unit_IK(kappa, 1, 1)[1]) * f)
    den_terms = sp.Tuple(*sp.Add.make_args(den))
    kernels = [
        Kernel("ci", (r, s, alpha, Omega), cis.subs(kappa, k0),
               "c_i(r, s) of Eq. (58): c'(1) = c'(alpha) = 1, kappa = sqrt((Omega s)**2) (principal root;\n"
               "the kernel is even in kappa), scaled I_1/K_1 form. s != 0, r in [1, alpha]."),
        Kernel("ci1", (s, alpha, Omega), ci1s.subs(kappa, k0),
               "c_i(1, s) of Eqs. (58), (61): the imposed-motion kernel on the beam surface, scaled form."),
        Kernel("cq", (r, s, q, alpha, gamma, Omega), cqs.subs(Delta, Dq).subs(kappa, kq),
               "c_q(r, s) of Eq. (58): c'(1) = -Delta_q, c'(alpha) = 0, kappa_q = sqrt((Omega s)**2 + (q pi gamma)**2)\n"
               "(principal root), scaled I_1/K_1 form; not at kappa_q = 0 (q = 0 and s = 0)."),
        Kernel("cq1", (s, q, alpha, gamma, Omega), cqs1.subs(Delta, Dq).subs(kappa, kq),
               "c_q(1, s) of Eqs. (58), (62) on the beam surface, scaled form."),
        Kernel("denominator_terms", (kappa, alpha), den_terms,
               "The two terms of the scaled denominator e^{-kappa(alpha-1)} [I_1'(kappa) K_1'(kappa alpha) -\n"
               "I_1'(kappa alpha) K_1'(kappa)] shared by every kernel: their sum vanishes at the poles (all on the\n"
               "imaginary s-axis); compare it with the sum of their moduli to detect a pole."),
    ]
    return ("Acoustic kernels c_i(r, s), c_q(r, s) (paper Eqs. 57-62), derived in derivations/acoustic.py.", kernels)
