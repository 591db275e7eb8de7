"""The clamped-free beam *in vacuo* (paper §2, Eqs. 1–9), derived in SymPy.

Steps (each a function returning SymPy objects; :func:`generate` asserts every check):

1. :func:`general_solution`, :func:`boundary_matrix`, :func:`characteristic_equation` — the general
   solution of φ'''' = λ⁴φ (Eq. 5) and the four clamped-free conditions (Eqs. 2, 5) give a 4×4
   homogeneous system whose determinant is 2λ⁶ (1 + cos λ cosh λ).
2. :func:`mode_shape_eq6` — Eq. (6), σ = (cos λ + cosh λ)/(sin λ + sinh λ); it satisfies the ODE and
   φ(0) = φ'(0) = φ''(1) = 0 identically and φ'''(1) = 0 by the characteristic equation.
3. :func:`mode_shape_stable` — the same function written with decaying exponentials only:
   cosh(λz) − σ sinh(λz) = a e^{λ(z−1)} + b e^{−λz} with

       a = (1 − σ) e^{λ}/2 = (sin λ − cos λ − e^{−λ}) / D,   b = (1 + σ)/2 = (1 + (sin λ + cos λ) e^{−λ}) / D,
       σ = (1 + e^{−2λ} + 2 cos λ e^{−λ}) / D,               D = 1 − e^{−2λ} + 2 sin λ e^{−λ},

   (sinh λ − cosh λ = −e^{−λ} removes the cancellation in 1 − σ, which is O(e^{−λ})), an identity in λ.
4. :func:`normalisation` — ∫₀¹ φ² dz = 1 (Eq. 7) modulo the characteristic equation.
5. :func:`projection` — φ_m^q = ∫₀¹ φ_m cos(qπz) dz (Eq. 9). For integer q (sin qπ = 0,
   cos qπ = (−1)^q) and with the characteristic equation,

       φ_m^q = (−1)^q E_m(k) + O_m(k),   k = qπ,
       E_m(k) = 2 λ τ k² / (k⁴ − λ⁴),    O_m(k) = 2 σ λ³ / (λ⁴ − k⁴),
       τ = sinh λ − σ cosh λ = sin λ + σ cos λ = sin λ sinh λ / (sin λ + sinh λ)   (char. eq.),

   and φ_m^0 = 2σ/λ. For k > λ: E = Σ_j 2τλ^{4j+1} k^{−4j−2}, O = −Σ_j 2σλ^{4j+3} k^{−4j−4}.
6. :func:`eigenvalue_asymptotics` — λ_n = λ⁰ + 2ε e^{−λ⁰} − 4 e^{−2λ⁰} + O(e^{−3λ⁰}),
   λ⁰ = π/2 + π(n−1), ε = (−1)^{n+1}.

The printed kernels (``fsilib/_generated/beam.py``) are listed in :func:`generate`.
"""
from __future__ import annotations

import sympy as sp

from derivations.codegen import Kernel

lam = sp.Symbol("lam", positive=True)  # λ (lambda_n), printed as `lam`
z = sp.Symbol("z", real=True)
k = sp.Symbol("k", positive=True)  # k = qπ
j = sp.Symbol("j", integer=True, nonnegative=True)
sigma = sp.Symbol("sigma", real=True)
tau = sp.Symbol("tau", real=True)
parity = sp.Symbol("p", real=True)  # (−1)^q

# placeholders for the trigonometric / hyperbolic functions of λ (polynomial reduction)
_c, _s, _C, _S = sp.symbols("c s C S", real=True)
_TRIG = {sp.cos(lam): _c, sp.sin(lam): _s, sp.cosh(lam): _C, sp.sinh(lam): _S}


# ---------------------------------------------------------------------------------------------
# 1. characteristic equation
def general_solution():
    """φ(z) = A cosh λz + B sinh λz + C cos λz + D sin λz and its coefficients (A, B, C, D)."""
    A, B, C, D = sp.symbols("A B C D")
    phi = A * sp.cosh(lam * z) + B * sp.sinh(lam * z) + C * sp.cos(lam * z) + D * sp.sin(lam * z)
    return phi, (A, B, C, D)


