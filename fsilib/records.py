r"""Imposed accelerations given as sampled records (a measured shock): response by Eq. (42).

A record is a table of samples (t_k, a_k), k = 0..K, of the imposed acceleration ẍ_i(t), with
0 ≤ t_0 < t_1 < ... < t_K. It is taken as its **piecewise-linear interpolant**, zero before t_0
and after t_K (so a record whose first or last sample is not 0 starts or stops with a jump):

.. math:: \ddot x_i(t) = \sum_{k=0}^{K} \big[J_k\,u(t - t_k) + S_k\,(t - t_k)\,u(t - t_k)\big],

with the jumps J_0 = a_0, J_K = −a_K (others 0) and the slope changes S_k = m_k − m_{k−1}
(m_k = (a_{k+1} − a_k)/(t_{k+1} − t_k) the slope on [t_k, t_{k+1}], m_{−1} = m_K = 0). Its
Laplace transform is exactly Σ_k e^{−t_k s} (J_k/s + S_k/s²): a sum of delayed steps and ramps.

By Eq. (42), x̂_n(s) = Ĥ_n(s) ẍ̂_i(s), hence for the interpolant, *exactly*,

.. math:: x_n(t) = \sum_k S_k\,R_n(t - t_k) + J_k\,U_n(t - t_k),\qquad
          \hat R_n = \hat H_n/s^2,\quad \hat U_n = \hat H_n/s,

and the relative acceleration ẍ_n(t) = Σ_k S_k H_n(t − t_k) + J_k H_n'(t − t_k) (R'' = H, U'' = H',
H_n(0) = 0 and H_n'(0⁺) = lim s²Ĥ_n(s): the instantaneous gain). The ramp, step, impulse and
derivative responses R_n, U_n, H_n, H_n' are

* closed forms for fluids without memory (in vacuo, potential flow: the coupled modes of
  :class:`fsilib.modal.ModalSolution`, H_n(t) = Σ_k ψ_nk(ψ_kᵀb) sin(Ω_k t)/Ω_k, so that
  R_n = Σ_k ψ_nk(ψ_kᵀb)(Ω_k t − sin Ω_k t)/Ω_k³ and U_n = Σ_k ψ_nk(ψ_kᵀb)(1 − cos Ω_k t)/Ω_k²);
* one Laplace inversion (:func:`fsilib.laplace.invert`, one sample set of Ĥ(s)) on the set of the
  distinct delays t_j − t_k for fluids with memory (viscous, acoustic).

Accuracy
--------
The step from the interpolant to the response is exact up to the evaluation of R, U, H, H': the
error estimate carried per point is Σ_k |S_k| ε_R(t − t_k) + |J_k| ε_U(t − t_k) (the inversion's own
per-point estimates, or the added-mass tail bound for the modal forms) plus the rounding of the
superposition, ε_mach Σ_k |S_k R_n(t − t_k)|. Σ_k |S_k| is the total variation of the record's
slope: small for a smooth shock, large for a noisy one. What the estimate does *not* contain is
the difference between the interpolant and the true signal between samples: for a smooth signal
it is ≤ h² max|ẍ_i''|/8 (h the sampling step), so the response converges like h² (measured in
tests/test_reference.py and notebooks/07_reference_data.ipynb with the sine shock of Eq. 63).

Measured (Fig. 2 parameters W = 1, M = 1/8, α = 2, γ = 0.2, N = 6; ½ sin t sampled with step h on
[0, 2π], responses on 0 ≤ t ≤ 20): potential flow, max|x_h(1,t) − x(1,t)| = 1.0e-3, 2.5e-4, 6.4e-5,
1.6e-5, 4.0e-6, 9.9e-7 for h = 2π/16 ... 2π/512 (order 2.00), and (x_h − x)/h² → −x/12 (relative
deviation 4e-3 at h = 0.098, 1.4e-4 at h = 0.025) while the estimate of the numerical step stays
≤ 1.3e-13; closed form against inversion on the same record 1.5e-14 (a record with jumps: 3e-14);
viscous β = 1000 against the inverted sine-shock response: the same −x/12 law to 1e-2, estimate
2.4e-13. The ramp response is inverted as (Ĥ(s) − Ĥ(0))/s² (bounded) with Ĥ(0)τ added exactly:
inverting Ĥ/s² directly left 7e-11 (its error grows with τ). Timings (2 cores): 513 knots × 1630
output times, potential, 0.6 s; 129 knots × 300 times, viscous, 1 s.

Limits: double precision only (a measured record carries far fewer digits); for fluids with memory
the cost grows with the number of distinct delays t_j − t_k (sample the output on the record's own
step to keep it small, see :data:`MAX_DELAYS`).
"""
from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field

