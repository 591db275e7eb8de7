"""Exponentially scaled I_0, I_1, K_0, K_1 by python-flint (Arb ball arithmetic) for mpmath callers.

Arb evaluates e^{-z} I_nu(z) (``acb.bessel_i(nu, scaled=True)``) and e^{z} K_nu(z)
(``acb.bessel_k(nu, scaled=True)``) as *balls* [mid ± rad] whose radius is a rigorous bound of
the error. This module

* converts an ``mpmath.mpf``/``mpc`` to an ``acb`` exactly (mantissa and exponent, no decimal
  string and no double on the way),
* evaluates at the caller's mpmath precision p (``mpmath.mp.prec`` bits) plus ``GUARD_BITS``,
  inside ``flint.ctx.workprec`` (the flint context is never changed globally), by the forced
  asymptotic series of Tricomi's U where it can reach p bits (:func:`_asymptotic`), else by
  ``bessel_i``/``bessel_k`` with the bits its ascending series will lose added up front
  (:func:`_first_precision`),
* looks at the ball before converting it back: when its relative accuracy is below p + 2 bits
  (the Arb series for K near |z| ~ 10..50 loses bits to cancellation; a ball may even contain 0
  and carry no information) the evaluation is repeated at a higher precision (``MAX_RETRIES``
  times, the extra precision doubling each time), and a ``ArithmeticError`` is raised if the ball
  never becomes informative (never observed on the test grid),
* returns the midpoint rounded to p bits (``mpmath.mpf((man, exp))`` is exact, the final ``+x``
  rounds once).

Measured (benchmarks/high_precision.py, 30 digits, complex 1e-3 ≤ |z| ≤ 1e4, machine load ~9):
0.02–0.2 ms per call against 0.1–110 ms for ``mpmath.besseli``/``besselk``; agreement with
mpmath ≤ 2·10^{-D-1} relative at D = 20, 30, 50 (tests/test_special.py).

Not thread-safe (neither is mpmath's precision): ``flint.ctx`` is process-global.

Also here: Hurwitz ζ(p, a) (:func:`hurwitz_zeta`) and the two linear-algebra kernels of the
q-series, the Gram sum Σ_q φ_m^q φ_n^q c_q (:func:`gram`) and the Hankel products of the closed-form
tail (:func:`hankel_products`), in Arb matrices with the radii checked.
"""
from __future__ import annotations

import math

import mpmath
import numpy as np

try:  # python-flint is optional: fsilib._special falls back to its own mpmath series
    import flint as _flint
except ImportError:  # pragma: no cover - exercised only where python-flint is missing
    _flint = None

__all__ = ["AVAILABLE", "arb_rows", "gram", "hankel_products", "hurwitz_zeta", "ive_arb", "kve_arb", "to_acb", "to_mpc"]

#: python-flint importable
AVAILABLE = _flint is not None
#: bits added to the caller's precision for the first Arb evaluation
GUARD_BITS = 24
#: re-evaluations at doubled extra precision when the ball is too wide
MAX_RETRIES = 6


def _arb_of(x):
    """mpf (or int/float) → arb, exactly."""
    x = mpmath.mpf(x)
    sign, man, exp, _ = x._mpf_
    if not man:
        if x != 0:  # inf or nan
            raise ValueError(f"z = {x} is not finite: the Bessel argument must be a finite complex number")
        return _flint.arb(0)
    return _flint.arb((-man if sign else man, exp))


def to_acb(z):
    """mpc / mpf / complex → flint.acb, exactly (call inside a flint precision context)."""
    z = mpmath.mpc(z)
    return _flint.acb(_arb_of(z.real), _arb_of(z.imag))


def _mpf_of(a):
    """Midpoint of an arb → mpf (exact construction, rounded to mpmath's current precision)."""
    man, exp = a.mid().man_exp()
    return mpmath.mpf((int(man), int(exp)))


def to_mpc(b):
    """Midpoint of an acb → mpc at mpmath's current precision (check the radius first)."""
    return mpmath.mpc(_mpf_of(b.real), _mpf_of(b.imag))


