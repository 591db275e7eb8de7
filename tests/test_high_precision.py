"""The fast reference-grade (mpmath-precision) paths against the plain mpmath paths they replace.

Second method for every check: the same kernels with ``_special.MP_BACKEND = "mpmath"``
(mpmath.besseli/besselk) and ``_arb.AVAILABLE = False`` (object-array dot products and fsum,
mpmath.zeta) — the code as it was before the Arb paths; plus the double-precision potential added
mass against its 30-digit value (independent arithmetic: numpy/scipy).
"""
import mpmath
import numpy as np
import pytest

from fsilib import _arb, _special
from fsilib.fluids import Acoustic, Potential
from fsilib.fluids import _qseries as _pot

pytestmark = pytest.mark.skipif(not _arb.AVAILABLE, reason="python-flint not installed: nothing fast to test")


@pytest.fixture
def reference_paths(monkeypatch):
    """Switch to the plain mpmath implementation (and forget cached Hurwitz tables)."""
    def switch():
        monkeypatch.setattr(_special, "MP_BACKEND", "mpmath")
        monkeypatch.setattr(_arb, "AVAILABLE", False)
        _pot.hurwitz_tables.cache_clear()
    yield switch
    _pot.hurwitz_tables.cache_clear()


def _rel(a, b):
    with mpmath.workdps(60):
        return max(abs(x - y) for x, y in zip(np.ravel(a), np.ravel(b))) / max(abs(y) for y in np.ravel(b))


# s: right half-plane (de Hoog), left half-plane (Talbot contour), near the imaginary axis
S_VALUES = [mpmath.mpc("0.5", "3"), mpmath.mpc("-1.5", "2.5"), mpmath.mpc("1e-3", "7.1")]


def test_acoustic_kernels_fast_equal_plain_mpmath(reference_paths):
    """Ĉ_i, Ĉ (direct sum + closed-form tail) at 20 digits: Arb paths = mpmath paths to the rounding."""
    D = 20
    fluid = Acoustic(2.0, 1.0, 1.0)       # γ = 1: few direct terms, so that the mpmath path stays fast
    with mpmath.workdps(D):
        s = np.array(S_VALUES, dtype=object)
    fast = fluid.kernels(s, 3, digits=D)
    reference_paths()
    ref = Acoustic(2.0, 1.0, 1.0).kernels(s, 3, digits=D)
    assert fast.Q == ref.Q
    # the rounding of the direct sum is what tail_estimate reports (√Q 10^{-D} max|C|)
    assert _rel(fast.C, ref.C) < 10 * 10.0 ** (-D) * np.sqrt(fast.Q)
    assert _rel(fast.C_i, ref.C_i) < 10.0 ** (-D + 1)
    assert isinstance(fast.C[0, 0, 0], mpmath.mpc)


def test_acoustic_truncated_sum_fast_equal_plain_mpmath(reference_paths):
    """Integer Q (no tail): the Arb Gram product against the object-array dot at 30 digits."""
    D = 30
    fluid = Acoustic(2.0, 0.2, 1.0)
    with mpmath.workdps(D):
        s = np.array([mpmath.mpc("0.25", "4")], dtype=object)
    fast = fluid.kernels(s, 4, Q=12, digits=D)
    reference_paths()
    ref = Acoustic(2.0, 0.2, 1.0).kernels(s, 4, Q=12, digits=D)
    assert _rel(fast.C, ref.C) < 10.0 ** (-D + 1)


def test_potential_double_agrees_with_30_digits():
    """The double added mass (Arb Hurwitz tail at 26 digits) equals the 30-digit one to 1e-15 (paper case)."""
    fluid = Potential(2.0, 0.2)
    A = fluid.added_mass(9)
    A30 = fluid.added_mass(9, digits=30)
    assert isinstance(A30[0, 0], mpmath.mpf) and A.dtype == float
    assert float(_rel(A, A30)) < 1e-15
    # and within its own error estimate for a narrow gap (long direct sum)
    narrow = Potential(1.2, 0.1)
    Ad, _, est = narrow._added_mass(6, None, None)
    A30 = narrow.added_mass(6, digits=30)
    with mpmath.workdps(30):
        err = max(abs(x - y) for x, y in zip(Ad.ravel(), A30.ravel()))
    assert float(err) < est


def test_potential_30_digits_fast_equal_plain_mpmath(reference_paths):
    D = 20
    fast = Potential(2.0, 1.0).added_mass(4, digits=D)
    reference_paths()
    ref = Potential(2.0, 1.0).added_mass(4, digits=D)
    assert isinstance(fast[0, 0], mpmath.mpf)
    assert _rel(fast, ref) < 10.0 ** (-D + 1)


