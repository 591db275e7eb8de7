"""Potential flow in the annulus: separation of variables for c_q(r) (paper §3.2.2, §4.2; Eqs. 24–26, 43–46).

The derivation, step by step (each step is a function returning SymPy objects, and
:func:`checks` asserts every claim):

1. :func:`laplacian_separated` — the Laplace equation (24) in cylindrical coordinates with the
   vertical coordinate renormalised by L (§4.2: z → z/γ, so ∂²/∂z² carries γ²). With
   φ = c(r) cos(qπz) cos θ it reduces to the modified Bessel equation of order 1,
   c'' + c'/r − (1/r² + κ²) c = 0, κ = qπγ.
2. :func:`neumann_combination` — the Neumann conditions of Eq. (25) projected on cos(qπz):
   the beam velocity ẋ = Σ_m ẋ_m φ_m(z) = Σ_m ẋ_m Σ_q Δ_q φ_m^q cos(qπz) (cosine series on [0, 1],
   Δ_0 = 1, Δ_q = 2: the "2" of Eq. 45, see docs/errata.md), so c_q'(1) = −Δ_q and c_q'(α) = 0.
   For any basis (u, v) of the ODE's solutions the solution is a ratio of two 2×2 determinants,
   hence *independent of the basis* (:func:`basis_invariance` proves it): the J₁/Y₁ form of
   Eq. (45) at k_q = iqπγ, the I₁/K₁ form, and the form with −κ are one and the same function.
3. :func:`c0` — q = 0: u = r, v = 1/r gives Eq. (44); c_0(1) = (α²+1)/(α²−1).
4. :func:`cq_IK` — q ≥ 1 in I₁/K₁ form; :func:`cq_JY` — the paper's Eq. (45).
5. :func:`scaled` — the stable rewrite: I_ν(x) = e^{x} Ĩ_ν(x), K_ν(x) = e^{−x} K̃_ν(x)
   (``ScaledBesselI``/``ScaledBesselK``); numerator and denominator are multiplied by
   e^{−κ(α−1)} and every remaining exponential is e^{−κ P(r, α)} with P ≥ 0 on 1 ≤ r ≤ α
   (asserted): nothing overflows for any q, α.
6. :func:`asymptotic_coefficients` — for κ → ∞, c_q(1) = Δ_q g(κ) + O(e^{−2κ(α−1)}) with
   g(κ) = −K₁(κ)/(κ K₁'(κ)) = K₁/(κK₀ + K₁) ~ Σ_{j≥1} g_j κ^{−j} (Hankel expansion of K₀, K₁,
   DLMF 10.40.2). The exponentially small part is not in the series: the runtime starts the
   asymptotic tail only where e^{−2κ(α−1)} is below the target precision.
The parity split φ_m^q = (−1)^q E_m(qπ) + O_m(qπ) used with step 6 to sum the q-series tail in
closed form is derived in :mod:`derivations.beam` (``projection_closed_form``).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from derivations.codegen import Kernel, ScaledBesselI, ScaledBesselK, to_unscaled

r, alpha, kappa, z, theta = sp.symbols("r alpha kappa z theta", positive=True)
q = sp.Symbol("q", integer=True, positive=True)
gamma = sp.Symbol("gamma", positive=True)
Delta = sp.Symbol("Delta", positive=True)

#: number of coefficients g_1..g_J of the large-κ expansion printed into the generated module
N_ASYMPTOTIC = 80


# --- step 1 ---------------------------------------------------------------------------------
def laplacian_separated():
    """Eq. (24) with z renormalised by L, applied to φ = c(r) cos(qπz) cos θ, divided by cos·cos.

    Returns (ode, c) where ``ode`` is the expression that must vanish:
    c'' + c'/r − c/r² − (qπγ)² c.
    """
    c = sp.Function("c")
    phi = c(r) * sp.cos(q * sp.pi * z) * sp.cos(theta)
    # Cylindrical Laplacian in (r, θ) lengths scaled by R1, z scaled by L: d/dz_R1 = γ d/dz_L.
    lap = sp.diff(phi, r, 2) + sp.diff(phi, r) / r + sp.diff(phi, theta, 2) / r**2 + gamma**2 * sp.diff(phi, z, 2)
    ode = sp.simplify(lap / (sp.cos(q * sp.pi * z) * sp.cos(theta)))
    return sp.expand(ode), c


def bessel_ode(f, k=kappa):
    """Residual of the modified Bessel equation of order 1, f'' + f'/r − (1/r² + k²) f."""
    return sp.diff(f, r, 2) + sp.diff(f, r) / r - (1 / r**2 + k**2) * f


