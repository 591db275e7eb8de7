"""The viscous boundary layer on the beam (paper §3.2.3 and §4.3, Eqs. 27–32 and 48–56).

Steps (each function asserts its result):

1. :func:`cylindrical_equations` — the r-, θ-momentum and continuity of Eq. (22) in cylindrical
   coordinates, computed with ``sympy.vector`` (vector Laplacian ∇²u = ∇(∇·u) − ∇×∇×u with the
   Lamé coefficients of the cylindrical system).
2. :func:`inner_equations` — the inner variable η = β^{1/2}(r − 1) and the inner expansion (29)
   substituted; orders of δ = β^{−1/2} collected → Eq. (30); matching the pressure with the outer
   θ-momentum of Eq. (28) at r = 1 → the boundary-layer equation (31).
3. :func:`laplace_solution` — Eq. (31) in the Laplace domain (zero initial state) solved by
   ``dsolve`` in η with the no-slip and matching conditions (32) → Eq. (49).
4. :func:`composite_solution` — outer (48) + inner (49) − common part, the impulse response
   Q̂_m(s) and its inverse with erfc (Eqs. 50–51); the pair e^{−η√s}/s ↔ erfc(η/(2√t)).
5. :func:`modal_forces` — the wall shear and the pressure integrated over θ (Eq. 52) and projected
   on φ_n (Eq. 53): which part of the factor 2 is shear, which is pressure (see below), and the
   kernels of Eqs. (54)–(56).

Where the factor 2 comes from
-----------------------------
*Shear*: β⁻¹∂u_θ/∂r|_{r=1} = β^{−1/2}∂ū_θ⁰/∂η|_{η=0} gives exactly (δ_nm + A_nm)/√(βs).
*Pressure*: integrating by parts in θ, −∫p cosθ dθ = ∫∂p/∂θ sinθ dθ, and ∂p/∂θ comes from the
θ-momentum. At O(1) the θ-momentum of the layer (30) returns the potential pressure (Eq. 46). At
O(β^{−1/2}) the pressure is constant across the layer (the r-momentum at that order) and equals
that of the outer correction flow u₀¹ (Eq. 27) driven by the *displacement* of the layer (the
radial velocity its continuity equation pushes out, −(1/√s)∂D_θ/∂θ). For the cylinder in an
unbounded fluid (c₀ = 1) this pressure equals the shear — the factor 2 (= 1 shear + 1 pressure)
of Eq. (53), and the sum reproduces the large-β expansion of Stokes' exact solution
Ĉ = 1 + 4K₁(λ)/(λK₀(λ)), λ = √(βs) (:func:`stokes_cylinder`).
In the confined annulus (strip limit, q = 0) the same construction gives a displacement pressure
c₀(1 + c₀)/√(βs) instead of (1 + c₀)/√(βs) (:func:`displacement_pressure_strip`), and the
outer wall's layer — neglected by the paper, but of the same order β^{−1/2} — adds
4α/(α² − 1)²/√(βs): in all κ/√(βs) with κ = 4α(α³ + 1)/(α² − 1)² (8 at α = 2) against the paper's
2(1 + c₀) = 4α²/(α² − 1) (16/3 at α = 2). The exact 2-D Stokes solution of the annulus
(:func:`stokes_annulus`, Bessel I₁/K₁) confirms κ = 4α(α³ + 1)/(α² − 1)². The paper's Eqs. (55)–(56)
keep the unbounded-fluid closure "pressure part = shear part" and one wall (exact as α → ∞).
The library implements the paper's kernels; the difference is documented, not hidden.

Applying the θ-momentum at the wall to ū_θ⁰ alone (dropping ū_θ¹) would instead give
−(shear) at O(β^{−1/2}) from the curvature term β⁻¹(1/r)∂u_θ/∂r: the O(β^{−1/2}) wall pressure
gradient is ∂p̄¹/∂θ = ∂²ū_θ¹/∂η² + ∂ū_θ⁰/∂η at η = 0 and needs ū_θ¹ — hence the outer route.
"""
from __future__ import annotations

import mpmath
import sympy as sp
from sympy.vector import CoordSys3D, curl, divergence, gradient

from derivations.codegen import Kernel

__all__ = [
    "r", "theta", "z", "t", "s", "eta", "delta", "beta", "alpha",
    "cylindrical_equations", "inner_equations", "laplace_solution", "composite_solution",
    "transform_pair", "modal_forces", "displacement_pressure_strip", "stokes_cylinder", "stokes_annulus",
    "kernels", "check_all", "generate",
]

