"""From the compressible Navier–Stokes equations to the three fluid models (paper §3, Eqs. 10–35).

The dimensionless system (Table 1b normalisation)

    (10)  ∂ρ/∂t + K ∇·(ρu) = 0
    (11)  ∂(ρu)/∂t + K ∇·(ρ u⊗u) = −K M_a⁻² ∇p + β⁻¹ ∇·[ρ(∇u + ∇ᵀu − ⅔(∇·u) I)]
    (12)  dp = dρ + (∂p/∂s)_ρ ds

is written here in explicit Cartesian components (sympy functions of x, y, z, t; gradient,
divergence, tensor divergence computed symbolically, nothing typed in as a string). The regular
expansion (19), ρ = ρ₀ + ερ₁, u = u₀ + εu₁, p = p₀ + εp₁ with ε = K⁻¹M_a² (Eq. 18), is substituted
and the orders of ε are collected under each regime's ordering of the parameters, written with a
second small parameter so that every ordering is an explicit limit:

* **incompressible** (M_a² ≪ K ≪ 1): K = κ, M_a² = εκ (so K M_a⁻² = ε⁻¹ exactly); ε → 0 gives
  Eqs. (20)–(21), then κ → 0 gives Eq. (22);
* **potential**: Eq. (22) with β⁻¹ → 0, u₀ = ∇φ₀ → Laplace (24) and Bernoulli (26);
* **acoustic** (K = O(M_a), β → ∞): M_a = ΩK, hence K = ε/Ω², M_a = ε/Ω; ε → 0 gives Eq. (34),
  the isentropic state equation gives p₁ = ρ₁ and the wave equation (35) with Ω² = ε/K.

Every function asserts that what it obtains equals the paper's equation (a difference that
simplifies to zero) and returns the equations for display (notebook 02).
Erratum noted on the way (docs/errata.md): the outer-wall conditions of Eqs. (23), (25) are printed at
"r = z"; they hold at r = α.
"""
from __future__ import annotations

import sympy as sp

__all__ = [
    "x", "y", "z", "t", "eps", "kappa", "K", "Ma", "beta", "Omega", "X",
    "grad", "div", "div_tensor", "laplacian_vec", "advection",
    "navier_stokes", "expanded", "order", "incompressible", "potential", "acoustic", "check_all",
]

x, y, z, t = sp.symbols("x y z t", real=True)
X = (x, y, z)
eps, kappa = sp.symbols("varepsilon kappa", positive=True)
K, Ma, beta, Omega = sp.symbols("K M_a beta Omega", positive=True)


# ----------------------------------------------------------------------------- vector calculus
def grad(f):
    """∇f of a scalar (column Matrix)."""
    return sp.Matrix([sp.diff(f, v) for v in X])


def div(u):
    """∇·u of a vector (3×1 Matrix)."""
    return sum(sp.diff(u[i], X[i]) for i in range(3))


def jacobian(u):
    """(∇u)_ij = ∂u_j/∂x_i (the convention of Eq. 11; only ∇u + ∇ᵀu enters)."""
    return sp.Matrix(3, 3, lambda i, j: sp.diff(u[j], X[i]))


def div_tensor(T):
    """(∇·T)_j = Σ_i ∂T_ij/∂x_i."""
    return sp.Matrix([sum(sp.diff(T[i, j], X[i]) for i in range(3)) for j in range(3)])


def laplacian_vec(u):
    """∇²u component-wise (Cartesian)."""
    return sp.Matrix([sum(sp.diff(u[j], v, 2) for v in X) for j in range(3)])


def advection(u, w):
    """(u·∇)w."""
    return sp.Matrix([sum(u[i] * sp.diff(w[j], X[i]) for i in range(3)) for j in range(3)])


def _fields(name):
    """Scalar and vector fields of order `name` (0, 1) as functions of (x, y, z, t)."""
    rho = sp.Function(f"rho_{name}")(*X, t)
    p = sp.Function(f"p_{name}")(*X, t)
    u = sp.Matrix([sp.Function(f"u_{name}{c}")(*X, t) for c in "xyz"])
    return rho, u, p


rho0, u0, p0 = _fields(0)
rho1, u1, p1 = _fields(1)
phi0 = sp.Function("phi_0")(*X, t)


# ----------------------------------------------------------------------------- Eqs. (10)–(11)
def navier_stokes(rho, u, p, K=K, Ma=Ma, beta=beta):
    """Residuals (mass, momentum) of the dimensionless Eqs. (10)–(11): both vanish on a solution.

    Momentum is written LHS − RHS of Eq. (11), with the viscous stress
    ρ(∇u + ∇ᵀu − ⅔(∇·u)I) (the ⅔∇·u term multiplies the identity).
    """
    mass = sp.diff(rho, t) + K * div(rho * u)
    J = jacobian(u)
    stress = rho * (J + J.T - sp.Rational(2, 3) * div(u) * sp.eye(3))
    momentum = (sp.diff(rho * u, t) + K * div_tensor(rho * u * u.T)
                + K / Ma**2 * grad(p) - div_tensor(stress) / beta)
    return mass, momentum