def boundary_conditions(phi):
    """The four clamped-free conditions of Eqs. (2)/(5): φ(0), φ'(0), φ''(1), φ'''(1)."""
    return [phi.subs(z, 0), sp.diff(phi, z).subs(z, 0), sp.diff(phi, z, 2).subs(z, 1),
            sp.diff(phi, z, 3).subs(z, 1)]


def boundary_matrix():
    """The 4×4 matrix of the homogeneous system for (A, B, C, D)."""
    phi, coeffs = general_solution()
    rows = boundary_conditions(phi)
    return sp.Matrix([[sp.diff(r, v) for v in coeffs] for r in rows])


def characteristic_function():
    """f(λ) = 1 + cos λ cosh λ (its zeros are the eigenvalues λ_n)."""
    return 1 + sp.cos(lam) * sp.cosh(lam)


def characteristic_equation():
    """(det, factor): det of :func:`boundary_matrix` = factor · (1 + cos λ cosh λ)."""
    det = sp.expand(boundary_matrix().det())
    factor = sp.simplify(det / characteristic_function())
    return det, factor


def characteristic_scaled():
    """g(λ) = f(λ)/cosh λ = cos λ + sech λ, with sech λ = 2e^{−λ}/(1 + e^{−2λ}): bounded, same zeros."""
    e = sp.exp(-lam)
    return sp.cos(lam) + 2 * e / (1 + e**2)


# ---------------------------------------------------------------------------------------------
# 2. mode shape of Eq. (6)
def sigma_eq6():
    """σ_n of Eq. (6) as printed: (cos λ + cosh λ)/(sin λ + sinh λ)."""
    return (sp.cos(lam) + sp.cosh(lam)) / (sp.sin(lam) + sp.sinh(lam))


def mode_shape_eq6():
    """Eq. (6) as printed (cancels catastrophically in double precision for λ ≳ 10)."""
    s = sigma_eq6()
    return sp.cosh(lam * z) - sp.cos(lam * z) + s * (sp.sin(lam * z) - sp.sinh(lam * z))


def reduce_char(expr):
    """Remainder of numer(expr) modulo ⟨c²+s²−1, C²−S²−1, 1+cC⟩ (c = cos λ, …, C = cosh λ).

    Zero means expr vanishes whenever λ is a root of the characteristic equation.
    """
    e = sp.expand_trig(sp.sympify(expr)).subs(_TRIG)
    num = sp.numer(sp.together(e))
    G = sp.groebner([_c**2 + _s**2 - 1, _C**2 - _S**2 - 1, 1 + _c * _C], _S, _s, _C, _c, order="lex")
    _, rem = sp.reduced(sp.expand(num), list(G.exprs), _S, _s, _C, _c, order="lex")
    return sp.expand(rem)


def mode_shape_checks():
    """Residuals (all zero): ODE, φ(0), φ'(0), φ''(1) identically; φ'''(1) modulo the char. eq."""
    phi = mode_shape_eq6()
    ode = sp.simplify(sp.diff(phi, z, 4) - lam**4 * phi)
    bc = boundary_conditions(phi)
    return {"ode": ode, "phi(0)": sp.simplify(bc[0]), "phi'(0)": sp.simplify(bc[1]),
            "phi''(1)": sp.simplify(bc[2]), "phi'''(1) mod char": reduce_char(bc[3])}


# ---------------------------------------------------------------------------------------------
# 3. stable rewrite
def stable_coefficients():
    """{D, sigma, a, b}: σ = (1+e²+2ce)/D, a = (1−σ)e^{λ}/2, b = (1+σ)/2 with e = e^{−λ}."""
    e = sp.exp(-lam)
    D = 1 - e**2 + 2 * sp.sin(lam) * e
    return {"D": D,
            "sigma": (1 + e**2 + 2 * sp.cos(lam) * e) / D,
            "a": (sp.sin(lam) - sp.cos(lam) - e) / D,
            "b": (1 + (sp.sin(lam) + sp.cos(lam)) * e) / D}


def mode_shape_stable(derivative=0):
    """φ_n^{(derivative)}(z) with decaying exponentials only: a e^{λ(z−1)} + b e^{−λz} − cos λz + σ sin λz."""
    co = stable_coefficients()
    phi = co["a"] * sp.exp(lam * (z - 1)) + co["b"] * sp.exp(-lam * z) - sp.cos(lam * z) \
        + co["sigma"] * sp.sin(lam * z)
    return sp.diff(phi, z, derivative) if derivative else phi