r, theta, z, t = sp.symbols("r theta z t", real=True)
s, eta, delta, beta, alpha = sp.symbols("s eta delta beta alpha", positive=True)
#: modal symbols: φ_m(z), G_m(z) = Σ_q φ_m^q c_q(1) cos(qπz) (the outer potential velocity factor at
#: r = 1, Eq. 48), G_m(r, z) = Σ_q φ_m^q c_q(r) cos(qπz); V_i, V_m = transforms of ẋ_i, ẋ_m
phi_m, G_m, V_i, V_m = sp.symbols("varphi_m G_m V_i V_m")
G_mr = sp.Function("G_m")(r)
#: projections on φ_n: ∫φ_n φ_m dz = δ_nm (Eq. 7), ∫φ_n G_m dz = Σ_q φ_m^q φ_n^q c_q = A_nm (Eq. 46)
d_nm, A_nm, phi_n0 = sp.symbols("delta_nm A_nm varphi_n^0")

_C = CoordSys3D("C", transformation="cylindrical", variable_names=("r", "theta", "z"))
_to_plain = {_C.r: r, _C.theta: theta, _C.z: z}


def _project(expr):
    """∫_0^1 (·) φ_n dz of an expression linear in φ_m(z), G_m(z) and the z-independent V_i."""
    expr = sp.expand(expr)
    return sp.expand(expr.coeff(phi_m) * d_nm + expr.coeff(G_m) * A_nm
                     + expr.subs({phi_m: 0, G_m: 0}) * phi_n0)


# ----------------------------------------------------------------------------- step 1
def cylindrical_equations():
    """Continuity, r- and θ-momentum of Eq. (22) in cylindrical coordinates (residuals = 0).

    ∂u/∂t + ∇p − β⁻¹∇²u with ∇²u = ∇(∇·u) − ∇×(∇×u) evaluated by sympy.vector.
    Returns (u_r, u_θ, u_z, p) as functions of (r, θ, z, t) and the residuals.
    """
    f = {n: sp.Function(n)(_C.r, _C.theta, _C.z, t) for n in ("u_r", "u_theta", "u_z", "p")}
    u = f["u_r"] * _C.i + f["u_theta"] * _C.j + f["u_z"] * _C.k
    lap = gradient(divergence(u)) - curl(curl(u))
    res = sp.diff(f["u_r"], t) * _C.i + sp.diff(f["u_theta"], t) * _C.j + sp.diff(f["u_z"], t) * _C.k \
        + gradient(f["p"]) - lap / beta
    out = {
        "continuity": divergence(u).xreplace(_to_plain),
        "r": sp.expand(res.dot(_C.i)).xreplace(_to_plain),
        "theta": sp.expand(res.dot(_C.j)).xreplace(_to_plain),
    }
    ur, ut, uz, p = (sp.Function(n)(r, theta, z, t) for n in ("u_r", "u_theta", "u_z", "p"))
    # the textbook θ-component: ∂u_θ/∂t + (1/r)∂p/∂θ − β⁻¹(∇²u_θ − u_θ/r² + (2/r²)∂u_r/∂θ)
    scal_lap = lambda g: sp.diff(g, r, 2) + sp.diff(g, r) / r + sp.diff(g, theta, 2) / r**2 + sp.diff(g, z, 2)
    textbook = sp.diff(ut, t) + sp.diff(p, theta) / r - (scal_lap(ut) - ut / r**2 + 2 * sp.diff(ur, theta) / r**2) / beta
    assert sp.simplify(out["theta"] - textbook) == 0
    out["fields"] = (ur, ut, uz, p)
    return out