import numpy as np

from . import beam
from .excitations import Excitation, RampPiece, StepPiece

__all__ = ["Record", "read_record", "make_record", "RecordResponse", "record_response", "MAX_DELAYS"]

#: the largest number of distinct delays t_j − t_k inverted at once for a fluid with memory
#: (measured: 2e5 delays × 24 components take ~30 s in the de Hoog evaluation)
MAX_DELAYS = 200_000
#: distinct delays are merged on a grid of DELAY_QUANTUM_ULPS units in the last place of the largest
#: delay (aligned grids give t_j − t_k that differ by a few ulp only). The shift, ≤ half the quantum,
#: is added to the error estimate as (q/2) max|f'| (bounded from the next basis function).
#: (A coarser quantum, 1e-12 relative, was measured to move ẍ by 1e-10: fsilib.laplace evaluates a
#: grid that is uniform to 1e-9 at the ideal uniform times, so snapped delays must stay ulp-close.)
DELAY_QUANTUM_ULPS = 64
#: superposition block size (pairs of output times and knots evaluated at once)
_BLOCK = 1_000_000
_EPS = 2.220446049250313e-16
#: the unit ramp and step whose delayed copies make up the interpolant
_RAMP, _STEP = RampPiece(0, 1.0), StepPiece(0, 1.0)


@dataclass(frozen=True, eq=False)
class Record:
    """A sampled imposed acceleration ẍ_i(t_k) = a_k (dimensionless, Table 1a), interpolated linearly.

    Attributes
    ----------
    t, a : float arrays (K+1,): knots 0 ≤ t_0 < ... < t_K and samples of ẍ_i
    name : where it came from (file name)
    """

    t: np.ndarray
    a: np.ndarray
    name: str = "record"

    @property
    def jumps(self):
        """J_k: a_0 at t_0, −a_K at t_K, 0 elsewhere (the interpolant is 0 outside [t_0, t_K])."""
        J = np.zeros(self.t.size)
        J[0] += self.a[0]
        J[-1] -= self.a[-1]
        return J

    @property
    def slope_changes(self):
        """S_k = m_k − m_{k−1}: changes of slope of the interpolant at the knots."""
        m = np.diff(self.a) / np.diff(self.t)
        return np.concatenate([m, [0.0]]) - np.concatenate([[0.0], m])

    @property
    def end(self):
        """t_K: the interpolant vanishes after it."""
        return float(self.t[-1])

    @property
    def peak(self):
        """max_k |a_k| (the peak of the interpolant)."""
        return float(np.max(np.abs(self.a)))

    def acceleration(self, t):
        """The interpolant ẍ_i(t) at the times t (0 before t_0 and after t_K)."""
        t = np.asarray(t, dtype=float)
        out = np.interp(t, self.t, self.a)
        out[(t < self.t[0]) | (t > self.t[-1])] = 0.0
        return out

    @property
    def excitation(self):
        """The interpolant as an :class:`fsilib.excitations.Excitation` of delayed steps J_k u(t − t_k)
        and ramps S_k (t − t_k) u(t − t_k) (for checks and single solutions; record_response
        superposes the same pieces over the distinct delays)."""
        J, S = self.jumps, self.slope_changes
        pieces = tuple(StepPiece(float(tk), float(j)) for tk, j in zip(self.t, J) if j != 0)
        pieces += tuple(RampPiece(float(tk), float(m)) for tk, m in zip(self.t, S) if m != 0)
        return Excitation(pieces, name=self.name, peak=self.peak)

    def transform(self, s):
        """Exact Laplace transform of the interpolant: Σ_k e^{−t_k s}(J_k/s + S_k/s²) (checks only)."""
        s = np.asarray(s, dtype=complex)[..., None]
        return np.sum(np.exp(-self.t * s) * (self.jumps / s + self.slope_changes / s**2), axis=-1)