# --- step 2 ---------------------------------------------------------------------------------
def neumann_combination(u, v, g1, ga, uv_prime=None):
    """The solution c = a u + b v with c'(1) = g1, c'(α) = ga (Cramer's rule).

    ``u``, ``v`` are expressions in r; ``uv_prime`` optionally gives (u', v') (r-derivatives)
    written with chosen identities (e.g. I₁' = I₀ − I₁/x). The result is
    [(g1 v'(α) − ga v'(1)) u(r) − (g1 u'(α) − ga u'(1)) v(r)] / [u'(1) v'(α) − u'(α) v'(1)].
    """
    up, vp = uv_prime if uv_prime is not None else (sp.diff(u, r), sp.diff(v, r))
    u1p, v1p, uap, vap = up.subs(r, 1), vp.subs(r, 1), up.subs(r, alpha), vp.subs(r, alpha)
    num = (g1 * vap - ga * v1p) * u - (g1 * uap - ga * u1p) * v
    den = u1p * vap - uap * v1p
    return num, den


def basis_invariance():
    """Proof that :func:`neumann_combination` does not depend on the basis (u, v).

    With u → t11 u + t12 v, v → t21 u + t22 v, numerator and denominator are both multiplied by
    det T = t11 t22 − t12 t21. Returns the ratio new/old of numerator and of denominator.
    """
    ur, vr, u1, v1, ua, va, g1, ga = sp.symbols("u_r v_r u1p v1p uap vap g1 ga")
    t11, t12, t21, t22 = sp.symbols("t11 t12 t21 t22")

    def nd(ur, vr, u1, v1, ua, va):
        return (g1 * va - ga * v1) * ur - (g1 * ua - ga * u1) * vr, u1 * va - ua * v1

    n0, d0 = nd(ur, vr, u1, v1, ua, va)
    tr = lambda a, b: (t11 * a + t12 * b, t21 * a + t22 * b)  # noqa: E731
    (Ur, Vr), (U1, V1), (Ua, Va) = tr(ur, vr), tr(u1, v1), tr(ua, va)
    n1, d1 = nd(Ur, Vr, U1, V1, Ua, Va)
    det = t11 * t22 - t12 * t21
    return sp.expand(n1 - det * n0), sp.expand(d1 - det * d0)


# --- step 3, 4 ------------------------------------------------------------------------------
def c0(rr=r):
    """Eq. (44): c_0(r) = (α²/r + r)/(α² − 1), from u = r, v = 1/r with c'(1) = −1, c'(α) = 0."""
    num, den = neumann_combination(r, 1 / r, -1, 0)
    return sp.simplify(num / den).subs(r, rr)


def _dI1(x):
    """I₁'(x) = I₀(x) − I₁(x)/x (DLMF 10.29.2)."""
    return sp.besseli(0, x) - sp.besseli(1, x) / x


def _dK1(x):
    """K₁'(x) = −K₀(x) − K₁(x)/x (DLMF 10.29.2)."""
    return -sp.besselk(0, x) - sp.besselk(1, x) / x


def unit_IK(k=kappa, g1=-1, ga=0):
    """(numerator, denominator) of the solution with c'(1) = g1, c'(α) = ga in the I₁/K₁ basis."""
    u, v = sp.besseli(1, k * r), sp.besselk(1, k * r)
    up, vp = k * _dI1(k * r), k * _dK1(k * r)
    return neumann_combination(u, v, g1, ga, (up, vp))


