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
6. Reflections (:func:`reflection_blocks`, :func:`reflection_series`). With X, Y, A, B the
   exponential-free parts of the scaled numerator and denominator and E = e^{−2κ(α−1)},
   ĉ_q(1, s) = Δ_q (g + bE)/(1 − ρE) and ĉ_i(1, s) = (x e^{−κ(α−1)} − g − bE)/(1 − ρE) with
   g = A/X = K₁/(κK₀ + K₁), ρ = Y/X, b = B/X, x = 1/X (Wronskian Ĩ₀K̃₁ + Ĩ₁K̃₀ = 1/κ used for
   the numerator of ĉ_i). Expanding 1/(1 − ρE) = Σ_k (ρE)^k gives the waves in order of arrival:
   ĉ_q(1) = Δ_q [g + Σ_{k≥1} E^k ρ^{k−1}(gρ + b)] (front k at t = 2k(α−1)Ω) and
   ĉ_i(1) = Σ_j e^{−jκ(α−1)} P_j with P_0 = −g, P_{2k+1} = xρ^k, P_{2k} = −ρ^{k−1}(gρ + b)
   (fronts every (α−1)Ω: odd j start from the outer wall). Each piece is causal (bounded for
   Re κ → ∞), but ρ, b, x contain Ĩ₁(κα) in a denominator: the poles of a *full disk* of radius α
   and fronts of waves through the axis r < 1 ("hidden" fronts), which cancel only in the sum. The
   pieces are therefore not inverted one by one (measured: 0.4–1.0 error away from the jumps);
   their large-κ expansions (Hankel series, hidden exponentials dropped) give the *singular part*
   of the kernel at each front, P_j ~ Σ_p f_{j,p} κ^{−p}, which the runtime subtracts from the
   transform before inverting (:mod:`fsilib.kernels`). Leading terms: f_{j,1} = −1, 2√α, −2, 2√α, −2 …
   for ĉ_i (geometric acoustics: cylindrical spreading √α from the outer wall, pressure doubling
   at the rigid inner wall) and Δ_q·(1, 2, 2, …) for ĉ_q.
7. Fronts of the modal kernel (:func:`front_expansion`). Front k of Ĉ_m^n(s) = Σ_q w_q ĉ_q(1, s)/Δ_q,
   w_q = Δ_q φ_m^q φ_n^q, is e^{−t_k s} T_k(s), t_k = τΩ, τ = 2k(α−1),
   T_k = Σ_q w_q e^{−τ(κ_q − Ωs)} P_k(κ_q), P_k ~ Σ_p f_p κ^{−p} (step 6). With σ = Ωs, a_q = qπγ,
   κ_q − σ = a_q²/(κ_q + σ): each summand is a function of x = a_q²/σ with a power series in 1/σ,
   e^{−τx/2}·Σ_n σ^{−n} π_n(x) (π_n polynomials). The q-sum of such terms is done by its Mellin
   transform: Σ_q w_q h(εq²) (ε = (πγ)²/σ) ~ Σ_j h_j D_j ε^j + Σ_i (r_i/2) H(½ − 2i) ε^{2i−½}, where
   h_j are the Taylor coefficients of h, H its Mellin transform, D_j the ζ-regularised moments
   Σ_q w_q q^{2j} (D_0 = δ_mn and D_1 = ∫φ_m'φ_n'/π² by Parseval; D_j, j ≥ 2, the analytic
   continuation of the Dirichlet series Σ w_q q^{−z} to z = −2j) and r_i q^{−4i} the non-alternating
   large-q terms of w_q (beam modes: φ_m^q = (−1)^q E_m + O_m, E ~ k^{−2}, O ~ k^{−4}, k = qπ, so
   the smooth part of the product has only the powers q^{−4i}; the alternating part (−1)^q q^{−6}…
   has an entire Dirichlet series and adds nothing but D_j). The half-integer powers
   σ^{−5/2}, σ^{−7/2}, … are the high vertical modes q ~ √σ: (t − t_k)^{3/2}, (t − t_k)^{5/2}, …
   in time. The front at t = 0 (τ = 0) is different: h(y) = (1 + y)^{−p/2} of y = a_q²/σ², and
   its "half-integer" terms fall on integer powers σ^{−p−4i+1} (no (t)^{1/2}-type term at t = 0).
   Both expansions to σ^{−N_FRONT} are checked against the direct q-sum with a model weight whose
   regularised moments are ζ and η values (40 digits: the remainder falls like σ^{−13/2},
   resp. σ^{−7}).
