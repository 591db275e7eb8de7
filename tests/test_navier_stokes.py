"""derivations.navier_stokes: the ε-expansion of Eqs. (10)–(12) into the three fluid models.

The derivation functions assert their results against the paper's equations; here we run them,
check that the comparison machinery can fail (a wrong equation is detected), and check the vector
calculus on exact solutions known independently (Stokes' first problem, a plane acoustic wave,
the rest state).
"""
import sympy as sp
import pytest

from derivations import navier_stokes as ns
from derivations.navier_stokes import eps, kappa, t, x, y, z


@pytest.fixture(scope="module")
def results():
    return ns.check_all()


def test_incompressible_orders(results):
    inc = results["incompressible"]
    # order ε^-1 of momentum is ∇p0 alone, order ε^0 of mass is κ∇·u0
    assert inc["order_m1_momentum"] == ns.grad(ns.p0)
    assert sp.simplify(inc["order_0_mass"] - kappa * ns.div(ns.u0)) == 0
    # K M_a^-2 = 1/ε under the ordering used
    assert sp.simplify(inc["ordering"][ns.K] / inc["ordering"][ns.Ma**2] - 1 / eps) == 0


def test_wrong_equation_is_detected():
    """The comparison would fail if the order-ε^0 momentum were compared with a wrong Eq. (21)."""
    mass, mom = ns.expanded(K=kappa, Ma=sp.sqrt(eps * kappa))
    mom0 = ns._eliminate_divergence(ns.order(mom, 0).subs({ns.rho0: 1}).doit())
    u0, p1 = ns.u0, ns.p1
    right = sp.diff(u0, t) + kappa * ns.advection(u0, u0) + ns.grad(p1) - ns.laplacian_vec(u0) / ns.beta
    wrong_no_advection = sp.diff(u0, t) + ns.grad(p1) - ns.laplacian_vec(u0) / ns.beta
    wrong_sign = sp.diff(u0, t) + kappa * ns.advection(u0, u0) - ns.grad(p1) - ns.laplacian_vec(u0) / ns.beta
    assert ns._same(mom0, ns._eliminate_divergence(right))
    assert not ns._same(mom0, ns._eliminate_divergence(wrong_no_advection))
    assert not ns._same(mom0, ns._eliminate_divergence(wrong_sign))


def test_compressible_viscous_term_needs_two_thirds():
    """Without the ⅔∇·u term the viscous force of Eq. (11) is not ∇²u + ⅓∇(∇·u) (Stokes' hypothesis)."""
    u = sp.Matrix([sp.Function(f"w{c}")(x, y, z, t) for c in "xyz"])
    rho = sp.Integer(1)
    _, mom = ns.navier_stokes(rho, u, sp.Integer(0), K=0, Ma=1, beta=1)
    viscous = -(mom - sp.diff(u, t))
    expected = ns.laplacian_vec(u) + ns.grad(ns.div(u)) / 3
    assert ns._same(viscous, expected)
    assert not ns._same(viscous, ns.laplacian_vec(u) + ns.grad(ns.div(u)))


def test_rest_state_solves_full_system():
    mass, mom = ns.navier_stokes(sp.Integer(1), sp.zeros(3, 1), sp.Integer(7))
    assert mass == 0 and mom == sp.zeros(3, 1)


def test_stokes_first_problem_solves_eq22():
    """u_x = erfc(y/(2√(t/β))) (impulsively started plate) with p1 = 0 solves Eq. (22) exactly."""
    b = sp.Symbol("b", positive=True)
    tt = sp.Symbol("tt", positive=True)
    ux = sp.erfc(y / (2 * sp.sqrt(tt / b)))
    u = sp.Matrix([ux, 0, 0])
    res = sp.diff(u, tt) - ns.laplacian_vec(u) / b
    assert sp.simplify(res[0]) == 0
    assert ns.div(u) == 0


def test_plane_wave_solves_eq35(results):
    Om = ns.Omega
    f = sp.Function("f")
    phi = f(x - t / Om)
    eq35 = results["acoustic"]["eq35"].lhs
    assert sp.simplify(eq35.subs(ns.phi0, phi).doit()) == 0
    # and a wave at the wrong speed does not
    assert sp.simplify(eq35.subs(ns.phi0, f(x - t)).doit()) != 0


def test_acoustic_results(results):
    ac = results["acoustic"]
    assert ac["state"] == sp.Eq(ns.p1, ns.rho1)
    Kε = ac["ordering"][ns.K]
    assert sp.simplify(eps / Kε - ns.Omega**2) == 0          # Ω² = ε/K
    assert sp.simplify(ac["ordering"][ns.Ma] / Kε - ns.Omega) == 0   # Ω = M_a/K (Eq. 17)


def test_potential_bernoulli(results):
    pot = results["potential"]
    assert pot["eq26"].lhs == sp.diff(ns.phi0, t) + ns.p1
    # viscous term on a harmonic potential flow vanishes: ∇²∇φ = ∇(∇²φ)
    harmonic = x**2 - y**2 + sp.exp(x) * sp.cos(y) * t
    assert ns._same(pot["viscous_term"].subs(ns.phi0, harmonic).doit(), sp.zeros(3, 1))