def cq_IK(k=kappa, D=Delta):
    """c_q(r) = −(Δ/κ)[K₁'(κα) I₁(κr) − I₁'(κα) K₁(κr)]/[I₁'(κ) K₁'(κα) − I₁'(κα) K₁'(κ)]."""
    num, den = unit_IK(k, -D, 0)
    return num / den


def cq_JY(k, D=2):
    """Eq. (45) as printed: −(Δ/k)[Y₁'(kα)J₁(kr) − J₁'(kα)Y₁(kr)]/[J₁'(k)Y₁'(kα) − J₁'(kα)Y₁'(k)]."""
    dJ = lambda x: sp.besselj(0, x) - sp.besselj(1, x) / x  # noqa: E731
    dY = lambda x: sp.bessely(0, x) - sp.bessely(1, x) / x  # noqa: E731
    num = dY(k * alpha) * sp.besselj(1, k * r) - dJ(k * alpha) * sp.bessely(1, k * r)
    den = dJ(k) * dY(k * alpha) - dJ(k * alpha) * dY(k)
    return -D / k * num / den


def jy_to_ik_transform():
    """J₁(iκρ) = i I₁(κρ), Y₁(iκρ) = −I₁(κρ) + (2i/π) K₁(κρ) (κρ > 0; DLMF 10.27.6, 10.27.8).

    Returns the matrix T with (J, Y) = T (I, K) and det T (≠ 0: the J/Y pair is a basis).
    """
    T = sp.Matrix([[sp.I, 0], [-1, 2 * sp.I / sp.pi]])
    return T, T.det()


# --- step 5: stable rewrite -------------------------------------------------------------------
def _to_scaled(expr):
    """I_ν(x) → e^{x} Ĩ_ν(x), K_ν(x) → e^{−x} K̃_ν(x)."""
    return expr.replace(sp.besseli, lambda nu, x: sp.exp(x) * ScaledBesselI(nu, x)).replace(
        sp.besselk, lambda nu, x: sp.exp(-x) * ScaledBesselK(nu, x))


def _collect_exponentials(expr, k=kappa):
    """Write expr (a sum of terms) as Σ e^{−k P_i} × (exp-free part); return (expr, [P_i])."""
    expr = sp.expand(sp.powsimp(sp.expand(expr), combine="exp"))
    groups = {}
    for term in sp.Add.make_args(expr):
        exps = [f for f in sp.Mul.make_args(term) if isinstance(f, sp.exp)]
        rest = sp.Mul(*[f for f in sp.Mul.make_args(term) if not isinstance(f, sp.exp)])
        arg = sp.expand(sum(e.args[0] for e in exps))
        P = sp.expand(-arg / k)
        assert not P.has(k), f"exponent {arg} is not proportional to {k}"
        groups[P] = groups.get(P, 0) + rest
    out = sum((sp.exp(-k * sp.factor(P)) if P != 0 else 1) * sp.factor(sp.together(part))
              for P, part in sorted(groups.items(), key=lambda kv: sp.default_sort_key(kv[0])))
    return out, list(groups)


def _assert_decaying(Ps, rmin=1):
    """Every P(r, α) is ≥ 0 for rmin ≤ r ≤ α, α ≥ 1 (P is affine in r and α: check the edges)."""
    a1 = sp.Symbol("a1", nonnegative=True)  # α − 1
    for P in Ps:
        for edge in (P.subs(r, rmin), P.subs(r, alpha)):
            poly = sp.Poly(sp.expand(edge.subs(alpha, a1 + 1)), a1)
            assert all(c >= 0 for c in poly.all_coeffs()), f"exponential e^(-kappa*({P})) can grow"
        assert sp.Poly(sp.expand(P), r, alpha).total_degree() <= 1


def scaled(num, den, k=kappa, at_r=None):
    """The ratio num/den in exponentially scaled form, with only decaying exponentials.

    Both are multiplied by e^{−κ(α−1)} after I/K → scaled symbols. ``at_r`` substitutes r first.
    Returns (expression, list of exponent polynomials P).
    """
    if at_r is not None:
        num, den = num.subs(r, at_r), den.subs(r, at_r)
    f = sp.exp(-k * (alpha - 1))
    n, Pn = _collect_exponentials(_to_scaled(num) * f, k)
    d, Pd = _collect_exponentials(_to_scaled(den) * f, k)
    _assert_decaying(Pn + Pd)
    return n / d, Pn + Pd