def _hyperbolic_to_rational(expr):
    """Replace e^{±λ}, e^{±λz}, cosh, sinh by rational functions of X = e^{λ}, Y = e^{λz}."""
    X, Y = sp.symbols("X Y", positive=True)
    expr = expr.rewrite(sp.exp)  # only the hyperbolic functions are affected by this below
    expr = expr.replace(sp.cos, lambda a: sp.Function("COS")(a)).replace(sp.sin, lambda a: sp.Function("SIN")(a))
    expr = sp.powsimp(sp.expand(expr, power_exp=True, mul=False, multinomial=False))
    expr = expr.subs({sp.exp(lam * z): Y, sp.exp(-lam * z): 1 / Y, sp.exp(lam): X, sp.exp(-lam): 1 / X})
    expr = expr.replace(sp.exp, lambda a: sp.exp(sp.expand(a)))
    expr = expr.subs({sp.exp(lam * z - lam): Y / X, sp.exp(lam - lam * z): X / Y})
    return expr


def stable_equals_eq6(derivative=0):
    """Difference between the stable form and Eq. (6) (derivative `derivative`), as a rational function: 0."""
    diff = mode_shape_stable(derivative) - sp.diff(mode_shape_eq6(), z, derivative)
    return sp.cancel(_hyperbolic_to_rational(diff))


def tau_stable():
    """τ = sin λ sinh λ/(sin λ + sinh λ) = sin λ/(1 + sin λ/sinh λ), sin λ/sinh λ = 2 sin λ e^{−λ}/(1 − e^{−2λ})."""
    e = sp.exp(-lam)
    return sp.sin(lam) / (1 + 2 * sp.sin(lam) * e / (1 - e**2))


def tau_checks():
    """τ = sinh λ − σ cosh λ = sin λ + σ cos λ (char. eq.), and the stable τ equals sin λ sinh λ/(sin λ + sinh λ)."""
    s = sigma_eq6()
    t = sp.sin(lam) * sp.sinh(lam) / (sp.sin(lam) + sp.sinh(lam))
    return {"sinh-sigma*cosh": reduce_char(sp.sinh(lam) - s * sp.cosh(lam) - t),
            "sin+sigma*cos": reduce_char(sp.sin(lam) + s * sp.cos(lam) - t),
            "stable tau": sp.cancel(_hyperbolic_to_rational(tau_stable() - t)),
            "stable sigma": sp.cancel(_hyperbolic_to_rational(stable_coefficients()["sigma"] - s)),
            "tip phi(1) = 2(-1)^(n+1) <=> phi(1)^2 = 4": reduce_char(mode_shape_eq6().subs(z, 1) ** 2 - 4)}


# ---------------------------------------------------------------------------------------------
# 4. normalisation (Eq. 7)
def normalisation():
    """∫₀¹ φ² dz − 1 reduced modulo the characteristic equation (0: Eq. 6 is already normalised)."""
    integral = sp.integrate(sp.expand(mode_shape_eq6() ** 2), (z, 0, 1))
    return integral, reduce_char(integral - 1)


# ---------------------------------------------------------------------------------------------
# 5. projections on cos(qπz) (Eq. 9)
def projection_raw():
    """∫₀¹ φ cos(kz) dz for real k (SymPy's integral of Eq. 6)."""
    return sp.integrate(mode_shape_eq6() * sp.cos(k * z), (z, 0, 1), conds="none")


def projection_parts_symbolic():
    """(E, O) of φ^q = p E(k) + O(k), p = (−1)^q, from the raw integral with sin k = 0, cos k = p."""
    raw = sp.expand(projection_raw().subs({sp.sin(k): 0, sp.cos(k): parity}))
    even = raw.coeff(parity, 1)
    odd = raw.coeff(parity, 0)
    assert sp.expand(raw - parity * even - odd) == 0
    return even, odd


def projection_closed_form():
    """(E(λ, τ, k), O(λ, σ, k), φ⁰(λ, σ)) — the simplified closed forms of Eq. (9)."""
    even = 2 * lam * tau * k**2 / (k**4 - lam**4)
    odd = 2 * sigma * lam**3 / (lam**4 - k**4)
    return even, odd, 2 * sigma / lam