8. Hankel form (:func:`hankel_form`). With e^{z}K_ν(z) = √(π/2z) h_ν(1/z) and, by DLMF 10.34.2,
   e^{−z}I_ν(z) = (h_ν(−1/z) + (−1)^ν c e^{−2z} h_ν(1/z))/√(2πz) (c = ±i by the sign of Im z),
   h_ν(u) = Σ_k a_k(ν) u^k the Hankel series (DLMF 10.17.1, 10.40.2), the scaled ĉ_q(1, s) is
   exactly, for every c (the e^{−2z} parts cancel between numerator and denominator),
   ĉ_q(1, s) = Δ_q u (p₁(u) + E p₁(−u))/(p₂(u) − E p₂(−u)), u = 1/κ_q, E = e^{−2κ_q(α−1)},
   p₁(u) = h₁(u) b(−u/α), p₂(u) = b(u) b(−u/α), b(u) = h₀(u) + u h₁(u) (b(1/z) ∝ −zK₁'(z));
   as E → 0 (evanescent modes) ĉ_q(1, s) = Δ_q u f(u), f = p₁/p₂. p₁, p₂, f are single power
   series, so for |κ_q| large one ĉ_q costs two polynomial evaluations instead of 8 Bessel
   functions. Checked symbolically (h_ν undefined functions) and to 30 digits against the
   generated kernel with the series truncated, at 32 points with |κ_q| ≥ 60.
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


#: order P of the printed large-κ expansions of the reflection blocks (u = 1/κ, coefficients u^0..u^P)
N_REFLECTION = 8


def reflection_blocks(k=kappa):
    """(g, ρ, b, x) of step 6 in scaled form (no exponential), functions of κ and α."""
    It = lambda nu, z: ScaledBesselI(nu, z)  # noqa: E731
    Kt = lambda nu, z: ScaledBesselK(nu, z)  # noqa: E731
    x5 = k * alpha * It(0, k * alpha) - It(1, k * alpha)          # e^{-κα} κα I₁'(κα)
    x6 = (k * alpha * Kt(0, k * alpha) + Kt(1, k * alpha)) / alpha  # −e^{κα} κ K₁'(κα)
    X = x5 * (k * Kt(0, k) + Kt(1, k)) / alpha
    Y = x6 * (k * It(0, k) - It(1, k))
    A = x5 * Kt(1, k) / alpha
    B = x6 * It(1, k)
    return A / X, Y / X, B / X, 1 / X


def _series_mul(a, b, P):
    return [sp.expand(sum(a[i] * b[n - i] for i in range(n + 1))) for n in range(P + 1)]


def _series_div(a, b, P):
    """Power series a/b (b[0] ≠ 0) to order P, coefficients simplified as rational functions."""
    out = []
    for n in range(P + 1):
        out.append(sp.factor(sp.together((a[n] - sum(out[i] * b[n - i] for i in range(n))) / b[0])))
    return out


def reflection_series(P=N_REFLECTION):
    """Large-κ expansions of the blocks, u = 1/κ, hidden exponentials e^{−2κ}, e^{−2κα} dropped.

    Hankel series (DLMF 10.40.1–2): K̃_ν(z) = √(π/2z) Σ a_k(ν) z^{−k}, Ĩ_ν(z) ~ Σ (−1)^k a_k(ν) z^{−k}/√(2πz).
    Returns {"g": [...], "rho": [...], "b": [...], "x": [...]}: coefficients of u^0..u^P (functions of α).
    """
    a0, a1 = pot.hankel_coefficients(0, P + 1), pot.hankel_coefficients(1, P + 1)
    SK = lambda a, w: [a[n] * w**n for n in range(P + 1)]  # noqa: E731
    SI = lambda a, w: [(-1) ** n * a[n] * w**n for n in range(P + 1)]  # noqa: E731
    shift = lambda c: [sp.Integer(0)] + c[:P]  # noqa: E731   (multiplication by u)
    add = lambda c, d, f=1: [sp.expand(x + f * y) for x, y in zip(c, d)]  # noqa: E731
    DI = add([alpha * v for v in SI(a0, 1 / alpha)], shift(SI(a1, 1 / alpha)), -1)   # α S_I0(u/α) − u S_I1(u/α)
    DK = add(SK(a0, 1), shift(SK(a1, 1)))                                          # S_K0(u) + u S_K1(u)
    NK = add([alpha * v for v in SK(a0, 1 / alpha)], shift(SK(a1, 1 / alpha)))       # α S_K0(u/α) + u S_K1(u/α)
    NI = add(SI(a0, 1), shift(SI(a1, 1)), -1)                                      # S_I0(u) − u S_I1(u)
    D = _series_mul(DI, DK, P)
    return {"g": _series_div(shift(SK(a1, 1)), DK, P),
            "rho": _series_div(_series_mul(NK, NI, P), D, P),
            "b": _series_div(shift(_series_mul(NK, SI(a1, 1), P)), D, P),
            "x": _series_div(shift([2 * alpha ** sp.Rational(3, 2)] + [sp.Integer(0)] * P), D, P)}


def _reflection_checks():
    """Blocks reproduce the scaled kernels; the series match the blocks at large κ (40 digits)."""
    g, rho, b, x = reflection_blocks()
    ci1s, _ = pot.scaled(*pot.unit_IK(kappa, 1, 1), at_r=1)
    cqs1, _ = pot.scaled(*pot.unit_IK(kappa, -Delta, 0), at_r=1)
    E = sp.exp(-2 * kappa * (alpha - 1))
    f = sp.lambdify((kappa, alpha, Delta), [to_unscaled(e) for e in (g, rho, b, x, E, ci1s, cqs1)], "mpmath")
    ser = reflection_series()
    fs = sp.lambdify((alpha,), [sp.Tuple(*ser[k]) for k in ("g", "rho", "b", "x")], "mpmath")
    with mpmath.workdps(40):
        for kv, av in ((mpmath.mpc("0.8", "0.6"), mpmath.mpf("1.7")), (mpmath.mpc(3, 5), mpmath.mpf(2)),
                       (mpmath.mpf("0.4"), mpmath.mpf("1.5"))):
            gv, rv, bv, xv, Ev, ci, cq = f(kv, av, 2)
            assert abs((xv * mpmath.sqrt(Ev) - gv - bv * Ev) / (1 - rv * Ev) - ci) < 1e-30 * abs(ci)
            assert abs(2 * (gv + bv * Ev) / (1 - rv * Ev) - cq) < 1e-30 * abs(cq)
        P = N_REFLECTION
        for av in (mpmath.mpf("1.5"), mpmath.mpf(2), mpmath.mpf(5)):
            # the remainder after u^P must fall like κ^{-P-1}: halving u divides it by ~2^{P+1}
            errs = []
            for kv in (mpmath.mpf(200), mpmath.mpf(400)):
                vals = f(kv, av, 2)[:4]
                errs.append([abs(sum(cj * kv ** (-j) for j, cj in enumerate(c)) - v) for v, c in zip(vals, fs(av))])
            for e1, e2 in zip(*errs):
                assert e2 < 1e3 * mpmath.mpf(400) ** (-P - 1) and e2 < e1 * 2 ** (-P - 0.5), "reflection series is wrong"
    assert ser["g"][:3] == [0, 1, -sp.Rational(1, 2)]
    assert sp.simplify(ser["rho"][0] - 1) == 0 and sp.simplify(ser["b"][1] - 1) == 0
    assert sp.simplify(ser["x"][1] - 2 * sp.sqrt(alpha)) == 0


#: highest power ν of 1/(Ωs) in the front expansions of step 7 (ν = 1, 3/2, …, N_FRONT)
N_FRONT = 6
#: number of non-alternating large-q terms r_i q^{−4i} of the weight w_q used (i = 1..N_WEIGHT):
#: r_i enters at σ^{−(n + 2i − 1/2)}, so i ≤ 2 suffices for N_FRONT = 6
N_WEIGHT = 2

tau = sp.Symbol("tau", positive=True)           # 2k(α − 1): the front at t_k = τ Ω
pg = sp.Symbol("pg", positive=True)             # π γ
F_SYM = sp.symbols(f"f1:{N_FRONT + 1}")          # f_p of P_k(κ) ~ Σ f_p κ^{−p} (step 6)
D_SYM = sp.symbols(f"D0:{N_FRONT}")              # regularised moments Σ_q w_q q^{2j}
R_SYM = sp.symbols(f"r1:{N_WEIGHT + 1}")         # w_q ~ Σ_i r_i q^{−4i} + alternating terms


def front_powers(P=N_FRONT):
    """ν = 1, 3/2, 2, …, P: the powers of 1/(Ωs) of :func:`front_expansion` (its tuple order)."""
    return [sp.Rational(n, 2) for n in range(2, 2 * P + 1)]


def _binomial(a, j):
    out = sp.Integer(1)
    for l in range(j):
        out = out * (a - l) / (l + 1)
    return out


def front_expansion(P=N_FRONT, origin=False):
    """{ν: coefficient of σ^{−ν}} of T_k(σ) = Σ_q w_q e^{−τ(κ_q − σ)} Σ_p f_p κ_q^{−p}, σ = Ωs → ∞.

    κ_q = √(σ² + (q·pg)²), w_q with regularised moments D_j = Σ_q w_q q^{2j} and non-alternating
    large-q terms r_i q^{−4i} (step 7). ``origin=True``: the front at t = 0 (τ = 0).
    """
    u, x = sp.Symbol("u", positive=True), sp.Symbol("x", positive=True)
    half = sp.Rational(1, 2)
    out = {nu: sp.Integer(0) for nu in front_powers(P)}
    if origin:
        # Σ_q w_q (σ² + a_q²)^{−p/2} = σ^{−p} Σ_q w_q h_p(ε' q²), h_p(y) = (1 + y)^{−p/2}, ε' = pg²/σ²,
        # H_p(w) = B(w, p/2 − w)
        for p in range(1, P + 1):
            for j in range((P - p) // 2 + 1):
                out[p + 2 * j] += F_SYM[p - 1] * _binomial(sp.Rational(-p, 2), j) * D_SYM[j] * pg ** (2 * j)
            for i in range(1, N_WEIGHT + 1):
                if p + 4 * i - 1 <= P:
                    w = half - 2 * i
                    H = sp.gamma(w) * sp.gamma(sp.Rational(p, 2) - w) / sp.gamma(sp.Rational(p, 2))
                    out[p + 4 * i - 1] += F_SYM[p - 1] * R_SYM[i - 1] / 2 * H * pg ** (4 * i - 1)
        return {nu: sp.expand(v) for nu, v in out.items()}
    # e^{−τ(κ − σ)} κ^{−p} with κ = σ√(1 + x u), u = 1/σ, x = a²/σ: e^{−τx/2} Σ_n u^n π_n(x)
    shift = sp.series((sp.sqrt(1 + x * u) - 1) / u - x / 2, u, 0, P).removeO()
    ex = sp.series(sp.exp(-tau * shift), u, 0, P).removeO()
    kap = sum(F_SYM[p - 1] * u ** p * sp.series((1 + x * u) ** sp.Rational(-p, 2), u, 0, P - p + 1).removeO()
              for p in range(1, P + 1))
    G = sp.expand(ex * kap)
    for n in range(1, P + 1):
        pin = sp.expand(G.coeff(u, n))
        # Taylor part: h_j of e^{−τx/2} π_n(x), times D_j ε^j, ε = pg²/σ
        taylor = sp.expand(sp.series(sp.exp(-tau * x / 2), x, 0, P - n + 1).removeO() * pin)
        for j in range(P - n + 1):
            out[n + j] += taylor.coeff(x, j) * D_SYM[j] * pg ** (2 * j)
        # half-integer part: (r_i/2) H(½ − 2i) ε^{2i − ½}, H(w) = Σ_l π_{n,l} Γ(w + l)(τ/2)^{−w−l}
        for i in range(1, N_WEIGHT + 1):
            nu = n + 2 * i - half
            if nu > P:
                continue
            w = half - 2 * i
            H = sum(c * sp.gamma(w + l) * (tau / 2) ** (-(w + l)) for (l,), c in sp.Poly(pin, x).terms())
            out[nu] += R_SYM[i - 1] / 2 * H * pg ** (4 * i - 1)
    return {nu: sp.expand(v) for nu, v in out.items()}


def _front_expansion_checks():
    """Both expansions of step 7 against the direct q-sum (40 digits) with the model weight
    w_0 = 1, w_q = 2(q⁻⁴ + q⁻⁸ + (−1)^q q⁻⁶): D_j = δ_j0 + 2ζ(4 − 2j) + 2ζ(8 − 2j) − 2η(6 − 2j),
    r = (2, 2). The remainder after σ^{−N_FRONT} must fall like σ^{−13/2} (τ > 0: the next term is
    the half-integer σ^{−13/2}), resp. σ^{−7} (τ = 0), when σ doubles."""
    P = N_FRONT
    nus = front_powers(P)
    fv = [1, mpmath.mpf(-1) / 2, mpmath.mpf(1) / 3, 2, -1, mpmath.mpf(1) / 5][:P]
    with mpmath.workdps(40):
        pgv = mpmath.pi / 5
        eta = lambda v: (1 - mpmath.mpf(2) ** (1 - v)) * mpmath.zeta(v)  # noqa: E731
        Dv = [(1 if j == 0 else 0) + 2 * mpmath.zeta(4 - 2 * j) + 2 * mpmath.zeta(8 - 2 * j) - 2 * eta(6 - 2 * j)
              for j in range(P)]
        subs = dict(zip(F_SYM, fv))
        subs.update(zip(D_SYM, Dv))
        subs.update(zip(R_SYM, [2, 2]))
        subs[pg] = pgv
        for origin, tv, rate in ((False, mpmath.mpf(2), mpmath.mpf(2) ** -6.5), (True, mpmath.mpf(0), mpmath.mpf(2) ** -7)):
            expansion = front_expansion(P, origin)
            coef = sp.lambdify([tau], [expansion[nu].subs(subs) for nu in nus], "mpmath")(tv)
            res = []
            for sig in (mpmath.mpf(200), mpmath.mpf(400), mpmath.mpf(800)):
                h = lambda q, sig=sig: sum(fv[p - 1] * mpmath.sqrt(sig ** 2 + (q * pgv) ** 2) ** -p  # noqa: E731
                                           * mpmath.exp(-tv * (mpmath.sqrt(sig ** 2 + (q * pgv) ** 2) - sig))
                                           for p in range(1, P + 1))
                if origin:   # algebraic decay in q: Euler–Maclaurin (smooth part), alternating acceleration
                    direct = (h(0) + mpmath.nsum(lambda q: 2 * (q ** -4 + q ** -8) * h(q), [1, mpmath.inf],
                                                 method="euler-maclaurin")
                              + mpmath.nsum(lambda q: 2 * (-1) ** int(q) * q ** -6 * h(q), [1, mpmath.inf],
                                            method="alternating"))
                else:        # e^{−τ a_q²/2σ}: q ≤ √(200σ/τ)/pg leaves < 1e-40
                    qmax = int(mpmath.sqrt(200 * sig / tv) / pgv) + 10
                    direct = mpmath.fsum((1 if q == 0 else 2 * (mpmath.mpf(q) ** -4 + mpmath.mpf(q) ** -8
                                                                + (-1) ** q * mpmath.mpf(q) ** -6)) * h(q)
                                         for q in range(qmax))
                res.append(direct - mpmath.fsum(c * sig ** -mpmath.mpf(nu) for c, nu in zip(coef, nus)))
            for a, b in zip(res, res[1:]):
                assert abs(b / a / rate - 1) < 0.1, ("front expansion is wrong", origin, res)


#: the Hankel-form arguments: u = 1/κ_q, E = e^{−2κ_q(α−1)} and the series values p₁(±u), p₂(±u)
U, E_SYM = sp.Symbol("u"), sp.Symbol("E")
P1P, P1M, P2P, P2M = sp.symbols("p1u p1mu p2u p2mu")
F_U = sp.Symbol("fu")
_H = (sp.Function("h0"), sp.Function("h1"))


def hankel_series_functions():
    """(b, p₁, p₂) of step 8 as functions of u, in terms of the Hankel series h₀, h₁ (undefined functions)."""
    b = lambda x: _H[0](x) + x * _H[1](x)  # noqa: E731
    p1 = lambda x: _H[1](x) * b(-x / alpha)  # noqa: E731
    p2 = lambda x: b(x) * b(-x / alpha)  # noqa: E731
    return b, p1, p2


def hankel_form():
    """ĉ_q(1, s)/Δ_q of step 8 in the series values: (u (p₁(u) + E p₁(−u))/(p₂(u) − E p₂(−u)), u f(u))."""
    return U * (P1P + E_SYM * P1M) / (P2P - E_SYM * P2M), U * F_U


def _hankel_form_checks():
    """Step 8: the Hankel form equals the scaled ĉ_q(1, s) identically in h_ν and c; then to 30 digits
    with h_ν the truncated Hankel series (|κ| ≥ 60, α from 1.05 to 4; 40-digit arithmetic, as the
    poles near the imaginary κ-axis cost up to 3 digits)."""
    c = sp.Symbol("c")
    Kt = lambda nu, w: sp.sqrt(sp.pi / (2 * w)) * _H[nu](1 / w)  # noqa: E731
    It = lambda nu, w: (_H[nu](-1 / w) + (-1) ** nu * c * sp.exp(-2 * w) * _H[nu](1 / w)) / sp.sqrt(2 * sp.pi * w)  # noqa: E731
    cqs1, _ = pot.scaled(*pot.unit_IK(kappa, -Delta, 0), at_r=1)
    bessel = cqs1.replace(ScaledBesselK, Kt).replace(ScaledBesselI, It)
    _, p1, p2 = hankel_series_functions()
    full, free = hankel_form()
    u = 1 / kappa
    vals = {U: u, E_SYM: sp.exp(-2 * kappa * (alpha - 1)), P1P: p1(u), P1M: p1(-u), P2P: p2(u), P2M: p2(-u)}
    num, _ = sp.fraction(sp.together(bessel - Delta * full.subs(vals)))
    assert sp.expand(sp.powsimp(sp.expand(num), force=True)) == 0, "Hankel form differs from Eq. (58)"
    assert sp.simplify(full.subs(E_SYM, 0) - free.subs(F_U, P1P / P2P)) == 0, "reflection-free limit is wrong"
    # numerically: h_ν truncated at 60 terms (first omitted term < 1e-40 at |κ| ≥ 60 for α ≤ 4)
    f = sp.lambdify((kappa, alpha, Delta), to_unscaled(cqs1), "mpmath")
    g = sp.lambdify((U, E_SYM, P1P, P1M, P2P, P2M), full, "mpmath")
    with mpmath.workdps(40):
        n = 60
        a = [[mpmath.mpf(sp.Rational(v)) for v in pot.hankel_coefficients(nu, n)] for nu in (0, 1)]
        hs = lambda nu, x: mpmath.polyval(a[nu][::-1], x)  # noqa: E731
        bs = lambda x: hs(0, x) + x * hs(1, x)  # noqa: E731
        worst = 0
        for av in (mpmath.mpf("1.05"), mpmath.mpf("1.5"), mpmath.mpf(2), mpmath.mpf(4)):
            for kv in (mpmath.mpc(60, 0), mpmath.mpc("0.3", 80), mpmath.mpc(5, -300), mpmath.mpc(200, 900),
                       mpmath.mpc("1e-3", 2500), mpmath.mpc(70, 70), mpmath.mpc(1000, 1), mpmath.mpc(61, "-0.5")):
                u = 1 / kv
                pv1 = lambda x: hs(1, x) * bs(-x / av)  # noqa: E731
                pv2 = lambda x: bs(x) * bs(-x / av)  # noqa: E731
                got = 2 * g(u, mpmath.exp(-2 * kv * (av - 1)), pv1(u), pv1(-u), pv2(u), pv2(-u))
                ref = f(kv, av, 2)
                worst = max(worst, abs(got - ref) / abs(ref))
        assert worst < mpmath.mpf(10) ** -30, ("Hankel form is wrong", worst)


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
    _reflection_checks()
    _front_expansion_checks()
    _hankel_form_checks()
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
    ser = reflection_series()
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
        Kernel("reflection_blocks", (kappa, alpha), sp.Tuple(*reflection_blocks()),
               "(g, rho, b, x) of the reflection expansion (derivations.acoustic step 6), scaled form:\n"
               "c_q(1) = Delta_q (g + b E)/(1 - rho E), c_i(1) = (x e^{-kappa(alpha-1)} - g - b E)/(1 - rho E),\n"
               "E = e^{-2 kappa (alpha - 1)}."),
        Kernel("reflection_series", (alpha,),
               sp.Tuple(*[sp.Tuple(*ser[k]) for k in ("g", "rho", "b", "x")]),
               "Large-kappa expansions of (g, rho, b, x): four tuples of the coefficients of kappa**(-p),\n"
               f"p = 0..{N_REFLECTION} (hidden exponentials dropped): the singular parts of the kernels at the fronts."),
        Kernel("cq1_hankel", (U, E_SYM, P1P, P1M, P2P, P2M), hankel_form()[0],
               "c_q(1, s)/Delta_q of Eq. (58) in the Hankel form (derivations.acoustic step 8):\n"
               "u = 1/kappa_q, E = exp(-2 kappa_q (alpha - 1)), p1u, p1mu, p2u, p2mu the series p1(u), p1(-u),\n"
               "p2(u), p2(-u). Plain arithmetic: also for Arb balls."),
        Kernel("cq1_hankel_free", (U, F_U), hankel_form()[1],
               "c_q(1, s)/Delta_q of the Hankel form as E -> 0 (evanescent modes, derivations.acoustic\n"
               "step 8): fu the series f(u) = p1(u)/p2(u)."),
        Kernel("front_expansion", (tau, pg) + F_SYM + D_SYM + R_SYM,
               sp.Tuple(*[v for v in front_expansion().values()]),
               "Front k >= 1 of C_m^n(s) (derivations.acoustic step 7): the coefficients of (Omega s)**(-nu),\n"
               f"nu = 1, 3/2, 2, ..., {N_FRONT}, of T_k = sum_q w_q exp(-tau (kappa_q - Omega s)) P_k(kappa_q),\n"
               "tau = 2k(alpha - 1), pg = pi gamma, f1.. the large-kappa coefficients of P_k, D0.. the\n"
               "zeta-regularised moments sum_q w_q q**(2j), r1, r2 the coefficients of q**-4, q**-8 of w_q."),
        Kernel("front_expansion_origin", (pg,) + F_SYM + D_SYM + R_SYM[:1],
               sp.Tuple(*[v for v in front_expansion(origin=True).values()]),
               "The front at t = 0 of C_m^n(s) (derivations.acoustic step 7, tau = 0): coefficients of\n"
               f"(Omega s)**(-nu), nu = 1, 3/2, ..., {N_FRONT} (the half-integer ones vanish); arguments as\n"
               "front_expansion."),
    ]
    return ("Acoustic kernels c_i(r, s), c_q(r, s) (paper Eqs. 57-62), derived in derivations/acoustic.py.", kernels)