# ----------------------------------------------------------------------------- step 2
def inner_equations():
    """Inner variable η = β^{1/2}(r − 1) and expansion (29) → Eqs. (30) and (31).

    δ = β^{−1/2}. Inner fields: u_r = ū_η⁰ + δū_η¹ (the paper's (29) sets ū_η⁰ = 0; continuity at
    O(δ⁻¹) shows it is independent of η, i.e. it is the wall's normal velocity, and it does not enter
    Eqs. 30–31), u_θ = ū_θ⁰ + δū_θ¹, u_z = ū_z⁰ + δū_z¹, p = p̄⁰ + δp̄¹.
    """
    eqs = cylindrical_equations()
    ur, ut, uz, p = eqs["fields"]
    args = (eta, theta, z, t)
    F = {n: sp.Function(n)(*args) for n in ("ubar_eta0", "ubar_eta1", "ubar_theta0", "ubar_theta1",
                                            "ubar_z0", "ubar_z1", "pbar0", "pbar1")}

    def inner(f0, f1):
        return sp.Lambda((r, theta, z, t), (f0 + delta * f1).subs(eta, (r - 1) / delta))

    subs = {
        ur.func: inner(F["ubar_eta0"], F["ubar_eta1"]),
        ut.func: inner(F["ubar_theta0"], F["ubar_theta1"]),
        uz.func: inner(F["ubar_z0"], F["ubar_z1"]),
        p.func: inner(F["pbar0"], F["pbar1"]),
    }

    def to_inner(e):
        e = e.subs(beta, delta**-2).subs(subs).doit()
        return sp.expand(sp.series(e.subs(r, 1 + delta * eta).doit(), delta, 0, 1).removeO())

    cont, rmom, tmom = (to_inner(eqs[k]) for k in ("continuity", "r", "theta"))
    # r-momentum, order δ^-1: ∂p̄⁰/∂η = 0 (first of Eq. 30)
    r_m1 = rmom.coeff(delta, -1)
    assert sp.simplify(r_m1 - sp.diff(F["pbar0"], eta)) == 0
    # continuity, order δ^-1: ∂ū_η⁰/∂η = 0
    assert sp.simplify(cont.coeff(delta, -1) - sp.diff(F["ubar_eta0"], eta)) == 0
    # θ-momentum, order δ^0: ∂ū_θ⁰/∂t = −∂p̄⁰/∂θ + ∂²ū_θ⁰/∂η² (second of Eq. 30)
    t_0 = tmom.coeff(delta, 0)
    eq30 = sp.diff(F["ubar_theta0"], t) + sp.diff(F["pbar0"], theta) - sp.diff(F["ubar_theta0"], eta, 2)
    assert sp.simplify(t_0 - eq30) == 0, t_0
    # outer θ-momentum of Eq. (28) at r = 1: ∂u_θ⁰/∂t = −∂p⁰/∂θ; matching p̄⁰ = p⁰|_{r=1}
    u_out = sp.Function("u_theta00")(theta, z, t)  # u_{θ,0}^0 at r = 1
    dp_dtheta = -sp.diff(u_out, t)
    eq31_lhs = sp.diff(F["ubar_theta0"], t) - sp.diff(F["ubar_theta0"], eta, 2)
    eq31 = sp.Eq(eq31_lhs, sp.diff(u_out, t))
    assert sp.simplify(eq30.subs(sp.Derivative(F["pbar0"], theta), dp_dtheta) - (eq31.lhs - eq31.rhs)) == 0
    # continuity at O(1) (the displacement effect used in displacement_pressure_strip)
    c_0 = cont.coeff(delta, 0)
    return {"fields": F, "r_order_m1": r_m1, "theta_order_0": t_0, "continuity_order_0": c_0,
            "continuity_order_m1": cont.coeff(delta, -1),
            "eq30": (sp.Eq(sp.diff(F["pbar0"], eta), 0),
                     sp.Eq(sp.diff(F["ubar_theta0"], t), -sp.diff(F["pbar0"], theta) + sp.diff(F["ubar_theta0"], eta, 2))),
            "eq31": eq31, "outer": u_out}


# ----------------------------------------------------------------------------- step 3
def outer_velocity_at_wall():
    """u_{θ,0}^0 at r = 1 (Eq. 48) for the imposed motion V_i and one mode m (linearity)."""
    return -(V_i - G_m * V_m) * sp.sin(theta)


def wall_velocity():
    """No-slip (Eq. 32): ū_θ⁰|_{η=0} = −[ẋ + ẋ_i] sinθ, with ẋ = φ_m(z) ẋ_m for one mode."""
    return -(phi_m * V_m + V_i) * sp.sin(theta)


def laplace_solution():
    """Eq. (31) in the Laplace domain, s ū − ū'' = s U (zero initial state), with Eq. (32) → Eq. (49).

    ``dsolve`` gives C₁e^{−η√s} + C₂e^{η√s} + U; matching (ū → U as η → ∞, Re √s > 0) kills C₂,
    no-slip fixes C₁. Returns ū(η, s) and checks it against Eq. (49) term by term.
    """
    U = outer_velocity_at_wall()
    u = sp.Function("u")
    sol = sp.dsolve(sp.Eq(s * u(eta) - u(eta).diff(eta, 2), s * U), u(eta)).rhs
    C1, C2 = sp.symbols("C1 C2")
    assert sp.limit(sp.exp(eta * sp.sqrt(s)), eta, sp.oo) == sp.oo  # growing branch: must vanish
    sol = sol.subs(C2, 0)
    c1 = sp.solve(sp.Eq(sol.subs(eta, 0), wall_velocity()), C1)[0]
    sol = sp.expand(sol.subs(C1, c1))
    # BCs and matching, ODE
    assert sp.simplify(sol.subs(eta, 0) - wall_velocity()) == 0
    assert sp.simplify(sp.limit(sol, eta, sp.oo) - U) == 0
    assert sp.simplify(s * sol - sol.diff(eta, 2) - s * U) == 0
    E = sp.exp(-eta * sp.sqrt(s))
    eq49 = sp.sin(theta) * (-V_i + ((1 - E) * G_m - E * phi_m) * V_m)
    assert sp.simplify(sol - eq49) == 0, "not Eq. (49)"
    return sol


# ----------------------------------------------------------------------------- step 4
def transform_pair():
    """L[erfc(η/(2√t))](s) = e^{−η√s}/s (symbolic forward transform, η > 0)."""
    F = sp.laplace_transform(sp.erfc(eta / (2 * sp.sqrt(t))), t, s, noconds=True)
    target = sp.exp(-eta * sp.sqrt(s)) / s
    assert sp.simplify((F - target).rewrite(sp.exp)) == 0
    return sp.Eq(sp.Symbol(r"\mathcal{L}[\mathrm{erfc}(\eta/2\sqrt{t})]"), target)