def _predicted_loss(method, z, prec):
    """Bits Arb loses to cancellation below its switch to the asymptotic expansion (|z| ≈ prec/2).

    Measured (python-flint 0.9): below |z| ≈ prec/2 Arb sums the ascending series, whose terms
    grow like e^{|z|} while e^{z}K(z) ~ 1 and e^{-z}I(z) ~ 1: it loses about (|z| + |Re z|)/ln 2
    bits for K and (|z| − Re z)/ln 2 for I (e.g. K_1 at |z| = 60, 124 bits: 140 bits lost).
    Asking for them at once avoids a failed first evaluation.
    """
    a = abs(complex(z))
    if a >= prec / 2:
        return 0
    re = float(mpmath.re(z))
    loss = (a + abs(re)) if method == "bessel_k" else (a - re)
    return int(loss / math.log(2))


def _first_precision(method, z, prec):
    """Working precision of the first Arb evaluation (target ``prec`` bits).

    Besides the predicted cancellation (:func:`_predicted_loss`): for a *real* argument Arb's K
    (python-flint 0.9) is 30–300x slower (5–120 ms instead of 0.1–0.4 ms) when x lies between
    about p/6 and 0.6 p (p the working precision in bits; measured at p = 124, 160, 250, 400),
    the band where it no longer sums the series. There the series is forced by p ≥ 6.5 x.
    """
    p = prec + GUARD_BITS
    if method == "bessel_k" and mpmath.im(z) == 0:
        x = abs(float(mpmath.re(z)))
        if x >= 0.6 * p:
            return p
        return max(p + int(2 * x / math.log(2)), int(6.5 * x) + 16)
    return p + _predicted_loss(method, z, p)


#: bits the forced asymptotic series of U(nu + 1/2, 2nu + 1, 2z) can deliver: its smallest term is
#: ~e^{-2|z|}, i.e. 2|z|/ln 2 bits (measured: 86 bits at |z| = 30, 130 at 45, full 162 at 60)
ASYMPTOTIC_BITS_PER_UNIT = 2 / math.log(2)


def _asymptotic(method, nu, z, prec):
    """The scaled I or K from Arb's *forced* asymptotic series of Tricomi's U, or None.

    e^{z} K_nu(z) = √π (2z)^nu U(nu + 1/2, 2nu + 1, 2z) (DLMF 10.39.6 with 13.6.10), and for Im z ≠ 0
    e^{-z} I_nu(z) = ±(√π/πi) (−2z)^nu [U(nu+1/2, 2nu+1, −2z) − e^{−2z} U(nu+1/2, 2nu+1, 2z)]
    (DLMF 10.34.2: I_nu(z) = ±[K_nu(z e^{∓πi}) − e^{±nu πi} K_nu(z)]/(πi), upper signs for Im z > 0;
    principal branches of U since ph(−2z) ∈ (−π, π)). Arb switches to this series by itself
    only beyond |z| ≈ 0.69 p (p bits) and sums the ascending series below, losing up to
    (|z| + |Re z|)/ln 2 bits that have to be paid for in working precision: measured 20–70x
    slower in 0.36 p ≲ |z| ≲ 0.69 p (python-flint 0.9, p = 167: 0.03–0.07 ms against 1.5–5 ms).
    The result is used only if the ball is accurate to p + 2 bits.
    """
    p = prec + GUARD_BITS
    if ASYMPTOTIC_BITS_PER_UNIT * abs(complex(z)) < p + 8:
        return None
    real_z = mpmath.im(z) == 0
    if method == "bessel_i" and real_z:
        return None   # Arb's own I is fast on the real axis (measured), and −2z sits on the cut of U
    with _flint.ctx.workprec(p):
        x = to_acb(z)
        a, b = _flint.arb(nu) + _flint.arb(1) / 2, 2 * nu + 1
        root_pi = _flint.arb.pi().sqrt()
        if method == "bessel_k":
            w = root_pi * (2 * x) ** nu * (2 * x).hypgeom_u(a, b, asymp=True)
        else:
            sigma = 1 if mpmath.im(z) > 0 else -1
            u = (-2 * x).hypgeom_u(a, b, asymp=True)
            if float(mpmath.re(z)) * 2 / math.log(2) < p + 8:   # e^{-2z} not negligible
                u = u - (-2 * x).exp() * (2 * x).hypgeom_u(a, b, asymp=True)
            w = sigma * root_pi * (-2 * x) ** nu * u * _flint.acb(0, -1) / _flint.arb.pi()
        if w.rel_accuracy_bits() >= prec + 2:
            return w
    return None


