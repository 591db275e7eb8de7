"""The viscous boundary-layer model: its derivation (derivations.boundary_layer) and fsilib.fluids.viscous.

Independent reasons for the expected values: closed forms of the paper (Eqs. 49–56), numerical
Laplace inversion by mpmath (de Hoog, Talbot) for the transform pairs, Stokes' exact solution for a
cylinder in unbounded fluid, the limit β → ∞ (potential flow), passivity (a viscous fluid only
dissipates), the no-slip condition and the Neumann condition of the potential flow (Eq. 25)
reconstructed from the independent beam mode shapes.
"""
import warnings

import mpmath
import numpy as np
import pytest
import sympy as sp

from derivations import boundary_layer as bl
from fsilib import beam
from fsilib._generated import boundary_layer as g
from fsilib.fluids.potential import Potential
from fsilib.fluids.viscous import Viscous
from fsilib.warnings import ValidityWarning

ALPHA, GAMMA, BETA = 2.0, 0.2, 500.0   # Fig. 3


@pytest.fixture(scope="module")
def derivation():
    return bl.check_all()


@pytest.fixture(scope="module")
def fluid():
    return Viscous(ALPHA, GAMMA, BETA)


# ------------------------------------------------------------------------------ derivation
def test_boundary_layer_equations(derivation):
    inner = derivation["inner"]
    F = inner["fields"]
    assert sp.simplify(inner["r_order_m1"] - sp.diff(F["pbar0"], bl.eta)) == 0          # Eq. (30a)
    lhs, rhs = inner["eq31"].lhs, inner["eq31"].rhs                                       # Eq. (31)
    assert sp.simplify(lhs - (sp.diff(F["ubar_theta0"], bl.t) - sp.diff(F["ubar_theta0"], bl.eta, 2))) == 0
    assert rhs == sp.diff(inner["outer"], bl.t)


def test_laplace_solution_bcs(derivation):
    u = derivation["laplace"]
    assert sp.simplify(u.subs(bl.eta, 0) + (bl.phi_m * bl.V_m + bl.V_i) * sp.sin(bl.theta)) == 0   # no-slip
    far = sp.limit(u, bl.eta, sp.oo)
    assert sp.simplify(far + (bl.V_i - bl.G_m * bl.V_m) * sp.sin(bl.theta)) == 0                # matching


def test_kernels_and_factor_two(derivation):
    f = derivation["forces"]
    b, s = bl.beta, bl.s
    h1 = 1 / sp.sqrt(b * s)
    # shear alone: (δ_nm + A_nm)/√(βs); paper's pressure part equal to it; total 2(δ + A)/√(βs)
    assert sp.simplify(f["f_shear"] + h1 * (bl.d_nm + bl.A_nm) * sp.Symbol("A_m")) == 0
    assert sp.simplify(f["C_nn"] - (bl.A_nm + 2 * h1 * (1 + bl.A_nm))) == 0
    assert sp.simplify(f["C_mn"] - (1 + 2 * h1) * bl.A_nm) == 0
    assert f["C_i"] == bl.phi_n0
    # unbounded fluid: the displacement pressure equals the shear (the factor 2 of Eq. 53)
    assert sp.simplify(f["f_pressure1_unbounded"] - sp.limit(f["strip"]["f_shear"], bl.alpha, sp.oo)) == 0


def test_strip_displacement_pressure_vs_paper(derivation):
    """Strip limit: rigorous inner-layer force (1 + c0)²/√(βs) vs the paper's 2(1 + c0)/√(βs)."""
    strip = derivation["forces"]["strip"]
    for a in (1.5, 2.0, 5.0, 100.0):
        c0 = (a**2 + 1) / (a**2 - 1)
        ratio = float(strip["ratio_rigorous_to_paper"].subs(bl.alpha, a))
        assert ratio == pytest.approx((1 + c0) ** 2 / (2 * (1 + c0)), rel=1e-14)
    assert sp.limit(strip["ratio_rigorous_to_paper"], bl.alpha, sp.oo) == 1


