"""The settings of the Fourier-series methods ("dehoog", "fourier") after defaults were filled in."""
from __future__ import annotations

import math
from dataclasses import dataclass

import mpmath

from .._checks import check_int, check_real
from ._constants import _EPS_DOUBLE, BAND_RATIO, CHECK_COVERAGE_INFINITE, HEAD_MARGIN, QD_GUARD_DIGITS, SCALE


@dataclass(frozen=True)
class FourierSettings:
    """Validated settings of one Fourier-series inversion (see :func:`fourier_settings`).

    ``work`` and ``qd_digits`` are the working precisions of the samples and of the QD table
    (None in double precision), ``eps_s`` the rounding unit of the samples, ``order`` the
    accelerator order (M or p) and ``n_acc`` / ``n_low`` the tail lengths of that order and of the
    lower order of the error estimate; ``shifts`` the frequency shifts (k + shift)π/T of the series
    (0 alone, or 0 and ½ for the midpoint estimate).
    """

    method: str
    accelerator: object
    digits: int | None
    wmax: float
    singularities: str | None
    delay: float
    sigma: float
    t_max: float
    scale: float
    ratio: float
    estimate: str
    tol: object
    work: int | None
    qd_digits: int | None
    eps_s: float
    margin: int
    order: int
    n_acc: int
    n_low: int
    ln_tol: float
    shifts: tuple
    check_coverage: float

    @property
    def mp(self):
        return self.digits is not None

    def record(self):
        """The settings as reported in :attr:`Inversion.settings` (plain values, fixed key order)."""
        used = {"max_frequency": self.wmax, "singularities": self.singularities, "delay": self.delay,
                "sigma": self.sigma, "t_max": self.t_max, "scale": self.scale, "band_ratio": self.ratio,
                "tol": float(self.tol), "head_margin": self.margin, "estimate": self.estimate,
                "check_coverage": self.check_coverage, self.accelerator.order_key: self.order}
        used.update({"method": self.method, "digits": self.digits, "working_digits": self.work,
                     "qd_digits": self.qd_digits})
        return used


def _target(digits, settings, scale):
    """(tol, work, qd_digits, eps_s): the aliasing target and the working precisions."""
    if digits is not None:
        default_tol = mpmath.mpf(10) ** (-(digits + 2))
        tol = check_real("tol", settings.get("tol", default_tol), lo=0, hi=1, lo_open=True, hi_open=True,
                         what="aliasing target e^{-2aT}")
        # rounding amplification e^{a t_top} = tol^(-1/(2 scale)): carried by extra working digits
        amp_digits = -float(mpmath.log10(tol)) / (2 * scale)
        work = digits + int(math.ceil(amp_digits)) + 5
        return tol, work, work + QD_GUARD_DIGITS, 10.0 ** (-work)
    default_tol = _EPS_DOUBLE ** (2 * scale / (2 * scale + 1))
    tol = float(check_real("tol", settings.get("tol", default_tol), lo=0, hi=1, lo_open=True,
                           hi_open=True, what="aliasing target e^{-2aT}"))
    return tol, None, None, _EPS_DOUBLE


def fourier_settings(spec, digits, common, settings, t_max):
    """The :class:`FourierSettings` of method ``spec`` (a registry entry) for the window t_max."""
    method, acc = spec.name, spec.accelerator
    wmax = common.max_frequency
    if common.singularities == "imaginary-axis" and wmax == 0:
        raise ValueError(f"max_frequency = None with singularities = 'imaginary-axis': method {method!r} "
                         "needs max_frequency = the highest |Im s| of the poles to derive its number of "
                         "terms (without it the series misses the resonance and its error estimate "
                         "cannot see that)")
    sigma = float(check_real("sigma", settings.get("sigma", 0.0), what="abscissa of convergence of F"))
    t_max = float(check_real("t_max", t_max, lo=0, lo_open=True, what="end of the time window"))
    scale = float(check_real("scale", settings.get("scale", SCALE), lo=1, what="T = scale * t_top"))
    ratio = float(check_real("band_ratio", settings.get("band_ratio", BAND_RATIO), lo=1, lo_open=True,
                             what="ratio of the ends of one band of t"))
    estimate = settings.get("estimate", "midpoint")
    if estimate not in ("midpoint", "order"):
        raise ValueError(f"estimate = {estimate!r} is not known: estimate must be 'midpoint' (second "
                         "series on the frequencies (k+1/2)pi/T, twice the samples) or 'order' (same samples)")
    tol, work, qd_digits, eps_s = _target(digits, settings, scale)
    margin = check_int("head_margin", settings.get("head_margin", HEAD_MARGIN), lo=0,
                       what="terms summed directly beyond the resonance index")
    key = acc.order_key
    order = check_int(key, settings.get(key, acc.default_order(digits)), lo=acc.min_order, what=acc.order_what)
    # infinitely many poles on the axis: the second series also covers four times the frequencies
    # (CHECK_COVERAGE_INFINITE), or it shares the truncation error of the first (see "Error estimate")
    default_check = CHECK_COVERAGE_INFINITE if common.singularities == "imaginary-axis-infinite" else 1.0
    check_coverage = float(check_real("check_coverage", settings.get("check_coverage", default_check), lo=1,
                                      hi=1e3, what="frequency coverage of the second series over max_frequency"))
    if check_coverage != 1.0 and estimate != "midpoint":
        raise ValueError(f"check_coverage = {check_coverage!r} needs estimate = 'midpoint' (the second series "
                         f"it widens); estimate = {estimate!r} has none: check_coverage must be 1")
    return FourierSettings(
        method=method, accelerator=acc, digits=digits, wmax=wmax, singularities=common.singularities,
        delay=common.delay, sigma=sigma, t_max=t_max, scale=scale, ratio=ratio, estimate=estimate, tol=tol,
        work=work, qd_digits=qd_digits, eps_s=eps_s, margin=margin, order=order, n_acc=2 * order + 1,
        n_low=2 * (order - acc.order_drop) + 1, ln_tol=float(mpmath.log(tol)),
        shifts=(0.0, 0.5) if estimate == "midpoint" else (0.0,), check_coverage=check_coverage)
