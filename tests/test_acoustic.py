"""Acoustic flow (paper Eqs. 57–62): ĉ_i(r, s), ĉ_q(r, s) and the modal kernels Ĉ_i, Ĉ."""
import mpmath
import numpy as np
import pytest

from fsilib import beam
from fsilib._generated import acoustic as G
from fsilib.fluids import Acoustic, Potential

ALPHA, GAMMA, OMEGA = 2.0, 0.2, 1.0
S_SAMPLES = [mpmath.mpc("0.7", "0.4"), mpmath.mpc("0.05", "3.1"), mpmath.mpc("-0.4", "1.3"), mpmath.mpc("2", "-5")]


def _ode_residual(f, rv, kap2):
    c, d1, d2 = (mpmath.diff(f, rv, n) for n in range(3))
    return d2 + d1 / rv - (1 / rv**2 + kap2) * c


@pytest.mark.parametrize("s", S_SAMPLES, ids=str)
def test_ci_solves_ode_and_bcs_at_30_digits(s):
    with mpmath.workdps(30):
        a, Om = mpmath.mpf(ALPHA), mpmath.mpf(OMEGA)
        f = lambda r: G.ci_mp(r, s, a, Om)  # noqa: E731
        scale = abs(f(mpmath.mpf(1))) + 1
        assert abs(_ode_residual(f, mpmath.mpf("1.4"), (Om * s) ** 2)) < 1e-20 * scale * (1 + abs(Om * s) ** 2)
        assert abs(mpmath.diff(f, mpmath.mpf(1)) - 1) < 1e-20
        assert abs(mpmath.diff(f, a) - 1) < 1e-20


@pytest.mark.parametrize("q", [0, 1, 6])
@pytest.mark.parametrize("s", S_SAMPLES[:3], ids=str)
def test_cq_solves_ode_and_bcs_at_30_digits(s, q):
    with mpmath.workdps(30):
        a, g, Om = mpmath.mpf(ALPHA), mpmath.mpf(GAMMA), mpmath.mpf(OMEGA)
        f = lambda r: G.cq_mp(r, s, q, a, g, Om)  # noqa: E731
        kap2 = (Om * s) ** 2 + (q * mpmath.pi * g) ** 2
        scale = abs(f(mpmath.mpf(1))) + 1
        assert abs(_ode_residual(f, mpmath.mpf("1.4"), kap2)) < 1e-20 * scale * (1 + abs(kap2))
        assert abs(mpmath.diff(f, mpmath.mpf(1)) + (1 if q == 0 else 2)) < 1e-20     # −Δ_q
        assert abs(mpmath.diff(f, a)) < 1e-20


def test_mp_and_numpy_backends_agree_over_the_s_plane():
    # |s| from 1e-3 to 1e4, right half-plane including arg s = ±1.55 (near the imaginary axis), and
    # Re s < 0 (Talbot); q up to 1000; α from 1.01 to 50. Tolerance: 1e-12, or the conditioning of
    # e^{−κ(α−1)} in double precision (its argument carries an absolute rounding error ~ε|κ|(α−1)).
    worst = 0.0
    for alpha in (1.01, 2.0, 50.0):
        fl = Acoustic(alpha, GAMMA, OMEGA)
        for mag in (1e-3, 1e-1, 1.0, 30.0, 1e3, 1e4):
            for ph in (0.0, 1.55, -1.55, 2.4):
                s = mag * np.exp(1j * ph)
                for q in (0, 1, 10, 1000):
                    v = fl.c_q(1.0, s, q)
                    with mpmath.workdps(20):      # reference: 20 digits ≫ the 12 tested
                        m = complex(G.cq1_mp(mpmath.mpc(s), q, mpmath.mpf(alpha), mpmath.mpf(GAMMA), mpmath.mpf(OMEGA)))
                    kap = abs(np.sqrt((OMEGA * s) ** 2 + (q * np.pi * GAMMA) ** 2))
                    tol = max(1e-12, 20 * 2.2e-16 * kap * (alpha - 1))
                    assert np.isfinite(v) and abs(v - m) <= tol * abs(m), (alpha, s, q, v, m)
                    worst = max(worst, abs(v - m) / abs(m) / tol)
                v = fl.c_i(1.0, s)
                with mpmath.workdps(20):
                    m = complex(G.ci1_mp(mpmath.mpc(s), mpmath.mpf(alpha), mpmath.mpf(OMEGA)))
                tol = max(1e-12, 20 * 2.2e-16 * abs(OMEGA * s) * (alpha - 1))
                assert np.isfinite(v) and abs(v - m) <= tol * abs(m), (alpha, s, v, m)
    assert worst <= 1