def _zeta_reference(p, num, den):
    """ζ(p, a), a = Q or Q + 1/2, from the Riemann zeta: ζ(p, 1) = ζ(p), ζ(p, 1/2) = (2^p − 1) ζ(p),
    minus the finite sum of the first terms, at enough digits for the cancellation.

    (Not mpmath.zeta(p, a): measured, mpmath 1.3 is wrong by up to 6e-13 relative at 40 digits for
    integer p ≥ 10 and a ≳ 20, e.g. ζ(30, 65); its Riemann zeta is fine.)
    """
    a = mpmath.mpf(num) / den
    with mpmath.workdps(60 + int(p * mpmath.log10(2 * a + 2))):
        a = mpmath.mpf(num) / den
        start = mpmath.mpf(1) if den == 1 else mpmath.mpf(1) / 2
        whole = mpmath.zeta(p) * (1 if den == 1 else 2**p - 1)
        return +(whole - mpmath.fsum((start + k) ** (-p) for k in range(int(a - start))))


def test_hurwitz_zeta_against_closed_forms():
    for p, num, den in [(2, 7, 1), (5, 20, 1), (30, 65, 1), (37, 41, 2), (120, 13, 2)]:
        ref = _zeta_reference(p, num, den)
        with mpmath.workdps(40):
            assert abs(_arb.hurwitz_zeta(p, num, den) / ref - 1) < mpmath.mpf(10) ** (-39), (p, num, den)


def test_gram_and_hankel_products_against_mpmath_sums():
    rng = np.random.default_rng(3)
    with mpmath.workdps(30):
        P = np.array([[mpmath.mpf(float(x)) / 7 for x in row] for row in rng.normal(size=(3, 40))], dtype=object)
        c = [mpmath.mpc(float(x), float(y)) / 3 for x, y in rng.normal(size=(40, 2))]
        ref = (P * np.array(c, dtype=object)[None, :]).dot(P.T)
        got = _arb.gram(_arb.arb_rows(P), c)
        assert _rel(got, ref) < mpmath.mpf(10) ** (-29)
        creal = [mpmath.re(v) for v in c]
        got_r = _arb.gram(_arb.arb_rows(P), creal)
        assert isinstance(got_r[0, 0], mpmath.mpf)
        table = [mpmath.mpf(1) / (k + 3) ** 2 for k in range(60)]
        G = c[:20]
        ref = [mpmath.fsum(G[p] * table[i + p] for p in range(20)) for i in range(30)]
        got = _arb.hankel_products(G, _arb.arb_rows([table])[0], 30)
        assert _rel(got, ref) < mpmath.mpf(10) ** (-29)


def test_hurwitz_tables_derived_from_a_base_keep_the_precision():
    """Tables at Q₀ off the base grid (derived by the recurrence) against the closed-form reference."""
    with mpmath.workdps(40):
        for Q0, P in [(113, 198), (479, 230), (18505, 64)]:
            zb, _ = _pot._arb_hurwitz_tables(Q0, P, 40)
            for p in (5, 37, P - 1):
                ref = _zeta_reference(p, Q0, 1) / mpmath.pi ** p
                assert abs(_arb._mpf_of(zb[p]) / ref - 1) < mpmath.mpf(10) ** (-39), (Q0, P, p)


def test_results_do_not_depend_on_the_call_history():
    """A derived Hurwitz table is a function of (Q₀, P, dps) only: same added mass, fresh or after other calls."""
    def clear():
        for f in (_pot.hurwitz_tables, _pot._arb_base_table, _pot._arb_hurwitz_tables):
            f.cache_clear()

    clear()
    fresh = Potential(1.9076825572748506, 0.10864523571042646).added_mass(4)
    fresh30 = Potential(1.5, 0.3).added_mass(3, digits=30)
    clear()
    Potential(2.739984507583272, 0.9789217328808983).added_mass(2)      # seeds other tables first
    Potential(1.5, 0.31).added_mass(3, digits=30)
    after = Potential(1.9076825572748506, 0.10864523571042646).added_mass(4)
    after30 = Potential(1.5, 0.3).added_mass(3, digits=30)
    assert fresh.tolist() == after.tolist()
    assert [repr(v) for v in fresh30.ravel()] == [repr(v) for v in after30.ravel()]


# ------------------------------------------------------------------------------ fast acoustic q-sum
def _cq_reference(fluid, s, q):
    """ĉ_q(1, s)/Δ_q by the generated kernel with Arb Bessel functions (fsilib._arb, itself tested
    against mpmath.besseli/besselk in tests/test_special.py)."""
    from fsilib._generated import acoustic as _ga

    a, g, Om = (mpmath.mpf(v) for v in (fluid.alpha, fluid.gamma, fluid.Omega))
    return _ga.cq1_mp(s, q, a, g, Om) / (1 if q == 0 else 2)