def composite_solution():
    """Outer (48) + inner (49) − common limit; Q̂_m(s) and Q_m(t) (Eqs. 50–51).

    Returns dict with the composite Laplace-domain velocity (per unit V_m, θ-factor included),
    Q̂_m = (coefficient of V̂_m)/s (Eq. 50 convolves with ẍ_m, whose transform is s V̂_m), and the
    time-domain Q_m. Note: the outer azimuthal velocity is (1/r)∂φ/∂θ, so the potential part of
    Q_m carries c_q(r)/r (Eq. 48); Eq. (51) as printed drops the 1/r (equal at r = 1 only).
    """
    inner = laplace_solution()
    outer = -(V_i - G_mr / r * V_m) * sp.sin(theta)     # Eq. (48) with G_m(r) = Σ φ_m^q c_q(r) cos qπz
    common = outer_velocity_at_wall()                     # lim_{η→∞} inner = lim_{r→1} outer
    assert sp.simplify(sp.limit(inner, eta, sp.oo) - common) == 0
    assert sp.simplify(outer.subs(r, 1).subs(G_mr.subs(r, 1), G_m) - common) == 0
    comp = sp.expand(outer + inner - common)
    comp_r = comp.subs(eta, sp.sqrt(beta) * (r - 1))
    # no-slip at r = 1 and the potential velocity far from the wall
    assert sp.simplify(comp_r.subs(r, 1).subs(G_mr.subs(r, 1), G_m) - wall_velocity()) == 0
    h = sp.Symbol("h", positive=True)                     # r − 1 > 0, fixed while β → ∞
    far = comp_r.subs(G_mr, G_m).subs(r, 1 + h)
    assert sp.simplify(sp.limit(far, beta, sp.oo) - outer.subs(G_mr, G_m).subs(r, 1 + h)) == 0
    assert sp.simplify(comp.coeff(V_i) + sp.sin(theta)) == 0   # −sinθ ẋ_i of Eq. (50), no correction
    Qhat = sp.expand(comp.coeff(V_m) / s)
    E = sp.exp(-eta * sp.sqrt(s))
    assert sp.simplify(Qhat - sp.sin(theta) * (G_mr / r / s - (phi_m + G_m) * E / s)) == 0
    transform_pair()
    Q_time = sp.sin(theta) * (sp.Heaviside(t) * G_mr / r
                              - sp.erfc((r - 1) / 2 * sp.sqrt(beta / t)) * (phi_m + G_m))
    return {"composite": comp, "composite_r": comp_r, "Qhat": Qhat, "Q": Q_time,
            "inner_factor": E / s, "outer": outer}