def make_record(t, a, name="record", *, lines=None):
    """A :class:`Record` from arrays, validated: finite, t strictly increasing, t_0 ≥ 0, ≥ 2 samples,
    finite slopes between samples.

    Raises ValueError naming ``name`` and the first offending row (rows counted from 1; with
    ``lines``, the file line of each row, the rows are named by their lines).
    """
    row = (lambda k: f"line {lines[k - 1]}") if lines is not None else (lambda k: f"row {k}")
    t = np.asarray(t, dtype=float).ravel()
    a = np.asarray(a, dtype=float).ravel()
    if t.size != a.size:
        raise ValueError(f"{name}: t has {t.size} samples and the acceleration {a.size}: they must match")
    if t.size < 2:
        where = "" if lines is None else (" (no data line)" if not lines else f" (only line {lines[0]})")
        raise ValueError(f"{name}: {t.size} sample(s){where}: a record needs at least 2 samples (t, acceleration)")
    for label, v in (("t", t), ("acceleration", a)):
        bad = ~np.isfinite(v)
        if bad.any():
            k = int(np.argmax(bad))
            raise ValueError(f"{name}: {row(k + 1)} has {label} = {float(v[k])!r}: every sample must be finite")
    if t[0] < 0:
        raise ValueError(f"{name}: {row(1)} has t = {float(t[0])!r}: the record must start at t >= 0")
    step = np.diff(t)
    if np.any(step <= 0):
        k = int(np.argmax(step <= 0)) + 1
        raise ValueError(f"{name}: {row(k + 1)} has t = {float(t[k])!r} after t = {float(t[k - 1])!r}: "
                         "t must increase strictly (the record is not monotone in time)")
    with np.errstate(over="ignore", invalid="ignore"):
        slope = np.diff(a) / step
    if not np.all(np.isfinite(slope)):
        k = int(np.argmax(~np.isfinite(slope))) + 1
        raise ValueError(f"{name}: {row(k)} and {row(k + 1)} (t = {float(t[k - 1])!r}, {float(t[k])!r}; acceleration "
                         f"{float(a[k - 1])!r}, {float(a[k])!r}) give a slope that overflows double precision")
    with np.errstate(over="ignore", invalid="ignore"):
        change = np.diff(np.concatenate([[0.0], slope, [0.0]]))  # the slope changes S_k of the interpolant
    if not np.all(np.isfinite(change)):
        k = int(np.argmax(~np.isfinite(change))) + 1
        raise ValueError(f"{name}: the change of slope at {row(k)} (t = {float(t[k - 1])!r}) overflows double precision: "
                         "the samples vary too fast for their spacing")
    return Record(t, a, name)


#: a number in a record: decimal notation with an optional exponent (Python's float() would also take
#: "1_0" = 10 or non-ASCII digits); nan and inf are read so that the finiteness check names their row
_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf|infinity)", re.IGNORECASE | re.ASCII)


def _number(text):
    text = text.strip()
    if not _NUMBER.fullmatch(text):
        raise ValueError(text)
    return float(text)


def read_record(path, units="dimensionless", omega_i=None, U_i=None, name=None):
    """Read a record from a CSV file of two columns t, ẍ_i (one header line and ``#`` comments allowed).

    Every data row has exactly two fields, both numbers; the first non-comment line is taken as a
    header only when none of its fields is a number (a malformed first data row is refused, not
    skipped). UTF-8 text, an optional byte-order mark.

    Parameters
    ----------
    path : file name
    units : "dimensionless" (t in units of 1/ω_i, ẍ_i in units of U_i ω_i, Table 1a) or "SI"
        (t in s, ẍ_i in m/s², converted with t = ω_i t̃ and ẍ_i = ẍ̃_i/(U_i ω_i))
    omega_i, U_i : characteristic frequency (1/s) and velocity (m/s) of the imposed motion, for "SI"
    name : label used in error messages (default: the path)
    """
    name = name or str(path)
    if not isinstance(units, str) or units not in ("dimensionless", "SI"):
        raise ValueError(f"{name}: units = {units!r} is unknown: units must be 'dimensionless' or 'SI'")
    if units == "SI":
        for label, v in (("omega_i", omega_i), ("U_i", U_i)):
            if v is None or isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: units = 'SI' needs {label} > 0 (got {v!r})")
    rows, lines = [], []
    seen_line = False  # a non-comment line was read (only the first can be a header)
    line_no = 0
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            for line_no, row in enumerate(csv.reader(fh, strict=True), start=1):
                if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                    continue
                first, seen_line = not seen_line, True
                try:
                    vals = [_number(x) for x in row]
                except ValueError:
                    if first and not any(_NUMBER.fullmatch(x.strip()) for x in row):
                        continue  # the header line
                    raise ValueError(f"{name}: line {line_no} = {_shorten(','.join(row))!r} is not two numbers "
                                     "(t, acceleration)") from None
                if len(vals) != 2:
                    raise ValueError(f"{name}: line {line_no} has {len(vals)} fields: each row must be t, acceleration")
                rows.append(vals)
                lines.append(line_no)
    except OSError as exc:
        raise ValueError(f"{name}: cannot read the record ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{name}: not UTF-8 text (byte {exc.start}: {exc.reason}): the record must be a CSV text file") from None
    except csv.Error as exc:  # e.g. a field beyond the csv module's size limit, a stray quote
        raise ValueError(f"{name}: line {line_no + 1}: not CSV ({str(exc).splitlines()[0]})") from None
    arr = np.array(rows, dtype=float).reshape(-1, 2)
    t, a = arr[:, 0], arr[:, 1]
    if units == "SI":
        t, a = omega_i * t, a / (U_i * omega_i)
    return make_record(t, a, name, lines=lines)


