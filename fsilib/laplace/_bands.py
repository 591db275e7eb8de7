"""The bands of t of a Fourier-series inversion: t in (t_top/ratio, t_top] shares one series of
period 2T, T = scale·t_top (see "Time windows" in :mod:`fsilib.laplace`), and the number of samples
a window draws."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._checks import check_real
from ._constants import DEFAULT_BANDS


@dataclass(eq=False)
class Band:
    """One band: its series' parameters and, once drawn, its samples.

    ``K0`` / ``n_terms`` are the head and total length of the first series (frequencies kπ/T),
    ``K0_check`` / ``n_terms_check`` those of the second series of the error estimate
    (frequencies (k + ½)π/T, head covering check_coverage·max_frequency); ``uniform``: T was
    adjusted to a uniform grid (FFT head). ``tail_resonance`` is the frequency of a resonance
    peak inside the accelerated tail (None: none), known once the series was examined
    (``resonance_checked``).
    """

    t_top: float
    T: float
    a: float
    K0: int
    n_terms: int
    K0_check: int
    n_terms_check: int
    uniform: bool
    tail_resonance: float | None = None
    resonance_checked: bool = False
    #: per drawn series: the s_k and F(s_k) (rows (n, P))
    s: list = field(default_factory=list)
    raw: list = field(default_factory=list)
    #: per derivative order m: the band's Series (see fsilib.laplace._fourier)
    series: dict = field(default_factory=dict)
    #: T and a as mpf at the working precision (mpmath only)
    T_mp: object = None
    a_mp: object = None

    @property
    def heads(self):
        """Head length per series (shift 0, shift ½)."""
        return (self.K0, self.K0_check)

    @property
    def lengths(self):
        """Number of terms per series (shift 0, shift ½)."""
        return (self.n_terms, self.n_terms_check)

    def info(self):
        """The band as reported in ``settings["bands"]`` (plain values, fixed key order)."""
        out = {"t_top": self.t_top, "T": self.T, "a": self.a, "K0": self.K0, "n_terms": self.n_terms,
               "K0_check": self.K0_check, "n_terms_check": self.n_terms_check, "uniform": self.uniform}
        if self.resonance_checked:
            out["tail_resonance"] = self.tail_resonance
        return out


def new_band(cfg, top, step=None):
    """The band of t_top = ``top`` under the settings ``cfg``; ``step``: the uniform grid step of the
    band's times, to which T is adjusted so that 2T is a whole number of steps (FFT head)."""
    T = cfg.scale * top
    if step is not None:
        T = math.ceil(2 * T / step - 1e-9) * step / 2
    T = float(T)
    a = float(cfg.sigma - cfg.ln_tol / (2 * T))
    # the head covers max_frequency (dehoog with max_frequency = 0: the published algorithm, K0 = 0)
    head = cfg.wmax > 0 or cfg.accelerator.always_head
    K0 = int(math.ceil(cfg.wmax * T / math.pi)) + cfg.margin if head else 0
    # the second series of the error estimate has its own head, covering check_coverage·max_frequency
    K0_check = int(math.ceil(cfg.check_coverage * cfg.wmax * T / math.pi)) + cfg.margin if head else 0
    return Band(t_top=float(top), T=T, a=a, K0=K0, n_terms=K0 + cfg.n_acc, K0_check=K0_check,
                n_terms_check=K0_check + cfg.n_acc, uniform=step is not None)


def extend_tops(tops, ratio, low):
    """The band tops t_max, t_max/ratio, … continued until one lies below ``low``."""
    tops = list(tops)
    while tops[-1] >= low:
        tops.append(tops[-1] / ratio)
    return tops


def band_index(tops, t):
    """Band j of each t: t in (tops[j+1], tops[j]] (−1 for t = 0); ``tops`` must reach below min t > 0."""
    lows = np.array(tops[1:])
    j = np.sum(lows[None, :] >= t[:, None], axis=1)
    return np.where(t > 0, j, -1)


def initial_bands(cfg, tops, t_min):
    """(tops, bands j drawn at once) for a window prepared without a grid: down to the band of t_min
    (default t_max / ratio^DEFAULT_BANDS)."""
    if t_min is None:
        t_min = cfg.t_max / cfg.ratio ** DEFAULT_BANDS
    t_min = float(check_real("t_min", t_min, lo=0, lo_open=True, hi=cfg.t_max,
                             what="smallest t whose band is drawn at once"))
    tops = extend_tops(tops, cfg.ratio, t_min)
    return tops, list(range(int(band_index(tops, np.array([t_min]))[0]) + 1))


def window_samples(cfg, t_min=None, lazy_estimate=False):
    """Samples drawn at once by a window prepared without a grid (both series unless lazy)."""
    tops, js = initial_bands(cfg, [cfg.t_max], t_min)
    both = len(cfg.shifts) > 1 and not lazy_estimate
    n = 0
    for j in js:
        band = new_band(cfg, tops[j])
        n += band.n_terms + (band.n_terms_check if both else 0)
    return n