# ----------------------------------------------------------------------------- step 5
def modal_forces():
    """The modal force (53) and the kernels (54)–(56), shear and pressure derived separately.

    F(z) = −(1/π)∫_0^{2π} [p₁|_{r=1} cosθ + β⁻¹∂u_θ/∂r|_{r=1} sinθ] dθ   (Eq. 52), in the Laplace
    domain, per mode m and imposed motion (A_i = s V_i, A_m = s V_m are the transforms of ẍ).
    """
    inner = laplace_solution()
    D = sp.expand(inner - outer_velocity_at_wall()).subs(eta, 0) / 1  # wall slip of the outer flow
    D = sp.expand(D)
    assert sp.simplify(D + (phi_m + G_m) * V_m * sp.sin(theta)) == 0
    A_i, A_m = sp.symbols("A_i A_m")  # transforms of ẍ_i, ẍ_m
    V = {V_i: A_i / s, V_m: A_m / s}
    # integration by parts in θ: ∫ p cosθ = [p sinθ]_0^{2π} − ∫ ∂p/∂θ sinθ; the bracket vanishes
    pf = sp.Function("p")(theta)
    assert sp.expand(sp.diff(pf * sp.sin(theta), theta) - pf * sp.cos(theta) - sp.diff(pf, theta) * sp.sin(theta)) == 0
    bracket = (pf * sp.sin(theta)).subs(theta, 2 * sp.pi) - (pf * sp.sin(theta)).subs(theta, 0)
    assert bracket == 0
    # check on a generic Fourier pressure: −(1/π)∫p cosθ = (1/π)∫∂p/∂θ sinθ
    a0, a1, b1, a2 = sp.symbols("a0 a1 b1 a2")
    pt = a0 + a1 * sp.cos(theta) + b1 * sp.sin(theta) + a2 * sp.cos(2 * theta)
    assert sp.simplify(-sp.integrate(pt * sp.cos(theta), (theta, 0, 2 * sp.pi))
                       - sp.integrate(sp.diff(pt, theta) * sp.sin(theta), (theta, 0, 2 * sp.pi))) == 0
    # --- pressure at O(1): the θ-momentum of the layer (30) at η = 0, Laplace domain
    dp0 = -(s * inner - inner.diff(eta, 2)).subs(eta, 0)        # ∂p̄⁰/∂θ
    F_p0 = sp.integrate(dp0 * sp.sin(theta), (theta, 0, 2 * sp.pi)) / sp.pi
    f_p0 = _project(sp.expand(F_p0.subs(V)))
    assert sp.simplify(f_p0 - (phi_n0 * A_i - A_nm * A_m)) == 0, "not Eq. (46)"
    # --- shear at O(β^{-1/2}): β⁻¹∂u_θ/∂r = β^{-1/2}∂ū/∂η at η = 0
    tau = inner.diff(eta).subs(eta, 0) / sp.sqrt(beta)
    F_shear = -sp.integrate(tau * sp.sin(theta), (theta, 0, 2 * sp.pi)) / sp.pi
    f_shear = _project(sp.expand(F_shear.subs(V)))
    assert sp.simplify(f_shear + (d_nm + A_nm) * A_m / sp.sqrt(beta * s)) == 0
    # --- a wrong route, for the record: the θ-momentum at the wall applied to ū⁰ alone. Its
    # O(β^{-1/2}) viscous piece is the curvature term β⁻¹(1/r)∂u_θ/∂r = β^{-1/2}∂ū⁰/∂η, which gives
    # minus the shear (it would cancel the drag): the O(β^{-1/2}) wall pressure needs ū¹.
    dp_naive = (inner.diff(eta) / sp.sqrt(beta)).subs(eta, 0)
    f_naive = _project(sp.expand((sp.integrate(dp_naive * sp.sin(theta), (theta, 0, 2 * sp.pi)) / sp.pi).subs(V)))
    assert sp.simplify(f_naive + f_shear) == 0
    # --- pressure at O(β^{-1/2}), unbounded fluid (c₀ = 1, 2-D): displacement pressure
    strip = displacement_pressure_strip()
    f_p1_unbounded = sp.limit(strip["f_pressure1"], alpha, sp.oo)
    f_shear_unbounded = sp.limit(strip["f_shear"], alpha, sp.oo)
    assert sp.simplify(f_p1_unbounded - f_shear_unbounded) == 0    # pressure half == shear half
    # the paper's closure (Eq. 53): the viscous pressure part equals the shear part
    f_p1_paper = f_shear
    f_visc = sp.expand(f_shear + f_p1_paper)
    assert sp.simplify(f_visc + 2 / sp.sqrt(beta * s) * (d_nm + A_nm) * A_m) == 0
    f_total = sp.expand(f_p0 + f_visc)
    # kernels of Eq. (36): f̂_n = Ĉ_i^n Â_i − Σ_m Ĉ_m^n Â_m
    C_i = f_total.coeff(A_i)
    C_mn = -f_total.coeff(A_m)
    assert sp.simplify(C_i - phi_n0) == 0, "Eq. (54)"
    C_nn = sp.expand(C_mn.subs(d_nm, 1))
    C_off = sp.expand(C_mn.subs(d_nm, 0))
    assert sp.simplify(C_nn - (A_nm + 2 / sp.sqrt(beta * s) * (1 + A_nm))) == 0, "Eq. (55)"
    assert sp.simplify(C_off - (1 + 2 / sp.sqrt(beta * s)) * A_nm) == 0, "Eq. (56)"
    # time domain: 2/√(βs) ↔ 2/√(πβt)
    tt = sp.Symbol("t", positive=True)
    hist = sp.inverse_laplace_transform(2 / sp.sqrt(beta * s), s, tt)
    assert sp.simplify(hist - 2 / sp.sqrt(sp.pi * beta * tt)) == 0
    back = sp.laplace_transform(2 / sp.sqrt(sp.pi * beta * tt), tt, s, noconds=True)
    assert sp.simplify(back - 2 / sp.sqrt(beta * s)) == 0
    return {"f_pressure0": f_p0, "f_shear": f_shear, "f_pressure1_paper": f_p1_paper, "f_naive_curvature": f_naive,
            "f_pressure1_unbounded": f_p1_unbounded, "f_total": f_total,
            "C_i": C_i, "C_nn": C_nn, "C_mn": C_off, "history_kernel": hist, "strip": strip}


