"""The entry points of :mod:`fsilib.laplace`: one registry lookup of the method, then the shared
Fourier-series core or the Talbot contour; delayed pieces as sums of shifted inversions."""
from __future__ import annotations

import mpmath
import numpy as np

from .._checks import check_array, check_real
from ._bands import window_samples
from ._common import Inversion, parse_times
from ._fourier import PreparedInversion
from ._registry import check_precision, common_settings, lookup
from ._settings import fourier_settings
from ._talbot import PreparedTalbot, talbot


def _without_t_max(settings):
    return {k: v for k, v in settings.items() if k != "t_max"}


def invert(F, t, method="dehoog", digits=None, **settings):
    r"""Inverse Laplace transform of F on the time grid t (paper Eq. 40).

    Parameters
    ----------
    F : callable
        Vectorised transform: ``F(s)`` with s a 1-D array (complex128, or object array of mpc when
        ``digits`` is given) returns an array of shape (len(s), ...).
    t : array_like of float
        Times ≥ 0, any order (an object array of mpf is accepted with ``digits``).
    method : {"dehoog", "fourier", "talbot"}
    digits : None or int ≥ 15
        None: double precision. D: mpmath; the methods aim at ~D correct digits and raise the
        working precision of the samples themselves (reported as ``settings["working_digits"]``).
    **settings
        Common: ``max_frequency`` / ``poles_bound`` (ω_max ≥ 0, highest frequency of the
        response = largest |Im| of the poles; both names mean the same), ``singularities`` (one of
        :data:`SINGULARITIES`), ``delay`` (τ ≥ 0 declared inside F; refused by Talbot).
        Fourier methods: ``sigma`` (abscissa of convergence, default 0), ``t_max`` (default max t),
        ``scale`` (T = scale·t_top), ``band_ratio``, ``tol`` (aliasing target e^{-2aT}),
        ``M`` (QD order, "dehoog"), ``p`` (ε order, "fourier"), ``head_margin``.
        Talbot: ``degree`` (minimum number of contour nodes).

    Returns
    -------
    Inversion

    Raises
    ------
    ValueError
        Unknown method or setting, bad t, Talbot asked for singularities its contour cannot
        enclose, a method asked for a precision it does not support.
    """
    spec = lookup(method)
    digits = check_precision(spec, digits)
    t_float, t_exact = parse_times(t)
    common = common_settings(spec, settings)
    if not spec.fourier_series:
        return talbot(F, t_float, t_exact, digits, common, settings)
    t_max = settings.get("t_max", float(t_float.max()) if t_float.max() > 0 else 1.0)
    cfg = fourier_settings(spec, digits, common, _without_t_max(settings), t_max)
    prep = PreparedInversion(F, cfg, grid=t_float)
    return prep(t if t_exact is not None else t_float)


def invert_delayed(pieces, t, method="dehoog", digits=None, **settings):
    r"""Σ_k u(t − τ_k) f_k(t − τ_k) for pieces [(τ_k, F_k)], i.e. L⁻¹[Σ_k e^{−τ_k s} F_k(s)].

    Each piece is inverted with :func:`invert` on its own shifted grid t − τ_k (only the points with
    t ≥ τ_k; one sample set per piece), so that no e^{-τs} ever enters a Fourier series or a Talbot
    contour (the sine shock of Eq. 64 is two such pieces, τ = 0 and 2π). ``settings`` are passed to
    every piece; ``t_max`` is set per piece to max(t) − τ_k so that all pieces use one window rule.

    Examples
    --------
    The box u(t) − u(t − 1), from L⁻¹[1/s] and its delayed copy:

    >>> import numpy as np
    >>> box = invert_delayed([(0, lambda s: 1 / s), (1, lambda s: -1 / s)], [0.5, 1.5, 3.0])
    >>> bool(np.max(np.abs(box.values - [1.0, 0.0, 0.0])) < 1e-10)
    True

    Returns
    -------
    Inversion
        values and error_estimate summed over the pieces (estimates add); ``settings["pieces"]``
        holds each piece's delay and settings.
    """
    spec = lookup(method)
    t = np.asarray(t)
    tf = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
    rest = dict(settings)
    piece_t_max = rest.pop("t_max", None) if spec.fourier_series else None
    prep = PreparedDelayed(pieces, float(tf.max()), method, digits, t, piece_t_max, None, rest)
    return prep(t)