def _evaluate(method, nu, z):
    real = not isinstance(z, (mpmath.mpc, complex))
    prec = mpmath.mp.prec
    w = _asymptotic(method, nu, z, prec)
    if w is not None:
        if real and w.imag.is_zero():
            return _mpf_of(w.real)
        return to_mpc(w)
    extra = _first_precision(method, z, prec) - prec
    for _ in range(MAX_RETRIES + 1):
        with _flint.ctx.workprec(max(prec + extra, 2)):
            w = getattr(to_acb(z), method)(nu, scaled=True)
            # an exact ball (e.g. e^{-0} I_1(0) = 0) is informative however small
            acc = w.rel_accuracy_bits()
            if acc >= prec + 2 or w.is_exact():
                if real and w.imag.is_zero():  # real argument, real result: mpf as mpmath returns
                    return _mpf_of(w.real)
                return to_mpc(w)
        used = prec + extra
        # the loss is roughly independent of the precision: add the deficit, then double the guard
        extra = 2 * max(extra, GUARD_BITS) + min(max(prec + 2 - acc, 0), 4 * prec + 1000)
    raise ArithmeticError(f"Arb {method}({nu}, {z}) did not reach {prec} bits with {used} bits "
                          f"of working precision (ball: {w})")


def ive_arb(nu, z):
    """e^{-z} I_nu(z) at mpmath's current precision (Arb ball, radius checked); returns mpc."""
    return _evaluate("bessel_i", nu, z)


def kve_arb(nu, z):
    """e^{z} K_nu(z) at mpmath's current precision (Arb ball, radius checked); returns mpc.

    K_nu has its branch cut on the negative real axis (as mpmath.besselk); z = 0 is a pole
    (mpmath returns +inf): callers must not pass it (``fsilib._special.kve_mp`` handles it).
    """
    return _evaluate("bessel_k", nu, z)


def hurwitz_zeta(p, num, den=1):
    """ζ(p, num/den) (Hurwitz) for an integer p ≥ 2 and a rational num/den > 0, at mpmath's current
    precision; the Arb ball is checked and the evaluation retried at a higher precision when too wide.

    Measured: ~0.1 ms per value at 40 digits against ~2 ms for ``mpmath.zeta(p, a)``.
    """
    prec = mpmath.mp.prec
    extra = GUARD_BITS
    a = _flint.fmpq(int(num), int(den))
    for _ in range(MAX_RETRIES + 1):
        with _flint.ctx.workprec(prec + extra):
            w = _flint.arb(int(p)).zeta(_flint.arb(a))
            acc = w.rel_accuracy_bits()
            if acc >= prec + 2:
                return _mpf_of(w)
        used = prec + extra
        extra = 2 * extra + min(max(prec + 2 - acc, 0), 4 * prec + 1000)
    raise ArithmeticError(f"Arb zeta({p}, {num}/{den}) did not reach {prec} bits with {used} bits (ball: {w})")


# ------------------------------------------------------------------------------ linear algebra
def arb_rows(table):
    """2-d array of mpf/mpc (or numbers) → list of rows of exact arb/acb balls (cache the result)."""
    out = []
    for row in table:
        out.append([to_acb(v) if isinstance(v, (mpmath.mpc, complex)) else _arb_of(v) for v in row])
    return out


def _log2(x):
    """log₂ of a non-negative arb's midpoint (−inf for 0), without going through a double."""
    man, exp = x.mid().man_exp()
    man = abs(int(man))
    if man == 0:
        return -math.inf
    shift = max(man.bit_length() - 53, 0)
    return math.log2(man >> shift) + shift + int(exp)