@pytest.mark.parametrize("D, s, Q0, step", [
    (43, ("0.7626", "120.3"), 330, 1),     # propagating (Hankel with reflections), near cut-off, evanescent
    (43, ("12.2", "40.5"), 200, 1),        # Re s large: reflection-free Hankel form for most q
    (60, ("0.5", "75.1"), 260, 3),         # a higher precision (other truncations and radius)
])
def test_acoustic_fast_q_terms_equal_generated_kernel(D, s, Q0, step):
    """Every branch of fluids/_acoustic_arb.QSum (Hankel form with and without reflections, ascending
    series at κ with Hankel or ascending at ακ) against the generated Eq. (58) to 100 ulps."""
    from fsilib.fluids._acoustic_arb import QSum

    fluid = Acoustic(2.0, 0.2, 1.0)
    with mpmath.workdps(D):
        sv = mpmath.mpc(*s)
        qs = QSum(fluid, 3, mpmath.mp.prec)
        got = qs.cq(sv, Q0)
        assert qs.stats["bessel"] > 0 and qs.stats["hankel"] + qs.stats["hankel_free"] > 0
        worst = 0
        for q in range(0, Q0, step):
            ref = _cq_reference(fluid, sv, q)
            assert got[q].rel_accuracy_bits() > mpmath.mp.prec - 8, q
            worst = max(worst, abs(_arb.to_mpc(got[q]) - ref) / abs(ref))
    assert worst < mpmath.mpf(10) ** (-D + 2)


def test_acoustic_kernels_fast_path_equal_reference_path(monkeypatch):
    """Ĉ (direct sum + tail) with the fast q-sum (Q₀ rounded up, tail orders of the worst case) against
    the generated kernel for every q (FAST_QSUM off): the same to the rounding the kernels report."""
    from fsilib.fluids import acoustic as _ac

    D = 30
    with mpmath.workdps(D):
        s = np.array([mpmath.mpc("0.76", "35.2"), mpmath.mpc("3.05", "-8.4")], dtype=object)
    fast = Acoustic(2.0, 0.2, 1.0).kernels(s, 4, digits=D)
    monkeypatch.setattr(_ac, "FAST_QSUM", False)
    ref = Acoustic(2.0, 0.2, 1.0).kernels(s, 4, digits=D)
    assert _rel(fast.C, ref.C) < 10 * 10.0 ** (-D) * np.sqrt(fast.Q)
    assert fast.Q >= ref.Q


def test_arb_matrix_conversion_beyond_the_double_range():
    """Entries of 1e500 (the acoustic G_p at |s| ~ 100 reach 1e460) convert; a too wide ball raises."""
    fl = _arb._flint
    with fl.ctx.workprec(200):
        M = fl.acb_mat([[fl.acb(fl.arb(10) ** 500, 1)], [fl.acb(3)]])
    with mpmath.workdps(50):
        out = _arb._to_objects(M, 2, 1, mpmath.mp.prec)
        assert abs(out[0, 0] / mpmath.mpf(10) ** 500 - 1) < mpmath.mpf(10) ** -49 and out[1, 0] == 3
        wide = fl.acb_mat([[fl.acb(fl.arb(10 ** 500, 10 ** 480))]])
        with pytest.raises(ArithmeticError, match="lost its precision"):
            _arb._to_objects(wide, 1, 1, mpmath.mp.prec)


def test_arb_solve_against_mpmath_lu_solve():
    rng = np.random.default_rng(5)
    with mpmath.workdps(40):
        A = [[mpmath.mpc(*map(float, rng.normal(size=2))) for _ in range(6)] for _ in range(6)]
        b = [mpmath.mpc(*map(float, rng.normal(size=2))) for _ in range(6)]
        ref = mpmath.lu_solve(mpmath.matrix(A), mpmath.matrix(b))
        got = _arb.solve(A, b)
        assert max(abs(got[i] - ref[i]) for i in range(6)) / max(abs(v) for v in ref) < mpmath.mpf(10) ** -38


def test_response_functions_in_arb_equal_coupling():
    """The Arb solve of the coupled system (ModalSystem.response_functions, arb=True) = mpmath's LU."""
    from fsilib.coupling import ModalSystem

    system = ModalSystem(Acoustic(2.0, 1.0, 1.0), 3, 0.3, 0.125, digits=30)
    with mpmath.workdps(30):
        s = np.array([mpmath.mpc("0.5", "7.25")], dtype=object)
        kern = system.kernels(s)
        ref = system.response_functions(s, kern, arb=False)
        got = system.response_functions(s, kern, arb=True)
        default = system.response_functions(s, kern)
    assert _rel(got, ref) < 10.0 ** -28
    assert all(a == b for a, b in zip(default.ravel(), got.ravel()))   # Arb is the default with python-flint


def test_high_precision_history_draws_only_the_bands_of_its_grid():
    """At mpmath precision the first evaluation's grid picks the bands (samples identical per band):
    two late times draw band 0 only, and give the values of the object that drew all 17 bands."""
    from fsilib.fluids import InVacuo
    from fsilib.responses import InvertedSolution

    t = np.array([20.0, 24.0])
    hinted = InvertedSolution(InVacuo(), 2, 0.3, 0.125, 24.2, digits=20)
    x = hinted.tip_displacement(t).values
    prep = hinted.prepared("displacement")
    assert sorted(prep._bands) == [0]
    assert hinted.samples_drawn == 2 * prep._bands[0].n_terms
    full = InvertedSolution(InVacuo(), 2, 0.3, 0.125, 24.2, digits=20)
    full.prepared("displacement")               # no grid: every band t_max/2^j, j <= 16
    assert len(full.prepared("displacement")._bands) == 17
    y = full.tip_displacement(t).values
    assert [repr(v) for v in x] == [repr(v) for v in y]