@pytest.mark.parametrize("s", [0.3 + 0.2j, 1 + 4j, 0.01 + 0.5j])
def test_paper_JY_form_equals_IK_form(s):
    # Eq. (58) as printed, k_q = i√((Ωs)² + (qπγ)²), evaluated with mpmath's J and Y at 50 digits
    with mpmath.workdps(50):
        a, r = mpmath.mpf(ALPHA), mpmath.mpf("1.3")
        dJ = lambda x: mpmath.besselj(1, x, derivative=1)  # noqa: E731
        dY = lambda x: mpmath.bessely(1, x, derivative=1)  # noqa: E731
        J, Y = (lambda x: mpmath.besselj(1, x)), (lambda x: mpmath.bessely(1, x))
        k0 = 1j * OMEGA * mpmath.mpc(s)
        ci = ((dY(k0 * a) - dY(k0)) * J(k0 * r) - (dJ(k0 * a) - dJ(k0)) * Y(k0 * r)) / (
            k0 * (dJ(k0) * dY(k0 * a) - dJ(k0 * a) * dY(k0)))
        q = 3
        kq = 1j * mpmath.sqrt((OMEGA * mpmath.mpc(s)) ** 2 + (q * mpmath.pi * GAMMA) ** 2)
        cq = -2 * (dY(kq * a) * J(kq * r) - dJ(kq * a) * Y(kq * r)) / (kq * (dJ(kq) * dY(kq * a) - dJ(kq * a) * dY(kq)))
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    assert abs(complex(fl.c_i(1.3, s, digits=30)) - complex(ci)) < 1e-14 * abs(complex(ci))
    assert abs(complex(fl.c_q(1.3, s, q, digits=30)) - complex(cq)) < 1e-14 * abs(complex(cq))


def test_even_in_s_and_real_on_real_axis():
    # κ depends on s² only, and the kernel is even in κ: ĉ(−s) = ĉ(s); real for real s: ĉ(s̄) = conj ĉ(s)
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    s = np.array([0.3 + 2j, 1.5 - 0.7j, 4 + 40j])
    for q in (0, 2):
        assert np.allclose(fl.c_q(1.0, -s, q), fl.c_q(1.0, s, q), rtol=1e-12, atol=0)
        assert np.allclose(fl.c_q(1.0, s.conj(), q), fl.c_q(1.0, s, q).conj(), rtol=1e-12, atol=0)
    assert np.allclose(fl.c_i(1.0, -s), fl.c_i(1.0, s), rtol=1e-12, atol=0)


def test_incompressible_limit_is_potential_flow():
    # Ω → 0: ĉ_q(r, s) → c_q(r), ĉ_i(r, s) → r, and the modal kernels → (φ⁰, A); error O((Ωs)² ln Ωs)
    s = np.array([0.5 + 1j, 2 - 3j, -1 + 0.5j])
    P = Potential(ALPHA, GAMMA)
    fl = Acoustic(ALPHA, GAMMA, 1e-6)
    K = fl.kernels(s, 4)
    assert np.max(np.abs(K.C - P.added_mass(4)[None])) < 1e-9
    assert np.max(np.abs(K.C_i - beam.phi0(4)[None])) < 1e-9
    r = np.array([1.0, 1.5, 2.0])
    assert np.allclose(fl.c_i(r, 1 + 1j), r, rtol=1e-9)
    assert np.allclose(fl.c_q(r, 1 + 1j, 3), P.c_q(r, 3), rtol=1e-9)