def displacement_pressure_strip():
    """O(β^{−1/2}) pressure from the displacement of the layer, strip limit (q = 0, 2-D annulus).

    Continuity in the layer at O(1) minus the outer continuity at r = 1 gives the outflow at the
    edge of the layer T = −∫₀^∞ ∂(ū_θ⁰ − U)/∂θ dη = −(1/√s)∂D_θ/∂θ (D_θ the wall slip, z-derivatives
    dropped in the strip). The outer correction φ¹ = f(r)cosθ, ∇²φ¹ = 0, f'(1) = T̂, f'(α) = 0 is
    f = −T̂ c₀(r); its θ-momentum ∂u_θ¹/∂t = −(1/r)∂p¹/∂θ gives the pressure, integrated by parts.
    Per unit ẍ_m of a rigid strip (φ_m = 1, G_m = c₀, A = c₀) in the Laplace domain.
    """
    c0r = (alpha**2 / r + r) / (alpha**2 - 1)        # Eq. (44)
    c0 = c0r.subs(r, 1)
    assert sp.simplify(sp.diff(c0r, r).subs(r, 1) + 1) == 0 and sp.simplify(sp.diff(c0r, r).subs(r, alpha)) == 0
    assert sp.simplify(sp.diff(r * sp.diff(c0r, r), r) / r - c0r / r**2) == 0   # ∇²(c₀(r)cosθ) = 0
    Am = sp.Symbol("A_m")
    Vm = Am / s
    Dth = -(1 + c0) * Vm * sp.sin(theta)                 # wall slip for φ_m = 1, G_m = c₀
    T = -sp.integrate(sp.diff(Dth, theta) * sp.exp(-eta * sp.sqrt(s)), (eta, 0, sp.oo))
    T = sp.simplify(T)
    That = sp.simplify(T / sp.cos(theta))
    phi1 = -That * c0r * sp.cos(theta)
    assert sp.simplify(sp.diff(phi1, r).subs(r, 1) - T) == 0
    u_th1 = sp.diff(phi1, theta) / r
    dp1_dtheta = -r * s * u_th1                          # outer θ-momentum at O(β^{-1/2})
    F_p1 = sp.integrate((dp1_dtheta * sp.sin(theta)).subs(r, 1), (theta, 0, 2 * sp.pi)) / sp.pi / sp.sqrt(beta)
    F_p1 = sp.simplify(F_p1)
    tau = sp.diff(Dth * sp.exp(-eta * sp.sqrt(s)), eta).subs(eta, 0) / sp.sqrt(beta)
    F_sh = sp.simplify(-sp.integrate(tau * sp.sin(theta), (theta, 0, 2 * sp.pi)) / sp.pi)
    assert sp.simplify(F_sh + (1 + c0) * Am / sp.sqrt(beta * s)) == 0
    assert sp.simplify(F_p1 + c0 * (1 + c0) * Am / sp.sqrt(beta * s)) == 0
    paper = -(1 + c0) * Am / sp.sqrt(beta * s)
    # --- the outer wall's layer (neglected by the paper): the potential flow slips along r = α too
    U_a = sp.simplify((sp.diff(-Vm * c0r * sp.cos(theta), theta) / r).subs(r, alpha) / sp.sin(theta))
    D_a = -U_a * sp.sin(theta)                           # wall at rest minus potential flow
    # ξ = β^{1/2}(α − r): continuity gives the outer flow an extra u_r = (1/(α√s))∂D_α/∂θ at r = α
    ur_a = sp.simplify(sp.diff(D_a, theta) / (alpha * sp.sqrt(s)) / sp.cos(theta))
    Aa = sp.Symbol("A_a")
    fa = Aa * (r + 1 / r)                                # ∇²(f cosθ) = 0, f'(1) = 0
    Aa_val = sp.solve(sp.Eq(sp.diff(fa, r).subs(r, alpha), ur_a), Aa)[0]
    p_a = -s * fa.subs(Aa, Aa_val) * sp.cos(theta)       # outer θ-momentum: p¹ = −s φ¹
    F_outer_wall = sp.simplify(-sp.integrate(p_a.subs(r, 1) * sp.cos(theta), (theta, 0, 2 * sp.pi)) / sp.pi
                               / sp.sqrt(beta))
    total = sp.simplify(F_sh + F_p1 + F_outer_wall)
    kappa_both = 4 * alpha * (alpha**3 + 1) / (alpha**2 - 1) ** 2
    assert sp.simplify(total + kappa_both * Am / sp.sqrt(beta * s)) == 0
    return {"c0": c0, "f_pressure1": F_p1, "f_shear": F_sh, "paper_pressure1": paper,
            "f_outer_wall": F_outer_wall, "kappa_two_walls": kappa_both,
            "kappa_paper": sp.simplify(2 * (1 + c0)),
            "ratio_rigorous_to_paper": sp.simplify((F_sh + F_p1) / (F_sh + paper))}