# --- step 6: large-κ asymptotics --------------------------------------------------------------
def hankel_coefficients(nu, J):
    """a_k(ν), k = 0..J, of K_ν(x) ~ √(π/2x) e^{−x} Σ a_k(ν) x^{−k} (DLMF 10.40.2)."""
    mu = 4 * sp.Integer(nu) ** 2
    a = [sp.Integer(1)]
    for k in range(1, J + 1):
        a.append(a[-1] * (mu - (2 * k - 1) ** 2) / (k * 8))
    return a


def asymptotic_coefficients(J=N_ASYMPTOTIC):
    """g_1..g_J with g(κ) = K₁/(κK₀ + K₁) ~ Σ_{j≥1} g_j κ^{−j} (exact rationals).

    With t = 1/κ: g = t P₁(t)/(P₀(t) + t P₁(t)), P_ν(t) = Σ a_k(ν) t^k; power-series division.
    """
    a0, a1 = hankel_coefficients(0, J), hankel_coefficients(1, J)
    den = [a0[k] + (a1[k - 1] if k >= 1 else 0) for k in range(J + 1)]  # P0 + t P1
    numer = [0] + a1[:J]  # t P1
    out = []
    for k in range(J + 1):  # series division: out[k] = (numer[k] − Σ out[i] den[k−i]) / den[0]
        out.append((numer[k] - sum(out[i] * den[k - i] for i in range(k))) / den[0])
    assert out[0] == 0
    return out[1:]