def test_large_s_radiation_limit_and_parseval():
    # Re s → ∞: ĉ_q(1, s) = Δ_q g(κ) + O(e^{−2κ(α−1)}), g = 1/κ − 1/(2κ²) + O(κ⁻³) (plane-wave
    # radiation, positive: the force opposes the wall velocity); ĉ_i(1, s) = −g(Ωs) → −1/(Ωs)
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    s = 1e4
    for q in (0, 1, 5):
        kap = np.sqrt((OMEGA * s) ** 2 + (q * np.pi * GAMMA) ** 2)
        dq = 1 if q == 0 else 2
        assert fl.c_q(1.0, s, q).real == pytest.approx(dq * (1 / kap - 1 / (2 * kap**2)), rel=1e-7)
    assert fl.c_i(1.0, s).real == pytest.approx(-(1 / (OMEGA * s) - 1 / (2 * (OMEGA * s) ** 2)), rel=1e-7)
    # Σ_q Δ_q φ_m^q φ_n^q = δ_mn (Parseval for the cosine series): Ωs·Ĉ(s) → I, with the 1/(2κ) correction
    K = fl.kernels([1e3], 5)
    assert np.max(np.abs(OMEGA * 1e3 * K.C[0] - np.eye(5))) < 1e-3
    assert np.max(np.abs(OMEGA * 1e3 * K.C_i[0] + beam.phi0(5))) < 1e-3


def test_tail_against_brute_force_and_two_precisions():
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    s = np.array([0.5 + 1j, 0.1 - 0.3j, -0.5 + 3j, 3 + 60j])
    K = fl.kernels(s, 5)
    brute = fl.kernels(s, 5, Q=8000)          # truncation error ~ Q⁻⁴ ≈ 1e-16 relative
    assert np.max(np.abs(K.C - brute.C)) < 1e-13
    assert np.allclose(K.C, np.swapaxes(K.C, 1, 2), rtol=0, atol=1e-15)
    fl2 = Acoustic(ALPHA, 0.5, OMEGA)         # fewer direct terms at high precision
    Km = fl2.kernels([mpmath.mpc("0.5", "1")], 3, digits=20)
    Kd = fl2.kernels([0.5 + 1j], 3)
    assert np.max(np.abs(np.array(Km.C[0], dtype=complex) - Kd.C[0])) < 1e-14
    assert np.max(np.abs(np.array(Km.C_i[0], dtype=complex) - Kd.C_i[0])) < 1e-14


def _first_pole(alpha):
    """μ > 0 with J₁'(μ)Y₁'(μα) − J₁'(μα)Y₁'(μ) = 0 (the J/Y cross product of Eq. 58): s = iμ/Ω is a pole."""
    f = lambda m: (mpmath.besselj(1, m, 1) * mpmath.bessely(1, m * alpha, 1)  # noqa: E731
                   - mpmath.besselj(1, m * alpha, 1) * mpmath.bessely(1, m, 1))
    grid = [0.05 * k for k in range(1, 100)]
    for a, b in zip(grid, grid[1:]):
        if f(a) * f(b) < 0:
            return float(mpmath.findroot(f, (a, b), solver="anderson"))
    raise AssertionError("no pole found")


def test_pole_on_the_imaginary_axis_is_refused():
    mu = _first_pole(ALPHA)
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    with pytest.raises(ValueError, match="pole"):
        fl.kernels([1j * mu / OMEGA], 3)
    with pytest.raises(ValueError, match="pole"):
        fl.c_i(1.0, 1j * mu / OMEGA)
    # just off the axis the kernel is finite, and large (a resonance)
    assert np.all(np.isfinite(fl.kernels([1e-6 + 1j * mu / OMEGA], 3).C))
    assert abs(fl.c_i(1.0, 1e-6 + 1j * mu / OMEGA)) > 1e3