def prepare(F, t_max, method="dehoog", digits=None, grid=None, t_min=None, lazy_estimate=False, **settings):
    r"""Prepare the inversion of F on the window 0 ≤ t ≤ t_max: draw the samples once.

    Parameters
    ----------
    F : callable
        Vectorised transform, as for :func:`invert`.
    t_max : float
        End of the window (the bands are t_max/ratio^j; ignored by "talbot").
    method, digits, **settings
        As for :func:`invert` (``t_max`` is this argument).
    grid : array_like, optional
        Times the object will be asked for: only their bands are drawn, and a uniform band of the
        grid gets its T adjusted so that 2T is a whole number of steps (FFT head), exactly as
        :func:`invert` does (``invert(F, t)`` is ``prepare(F, max t, grid=t)(t)``).
    t_min : float, optional
        Without ``grid``: bands down to the one containing t_min are drawn at once (default
        t_max / ratio^DEFAULT_BANDS); smaller t draw their band when first asked for (a further
        call of F), and so does t = 0 (the initial-value nodes, real s ≫ ω_max).
    lazy_estimate : bool
        False (default): the second series of the error estimate ("midpoint") is drawn with the
        first, in the same call of F. True: it is drawn per band when a call first asks for an
        estimate there (one further call of F per band) — for callers that evaluate many t
        without an estimate (sampling passes, max refinement) and want it at a few t only (the
        results are the same).

    Returns
    -------
    PreparedInversion
        Callable ``(t, estimate=True, derivative=0) -> Inversion`` for any t in [0, t_max];
        ``fft_step(h)`` gives a step for FFT-summed uniform grids; ``n_samples`` and ``n_calls``
        count the F evaluations.
    """
    spec = lookup(method)
    digits = check_precision(spec, digits)
    common = common_settings(spec, settings)
    if not spec.fourier_series:
        return PreparedTalbot(F, digits, common, settings)
    cfg = fourier_settings(spec, digits, common, _without_t_max(settings), t_max)
    return PreparedInversion(F, cfg, grid=grid, t_min=t_min, lazy_estimate=lazy_estimate)


def sample_count(t_max, method="dehoog", digits=None, t_min=None, lazy_estimate=False, **settings):
    r"""Number of samples F(s_k) that ``prepare(F, t_max, method, digits, t_min=t_min, lazy_estimate=...,
    **settings)`` draws in its first call of F (no ``grid``), without calling F.

    Σ_j (n_j + n'_j) over the bands j = 0 .. J of the window (J: the band of ``t_min``, default
    ``DEFAULT_BANDS``), n_j = K₀ + 2M+1 terms of the first series (K₀ = ⌈ω_max T_j/π⌉ +
    ``head_margin`` with ``max_frequency`` = ω_max > 0) and n'_j those of the second series of the
    midpoint estimate (0 with ``estimate="order"`` or ``lazy_estimate=True``), T_j = scale·t_max/ratio^j.

    >>> sample_count(10.0, max_frequency=1.0) == sum(
    ...     2 * (int(np.ceil(1.0 * 20.0 / 2 ** j / np.pi)) + 10 + 2 * 24 + 1) for j in range(17))
    True

    Raises
    ------
    ValueError
        For method "talbot" (one contour per t, no window), and as :func:`prepare`.
    """
    spec = lookup(method)
    if not spec.fourier_series:
        raise ValueError(f"method = {method!r} has no window sample count (one contour per t): sample_count "
                         "counts the Fourier-series methods 'dehoog' and 'fourier'")
    digits = check_precision(spec, digits)
    common = common_settings(spec, settings)
    cfg = fourier_settings(spec, digits, common, _without_t_max(settings), t_max)
    return window_samples(cfg, t_min, lazy_estimate)