@pytest.mark.parametrize("a", [1.5, 2.0, 5.0])
def test_exact_annulus_vs_two_wall_layers_and_paper(derivation, a):
    """Exact 2-D Stokes annulus (Bessel I1/K1) → c0 + κ/λ with κ = 4α(α³+1)/(α²−1)², not the paper's 2(1+c0)."""
    strip = derivation["forces"]["strip"]
    c0 = (a * a + 1) / (a * a - 1)
    kap = {L: float((bl.stokes_annulus(a, L) - c0) * L) for L in (1e3, 1e4)}
    k_inf = (10 * kap[1e4] - kap[1e3]) / 9                 # Richardson: κ(λ) = κ + O(1/λ)
    two_walls = float(strip["kappa_two_walls"].subs(bl.alpha, a))
    paper = float(strip["kappa_paper"].subs(bl.alpha, a))
    assert two_walls == pytest.approx(4 * a * (a**3 + 1) / (a * a - 1) ** 2, rel=1e-14)
    assert paper == pytest.approx(2 * (1 + c0), rel=1e-14)
    assert k_inf == pytest.approx(two_walls, rel=1e-5)
    assert abs(k_inf - paper) > 0.005 * paper


def test_exact_annulus_tends_to_unbounded_cylinder():
    """α → ∞: the annulus solution tends to Stokes' unbounded cylinder 1 + 4K1/(λK0)."""
    L = 20
    unbounded = 1 + 4 * mpmath.besselk(1, L) / (L * mpmath.besselk(0, L))
    assert float(bl.stokes_annulus(400, L)) == pytest.approx(float(unbounded), rel=1e-4)


def test_stokes_cylinder_split_numerically(derivation):
    """Stokes' exact solution: pressure 1 + 2K1/(λK0), shear 2K1/(λK0); each viscous part → 2/λ."""
    st = derivation["stokes"]
    lam = sp.Symbol("lambda", positive=True)
    for L in (50, 400):
        cp = float(st["C_pressure"].subs(lam, L).evalf(20))
        ct = float(st["C_shear"].subs(lam, L).evalf(20))
        q = float(mpmath.besselk(1, L) / (L * mpmath.besselk(0, L)))
        assert cp == pytest.approx(1 + 2 * q, rel=1e-13) and ct == pytest.approx(2 * q, rel=1e-13)
        assert (cp - 1) * L / 2 == pytest.approx(1, abs=1 / L)     # pressure half: 2/λ
        assert ct * L / 2 == pytest.approx(1, abs=1 / L)           # shear half: 2/λ


@pytest.mark.parametrize("eta,t", [(0.5, 0.3), (2.0, 1.0), (1.0, 4.0)])
def test_transform_pair_numerically(eta, t):
    """e^{−η√s}/s ↔ erfc(η/(2√t)) by mpmath's de Hoog and Talbot inversions (tmax == t)."""
    F = lambda s: mpmath.exp(-eta * mpmath.sqrt(s)) / s
    expected = mpmath.erfc(eta / (2 * mpmath.sqrt(t)))
    with mpmath.workdps(30):
        assert abs(mpmath.invertlaplace(F, t, method="dehoog") - expected) < 1e-12
        assert abs(mpmath.invertlaplace(F, t, method="talbot") - expected) < 1e-12
    assert g.inner_factor_time_np(eta, t) == pytest.approx(float(expected), rel=1e-13)
    s = 0.7 + 1.3j
    assert g.inner_factor_laplace_np(eta, s) == pytest.approx(complex(F(s)), rel=1e-13)


@pytest.mark.parametrize("t", [0.1, 1.0, 7.0])
def test_history_kernel_pair_numerically(t):
    with mpmath.workdps(30):
        inv = mpmath.invertlaplace(lambda s: g.history_factor_mp(mpmath.mpf(BETA), s), t, method="talbot")
    assert float(inv) == pytest.approx(2 / np.sqrt(np.pi * BETA * t), rel=1e-12)
    assert g.history_kernel_np(BETA, t) == pytest.approx(2 / np.sqrt(np.pi * BETA * t), rel=1e-14)


# ------------------------------------------------------------------------------ Viscous kernels
S = np.array([0.3, 1j, 2 + 5j, 40 - 3j, -1.5 + 0.2j, -3 - 4j])   # incl. Talbot-contour points (Re s < 0)