def test_kernels_shapes_and_vectorisation():
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    s = 0.5 + 1j * np.linspace(0, 50, 200)
    K = fl.kernels(s, 4)
    assert K.C.shape == (200, 4, 4) and K.C_i.shape == (200, 4) and not fl.instantaneous
    one = fl.kernels(s[17:18], 4)
    assert np.allclose(one.C[0], K.C[17], rtol=1e-13, atol=1e-15)
    # field kernel: m = 0 gives −ĉ_i cos θ; at θ = π/2 everything vanishes
    assert np.allclose(fl.pressure_kernel(1.5, 0.0, 0.5, 1 + 1j, 0), -fl.c_i(1.5, 1 + 1j))
    assert np.allclose(fl.pressure_kernel(1.5, np.pi / 2, 0.5, 1 + 1j, 2, Q=20), 0, atol=1e-15)


@pytest.mark.parametrize("args,name", [((1.0, 0.2, 1.0), "alpha"), ((2.0, -0.1, 1.0), "gamma"),
                                       ((2.0, 0.2, 0.0), "Omega"), ((2.0, 0.2, float("inf")), "Omega")])
def test_bad_parameters(args, name):
    with pytest.raises(ValueError, match=name):
        Acoustic(*args)


def test_bad_arguments():
    fl = Acoustic(ALPHA, GAMMA, OMEGA)
    with pytest.raises(ValueError, match="s"):
        fl.kernels([np.nan + 1j], 2)
    with pytest.raises(ValueError, match="r"):
        fl.c_i(0.5, 1.0)
    with pytest.raises(ValueError, match="q"):
        fl.c_q(1.0, 1.0, -2)


@pytest.mark.parametrize("alpha", [1.05, 1.5, 2.0, 4.0])
def test_double_hankel_form_against_30_digits(alpha):
    """ĉ_q(1, s) by the Hankel form (fluids/_acoustic_hankel.py, |κ| ≥ 22.6) vs the generated kernel
    at 30 digits, over propagating (Re κ small: the reflection term E = e^{-2κ(α-1)} of modulus ~1)
    and evanescent modes, |κ| ≤ 3e3.

    Tolerance from first-order error analysis: the denominator p₂(u) − E p₂(−u) cancels near a pole
    (propagating modes), with condition number cond = (|p₂(u)| + |E p₂(−u)|) / |p₂(u) − E p₂(−u)|,
    and the rounding of κ² = (Ωs)² + (qπγ)² (relative ε·m, m = (|Ωs|² + (qπγ)²)/|κ|², the
    cancellation of the two squares) moves E by 2(α−1)|κ|·εm: relative error
    ≤ 8ε·cond·(1 + 2(α−1)|κ| m) plus 4e-15 for the series. The generated double kernel (AMOS) is held to the same bound: both
    routes lose digits alike there (measured: 1e-13 at |κ| ~ 1e3 for both); elsewhere ~1e-15.
    The compiled loop and its numpy twin are held to it each.
    """
    from fsilib.fluids import _acoustic_hankel as H

    rng = np.random.default_rng(int(alpha * 100))
    s = np.concatenate([rng.uniform(0.05, 1.0, 12) + 1j * rng.uniform(-3e3, 3e3, 12), [30.0 + 0j, 0.5 + 200j]])
    q = rng.integers(0, 4000, s.size)
    kappa = np.sqrt(s**2 + np.pi**2 * 0.04 * q**2)
    keep = np.abs(kappa) >= H.radius(alpha)
    assert keep.sum() >= 10
    s, q, kappa = s[keep], q[keep], kappa[keep]
    ref, tol = _hankel_reference(s, q, kappa, alpha)
    for name, got in (("compiled", H.cq1(kappa, q, alpha)), ("numpy twin", H.cq1_numpy(kappa, q, alpha)),
                      ("generated (AMOS)", G.cq1_np(s, q, alpha, 0.2, 1.0))):
        err = np.abs(got - ref) / np.abs(ref)
        assert np.all(err <= tol), (name, s[err > tol], q[err > tol], err[err > tol], tol[err > tol])