def _shorten(text, width=60):
    return text if len(text) <= width else text[:width - 3] + "..."


@dataclass(frozen=True, eq=False)
class RecordResponse:
    """Modal responses to a record on the output times.

    Attributes
    ----------
    t : output times (len(t),)
    x, x_error : x_n(t) and its error estimate, (len(t), N)
    acc, acc_error : relative accelerations ẍ_n(t) and error estimate, (len(t), N)
    tip_shape : φ_n(1), (N,)
    settings : how R, U, H, H' were obtained (method, delays, inversion settings)
    """

    t: np.ndarray
    x: np.ndarray
    x_error: np.ndarray
    acc: np.ndarray
    acc_error: np.ndarray
    tip_shape: np.ndarray
    record: Record
    settings: dict = field(default_factory=dict)

    def tip_displacement(self):
        """(x(1, t), error estimate) = Σ_n φ_n(1) x_n(t) (Eq. 41), error Σ_n |φ_n(1)| ε_n."""
        return self.x @ self.tip_shape, self.x_error @ np.abs(self.tip_shape)

    def tip_acceleration(self):
        """(ẍ_a(1, t), error estimate): Σ_n φ_n(1) ẍ_n(t) + ẍ_i(t) (§5.1)."""
        return self.acc @ self.tip_shape + self.record.acceleration(self.t), self.acc_error @ np.abs(self.tip_shape)

    def field(self, z):
        """(x(z, t), error) on a z-grid: arrays (len(t), len(z)) (Eq. 41)."""
        phi = np.array([beam.mode_shape(n, np.asarray(z, dtype=float)) for n in range(1, self.x.shape[1] + 1)])
        return self.x @ phi, self.x_error @ np.abs(phi)


# ---------------------------------------------------------------------------------------------
# the four basic responses: R (ramp), U (step), H (impulse), Hd (H')
# ---------------------------------------------------------------------------------------------
def _modal_basis(sol, tau, need_step):
    """R, U, H, H' (each (len(tau), N)) from the coupled modes of a ModalSolution: the Duhamel
    integrals of the unit ramp (R and its second derivative H) and step (U and its second derivative H')."""
    Om, Rm = sol._data["Omega"][None, :], sol._data["R"]  # R[n, k] = ψ_nk (ψ_kᵀ b)
    tau = tau[:, None]
    out = {"R": _RAMP.duhamel(Om, tau, 0, None) @ Rm.T, "H": _RAMP.duhamel(Om, tau, 2, None) @ Rm.T}
    if need_step:
        out["U"] = _STEP.duhamel(Om, tau, 0, None) @ Rm.T
        out["Hd"] = _STEP.duhamel(Om, tau, 2, None) @ Rm.T
    return out


def _modal_errors(fluid, N, W, M, Q, sol, tau, need_step):
    """Per-point error of the modal basis: added-mass tail (second solution) + rounding."""
    base = _modal_basis(sol, tau, need_step)
    # rounding: the coupled frequencies moved by 8 ulp (the error of Ω_k τ grows with τ) + 8 eps of the sums
    moved = object.__new__(type(sol))
    for name in ("fluid", "N", "W", "M", "Q", "kernels", "digits"):
        object.__setattr__(moved, name, getattr(sol, name))
    object.__setattr__(moved, "_data", dict(sol._data, Omega=sol._data["Omega"] * (1 + 8 * _EPS)))
    other = _modal_basis(moved, tau, need_step)
    err = {k: 8 * _EPS * (np.abs(v) + np.max(np.abs(v), axis=0, initial=0.0)) + np.abs(other[k] - v)
           for k, v in base.items()}
    return base, err, {"basis": "closed form (coupled modes, fsilib.modal; decomposition at 25 digits)",
                       "Q": int(sol.fluid_modes)}