def test_kernels_closed_form(fluid):
    N = 4
    k = fluid.kernels(S, N)
    A = Potential(ALPHA, GAMMA).added_mass(N)
    h = 2 / np.sqrt(BETA * S)                      # principal root, Eqs. (55)-(56)
    expected = A[None] + h[:, None, None] * (np.eye(N) + A)[None]
    assert k.C.shape == (S.size, N, N) and k.C_i.shape == (S.size, N)
    np.testing.assert_allclose(k.C, expected, rtol=1e-9, atol=1e-9 * np.abs(A).max())
    np.testing.assert_allclose(k.C_i, np.broadcast_to(beam.phi0(N), (S.size, N)), rtol=1e-13)   # Eq. (54)
    np.testing.assert_allclose(k.C, np.swapaxes(k.C, 1, 2), rtol=0, atol=0)    # symmetric


def test_conjugate_symmetry(fluid):
    """Real time-domain kernels: Ĉ(s̄) = conj Ĉ(s) (holds because the cut is on the negative real axis)."""
    k1, k2 = fluid.kernels(S, 3), fluid.kernels(np.conj(S), 3)
    np.testing.assert_allclose(k2.C, np.conj(k1.C), rtol=1e-13)


def test_tends_to_potential(fluid):
    N = 3
    A = Potential(ALPHA, GAMMA).added_mass(N)
    d = {}
    for b in (1e6, 1e10):
        C = Viscous(ALPHA, GAMMA, b).kernels(S, N).C
        d[b] = C - A[None]
        bound = 2 / np.sqrt(b * np.abs(S))[:, None, None] * (1 + np.abs(A).max()) * 1.01
        assert np.all(np.abs(d[b]) <= bound)
    # the correction scales exactly like β^{-1/2}
    np.testing.assert_allclose(d[1e10] * 100, d[1e6], rtol=1e-6)