def expanded(K=K, Ma=Ma, beta=beta):
    """Eqs. (10)–(11) with the regular expansion (19) substituted (terms O(ε²) in the fields dropped)."""
    rho = rho0 + eps * rho1
    u = u0 + eps * u1
    p = p0 + eps * p1
    return navier_stokes(rho, u, p, K=K, Ma=Ma, beta=beta)


def order(expr, n, var=eps):
    """Coefficient of var**n of an expression (scalar or Matrix) that is a Laurent polynomial in var."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: order(e, n, var))
    return sp.expand(expr).coeff(var, n)


def _zero(expr):
    if isinstance(expr, sp.MatrixBase):
        return all(_zero(e) for e in expr)
    return sp.simplify(sp.expand(expr)) == 0


def _same(a, b):
    """a and b agree (difference simplifies to zero), scalars or matrices."""
    return _zero(a - b)


# ----------------------------------------------------------------------------- incompressible
def incompressible():
    """Incompressible limit M_a² ≪ K ≪ 1: Eqs. (20), (21), (22).

    Ordering: K = κ and M_a² = εκ (so K M_a⁻² = ε⁻¹; ε = M_a²/K → 0 first at fixed κ, then κ → 0).
    Assumption of the paper: ρ₀ = 1 (the leading density is constant: the fluid density at rest).
    Returns a dict of the equations obtained at each order (sympy Eq or Matrix residuals).
    """
    mass, mom = expanded(K=kappa, Ma=sp.sqrt(eps * kappa))
    assert _same(kappa / sp.sqrt(eps * kappa) ** 2, 1 / eps)  # K M_a^-2 = 1/ε under this ordering
    const = {rho0: 1}
    # order ε^-1 of the momentum: the pressure gradient alone -> ∇p0 = 0 (second of Eq. 20)
    mom_m1 = order(mom, -1)
    assert _same(mom_m1, grad(p0))
    # order ε^0 of the mass equation with ρ0 = 1 -> κ ∇·u0 = 0 (first of Eq. 20)
    mass_0 = order(mass, 0).subs(const).doit()
    assert _same(mass_0, kappa * div(u0))
    # order ε^0 of the momentum with ρ0 = 1 and ∇·u0 = 0 -> Eq. (21)
    mom_0 = order(mom, 0).subs(const).doit()
    # use ∇·u0 = 0 to eliminate ∂u0z/∂z (and its derivatives)
    mom_0_div = _eliminate_divergence(mom_0)
    eq21 = sp.diff(u0, t) + kappa * advection(u0, u0) + grad(p1) - laplacian_vec(u0) / beta
    assert _same(mom_0_div, _eliminate_divergence(eq21)), "order ε^0 is not Eq. (21)"
    # κ → 0: the advection term drops -> Eq. (22)
    eq22 = sp.diff(u0, t) + grad(p1) - laplacian_vec(u0) / beta
    assert _same(mom_0_div.subs(kappa, 0), _eliminate_divergence(eq22)), "κ → 0 is not Eq. (22)"
    return {
        "ordering": {K: kappa, Ma**2: eps * kappa},
        "eq20": (sp.Eq(div(u0), 0), sp.Eq(grad(p0), sp.zeros(3, 1))),
        "eq21": sp.Eq(sp.diff(u0, t) + kappa * advection(u0, u0), -grad(p1) + laplacian_vec(u0) / beta),
        "eq22": (sp.Eq(div(u0), 0), sp.Eq(sp.diff(u0, t), -grad(p1) + laplacian_vec(u0) / beta)),
        "order_m1_momentum": mom_m1,
        "order_0_mass": mass_0,
        "order_0_momentum": mom_0,
    }


def _eliminate_divergence(expr):
    """Replace ∂u0z/∂z by −∂u0x/∂x − ∂u0y/∂y everywhere (incl. its derivatives): imposes ∇·u0 = 0."""
    fz = u0[2]
    sub = -sp.diff(u0[0], x) - sp.diff(u0[1], y)

    def repl(d):
        # d = Derivative(u0z, ...) containing at least one z
        vars_ = list(d.variables)
        if z not in vars_:
            return d
        vars_.remove(z)
        return sp.diff(sub, *vars_) if vars_ else sub

    return expr.replace(lambda e: isinstance(e, sp.Derivative) and e.expr == fz and z in e.variables, repl)


# ----------------------------------------------------------------------------- potential
def potential():
    """Potential model: Eq. (22) with β → ∞ and u₀ = ∇φ₀ → Laplace (24) and Bernoulli (26).

    Substituting u₀ = ∇φ₀ into the momentum residual of Eq. (22) gives exactly ∇(∂φ₀/∂t + p₁) —
    so p₁ = c(t) − ∂φ₀/∂t (26) — and into the mass equation ∇²φ₀ (24). The viscous term
    β⁻¹∇²∇φ₀ = β⁻¹∇(∇²φ₀) vanishes identically on a potential flow: β → ∞ does not change the
    interior equations, it removes the no-slip conditions (only the normal ones, Eq. 25, remain).
    """
    u = grad(phi0)
    mass = div(u)
    mom_viscous = sp.diff(u, t) + grad(p1) - laplacian_vec(u) / beta
    mom = sp.diff(u, t) + grad(p1)
    lap = sum(sp.diff(phi0, v, 2) for v in X)
    assert _same(mass, lap), "∇·∇φ0 is not ∇²φ0 (Eq. 24)"
    assert _same(mom, grad(sp.diff(phi0, t) + p1)), "momentum is not ∇(φ0_t + p1) (Eq. 26)"
    assert _same(laplacian_vec(u), grad(lap)), "∇²∇φ ≠ ∇∇²φ"
    # with ∇²φ0 = 0, the viscous term vanishes: momentum of (22) ≡ ∇(φ0_t + p1)
    on_shell = mom_viscous - mom
    assert _same(on_shell.subs(beta, 1), -grad(lap))
    c = sp.Function("c")(t)
    bernoulli = sp.Eq(sp.diff(phi0, t) + p1, c)
    return {"eq24": sp.Eq(lap, 0), "eq26": bernoulli, "momentum": mom, "viscous_term": -laplacian_vec(u) / beta}


# ----------------------------------------------------------------------------- acoustic
def acoustic():
    """Acoustic model, K = O(M_a) ≪ 1 and β → ∞: Eqs. (34), p₁ = ρ₁ from Eq. (12), wave equation (35).

    Ordering: M_a = ΩK (Eq. 17) and ε = M_a²/K, hence K = ε/Ω², M_a = ε/Ω (both O(ε)).
    """
    Kε, Maε = eps / Omega**2, eps / Omega
    assert _same(Maε**2 / Kε, eps) and _same(Maε / Kε, Omega)
    mass, mom = expanded(K=Kε, Ma=Maε, beta=sp.oo)
    mom = mom.applyfunc(lambda e: e.subs(1 / sp.oo, 0))
    # order ε^0 of mass: ∂ρ0/∂t = 0 -> ρ0 constant in time; the paper takes it uniform too: ρ0 = 1
    assert _same(order(mass, 0), sp.diff(rho0, t))
    # order ε^-1 of momentum: ∇p0 = 0
    assert _same(order(mom, -1), grad(p0))
    const = {rho0: 1}
    mass_1 = order(mass, 1).subs(const).doit()
    mom_0 = order(mom, 0).subs(const).doit()
    K_over_eps = Kε / eps
    eq34_mass = sp.diff(rho1, t) + K_over_eps * div(u0)
    eq34_mom = sp.diff(u0, t) + grad(p1)
    assert _same(mass_1, eq34_mass), "order ε of mass is not Eq. (34a)"
    assert _same(mom_0, eq34_mom), "order ε^0 of momentum is not Eq. (34b)"
    # isentropic state equation (12) with ds = 0: dp = dρ; expand p(ρ) about the rest state
    ds = 0
    drho = eps * rho1
    dp = drho + sp.Symbol("dp_ds") * ds
    p1_from_state = order(dp, 1)
    assert _same(p1_from_state, rho1)  # p1 = ρ1
    # potential u0 = ∇φ0: Bernoulli p1 = −φ0_t (c(t) absorbed), then the mass equation
    u = grad(phi0)
    assert _same(eq34_mom.subs({u0[i]: u[i] for i in range(3)}).doit(), grad(sp.diff(phi0, t) + p1))
    p1_b = -sp.diff(phi0, t)
    wave = eq34_mass.subs({u0[i]: u[i] for i in range(3)}).doit().subs(rho1, p1_b).doit()
    lap = sum(sp.diff(phi0, v, 2) for v in X)
    Om2 = eps / Kε
    assert _same(Om2, Omega**2), "Ω² = ε/K (Eq. 35)"
    eq35 = lap - Om2 * sp.diff(phi0, t, 2)
    # the mass equation became −φ0_tt + Ω⁻²∇²φ0 = Ω⁻²(∇²φ0 − Ω²φ0_tt): Eq. (35)
    assert _same(wave, eq35 / Om2), "not Eq. (35)"
    return {
        "ordering": {K: Kε, Ma: Maε},
        "eq34": (sp.Eq(sp.diff(rho1, t) + sp.Symbol("K") / eps * div(u0), 0),
                 sp.Eq(sp.diff(u0, t), -grad(p1))),
        "state": sp.Eq(p1, rho1),
        "eq35": sp.Eq(lap - Omega**2 * sp.diff(phi0, t, 2), 0),
        "order_1_mass": mass_1,
        "order_0_momentum": mom_0,
    }


def check_all():
    """Run every derivation of this module (each asserts its result against the paper)."""
    return {"incompressible": incompressible(), "potential": potential(), "acoustic": acoustic()}