def _hankel_reference(s, q, kappa, alpha, gamma=0.2, Omega=1.0):
    """(ĉ_q(1, s) at 30 digits by the generated kernel, the relative tolerance of a double evaluation)
    for the pairs (s, q) with κ_q their double κ (the first-order bound of the 30-digit test's docstring)."""
    import mpmath
    from fsilib.fluids import _acoustic_hankel as H

    p1, p2, _ = H._series(alpha)
    u = 1 / kappa
    E = np.exp(-2 * (alpha - 1) * kappa)
    P2p, P2m = H._horner(p2[:26], u), H._horner(p2[:26], -u)
    cond = (np.abs(P2p) + np.abs(E * P2m)) / np.abs(P2p - E * P2m)
    m = (np.abs(Omega * s) ** 2 + (np.pi * gamma * q) ** 2) / np.abs(kappa) ** 2
    tol = 4e-15 + 8 * 2.2e-16 * cond * (1 + 2 * (alpha - 1) * np.abs(kappa) * m)
    with mpmath.workdps(30):
        ref = np.array([complex(G.cq1_mp(mpmath.mpc(sv), int(qv), mpmath.mpf(alpha), mpmath.mpf(str(gamma)),
                                         mpmath.mpf(str(Omega)))) for sv, qv in zip(s, q)])
    return ref, tol


def test_double_hankel_grid_from_a_later_q_against_30_digits():
    """cq1_grid on a q-chunk that starts past 0 (as the kernels' direct sum calls it): the terms q ≥ limit
    are 0 and marked done; the others, sampled over every row, within the bound of the 30-digit test."""
    from fsilib.fluids import _acoustic_hankel as H

    alpha, gamma, Omega = 2.0, 0.2, 1.0
    s = np.array([0.4 + 80j, 0.4 + 200j, 0.6 + 260j, 1.0 - 90j, 0.05 + 400j, 0.05 + 900j])
    q = np.arange(300, 556)
    limit = np.array([250, 300, 301, 420, 10**6, 10**6])
    got, done = H.cq1_grid(s, q, alpha, gamma, Omega, limit)
    beyond = q[None, :] >= limit[:, None]
    assert np.all(got[beyond] == 0) and np.all(done[beyond])
    assert np.all(done[~beyond])                         # |κ| ≥ 22.6 everywhere here
    rows, cols = np.nonzero(~beyond)
    pick = np.random.default_rng(3).choice(rows.size, 60, replace=False)
    rows, cols = rows[pick], cols[pick]
    S, Q = s[rows], q[cols]
    kappa = np.sqrt((Omega * S) ** 2 + (np.pi * gamma * Q) ** 2)
    ref, tol = _hankel_reference(S, Q, kappa, alpha, gamma, Omega)
    err = np.abs(got[rows, cols] - ref) / np.abs(ref)
    assert np.all(err <= tol), (S[err > tol], Q[err > tol], err[err > tol], tol[err > tol])


def test_double_kernels_hankel_path_equals_generated_kernel_sum():
    """Ĉ(s) with the Hankel form vs the same q-sum with the generated kernel alone (≤ 1e-14 of max|C|)."""
    from fsilib._generated import acoustic as G

    f = Acoustic(2.0, 0.2, 1.0)
    s = np.array([0.4 + 3j, 0.4 + 80j, 0.6 + 400j, 2.0 + 0.1j])
    got = f._direct_np(s, 4, 300)
    P = beam.projections(4, 299)
    q = np.arange(300)
    c = G.cq1_np(s[:, None], q[None, :], 2.0, 0.2, 1.0)
    ref = np.einsum("sq,mq,nq->smn", c, P, P)
    assert np.max(np.abs(got - ref)) <= 1e-14 * np.max(np.abs(ref))