def projection_checks():
    """Residuals (all zero) of the closed forms against the raw integrals, modulo the char. eq."""
    even_raw, odd_raw = projection_parts_symbolic()
    even, odd, p0 = projection_closed_form()
    s = sigma_eq6()
    t = sp.sin(lam) * sp.sinh(lam) / (sp.sin(lam) + sp.sinh(lam))
    q0 = sp.integrate(mode_shape_eq6(), (z, 0, 1))
    return {"E": reduce_char(even_raw - even.subs(tau, t)),
            "O": sp.cancel(odd_raw - odd.subs(sigma, s)),
            "q=0": reduce_char(q0 - p0.subs(sigma, s)),
            "q=0 from general k": sp.simplify((even + odd).subs(k, 0) - p0)}


def projection_tail_series(order=4):
    """Expansions of E and O in 1/k (k > λ) against the general terms 2τλ^{4j+1}/k^{4j+2}, −2σλ^{4j+3}/k^{4j+4}."""
    even, odd, _ = projection_closed_form()
    u = sp.Symbol("u", positive=True)  # u = 1/k
    se = sp.series(even.subs(k, 1 / u), u, 0, 4 * order + 2).removeO()
    so = sp.series(odd.subs(k, 1 / u), u, 0, 4 * order + 4).removeO()
    ge = sum(even_coefficient().subs(j, i) * u ** (4 * i + 2) for i in range(order))
    go = sum(odd_coefficient().subs(j, i) * u ** (4 * i + 4) for i in range(order))
    return sp.expand(se - ge), sp.expand(so - go)


def even_coefficient():
    """a_j = 2τλ^{4j+1}: E(k) = Σ_j a_j k^{−(4j+2)} for k > λ."""
    return 2 * tau * lam ** (4 * j + 1)


def odd_coefficient():
    """b_j = −2σλ^{4j+3}: O(k) = Σ_j b_j k^{−(4j+4)} for k > λ."""
    return -2 * sigma * lam ** (4 * j + 3)


# ---------------------------------------------------------------------------------------------
# 6. eigenvalue asymptotics
def eigenvalue_asymptotics(order=3):
    """Coefficients c_1..c_order of λ_n − λ⁰ = Σ c_i u^i, u = e^{−λ⁰} (ε = (−1)^{n+1}, ε² = 1).

    With λ = λ⁰ + δ, cos λ = −ε sin δ, so 1 + cos λ cosh λ = 0 reads sin δ (e^{δ} + u² e^{−δ}) = 2εu.
    """
    u, eps = sp.symbols("u epsilon", real=True)
    cs = sp.symbols(f"c1:{order + 1}")
    delta = sum(c * u ** (i + 1) for i, c in enumerate(cs))
    eq = sp.series(sp.sin(delta) * (sp.exp(delta) + u**2 * sp.exp(-delta)) - 2 * eps * u, u, 0, order + 1).removeO()
    sol = {}
    for i in range(1, order + 1):
        coeff = sp.expand(sp.expand(eq).coeff(u, i).subs(sol))
        ci = sp.solve(coeff, cs[i - 1])[0]
        sol[cs[i - 1]] = sp.expand(ci).subs(eps**2, 1)
    return [sp.expand(sol[c]).subs({eps**3: eps, eps**2: 1}) for c in cs], u, eps


def eigenvalue_guess():
    """λ⁰ + 2εe^{−λ⁰} − 4e^{−2λ⁰} (two terms of :func:`eigenvalue_asymptotics`): the Newton start."""
    lam0, eps = sp.symbols("lam0 eps", real=True)
    (c1, c2, *_), u, e = eigenvalue_asymptotics(2)
    u0 = sp.exp(-lam0)
    return lam0 + (c1 * u0 + c2 * u0**2).subs(e, eps), (lam0, eps)