def two_wall_closure():
    """The history coefficient with both walls' layers, as a factor on the paper's (strip limit).

    In the strip limit (q = 0, A = c₀) Eq. (55) gives Ĉ = c₀ + κ_paper/√(βs), κ_paper = 2(1 + c₀)
    = 4α²/(α² − 1); the inner layer's shear and displacement pressure and the outer wall's layer
    (:func:`displacement_pressure_strip`) give κ_two = 4α(α³ + 1)/(α² − 1)². The two-wall closure
    keeps the modal structure of Eqs. (55)–(56) and multiplies their history factor 2/√(βs) by
    ρ(α) = κ_two/κ_paper = (α³ + 1)/(α(α² − 1)) — exact in the strip limit, where every mode sees c₀,
    and tending to the paper's as α → ∞ (ρ → 1). It equals the paper's kernels at the Stokes number
    β/ρ².
    """
    strip = displacement_pressure_strip()
    rho = sp.simplify(strip["kappa_two_walls"] / strip["kappa_paper"])
    closed = (alpha**3 + 1) / (alpha * (alpha**2 - 1))
    assert sp.simplify(rho - closed) == 0
    assert sp.limit(closed, alpha, sp.oo) == 1 and closed.subs(alpha, 2) == sp.Rational(3, 2)
    # the paper's kernels at beta / rho^2 carry the history factor rho * 2/sqrt(beta s) (alpha = 1 + x > 1)
    x = sp.Symbol("x", positive=True)
    rho_x = closed.subs(alpha, 1 + x)
    assert sp.simplify(2 / sp.sqrt(beta / rho_x**2 * s) - rho_x * 2 / sp.sqrt(beta * s)) == 0
    return {"rho": closed, "kappa_two_walls": strip["kappa_two_walls"], "kappa_paper": strip["kappa_paper"]}


def stokes_annulus(alpha_value, lam, dps=50):
    """Exact 2-D Stokes solution for a rigid cylinder oscillating in a fixed coaxial tube (mpmath).

    ψ = f(r) sinθ, f = a r + b/r + c I₁(λr) + d K₁(λr), λ = √(βs), with f(1) = f'(1) = 1 (no-slip on
    the moving cylinder) and f(α) = f'(α) = 0 (fixed tube). The force per unit ẍ is
    Ĉ = (b − a) − f''(1)/λ² (pressure of the potential part + wall shear, as in
    :func:`stokes_cylinder`). Its large-λ form c₀ + κ/λ checks :func:`displacement_pressure_strip`:
    κ = 4α(α³ + 1)/(α² − 1)² with both walls' layers, against 2(1 + c₀) in Eq. (55)'s strip limit.
    """
    with mpmath.workdps(dps):
        a_, L = mpmath.mpf(alpha_value), mpmath.mpf(lam)
        I = lambda x: mpmath.besseli(1, x)
        K = lambda x: mpmath.besselk(1, x)
        Ip = lambda x: mpmath.besseli(0, x) - mpmath.besseli(1, x) / x
        Kp = lambda x: -mpmath.besselk(0, x) - mpmath.besselk(1, x) / x    # (mpmath ignores derivative=1 for K)
        sc, sd = I(L * a_), K(L)                          # column scaling: I₁ ~ e^{λα}, K₁ ~ e^{−λ}
        rows, rhs = [], []
        for rr, val, dval in ((mpmath.mpf(1), 1, 1), (a_, 0, 0)):
            rows.append([rr, 1 / rr, I(L * rr) / sc, K(L * rr) / sd]); rhs.append(val)
            rows.append([1, -1 / rr**2, L * Ip(L * rr) / sc, L * Kp(L * rr) / sd]); rhs.append(dval)
        a, b, c, d = mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix(rhs))
        c, d = c / sc, d / sd
        # f'' from the Bessel equations: I₁'' = (1 + 1/x²)I₁ − I₁'/x, same for K₁
        Ipp = (1 + 1 / L**2) * I(L) - Ip(L) / L
        Kpp = (1 + 1 / L**2) * K(L) - Kp(L) / L
        fpp = 2 * b + c * L**2 * Ipp + d * L**2 * Kpp
        return (b - a) - fpp / L**2