# --- checks ---------------------------------------------------------------------------------
def checks():
    """Assert every claim of the derivation (symbolic, with numerical spot checks at 40 digits)."""
    ode, c = laplacian_separated()
    kq = q * sp.pi * gamma
    target = sp.expand(sp.diff(c(r), r, 2) + sp.diff(c(r), r) / r - c(r) / r**2 - kq**2 * c(r))
    assert sp.simplify(ode - target) == 0, "separation of variables does not give the Bessel ODE"

    n, d = basis_invariance()
    assert n == 0 and d == 0, "Neumann solution depends on the basis"
    T, det = jy_to_ik_transform()
    assert sp.simplify(det + 2 / sp.pi) == 0

    # c_0: Eq. (44), the ODE at κ = 0, both BCs, c_0(1)
    f0 = c0()
    assert sp.simplify(f0 - (alpha**2 / r + r) / (alpha**2 - 1)) == 0
    assert sp.simplify(bessel_ode(f0, 0)) == 0
    assert sp.simplify(sp.diff(f0, r).subs(r, 1) + 1) == 0 and sp.simplify(sp.diff(f0, r).subs(r, alpha)) == 0
    assert sp.simplify(f0.subs(r, 1) - (alpha**2 + 1) / (alpha**2 - 1)) == 0

    # each basis function solves the ODE (J/Y at k = iκ, I/K at κ)
    for U in (sp.besseli(1, kappa * r), sp.besselk(1, kappa * r),
              sp.besselj(1, sp.I * kappa * r), sp.bessely(1, sp.I * kappa * r)):
        assert sp.simplify(sp.besselsimp(bessel_ode(U))) == 0
    # derivative identities used
    xx = sp.Symbol("x", positive=True)
    assert sp.simplify(sp.besselsimp(sp.diff(sp.besseli(1, xx), xx) - _dI1(xx))) == 0
    assert sp.simplify(sp.besselsimp(sp.diff(sp.besselk(1, xx), xx) - _dK1(xx))) == 0

    # c_q: BCs symbolically (the ODE holds termwise), J/Y = I/K and scaled = unscaled numerically
    cq = cq_IK(kappa, Delta)
    dcq = sp.diff(cq, r)
    assert sp.simplify(sp.besselsimp(dcq.subs(r, 1) + Delta)) == 0
    assert sp.simplify(sp.besselsimp(dcq.subs(r, alpha))) == 0
    assert sp.simplify(sp.besselsimp(bessel_ode(cq))) == 0

    cs, _ = scaled(*unit_IK(kappa, -Delta, 0))
    cs1, _ = scaled(*unit_IK(kappa, -Delta, 0), at_r=1)
    with mpmath.workdps(40):
        for kv, av, rv in ((mpmath.mpf("0.7"), mpmath.mpf(2), mpmath.mpf("1.3")),
                           (mpmath.mpf(3), mpmath.mpf("1.2"), mpmath.mpf("1.1"))):
            sub = {kappa: kv, alpha: av, r: rv, Delta: 2}
            ref = sp.N(cq.subs(sub), 40)
            jy = sp.N(cq_JY(sp.I * kappa).subs(sub), 40)
            sc = sp.N(to_unscaled(cs).subs(sub), 40)
            assert abs(complex(jy - ref)) < 1e-30 and abs(sc - ref) < 1e-30
            sub1 = {kappa: kv, alpha: av, Delta: 2}
            assert abs(sp.N(to_unscaled(cs1).subs(sub1), 40) - sp.N(cq.subs(r, 1).subs(sub1), 40)) < 1e-30
        # J/Y identities of jy_to_ik_transform
        x = mpmath.mpf("1.7")
        assert abs(mpmath.besselj(1, 1j * x) - 1j * mpmath.besseli(1, x)) < 1e-35
        assert abs(mpmath.bessely(1, 1j * x) - (-mpmath.besseli(1, x) + 2j / mpmath.pi * mpmath.besselk(1, x))) < 1e-35

    # asymptotics: g_j against mpmath at κ = 60 (truncated at the smallest term)
    g = asymptotic_coefficients()
    with mpmath.workdps(50):
        kv = mpmath.mpf(60)
        exact = mpmath.besselk(1, kv) / (kv * mpmath.besselk(0, kv) + mpmath.besselk(1, kv))
        approx = sum(mpmath.mpf(gj.p) / gj.q / kv ** (j + 1) for j, gj in enumerate(g))
        assert abs(approx / exact - 1) < mpmath.mpf(10) ** -40, "asymptotic expansion of c_q(1) is wrong"
    assert g[0] == 1 and g[1] == -sp.Rational(1, 2)

    return True


def generate():
    """Run the checks and return the kernels printed into ``fsilib/_generated/potential.py``."""
    checks()
    kq = q * sp.pi * gamma
    cs, _ = scaled(*unit_IK(kappa, -2, 0))
    cs1, _ = scaled(*unit_IK(kappa, -2, 0), at_r=1)
    g = asymptotic_coefficients()
    kernels = [
        Kernel("c0", (r, alpha), c0(),
               "c_0(r) = (alpha**2/r + r)/(alpha**2 - 1), Eq. (44) (q = 0, Delta_0 = 1)."),
        Kernel("cq", (r, q, alpha, gamma), cs.subs(kappa, kq),
               "c_q(r) for q >= 1, Eq. (45) rewritten with I_1, K_1 of kappa = q*pi*gamma in exponentially\n"
               "scaled form (only decaying exponentials): c_q'(1) = -2, c_q'(alpha) = 0. Broadcasts over r, q."),
        Kernel("cq1", (q, alpha, gamma), cs1.subs(kappa, kq),
               "c_q = c_q(1) for q >= 1 (the added-mass coefficient of Eq. 46), scaled form."),
        Kernel("asymptotic_g", (), sp.Tuple(*g),
               "(g_1, ..., g_J): c_q(1) = Delta_q * sum_j g_j kappa**(-j) + O(exp(-2 kappa (alpha - 1))),\n"
               "kappa = q pi gamma -> infinity; g = K_1/(kappa K_0 + K_1) from the Hankel expansions."),
    ]
    return ("Potential flow kernels c_q(r) (paper Eqs. 44-46), derived in derivations/potential.py.", kernels)