@pytest.mark.parametrize("beta", [50.0, 500.0, 5000.0])
def test_passivity(beta):
    """Hermitian part of the impedance s·Ĉ(s) on s = iω is positive semi-definite (dissipation ≥ 0)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityWarning)
        fl = Viscous(ALPHA, GAMMA, beta)
    w = np.concatenate([-np.logspace(-3, 3, 13), np.logspace(-3, 3, 13)])
    k = fl.kernels(1j * w, 5)
    Z = (1j * w)[:, None, None] * k.C
    H = (Z + np.conj(np.swapaxes(Z, 1, 2))) / 2
    ev = np.linalg.eigvalsh(H)
    assert np.all(ev >= -1e-12 * np.abs(Z).max())
    assert np.all(ev.max(axis=1) > 0)          # strictly dissipative


def test_branch_cut_and_bad_input(fluid):
    for bad in (0, -1.0, -2 + 0j, np.array([1j, -0.5]), np.nan, "x"):
        with pytest.raises(ValueError, match=r"\bs\b"):
            fluid.kernels(bad, 2)
    with pytest.raises(ValueError, match="alpha"):
        Viscous(1.0, GAMMA, BETA)
    with pytest.raises(ValueError, match="gamma"):
        Viscous(ALPHA, 0.0, BETA)
    for b in (0.0, -5.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="beta"):
            Viscous(ALPHA, GAMMA, b)
    with pytest.raises(ValueError, match="N"):
        fluid.kernels(1j, 0)
    with pytest.raises(ValueError, match="digits"):
        fluid.kernels(1j, 2, digits=5)
    with pytest.raises(ValueError, match="r"):
        fluid.velocity_kernel(1, 0.5, 0.3, 1.0)
    with pytest.raises(ValueError, match="z"):
        fluid.velocity_kernel(1, 1.2, 1.5, 1.0)
    with pytest.raises(ValueError, match="m"):
        fluid.velocity_kernel(0, 1.2, 0.5, 1.0)
    with pytest.raises(ValueError, match=r"\bs\b"):
        fluid.velocity_kernel_laplace(1, 1.2, 0.5, -1.0)


def test_validity_warning():
    with pytest.warns(ValidityWarning, match=r"β\^\{1/2\}\(α−1\) = 3\.16"):
        Viscous(2.0, 0.2, 10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ValidityWarning)
        Viscous(2.0, 0.2, 500.0)


def test_high_precision_agrees(fluid):
    k = fluid.kernels(S[:3], 2)
    kd = fluid.kernels(S[:3], 2, digits=20)
    assert kd.C.dtype == object and isinstance(kd.C[0, 0, 0], mpmath.mpc)
    np.testing.assert_allclose(np.array(kd.C, dtype=complex), k.C, rtol=1e-10)
    assert mpmath.mp.dps == 15


# ------------------------------------------------------------------------------ velocity kernel Q_m
@pytest.mark.parametrize("m", [1, 3])
def test_velocity_kernel_no_slip(fluid, m):
    """At r = 1 the fluid moves with the wall: Q_m = −φ_m(z) sinθ for t > 0 (ẋ_m = u(t))."""
    z = np.linspace(0, 1, 11)
    for theta in (np.pi / 2, 0.4):
        for t in (0.01, 1.0, 10.0):
            Qm = fluid.velocity_kernel(m, 1.0, z, t, theta=theta)
            np.testing.assert_allclose(Qm, -beam.mode_shape(m, z) * np.sin(theta), atol=1e-12)


def _potential_velocity(m, r, z, Q=200):
    """u_θ/sinθ at θ = π/2 of the potential flow, (1/r)∂φ/∂θ by central differences of Potential.potential_field."""
    pot = Potential(ALPHA, GAMMA)
    h = 1e-4
    th = np.pi / 2
    dphi = (pot.potential_field(r, th + h, z, m, Q=Q) - pot.potential_field(r, th - h, z, m, Q=Q)) / (2 * h)
    return dphi / r * (1 + h**2 / 6)      # central difference of cosθ: sin(h)/h correction


def test_velocity_kernel_far_field_is_potential(fluid):
    """For r − 1 ≫ β^{−1/2} the composite tends to the potential azimuthal velocity."""
    z = np.linspace(0.05, 0.95, 7)
    r = 1.5                                          # (r − 1)β^{1/2} ≈ 11
    for t in (0.5, 2.0):
        far = fluid.velocity_kernel(3, r, z, t)
        pot = _potential_velocity(3, r, z)
        # the viscous remainder is bounded by erfc(η/2√t)·|φ_m + G_m(1)|
        eta = np.sqrt(BETA) * (r - 1)
        bound = float(mpmath.erfc(eta / (2 * np.sqrt(t)))) * 5
        np.testing.assert_allclose(far, pot, atol=max(bound, 1e-12))
    # and the potential part satisfies the Neumann condition (25): −∂(r u_θ)/∂r = φ_m(z) at r = 1
    hr = 1e-5
    rG = [_potential_velocity(3, 1 + k * hr, z, Q=400) * (1 + k * hr) for k in (0, 1, 2)]
    dG = (-3 * rG[0] + 4 * rG[1] - rG[2]) / (2 * hr)          # one-sided, O(h²)
    np.testing.assert_allclose(-dG, beam.mode_shape(3, z), atol=2e-3)


def test_velocity_kernel_grid_and_causality(fluid):
    r = np.linspace(1, ALPHA, 9)[:, None]
    z = np.linspace(0, 1, 13)[None, :]
    Qm = fluid.velocity_kernel(2, r, z, 0.7)
    assert Qm.shape == (9, 13) and np.all(np.isfinite(Qm))
    assert np.all(fluid.velocity_kernel(2, r, z, -1.0) == 0)


def test_velocity_kernel_laplace_inverts_to_time_domain(fluid):
    """Numerical inversion (mpmath Talbot, tmax = t) of Q̂_m(s) reproduces Q_m(t) (Eqs. 49–51)."""
    m, r, z = 3, 1.05, 0.37
    for t in (0.2, 1.5):
        F = lambda s: mpmath.mpc(complex(fluid.velocity_kernel_laplace(m, r, z, complex(s), Q=60)))
        inv = float(mpmath.invertlaplace(F, t, method="talbot", degree=24).real)
        assert inv == pytest.approx(float(fluid.velocity_kernel(m, r, z, t, Q=60)), abs=1e-8)