def stokes_cylinder(lam=10**6):
    """Stokes' exact solution for a rigid cylinder in unbounded fluid, split into pressure and shear.

    Stream function ψ = f(r) sinθ, f = a/r + b K₁(λr), λ = √(βs) (the K₁ part is vortical: it solves
    (∇² − 1/r² − λ²)K₁ = 0, the diffusion equation in the Laplace domain, and carries no pressure);
    no-slip u = V e_x at r = 1 means f(1) = f'(1) = V. Per unit ẍ (transform sV):
    pressure p = −sφ = s a cosθ/r → Ĉ_p = a/V = 1 + 2K₁/(λK₀); wall shear
    τ_rθ = β⁻¹(∂u_θ/∂r − u_θ/r + (1/r)∂u_r/∂θ) → Ĉ_τ = −f''(1)/(λ²V) = 2K₁/(λK₀).
    Ĉ = 1 + 4K₁(λ)/(λK₀(λ)) → 1 + 4/λ = the paper's A + 2(1 + A)/√(βs) with A = 1: at
    O(β^{−1/2}) pressure and shear contribute equally, exactly. Checked at λ = 3 and λ = ``lam``.
    """
    lm, a, b, V = sp.symbols("lambda a b V", positive=True)
    f = a / r + b * sp.besselk(1, lm * r)
    sol = sp.solve([sp.Eq(f.subs(r, 1), V), sp.Eq(sp.diff(f, r).subs(r, 1), V)], [a, b], dict=True)[0]
    k = sp.besselk(1, lm * r)
    bessel_ode = sp.diff(k, r, 2) + sp.diff(k, r) / r - k / r**2 - lm**2 * k
    fs = f.subs(sol)
    ur = fs / r * sp.cos(theta)
    ut = -sp.diff(fs, r) * sp.sin(theta)
    tau_beta = (sp.diff(ut, r) - ut / r + sp.diff(ur, theta) / r).subs(r, 1)   # β·τ_rθ at the wall
    amp = sp.simplify(tau_beta / sp.sin(theta))              # τ ∝ sinθ: integrate the θ-factor alone
    assert sp.diff(amp, theta) == 0
    F_shear_over_sV = -amp * sp.integrate(sp.sin(theta) ** 2, (theta, 0, 2 * sp.pi)) / sp.pi / lm**2 / V
    C_tau = sp.simplify(-F_shear_over_sV)
    C_p = sp.simplify(sol[a] / V)
    out = {"C_pressure": C_p, "C_shear": C_tau}
    assert abs(sp.N(bessel_ode.subs({lm: 3, r: sp.Rational(13, 10)}), 30)) < 1e-25
    q = sp.besselk(1, lm) / (lm * sp.besselk(0, lm))
    assert sp.simplify(C_p - (1 + 2 * q)) == 0 and sp.simplify(C_tau - 2 * q) == 0
    with mpmath.workdps(30):
        L = mpmath.mpf(lam)
        Cn = 1 + 4 * mpmath.besselk(1, L) / (L * mpmath.besselk(0, L))
        assert abs((Cn - 1) * L / 4 - 1) < 2 / L    # 1 + 4/λ + O(λ⁻²)
    return out


# ----------------------------------------------------------------------------- kernels
def kernels():
    """The expressions printed into fsilib/_generated/boundary_layer.py."""
    forces = modal_forces()
    comp = composite_solution()
    A, b, ss, tt, e = sp.symbols("A beta s t eta")
    sub = {A_nm: A, beta: b, s: ss}
    hist_s = sp.factor(sp.cancel((forces["C_nn"] - A_nm) / (1 + A_nm))).subs(sub)
    assert sp.simplify(hist_s - 2 / (sp.sqrt(b) * sp.sqrt(ss))) == 0  # β > 0: equals the principal √(βs)
    hist_t = forces["history_kernel"].subs({beta: b, sp.Symbol("t", positive=True): tt})
    C_nn = forces["C_nn"].subs(sub)
    C_mn = forces["C_mn"].subs(sub)
    inner_s = comp["inner_factor"].subs({eta: e, s: ss})
    inner_t = sp.erfc(e / (2 * sp.sqrt(tt)))
    a = sp.Symbol("alpha")
    rho = two_wall_closure()["rho"].subs(alpha, a)
    return [
        Kernel("two_wall_ratio", (a,), rho,
               "Two-wall closure: factor (alpha**3 + 1)/(alpha*(alpha**2 - 1)) on the history term of "
               "Eqs. (55)-(56), the ratio of both walls' strip-limit coefficient 4 alpha (alpha^3 + 1)/"
               "(alpha^2 - 1)^2 to the paper's 2 (1 + c0)."),
        Kernel("history_factor", (b, ss), hist_s,
               "Laplace-domain viscous history factor 2/sqrt(beta*s) of Eqs. (53), (55)-(56) "
               "(principal square root: branch cut on the negative real s axis)."),
        Kernel("history_kernel", (b, tt), hist_t,
               "Time-domain viscous history kernel 2/sqrt(pi*beta*t) of Eqs. (53), (55)-(56), t > 0."),
        Kernel("C_diag", (A, b, ss), C_nn,
               "Diagonal viscous kernel A_nn + 2/sqrt(beta*s)*(1 + A_nn), Eq. (55), Laplace domain."),
        Kernel("C_offdiag", (A, b, ss), C_mn,
               "Off-diagonal viscous kernel (1 + 2/sqrt(beta*s))*A_mn, Eq. (56), Laplace domain."),
        Kernel("inner_factor_laplace", (e, ss), inner_s,
               "Boundary-layer factor exp(-eta*sqrt(s))/s of Eqs. (49)-(51) (per unit acceleration), "
               "eta = sqrt(beta)*(r - 1)."),
        Kernel("inner_factor_time", (e, tt), inner_t,
               "Time-domain boundary-layer factor erfc(eta/(2*sqrt(t))) of Eq. (51), t > 0."),
    ]


def check_all():
    """Run every step (each asserts its own result)."""
    return {"inner": inner_equations(), "laplace": laplace_solution(), "composite": composite_solution(),
            "forces": modal_forces(), "stokes": stokes_cylinder(), "two_wall": two_wall_closure()}


def generate():
    """(description, kernels) for fsilib/_generated/boundary_layer.py; runs the checks first."""
    inner_equations()
    return ("Viscous boundary-layer kernels (paper Eqs. 49-56), derived in derivations.boundary_layer.",
            kernels())