def _static_gain(inv):
    """Ĥ(0) = diag(ω_n⁻²)(M Ĉ_i(0) − φ⁰): the static response (s² M Ĉ(s) → 0 as s → 0 for every model).

    Ĉ_i = φ⁰ for potential and viscous flow (Eqs. 47, 54), 0 in vacuo; for the acoustic model
    Ĉ_i(0) is not written in closed form here and Ĥ(0) is taken as 0 (no subtraction).
    """
    Ci0 = inv.fluid.static_C_i(inv.N)
    if Ci0 is None:
        return np.zeros(inv.N)
    phi0 = beam.phi0(inv.N)
    omega2 = beam.frequencies(inv.N, inv.system.W) ** 2
    return (inv.system.M * Ci0 - phi0) / omega2


def _inverted_basis(inv, tau, need_step):
    """R, U, H, H' on the delays tau by one inversion of [Ĥ/s², Ĥ/s, Ĥ, sĤ] (one sample set)."""
    from .laplace import invert

    N = inv.N
    H0 = _static_gain(inv)

    def F(s):
        H = inv._H(s)
        s1 = s[:, None]
        # the ramp response grows like Ĥ(0) τ: invert (Ĥ − Ĥ(0))/s², bounded, and add Ĥ(0) τ exactly
        parts = [_RAMP.response_transform(H - H0[None, :], s), H]
        if need_step:  # H' = L^-1[s H(s)] jumps to G_inf at 0+: invert s H - G_inf/s (continuous), add G_inf back
            parts += [_STEP.response_transform(H, s), s1 * H - inv.G_inf[None, :] / s1]
        return np.concatenate(parts, axis=1)

    settings = inv._settings()
    if "t_max" in settings:
        settings["t_max"] = max(float(tau.max()), 1e-3)
    res = invert(F, tau, method=inv.method, **settings)
    v, e = res.values, res.error_estimate
    names = ["R", "H"] + (["U", "Hd"] if need_step else [])
    base = {k: v[:, i * N:(i + 1) * N] for i, k in enumerate(names)}
    base["R"] = base["R"] + tau[:, None] * H0[None, :]
    err = {k: e[:, i * N:(i + 1) * N] for i, k in enumerate(names)}
    at0 = tau == 0  # the system starts from rest: R, U, H vanish at 0; H'(0+) is the instantaneous gain
    for k in ("R", "U", "H"):
        if k in base:
            base[k][at0], err[k][at0] = 0.0, 0.0
    if need_step:
        base["Hd"] = base["Hd"] + inv.G_inf[None, :]
        base["Hd"][at0] = inv.G_inf
        err["Hd"][at0] = 0.0
    return base, err, {"basis": f"Laplace inversion of [(H - H(0))/s^2, H, H/s, sH - G_inf/s] ({inv.method}), "
                                "+ H(0) tau and G_inf added back",
                       "inversion": _plain(res.settings), "Q": inv.fluid_modes}