class PreparedDelayed:
    r"""Σ_k u(t − τ_k) f_k(t − τ_k) for pieces [(τ_k, F_k)], each piece prepared once (see :func:`prepare_delayed`)."""

    def __init__(self, pieces, t_max, method, digits, grid, piece_t_max, t_min, settings):
        if not pieces:
            raise ValueError("pieces = [] is empty: pieces must be a list of (delay, F) pairs")
        self.method, self.digits = method, digits
        self.t_max = float(check_real("t_max", t_max, lo=0, what="end of the time window"))
        self.pieces = []
        g = None
        if grid is not None:
            g_arr = np.asarray(grid)
            g = check_array("t", np.atleast_1d(np.asarray(g_arr, dtype=float)).ravel(), lo=0, what="times")
        for k, piece in enumerate(pieces):
            try:
                tau, Fk = piece
            except (TypeError, ValueError):
                raise ValueError(f"pieces[{k}] = {piece!r} is not a (delay, F) pair") from None
            tau = check_real(f"pieces[{k}] delay", tau, lo=0, what="delay τ_k ≥ 0")
            if float(tau) > self.t_max or (g is not None and not np.any(g >= float(tau))):
                self.pieces.append((tau, None))
                continue
            window = piece_t_max
            if window is None:
                window = self.t_max - float(tau) if self.t_max > float(tau) else 1.0
            gk = self._shifted(g_arr, tau) if (g is not None and method != "talbot") else None
            prep = prepare(Fk, window, method=method, digits=digits, grid=gk,
                           t_min=None if gk is not None else t_min, **settings)
            self.pieces.append((tau, prep))

    def _shifted(self, t, tau):
        """t − τ for the t ≥ τ (exactly, in mpmath at digits + 10, when digits is given)."""
        tf = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        mask = tf >= float(tau)
        if self.digits is None:
            return tf[mask] - float(tau)
        with mpmath.workdps(self.digits + 10):
            tt = np.asarray(t)
            src = tt.ravel() if tt.dtype == object else tf
            tk = np.array([mpmath.mpf(x) - mpmath.mpf(tau) for x, m in zip(src, mask) if m], dtype=object)
            return np.array([max(x, mpmath.mpf(0)) for x in tk], dtype=object)

    @property
    def n_samples(self):
        return sum(p.n_samples for _, p in self.pieces if p is not None)

    def fft_step(self, h):
        steps = [p.fft_step(h) for _, p in self.pieces if p is not None]
        return min(steps) if steps else float(h)

    def __call__(self, t, estimate=True, derivative=0, order=None, floor=None):
        """Σ_k u(t−τ_k) L⁻¹[s^m F_k](t−τ_k): an :class:`Inversion` (estimates add over the pieces;
        ``floor`` applies to each piece's shifted times, as in :meth:`PreparedInversion.__call__`)."""
        t = np.asarray(t)
        tf = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)).ravel(), lo=0, what="times")
        values = err = None
        info = []
        for tau, prep in self.pieces:
            mask = tf >= float(tau)
            if prep is None or not mask.any():
                info.append({"delay": tau, "points": 0})
                continue
            res = prep(self._shifted(t, tau), estimate=estimate, derivative=derivative, order=order, floor=floor)
            if values is None:
                shape = (tf.size,) + res.values.shape[1:]
                values = np.zeros(shape, dtype=float if self.digits is None else object)
                if self.digits is not None:
                    values[...] = mpmath.mpf(0)
                err = np.zeros(shape)
            if self.digits is None:
                values[mask] = values[mask] + res.values
            else:
                with mpmath.workdps(self.digits + 10):  # object-array sums round to the current precision
                    values[mask] = values[mask] + res.values
            err[mask] += res.error_estimate
            info.append({"delay": tau, "points": int(mask.sum()), "settings": res.settings})
        if values is None:
            raise ValueError("t: no time of the grid lies after any delay of pieces")
        return Inversion(values, err, self.method, {"method": self.method, "digits": self.digits, "pieces": info})


def prepare_delayed(pieces, t_max, method="dehoog", digits=None, grid=None, piece_t_max=None, t_min=None,
                    **settings):
    r"""Prepare Σ_k u(t − τ_k) f_k(t − τ_k), i.e. L⁻¹[Σ_k e^{−τ_k s} F_k(s)], on 0 ≤ t ≤ t_max.

    Each piece is prepared with :func:`prepare` on its own window (the shifted times t − τ_k never
    see e^{−τs}: sine shock of Eq. 64). ``piece_t_max=None`` gives piece k the window t_max − τ_k
    (the rule of :func:`invert_delayed`); a value gives every piece that window, so that pieces
    whose F_k share a factor (the tip transform φ(1)ᵀĤ(s) of the two sine-shock pieces) draw the
    same s and a memoised factor is computed once.

    Returns
    -------
    PreparedDelayed
        Callable ``(t, estimate=True, derivative=0) -> Inversion``.
    """
    lookup(method)
    return PreparedDelayed(pieces, t_max, method, digits, grid, piece_t_max, t_min, settings)