@pytest.mark.parametrize("Q", [None, 40])
def test_kernels_in_blocks_of_s_equal_one_piece(monkeypatch, Q):
    """Double-precision kernels are computed in blocks of S_BLOCK samples (memory): the blocks give
    the values of one piece, and the largest Q and tail estimate over the blocks."""
    import fsilib.fluids.acoustic as acoustic

    f = Acoustic(2.0, 0.2, 1.0)
    s = 0.05 + 1j * np.linspace(-400.0, 400.0, 23)
    whole = f.kernels(s, 3, Q=Q)
    monkeypatch.setattr(acoustic, "S_BLOCK", 5)
    blocks = f.kernels(s, 3, Q=Q)
    # equal but for the rounding of the BLAS products (their summation order depends on the rows)
    assert np.abs(blocks.C - whole.C).max() <= 1e-15 * np.abs(whole.C).max()
    assert np.array_equal(blocks.C_i, whole.C_i)
    assert blocks.Q == whole.Q and blocks.tail_estimate == whole.tail_estimate


@pytest.mark.parametrize("alpha", [1.5, 2.0, 5.0])
def test_double_taylor_path_against_30_digits(alpha):
    """ĉ_q(1, s) by the Taylor series in (Ωs)² (fluids/_acoustic_taylor.py) vs the generated kernel at
    30 digits: at random small-Ω samples, and on the edge of the region where the series is used,
    |Ωs|² = k_q²/4, in the directions of the poles (negative real (Ωs)²: propagating modes) and
    across. Rounding stays at a few ε (measured 2e-16; the generated double kernel 4e-16)."""
    from fsilib.fluids import _acoustic_taylor as T

    rng = np.random.default_rng(7)
    Om = 1e-3
    s = rng.uniform(0.01, 2, 40) + 1j * rng.uniform(-400, 400, 40)
    q = rng.integers(1, 36, 40)
    k2 = (q * np.pi * 0.2) ** 2
    # edge points: (Ωs)² = k_q²/4 · e^{iφ}, φ = π (toward the poles), ±π/2, 0
    qe = np.repeat(np.array([1, 3, 10, 30]), 4)
    phi = np.tile([np.pi * (1 - 1e-12), np.pi / 2, -np.pi / 2, 0.0], 4)
    se = np.sqrt(0.999 * (qe * np.pi * 0.2) ** 2 / 4 * np.exp(1j * phi)) / Om
    s, q = np.concatenate([s, se]), np.concatenate([q, qe])
    w = (Om * s) ** 2
    use = T.applies(w, q, alpha, 0.2)
    assert use[-qe.size:].all() and use.sum() >= 40
    val = T.cq1(w[use], q[use], alpha, 0.2)
    with mpmath.workdps(30):
        for v, sv, qv in zip(val, s[use], q[use]):
            ref = complex(G.cq1_mp(mpmath.mpc(sv), int(qv), mpmath.mpf(alpha), mpmath.mpf("0.2"), mpmath.mpf(Om)))
            assert abs(v - ref) <= 2e-15 * abs(ref), (sv, qv, abs(v - ref) / abs(ref))
    # not used for q = 0 nor beyond a quarter of k_q²
    assert not np.any(T.applies(np.zeros(3), 0, alpha, 0.2))
    assert not np.any(T.applies(1.01 * 0.25 * k2, q[:k2.size], alpha, 0.2))


def test_double_kernels_taylor_path_equals_generated_kernel_sum():
    """Ĉ(s) at small Ω (Taylor series for most terms) vs the same q-sum with the generated kernel alone."""
    f = Acoustic(2.0, 0.2, 1e-3)
    s = np.array([0.4 + 3j, 0.4 + 80j, 0.6 + 400j, 2.0 + 0.1j])
    got = f._direct_np(s, 4, 60)
    P = beam.projections(4, 59)
    q = np.arange(60)
    c = G.cq1_np(s[:, None], q[None, :], 2.0, 0.2, 1e-3)
    ref = np.einsum("sq,mq,nq->smn", c, P, P)
    assert np.max(np.abs(got - ref)) <= 1e-14 * np.max(np.abs(ref))