def _plain(obj):
    """JSON-friendly copy of inversion settings (numbers to float, arrays to lists)."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_plain(v) for v in obj.tolist()]
    if isinstance(obj, (bool, str, type(None))):
        return obj
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    try:
        return float(obj)
    except (TypeError, ValueError):
        return str(obj)


def record_response(fluid, N, W, M, record, t, Q=None, method=None):
    """Responses to the record's interpolant at the output times t (exact superposition, see module).

    Parameters
    ----------
    fluid : FluidModel; N : beam modes; W, M : Eq. (3); record : :class:`Record`
    t : output times ≥ 0
    Q : vertical fluid modes (None: automatic)
    method : "modal" (default for InVacuo, Potential) or a Laplace method ("dehoog", "fourier")

    Returns
    -------
    RecordResponse
    """
    from .modal import ModalSolution
    from .precision import for_precision
    from .inverted import InvertedSolution
    from .validation import check_array, check_int, check_real

    N = check_int("N", N, lo=1, what="number of beam modes")
    # a double-precision response: W and M are doubles (a decimal string rounded once)
    W = check_real("W", for_precision("W", W, None), lo=0, lo_open=True, what="dimensionless frequency")
    M = check_real("M", for_precision("M", M, None), lo=0, what="density ratio")
    t = check_array("t", np.atleast_1d(np.asarray(t, dtype=float)), lo=0, what="output times")
    if method is None:
        method = "modal" if fluid.instantaneous else "dehoog"
    S, J = record.slope_changes, record.jumps
    need_step = bool(np.any(J != 0))
    knots = record.t
    tip = np.array([beam.mode_shape(n, 1.0) for n in range(1, N + 1)])
    pairs_t, pairs_k = np.nonzero(t[:, None] >= knots[None, :])  # all (output time, knot) with t ≥ t_k
    tau = t[pairs_t] - knots[pairs_k]
    q = DELAY_QUANTUM_ULPS * float(np.spacing(max(float(tau.max()), 1.0)))
    uniq, idx = np.unique(np.round(tau / q) * q, return_inverse=True)
    if method == "modal":  # decomposed at 25 digits (double eigh leaves ~1e-14 in H_n), evaluated in double
        sol = ModalSolution(fluid, N, W, M, Q=Q, digits=25).double()
        base, err, info = _modal_errors(fluid, N, W, M, Q, sol, uniq, need_step)
    else:
        if uniq.size > MAX_DELAYS:
            raise ValueError(f"t: the output times and the record's knots give {uniq.size} distinct delays "
                             f"(more than {MAX_DELAYS}): sample the output on the record's own step")
        inv = InvertedSolution(fluid, N, W, M, max(float(uniq.max()), 1e-3), Q=Q, method=method)
        base, err, info = _inverted_basis(inv, uniq, need_step)
    omega_max = float(np.max(sol.coupled_frequencies)) if method == "modal" else float(inv.omega_max)
    # the merge of the delays moved each by at most q/2: add (q/2) max|f'| (R' = U, U' = H, H' = Hd,
    # |Hd'| <= omega_max max|Hd| for a sum of sinusoids; |U| <= tau max|H| when U was not computed)
    peak = {k: np.max(np.abs(v), axis=0, initial=0.0) for k, v in base.items()}
    slope = {"R": peak["U"] if "U" in peak else float(uniq.max()) * peak["H"],
             "H": peak["Hd"] if "Hd" in peak else omega_max * peak["H"]}
    if need_step:
        slope.update(U=peak["H"], Hd=omega_max * peak["Hd"])
    for k in err:
        err[k] = err[k] + (q / 2) * slope[k]
    info.update(delay_quantum=q, n_delays=int(uniq.size))
    x = np.zeros((t.size, N))
    acc = np.zeros((t.size, N))
    xe = np.zeros((t.size, N))
    ae = np.zeros((t.size, N))
    absx = np.zeros((t.size, N))
    absa = np.zeros((t.size, N))
    for lo in range(0, tau.size, max(1, _BLOCK // N)):
        sl = slice(lo, lo + max(1, _BLOCK // N))
        rows, ks = pairs_t[sl], pairs_k[sl]
        ii = idx[sl]
        g, ge = (lambda k: base[k][ii]), (lambda k: err[k][ii])
        Sk, Jk = S[ks][:, None], J[ks][:, None]
        cx, ca = Sk * g("R"), Sk * g("H")
        ex, ea = np.abs(Sk) * ge("R"), np.abs(Sk) * ge("H")
        if need_step:
            cx, ca = cx + Jk * g("U"), ca + Jk * g("Hd")
            ex, ea = ex + np.abs(Jk) * ge("U"), ea + np.abs(Jk) * ge("Hd")
        uniq_rows, starts = np.unique(rows, return_index=True)  # rows are sorted (np.nonzero order)
        for acc_arr, vals in ((x, cx), (acc, ca), (xe, ex), (ae, ea), (absx, np.abs(cx)), (absa, np.abs(ca))):
            acc_arr[uniq_rows] += np.add.reduceat(vals, starts, axis=0)
    xe += 4 * _EPS * absx  # rounding of the superposition
    ae += 4 * _EPS * absa
    info.update(method=method, knots=int(knots.size), pairs=int(tau.size),
                slope_variation=float(np.sum(np.abs(S))), jumps=float(np.sum(np.abs(J))),
                interpolation="piecewise linear, zero outside [t_0, t_K]")
    return RecordResponse(t, x, xe, acc, ae, tip, record, info)