def _to_objects(M, rows, cols, prec):
    """acb_mat → object array of mpc at the current precision, after checking the radii.

    Every entry's radius must be below 2^{-prec} times the largest entry (the rounding an mpmath
    dot product of the same terms would commit); a wider ball raises ArithmeticError.
    """
    vals = [[M[i, j] for j in range(cols)] for i in range(rows)]
    # compared as base-2 logarithms: entries beyond the double range (the coefficients G_p of the
    # acoustic tail reach 1e460 at |s| ~ 100) made complex(v.mid()) raise OverflowError
    big = max((_log2(v.mid().abs_upper()) for r in vals for v in r), default=-math.inf)
    worst = max((_log2(v.rad()) for r in vals for v in r), default=-math.inf)
    if big > -math.inf and worst > big - prec:
        raise ArithmeticError(f"Arb matrix product lost its precision: radius 2^{worst:.1f} against "
                              f"entries of size 2^{big:.1f} at {prec} bits")
    out = np.empty((rows, cols), dtype=object)
    for i in range(rows):
        for j in range(cols):
            out[i, j] = to_mpc(vals[i][j])
    return out


def gram(P_rows, c):
    """Σ_q P[m, q] P[n, q] c_q for q < len(c) (a symmetric (N, N) object array of mpc; mpf if c is real).

    ``P_rows``: rows of exact arb balls (:func:`arb_rows`), at least len(c) long; ``c``: mpc values.
    Computed in Arb at mpmath's precision + ``GUARD_BITS`` and rounded once (radius checked): the
    object-array ``(P * c).dot(P.T)`` costs ~2 N²Q mpmath operations (0.8 s for N = 9, Q = 320).
    """
    prec = mpmath.mp.prec
    Q = len(c)
    real = not any(isinstance(v, (mpmath.mpc, complex)) for v in c)
    mat = _flint.arb_mat if real else _flint.acb_mat
    with _flint.ctx.workprec(prec + GUARD_BITS):
        cc = [_arb_of(v) if real else to_acb(v) for v in c]
        Pc = mat([[row[q] * cc[q] for q in range(Q)] for row in P_rows])
        Pt = mat([[row[q] for row in P_rows] for q in range(Q)])
        out = _to_objects(Pc * Pt, len(P_rows), len(P_rows), prec)
    if real:  # real c (the potential added mass): mpf results
        out = np.vectorize(mpmath.re, otypes=[object])(out)
    return out


def hankel_products(G, table, rows):
    """Z_i = Σ_p G_p table[i + p] for i < rows (a list of mpc at the current precision).

    ``table``: exact arb balls (:func:`arb_rows` of one row), at least rows + len(G) − 1 long.
    """
    prec = mpmath.mp.prec
    PG = len(G)
    real = not any(isinstance(v, (mpmath.mpc, complex)) for v in G) and \
        not any(isinstance(v, _flint.acb) for v in table)
    with _flint.ctx.workprec(prec + GUARD_BITS):
        if real:  # real G (the potential tail): real balls, mpf results
            H = _flint.arb_mat([[table[i + p] for p in range(PG)] for i in range(rows)])
            g = _flint.arb_mat([[_arb_of(v)] for v in G])
        else:
            H = _flint.acb_mat([[table[i + p] for p in range(PG)] for i in range(rows)])
            g = _flint.acb_mat([[to_acb(v)] for v in G])
        out = _to_objects(H * g, rows, 1, prec)[:, 0]
    return [mpmath.re(v) for v in out] if real else list(out)


_CACHE = {}


def _cached(key, keep, make):
    """Memoised Arb matrices built from (immutable, cached) tables: ``key`` holds the ids of ``keep``,
    which are stored with the value so that an id is never reused while its entry lives. Exact
    entries (the matrices are built from exact balls), so the working precision does not matter."""
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) > 256:
            _CACHE.clear()
        hit = _CACHE[key] = (keep, make())
    return hit[1]


