"""The t-dependent sums of a Fourier-series band: phases e^{iπkx}, the directly summed head
Σ_{k<K₀} a_k z^k (FFT on uniform grids), the step of FFT-compatible grids, and the envelope of
the error estimate."""
from __future__ import annotations

import math

import mpmath
import numba
import numpy as np

from .._vector_math import sincos
from ._constants import SCALE


def uniform(tb):
    """(t0, dt) if the sorted band tb is a uniform grid (relative tolerance 1e-9), else None."""
    if tb.size < 8:
        return None
    ts = np.sort(tb)
    dt = np.diff(ts)
    if dt.min() <= 0 or (dt.max() - dt.min()) > 1e-9 * dt.mean():
        return None
    return ts[0], (ts[-1] - ts[0]) / (ts.size - 1)


def phase(k, x):
    """exp(iπ k x) for integer k (array) and real x (array), outer product (len(k), len(x)).

    k·x is formed as k·x_hi + k·x_lo with x_hi the leading 26 bits of x (Veltkamp split), so that
    k·x_hi and its reduction mod 2 are exact: the phase of term k is accurate to ~eps, not to
    ~k·eps (with k ~ 10^4 terms, a k·eps phase error costs 1e-10 of the response).
    """
    x = np.ascontiguousarray(np.ravel(x), dtype=float)
    k = np.ascontiguousarray(np.ravel(k), dtype=float)
    return _phase_loop(k, x).T


@numba.njit(cache=True, error_model="numpy", fastmath={"contract"})
def _phase_loop(k, x):
    """:func:`phase` transposed, (len(x), len(k)), as one compiled loop over k that the compiler vectorises
    (the sine and cosine of :mod:`fsilib._vector_math`: libm's complex exponential is one call per term)."""
    out = np.empty((x.size, k.size), dtype=np.complex128)
    re, im = np.empty(k.size), np.empty(k.size)
    for j in range(x.size):
        c = 134217729.0 * x[j]
        hi = c - (c - x[j])
        lo = x[j] - hi
        for i in range(k.size):
            t = k[i] * hi                               # exact, and so is its reduction mod 2
            ph = (t - 2.0 * np.floor(t * 0.5)) + k[i] * lo
            im[i], re[i] = sincos(np.pi * ph)
        for i in range(k.size):
            out[j, i] = complex(re[i], im[i])
    return out


def head_double(ak, tb, T, uniform):
    """Σ_{k<K} a_k e^{iπ k t/T} for every t of the band: FFT on uniform grids, else chunked sums."""
    K = ak.shape[0]
    if K == 0:
        return np.zeros((tb.size,) + ak.shape[1:], dtype=complex)
    if uniform is not None:
        t0, dt = uniform
        L = int(round(2 * T / dt))
        k = np.arange(K)
        b = ak * phase(k, np.array([t0 / T]))
        pad = (-K) % L
        B = np.concatenate([b, np.zeros((pad, b.shape[1]), complex)]).reshape(-1, L, b.shape[1]).sum(0)
        full = np.fft.ifft(B, axis=0) * L
        j = np.rint((tb - t0) / dt).astype(int)
        return full[j]
    out = np.zeros((tb.size, ak.shape[1]), dtype=complex)
    chunk = max(1, int(2e6 // max(tb.size, 1)))
    for k0 in range(0, K, chunk):
        k = np.arange(k0, min(K, k0 + chunk))
        out += phase(k, tb / T).T @ ak[k]
    return out


def head_mp(ak, z):
    """Horner sum Σ_{k<K} a_k z^k (object arrays), ak (K, P), z (nt,) -> (nt, P)."""
    K = ak.shape[0]
    out = np.full((len(z), ak.shape[1]), mpmath.mpc(0), dtype=object)
    zz = z[:, None]
    for k in range(K - 1, -1, -1):
        out = out * zz + ak[k][None, :]
    return out


def envelope(est, tb, width):
    """Running maximum of est over ±width neighbours in time order (est: (nt, P))."""
    if est.shape[0] <= 1 or width == 0:
        return est
    from scipy.ndimage import maximum_filter1d

    order = np.argsort(tb, kind="stable")
    env = np.empty_like(est)
    env[order] = maximum_filter1d(est[order], size=2 * width + 1, axis=0, mode="nearest")
    return env


def fft_step(t_max, h, scale=SCALE):
    """A step dt ≤ h (within 1/8) with 2T_j/dt whole for the bands j ≤ k of a prepared window t_max.

    A uniform grid t = t₀ + i dt with this step has the heads of those bands summed by an FFT
    (bands drawn without a ``grid`` hint have T_j = scale·t_max/2^j exactly, ``band_ratio``
    = 2): 2T₀/dt = L = m·2^k with k = min(12, ⌊log₂ L⌋ − 3), so that only bands j > k, which
    hold ≲ 2^{-k} of the grid's points, are summed directly. Depends on the window only: no
    sample is drawn.
    """
    T0 = float(scale) * float(t_max)
    L_min = 2 * T0 / float(h)
    k = max(0, min(12, int(math.floor(math.log2(max(L_min, 1.0)))) - 3))
    L = int(math.ceil(L_min / 2 ** k - 1e-9)) * 2 ** k
    return 2 * T0 / L