# ---------------------------------------------------------------------------------------------
def generate():
    """Run every check (assert) and return the kernels printed into fsilib/_generated/beam.py."""
    # the reduction modulo the characteristic equation is not vacuous
    assert reduce_char(sp.cos(lam)) != 0 and reduce_char(sp.sinh(lam) * sp.sin(lam)) != 0
    assert reduce_char(sp.cos(lam) * sp.cosh(lam) + 1) == 0
    det, factor = characteristic_equation()
    assert factor == 2 * lam**6, factor
    for name, r in mode_shape_checks().items():
        assert r == 0, (name, r)
    for d in range(4):
        assert stable_equals_eq6(d) == 0, d
    for name, r in tau_checks().items():
        assert r == 0, (name, r)
    _, r = normalisation()
    assert r == 0, r
    for name, r in projection_checks().items():
        assert r == 0, (name, r)
    re, ro = projection_tail_series(3)
    assert re == 0 and ro == 0, (re, ro)
    cs, u, eps = eigenvalue_asymptotics(3)
    assert cs[0] == 2 * eps and cs[1] == -4, cs
    guess, guess_args = eigenvalue_guess()

    co = stable_coefficients()
    f = characteristic_function()
    g = characteristic_scaled()
    even, odd, p0 = projection_closed_form()
    kernels = [
        Kernel("char_function", (lam,), f, "f(lam) = 1 + cos(lam) cosh(lam): the characteristic equation "
               "f = 0 of the clamped-free beam (paper Eqs. 2, 5, 6)."),
        Kernel("char_derivative", (lam,), sp.diff(f, lam), "f'(lam) = d/dlam [1 + cos(lam) cosh(lam)]."),
        Kernel("char_scaled", (lam,), g, "g(lam) = cos(lam) + sech(lam) = f(lam)/cosh(lam): same zeros as "
               "1 + cos cosh = 0, bounded (Newton iteration for lambda_n)."),
        Kernel("char_scaled_derivative", (lam,), sp.diff(g, lam), "g'(lam), derivative of cos(lam) + sech(lam)."),
        Kernel("eigenvalue_guess", guess_args, guess, "lambda_n ~ lam0 + 2 eps e^{-lam0} - 4 e^{-2 lam0}, "
               "lam0 = pi/2 + pi (n-1), eps = (-1)^(n+1): asymptotics of 1 + cos cosh = 0 (Newton start)."),
        Kernel("sigma", (lam,), co["sigma"], "sigma_n = (cos lam + cosh lam)/(sin lam + sinh lam) of Eq. (6), "
               "written with e^{-lam} only (no overflow, no cancellation)."),
        Kernel("tau", (lam,), tau_stable(), "tau_n = sinh lam - sigma cosh lam = sin lam sinh lam/(sin lam + "
               "sinh lam) (characteristic equation used), written with e^{-lam} only."),
    ]
    for d in range(4):
        kernels.append(Kernel(f"mode_shape_d{d}", (lam, z), mode_shape_stable(d),
                              f"d^{d}/dz^{d} of the mode shape phi_n(z) of Eq. (6), stable form: "
                              "a e^{lam(z-1)} + b e^{-lam z} - cos(lam z) + sigma sin(lam z) with a, b, sigma "
                              "written with decaying exponentials only."))
    kernels += [
        Kernel("mode_shape_eq6", (lam, z), mode_shape_eq6(), "Eq. (6) as printed: cosh - cos + sigma (sin - sinh). "
               "Cancels catastrophically in double precision for lam >~ 10; for comparison only."),
        Kernel("phi0", (lam, sigma), p0, "phi_n^0 = int_0^1 phi_n dz = 2 sigma_n/lambda_n (Eq. 9, q = 0)."),
        Kernel("projection_even", (lam, tau, k), even, "E_m(k) = 2 lam tau k^2/(k^4 - lam^4): the part of "
               "phi_m^q (Eq. 9) multiplying (-1)^q, k = q pi. Arithmetic only: broadcasts over arrays."),
        Kernel("projection_odd", (lam, sigma, k), odd, "O_m(k) = 2 sigma lam^3/(lam^4 - k^4): the part of "
               "phi_m^q (Eq. 9) without (-1)^q, k = q pi. Arithmetic only: broadcasts over arrays."),
        Kernel("even_coefficient", (lam, tau, j), even_coefficient(), "a_j = 2 tau lam^(4j+1): "
               "E_m(k) = sum_j a_j k^-(4j+2) for k > lam (large-q tail of Eq. 9)."),
        Kernel("odd_coefficient", (lam, sigma, j), odd_coefficient(), "b_j = -2 sigma lam^(4j+3): "
               "O_m(k) = sum_j b_j k^-(4j+4) for k > lam (large-q tail of Eq. 9)."),
    ]
    description = ("Clamped-free beam in vacuo (paper section 2, Eqs. 1-9): characteristic equation, "
                   "stable mode shapes, projections phi_m^q. Derived in derivations/beam.py.")
    return description, kernels