def closed_form_tail(G, zeta_table, alt_table, a, b):
    """The bilinear form a Z₄ aᵀ + b Z₈ bᵀ + a W₆ bᵀ + b W₆ aᵀ of
    :func:`fsilib.fluids._qseries.closed_form_tail`, entirely in Arb (one radius check at the end).

    ``zeta_table``, ``alt_table``: exact arb balls of the Hurwitz tables ζ̃_p, η̃_p; ``a``, ``b``:
    (N, J) object arrays of mpf; ``G``: the coefficients G_p (mpf: real result, mpc: complex).
    Returns an (N, N) object array (mpf for real G).
    """
    prec = mpmath.mp.prec
    N, J = a.shape
    PG = len(G)
    R = 8 * J + 8
    real = not any(isinstance(v, (mpmath.mpc, complex, _flint.acb)) for v in G)
    mat = _flint.arb_mat if real else _flint.acb_mat
    conv = _arb_of if real else to_acb
    with _flint.ctx.workprec(prec + GUARD_BITS):
        # G may hold acb balls (polynomial_rows(..., balls=True)): their radii enter the result's
        g = mat([[v if isinstance(v, _flint.acb) else conv(v)] for v in G])
        Hz, Hw = _cached(("hankel", id(zeta_table), id(alt_table), R, PG, real), (zeta_table, alt_table), lambda: (
            mat([[zeta_table[i + p] for p in range(PG)] for i in range(R)]),
            mat([[alt_table[i + p] for p in range(PG)] for i in range(R)])))
        Z, W = Hz * g, Hw * g
        Zl = [Z[i, 0] for i in range(R)]
        Wl = [W[i, 0] for i in range(R)]

        def H(X, off):
            return mat([[X[4 * j + 4 * l + off] for l in range(J)] for j in range(J)])

        A, B, At, Bt = _cached(("beam", id(a), id(b), real), (a, b), lambda: (
            mat([[conv(v) for v in row] for row in a]), mat([[conv(v) for v in row] for row in b]),
            mat([[conv(v) for v in row] for row in a]).transpose(),
            mat([[conv(v) for v in row] for row in b]).transpose()))
        T = A * H(Zl, 4) * At + B * H(Zl, 8) * Bt + A * H(Wl, 6) * Bt + B * H(Wl, 6) * At
        out = _to_objects(T, N, N, prec)
    if real:
        out = np.vectorize(mpmath.re, otypes=[object])(out)
    return out


def polynomial_rows(rows, w, degree, balls=False):
    """[Σ_i rows[p][i] w^i for each p] (a list of mpc at the current precision), in Arb.

    ``rows``: exact arb balls (:func:`arb_rows`), each ``degree + 1`` long; ``w``: mpc.
    ``balls=True``: the acb balls themselves (computed with 64 more bits), for a caller that keeps
    computing in Arb and checks the radius of its own result (:func:`closed_form_tail`). The
    entries can span hundreds of orders of magnitude (the acoustic G_p, p = 0..~170, multiply
    k^{−p}), so a radius check against the largest entry, as the conversion does, is only
    meaningful for the combination the caller forms.
    """
    prec = mpmath.mp.prec
    with _flint.ctx.workprec(prec + GUARD_BITS + (64 if balls else 0)):
        x = to_acb(w)
        powers = [_flint.acb(1)]
        for _ in range(degree):
            powers.append(powers[-1] * x)
        table = rows if isinstance(rows, _flint.acb_mat) else _flint.acb_mat(rows)
        M = table * _flint.acb_mat([[v] for v in powers])
        if balls:
            return [M[i, 0] for i in range(M.nrows())]
        return list(_to_objects(M, M.nrows(), 1, prec)[:, 0])


def solve(A, b):
    """x with A x = b for an (n, n) object array A and an (n,) array b of mpc/mpf, in Arb.

    Gaussian elimination with Arb's ``acb_mat.solve`` at mpmath's precision + ``GUARD_BITS``
    (retried with twice the guard bits while the ball is too wide); each component is converted
    after its radius is checked against 2^{−prec} times the largest component. Measured: ~0.3 ms
    for n = 9 at 43 digits against ~30 ms for ``mpmath.lu_solve`` (the coupled system of every
    sample of a high-precision inversion).
    """
    prec = mpmath.mp.prec
    n = len(b)
    extra = GUARD_BITS
    for _ in range(MAX_RETRIES + 1):
        with _flint.ctx.workprec(prec + extra):
            M = _flint.acb_mat([[to_acb(v) for v in row] for row in A])
            rhs = _flint.acb_mat([[to_acb(v)] for v in b])
            try:
                x = M.solve(rhs)
            except ZeroDivisionError:   # singular to the working precision: retry wider
                x = None
            if x is not None:
                try:
                    return _to_objects(x, n, 1, prec)[:, 0]
                except ArithmeticError:
                    pass
        extra *= 2
    raise ArithmeticError(f"Arb solve of a {n}x{n} system did not reach {prec} bits with {prec + extra // 2} bits")

