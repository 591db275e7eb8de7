r"""``python -m fsilib compare``: validate a solver's time history against a reference case.

::

    python -m fsilib compare --case NAME | --spec FILE.toml --against RESULTS.csv
                             [--quantity Q] [--out DIR] [--json]

fsilib computes the reference *at the times of RESULTS.csv* (no interpolation of a reference
file), with its per-point error estimate e(t_k) (that of :mod:`fsilib.reference`: Laplace
inversion, q-series tail, rounding; not the truncation to N beam modes), and reports how far the
user's history u(t_k) is from the reference r(t_k), each figure beside the reference's own error
estimate and a verdict whether the difference is above the reference's accuracy.

RESULTS.csv
-----------
UTF-8 text, comma-separated, one header line then one row per time; exactly two columns:

* column 1, the time: ``t_dimensionless`` (t = omega_i t~, Table 1a) or ``t_s`` (seconds; needs a
  spec with a ``[dimensional]`` table, t = omega_i t_s);
* column 2, the value, ``<quantity>_<unit>`` in the same system as the time:

  ===============================  ========================================================  ==============
  quantity (``--quantity``)        column names                                              meaning
  ===============================  ========================================================  ==============
  ``tip_displacement``             ``tip_displacement_dimensionless``, ``tip_displacement_m`` x(1, t) (Eq. 41)
  ``tip_acceleration``             ``tip_absolute_acceleration_dimensionless``,              x_a''(1, t),
                                   ``tip_absolute_acceleration_m_s2``                        absolute (§5.1)
  ``H1`` .. ``HN``                 ``H<n>_dimensionless``                                    H_n(t) (Eq. 42)
  ===============================  ========================================================  ==============

  (the names of the columns of a reference dataset, so a dataset's two columns feed straight
  back). SI values need the spec's shock amplitude (``excitation.peak_acceleration`` or ``U_i``):
  displacement × U_i/omega_i, acceleration × U_i omega_i (Table 1a; peak of Eq. 63 = U_i omega_i/2).
  ``--quantity`` defaults to the column's quantity; given, it must match it.

Refused, with exit code 2 and one line naming the file, the line and the column (nothing is
written): an empty file or no data rows, fewer than :data:`MIN_POINTS` rows or more than
``fsilib.reference.MAX_TIMES``, a header other than the above (unknown or mixed units, a relative
``tip_acceleration_*``), a row with a different number of cells, a cell that is not a number,
NaN or infinity, times that do not increase strictly (unsorted or repeated), and times outside
the case's window 0 <= t <= t_max, t_max the last time of the spec's ``[time]`` grid (the window
the case documents and its error estimates cover; a spec without histories has no window).

Figures (u the user's values, r the reference, e its error estimate, all at the user's t_k)
-----------------------------------------------------------------------------------------
``max_abs_error``          max_k |u_k − r_k|; reference estimate max_k e_k; verdict pointwise: above
                           when some |u_k − r_k| > e_k (each point against its own error bar)
``max_rel_error``          max_k |u_k − r_k| / max_k |r_k|; estimate max_k e_k / max_k |r_k|; verdict
                           as for max_abs_error
``l2_rel_error``           ‖u − r‖₂ / ‖r‖₂ (discrete sums over k); estimate ‖e‖₂ / ‖r‖₂
``peak_value_error``       |û| − |r̂|, û, r̂ the 3-point parabolic vertices at the largest |u_k|, |r_k|;
                           estimate e at r's largest sample
``peak_rel_error``         the same over |r̂|
``peak_time_error``        t(û) − t(r̂); estimate sqrt(2 e / |r''|) (the time over which the parabola
                           falls by e; the local step when the peak is the first or last sample)
``zero_crossing_shift``    mean of t_u,j − t_r,j over paired zero crossings after the excitation
                           ends (2π for the sine shock of Eq. 63, the record's last sample, 0 for
                           H_n); crossings located by a cubic through 4 samples; estimate
                           max_j e/|r'| at the crossings. With fewer than :data:`MIN_CROSSINGS`
                           paired crossings (a free vibration about an offset: the acoustic case),
                           the extrema instead (3-point vertices; estimate sqrt(2 e/|r''|)); these
                           include the wiggles of higher modes and wave fronts, so their frequency
                           is the history's dominant one (acoustic case: 4.0; potential Omega_1 = 3.24),
                           while the frequency error still measures a time scaling of the history
``frequency_error``        1/(1 + b) − 1 with b the slope of the least-squares line
                           t_u,j − t_r,j = a + b t_r,j: the relative error of the first coupled
                           mode's frequency (the crossings of x(1, t) after the shock are those of
                           mode 1, higher modes entering with weights ~ 1/Omega_k²); estimate
                           2 max_j (e/|r'|) / (span of the crossings)

``--json`` prints one object with the keys

* ``case`` (name), ``source`` ({"case": NAME} or {"spec_file": PATH}), ``fluid``, ``quantity``,
  ``column`` (column 2's name), ``against`` (the file), ``points``, ``t_first``, ``t_last``,
  ``window`` ({"t_max": in the time unit}), ``N``, ``method``;
* ``units``: {"time", "value", "frequency", and one per figure}: "dimensionless", "s", "m",
  "m/s^2", "1" (relative), "rad/s" or "rad/dimensionless time";
* ``figures``: {name: {"value", "reference_error_estimate", "above_reference_accuracy", "unit"}}
  for the figures above, the verdict |value| > estimate unless said otherwise (value None, with
  "why", when there are fewer than :data:`MIN_CROSSINGS` paired crossings);
* ``points_above_error_estimate``: how many k have |u_k − r_k| > e_k;
* ``peak``: {"user": {"t", "value"}, "reference": {"t", "value"}};
* ``first_mode``: {"reference_frequency", "user_frequency", "crossings", "events", "t_from"}
  (frequencies π / mean spacing of the events, in rad per time unit; ``crossings`` the number of
  paired events, ``events`` "zero crossings" or "extrema"; None without them);
* ``verdict``: "within the reference's accuracy" or "differs from the reference above its accuracy",
  and ``above``: the names of the figures above the reference's accuracy;
* ``figure``: the PNG written to ``--out`` as ``<case>_<quantity>_compare.png`` (None without
  ``--out``): the histories overlaid, u − r with the band ±e, and |u − r| against e (log scale).

The exit code is 0 whatever the verdict (2 for bad input): the verdict is information, not a
test threshold.

Solver-validation cases
-----------------------
:data:`VALIDATION_CASES` (also in ``python -m fsilib reference --list`` and ``--case``) are given in
SI, one per fluid model: a steel rod clamped at the base of a tube, R1 = 10 mm, R2 = 20 mm,
L = 50 mm, E = 200 GPa, rho_s = 8000 kg/m^3, omega_i = 1e4 rad/s, peak base acceleration
1000 m/s^2 (the sine shock of Eq. 63: a_i(t~) = 1000 sin(omega_i t~) m/s² for 0 <= t~ <= 2π/omega_i),
fluid water-like rho_f = 1000 kg/m^3 (W = 1, M = 1/8, alpha = 2, gamma = 0.2; Fig. 2's numbers):

* ``validation-vacuo``: no fluid; difficulty: the jerk jumps at t = 0 and 2π, the absolute tip
  acceleration converges slowly in N;
* ``validation-potential``: difficulty: added-mass coupling (the 3-D added mass, A_11 = 1.41, below
  the 2-D strip value (alpha² + 1)/(alpha² − 1) = 5/3);
* ``validation-viscous-beta1000``: nu = 1e-3 m^2/s (beta = 1000); difficulty: boundary-layer
  memory (the 1/sqrt(t) history kernel of Eqs. 54-56);
* ``validation-acoustic-Omega1``: c_f = 100 m/s (Omega = 1), window 12 (1.2 ms), N = 4; difficulty:
  wave fronts reflected by the outer wall every 2 Omega (alpha − 1) = 2 (0.2 ms).

Each runs in seconds (measured: potential 0.2 s, vacuo 0.3 s, viscous 0.5 s, acoustic 6 s).
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._io import atomic_write

__all__ = ["VALIDATION_CASES", "ComparisonError", "read_results", "compare", "figure", "add_parser", "run"]

#: fewest rows of a results file (the parabolic peak needs three)
MIN_POINTS = 3
#: fewest paired zero crossings for the shift and frequency figures (a line through >= 3 points)
MIN_CROSSINGS = 3
#: a cell: a decimal number with optional exponent and surrounding blanks (no NaN, inf, or 1_000)
_NUMBER = re.compile(r"[ \t]*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?[ \t]*")
QUANTITIES = {"tip_displacement": "tip_displacement", "tip_acceleration": "tip_absolute_acceleration"}
SI_UNITS = {"tip_displacement": ("m", "m"), "tip_acceleration": ("m_s2", "m/s^2")}

# ---------------------------------------------------------------------------------------------
# the solver-validation catalogue (SI); merged into fsilib.reference.CASES
# ---------------------------------------------------------------------------------------------
_ROD = {"R1": 0.01, "R2": 0.02, "L": 0.05, "E": 2.0e11, "rho_s": 8000.0, "rho_f": 1000.0, "omega_i": 1.0e4}
_SHOCK = {"kind": "sine-shock", "peak_acceleration": 1000.0}
_UNITS = {"R1": "m", "R2": "m", "L": "m", "E": "Pa", "rho_s": "kg/m^3", "rho_f": "kg/m^3", "nu": "m^2/s", "c_f": "m/s",
          "omega_i": "rad/s"}


def _si_text(dim):
    """The SI definition written out: every field with its unit, and the shock's peak acceleration."""
    return ", ".join(f"{k} = {dim[k]:g} {u}" for k, u in _UNITS.items() if k in dim) + \
        f", peak base acceleration {_SHOCK['peak_acceleration']:g} m/s^2"


def _validation_case(name, fluid, extra, fluid_text, difficulty, t_max=20.0, points=2001, N=6):
    from .parameters import NEEDS

    dim = dict(_ROD, **extra)
    if "R2" not in NEEDS[fluid]:  # no fluid, no tube
        dim.pop("R2")
    return name, {"name": name, "fluid": fluid, "dimensional": dim, "excitation": dict(_SHOCK),
                  "description": f"Solver validation, {fluid}. SI: {_si_text(dim)}. A steel rod clamped at the base, "
                                 f"sine shock of Eq. 63 (U_i = 2 a_peak/omega_i); {fluid_text}; window 0 <= t <= {t_max:g} "
                                 f"({t_max / _ROD['omega_i']:g} s), N = {N}. Difficulty: {difficulty}",
                  "time": {"t_max": t_max, "points": points},
                  "outputs": {"tip_displacement": True, "tip_acceleration": True},
                  "numerics": {"N": N, "precision": "double", "method": "auto"}}


#: solver-validation cases in SI (TOML schema of fsilib.reference), one per fluid model
VALIDATION_CASES = dict([
    _validation_case("validation-vacuo", "vacuo", {},
                     "no fluid (rho_f enters only M, which multiplies zero kernels)",
                     "none from the fluid: the jerk of the shock jumps at t = 0 and 2 pi, and the absolute tip "
                     "acceleration converges slowly with the number of beam modes"),
    _validation_case("validation-potential", "potential", {},
                     "inviscid incompressible fluid filling the annulus between the rod and a rigid tube of radius R2, "
                     "closed by rigid planes at z = 0 and z = L (no flux); tube and planes move with the base",
                     "added-mass coupling: the 3D added mass (below the 2D strip value rho_f pi R1^2 (alpha^2+1)/(alpha^2-1) "
                     "near the free end) couples the modes and lowers the first frequency"),
    _validation_case("validation-viscous-beta1000", "viscous", {"nu": 1.0e-3},
                     "viscous incompressible fluid (beta = 1000), annulus as for potential "
                     "flow, a laminar boundary layer on the rod (Eqs. 55-56)",
                     "boundary-layer memory: the viscous force is a convolution with a 1/sqrt(t) kernel (Eqs. 54-56), "
                     "so damping and added mass depend on the whole past (a time stepper needs the history term); the "
                     "paper's kernels have no layer on the outer wall (a no-slip tube adds damping: 1.5x at alpha = 2 "
                     "for the exact 2-D annulus, fsilib.fluids.viscous), a modelling difference, not reference error"),
    _validation_case("validation-acoustic-Omega1", "acoustic", {"c_f": 100.0},
                     "compressible inviscid fluid (c_f of a bubbly liquid; Omega = 1), "
                     "annulus as for potential flow; round trip rod-tube-rod 2 Omega (alpha - 1) = 2 (2e-4 s), six times inside the window",
                     "wave fronts: pressure waves radiate from the rod and reflect from the outer wall every 2e-4 s, "
                     "so the tip acceleration has fronts (kinks): mesh and time step must resolve them (c_f dt within a fluid cell)",
                     t_max=12.0, points=1201, N=4),
])


class ComparisonError(ValueError):
    """A bad results file or comparison request: one line naming the file, line and column."""


# ---------------------------------------------------------------------------------------------
# reading the results file
# ---------------------------------------------------------------------------------------------
@dataclass
class Results:
    """A checked results file: times and values as given, and what the header says."""

    path: str
    t: np.ndarray
    values: np.ndarray
    time_column: str
    value_column: str
    quantity: str
    si: bool
    lines: np.ndarray  # the file's line number of each row (1 is the header)

    @property
    def time_unit(self):
        return "s" if self.si else "dimensionless"

    @property
    def value_unit(self):
        return SI_UNITS[self.quantity][1] if self.si else "dimensionless"


def _parse_value_column(where, name, quantity):
    """(quantity, si) from column 2's name ``<quantity>_<unit>``."""
    known = {"tip_displacement": ("dimensionless", "m"), "tip_absolute_acceleration": ("dimensionless", "m_s2")}
    q = None
    for base, units in known.items():
        if name.startswith(base + "_"):
            unit = name[len(base) + 1:]
            if unit not in units:
                raise ComparisonError(f"{where}: unit {unit!r} is not accepted for {base}: the column is "
                                      f"{base}_dimensionless or {base}_{units[1]}")
            q = "tip_displacement" if base == "tip_displacement" else "tip_acceleration"
            si = unit != "dimensionless"
    if q is None and name.startswith("tip_acceleration"):
        raise ComparisonError(f"{where}: {name!r} does not say which acceleration: the column is "
                              "tip_absolute_acceleration_dimensionless or tip_absolute_acceleration_m_s2 "
                              "(absolute x_a'' = x'' + x_i'', section 5.1)")
    if q is None and name[:1] == "H" and "_" in name and name[1:name.index("_")].isdigit():
        n, unit = name[1:name.index("_")], name[name.index("_") + 1:]
        if unit != "dimensionless" or int(n) < 1 or n.startswith("0"):
            raise ComparisonError(f"{where}: {name!r} is not accepted: the response functions are "
                                  "H<n>_dimensionless, n >= 1 (Eq. 42, dimensionless only)")
        q, si = f"H{n}", False
    if q is None:
        raise ComparisonError(f"{where}: {name!r} is not a known quantity with its unit: column 2 is "
                              "tip_displacement_{dimensionless|m}, tip_absolute_acceleration_{dimensionless|m_s2} "
                              "or H<n>_dimensionless")
    if quantity is not None and quantity != q:
        raise ComparisonError(f"{where}: the column holds {q} but --quantity is {quantity}")
    return q, si


def read_results(path, quantity=None):
    """Read and check a results file (see the module docstring): a :class:`Results`.

    The window is checked later (:func:`compare`), when the case is known.
    """
    from .reference import MAX_TIMES

    label = f"--against {str(path)!r}"
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise ComparisonError(f"{label}: cannot read the file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        start = raw.rfind(b"\n", 0, exc.start) + 1
        column = raw[start:exc.start].count(b",") + 1
        raise ComparisonError(f"{label}: line {line}, column {column}: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    lines = text.splitlines()
    while lines and not lines[-1].strip():  # blank lines at the end only
        lines.pop()
    if not lines:
        raise ComparisonError(f"{label}: line 1, column 1: the file is empty: it needs the header t_dimensionless,<quantity>_dimensionless "
                              "(or t_s,<quantity>_<SI unit>) and one row per time")
    header = [c.strip() for c in lines[0].lstrip("\ufeff").split(",")]
    if len(header) != 2:
        where = "column 2 is missing" if len(header) < 2 else f"column 3 ({header[2][:40]!r}) is one too many"
        raise ComparisonError(f"{label}: line 1, {where}: a results file has two columns, the time and the value "
                              "(e.g. t_dimensionless,tip_displacement_dimensionless)")
    tname, vname = header
    if tname not in ("t_dimensionless", "t_s"):
        why = f"unit {tname[2:]!r} is not accepted" if tname.startswith("t_") else "it is not the time"
        raise ComparisonError(f"{label}: line 1, column 1 ({tname!r}): {why}: column 1 is t_dimensionless or t_s")
    q, si = _parse_value_column(f"{label}: line 1, column 2", vname, quantity)
    if si != (tname == "t_s"):
        raise ComparisonError(f"{label}: line 1, column 2 ({vname!r}): column 1 is {tname} but column 2 is "
                              f"{'in SI' if si else 'dimensionless'}: both columns in one system "
                              "(t_dimensionless with _dimensionless, t_s with _m or _m_s2)")
    rows = len(lines) - 1
    if rows < MIN_POINTS or rows > MAX_TIMES:
        line = rows + 2 if rows < MIN_POINTS else MAX_TIMES + 2
        raise ComparisonError(f"{label}: line {line}, column 1: {rows} data rows: a results file has {MIN_POINTS} to "
                              f"{MAX_TIMES} rows after the header")
    data = np.empty((rows, 2))
    for i, line in enumerate(lines[1:]):
        cells = line.split(",")
        if len(cells) != 2:
            where = "column 2 is missing" if len(cells) < 2 else "column 3 is one too many"
            raise ComparisonError(f"{label}: line {i + 2}, {where}: {len(cells)} cell(s), the header has 2"
                                  + (" (an empty line)" if not line.strip() else ""))
        for j, cell in enumerate(cells):
            where = f"{label}: line {i + 2}, column {j + 1} ({header[j]})"
            if _NUMBER.fullmatch(cell):
                data[i, j] = float(cell)
                if math.isfinite(data[i, j]):
                    continue
                raise ComparisonError(f"{where}: {cell.strip()[:40]!r} is not finite (beyond double precision)")
            shown = cell.strip() if len(cell.strip()) <= 40 else cell.strip()[:37] + "..."
            try:
                finite = math.isfinite(float(cell))
            except ValueError:
                finite = True
            raise ComparisonError(f"{where}: {shown!r} is " + ("not a decimal number" if finite else
                                                                 "not finite (NaN or infinity)"))
    t = data[:, 0]
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0)) + 1
        what = "repeats" if steps[k - 1] == 0 else "is smaller than"
        raise ComparisonError(f"{label}: line {k + 2}, column 1 ({tname}): t = {float(t[k])!r} {what} the time of line {k + 1} "
                              f"({float(t[k - 1])!r}): the times must increase strictly")
    return Results(path=str(path), t=t, values=data[:, 1], time_column=tname, value_column=vname, quantity=q, si=si,
                   lines=np.arange(2, rows + 2))


# ---------------------------------------------------------------------------------------------
# the reference at the user's times
# ---------------------------------------------------------------------------------------------
def _window(res):
    """The last time of the spec's [time] grid (dimensionless), or ComparisonError without one."""
    if res.t is None:
        raise ComparisonError(f"case {res.name!r} has no time window (its outputs are maxima only): compare needs a "
                              "case or spec with a [time] grid")
    return float(res.t.max())


def _excitation_end(res, quantity):
    """End of the imposed motion: after it the history is free vibration (for the crossings)."""
    if quantity.startswith("H"):
        return 0.0
    if res.excitation.get("kind") == "record":
        return float(res.excitation["t_last"])
    return 2 * math.pi  # the sine shock of Eq. (63) lasts one period


def _reference(spec, results):
    """(resolved spec, t dimensionless, r, e in the results' units, window end in the time unit) at the
    results' times; the window and the units are checked against the spec here."""
    import copy

    from . import reference

    base = reference.resolve(spec)
    t_max = _window(base)
    label = f"--against {results.path!r}"
    q = results.quantity
    if results.si and base.dimensional is None:
        raise ComparisonError(f"{label}: line 1, column 1 ({results.time_column}): SI columns need a spec with a "
                              f"[dimensional] table; case {base.name!r} is dimensionless: use t_dimensionless and a "
                              "_dimensionless value column")
    omega = base.dimensional.si["omega_i"] if results.si else 1.0
    record_U = base.excitation.get("kind") == "record" and base.excitation.get("U_i") is not None
    if results.si and not (base.amplitude or record_U):
        raise ComparisonError(f"{label}: line 1, column 2 ({results.value_column}): SI values need the shock's amplitude "
                              f"(excitation.peak_acceleration or excitation.U_i; a record's U_i) in spec {base.name!r}")
    if q.startswith("H") and int(q[1:]) > base.N:
        raise ComparisonError(f"--quantity {q}: spec {base.name!r} has numerics.N = {base.N} beam modes: H1..H{base.N}")
    t = results.t * omega if results.si else results.t.copy()
    # the window in the results' unit, with room for the rounding of t_max / omega_i in a file
    slack = 1e-12 * t_max
    bad = np.flatnonzero((t < 0) | (t > t_max + slack))
    if bad.size:
        k = int(bad[0])
        unit = f" s (t_max = {t_max:g} dimensionless)" if results.si else " dimensionless"
        raise ComparisonError(f"{label}: line {results.lines[k]}, column 1 ({results.time_column}): t = {float(results.t[k])!r} "
                              f"is outside the case's window 0 <= t <= {t_max / omega:.17g}{unit}")
    same = np.flatnonzero(np.diff(t) <= 0)
    if same.size:  # seconds closer than the rounding of t_s omega_i
        k = int(same[0]) + 1
        raise ComparisonError(f"{label}: line {results.lines[k]}, column 1 ({results.time_column}): t = {float(results.t[k])!r} "
                              f"and the time before it are the same dimensionless time t_s omega_i = {float(t[k])!r}")
    spec = copy.deepcopy(base.spec)
    spec["time"] = {"values": [float(x) for x in t]}
    spec["outputs"] = {"response_functions": True} if q.startswith("H") else {q: True}
    res = reference.resolve(spec)
    files, _ = reference._compute(res)
    cols = {c.name: c for c in files[0][2]}
    if q.startswith("H"):
        name = f"{q}_dimensionless"
    else:
        name = f"{QUANTITIES[q]}_{SI_UNITS[q][0] if results.si else 'dimensionless'}"
    c = cols[name]
    return res, t, np.array([float(v) for v in c.values]), np.asarray(c.error, float), t_max / omega


# ---------------------------------------------------------------------------------------------
# the figures
# ---------------------------------------------------------------------------------------------
def _vertex(t, v, k):
    """3-point parabola through samples k-1, k, k+1: (t, value, curvature v''); the sample at an end."""
    if k == 0 or k == len(t) - 1:
        return float(t[k]), float(v[k]), None
    t0, t1, t2 = t[k - 1:k + 2]
    v0, v1, v2 = v[k - 1:k + 2]
    # Newton's divided differences of the parabola
    d01, d12 = (v1 - v0) / (t1 - t0), (v2 - v1) / (t2 - t1)
    a = (d12 - d01) / (t2 - t0)
    if a == 0:
        return float(t1), float(v1), 0.0
    b = d01 - a * (t0 + t1)
    tv = -b / (2 * a)
    tv = min(max(tv, t0), t2)
    return float(tv), float(v0 + d01 * (tv - t0) + a * (tv - t0) * (tv - t1)), float(2 * a)


def _crossings(t, v, e, t_from):
    """Zero crossings of v after t_from, each by a cubic through 4 samples: (times, time uncertainty
    e/|v'| there)."""
    s = np.sign(v)
    idx = np.flatnonzero((s[:-1] * s[1:] < 0) & (t[:-1] >= t_from))
    out, sig = [], []
    for i in idx:
        lo, hi = max(i - 1, 0), min(i + 3, len(t))
        h = t[i + 1] - t[i]
        x, slope = v[i] / (v[i] - v[i + 1]), abs(v[i + 1] - v[i]) / h  # linear, unless the cubic has a root
        if hi - lo >= 4:
            c = np.polyfit((t[lo:hi] - t[i]) / h, v[lo:hi], 3)
            roots = [z.real for z in np.roots(c) if abs(z.imag) < 1e-9 and -1e-9 <= z.real <= 1 + 1e-9]
            if roots:
                x = min(roots, key=lambda z: abs(z - 0.5))
                slope = abs(np.polyval(np.polyder(c), x)) / h
        out.append(t[i] + x * h)
        sig.append(max(e[i], e[i + 1]) / max(slope, 1e-300))
    return np.array(out), np.array(sig)


def _extrema(t, v, e, t_from):
    """Local extrema of v after t_from, each the 3-point parabolic vertex: (times, time uncertainty
    sqrt(2 e / |v''|)); for histories whose free vibration does not cross zero (an offset)."""
    dv = np.sign(np.diff(v))
    idx = np.flatnonzero((dv[:-1] * dv[1:] < 0) & (t[1:-1] >= t_from)) + 1
    out, sig = [], []
    for k in idx:
        tv, _, curv = _vertex(t, v, k)
        out.append(tv)
        sig.append(math.sqrt(2 * e[k] / abs(curv)) if curv else float(t[k + 1] - t[k - 1]))
    return np.array(out), np.array(sig)


def _pairs(cr, cu):
    """(t_r, t_u, index in cr) for each reference event with a user event within a quarter spacing."""
    pairs = []
    if cr.size >= 2 and cu.size:
        half = float(np.mean(np.diff(cr)))
        for j, tc in enumerate(cr):
            k = int(np.argmin(np.abs(cu - tc)))
            if abs(cu[k] - tc) < half / 2:
                pairs.append((tc, cu[k], j))
    return pairs


def _figure(value, estimate, unit, why=None, above=None):
    """One figure; ``above`` overrides the verdict |value| > estimate (the pointwise one of the max errors)."""
    if value is not None and not (math.isfinite(value) and math.isfinite(estimate)):
        value, why = None, "beyond double precision (the results' values are too large)"
    if value is None:
        return {"value": None, "reference_error_estimate": None, "above_reference_accuracy": None, "unit": unit,
                "why": why}
    return {"value": float(value), "reference_error_estimate": float(estimate),
            "above_reference_accuracy": bool(abs(value) > estimate) if above is None else bool(above), "unit": unit}


def _l2(x):
    """sqrt(sum x_k^2), scaled by max |x_k| so that no square overflows or underflows."""
    m = float(np.max(np.abs(x)))
    return m * float(np.sqrt(np.sum((x / m) ** 2))) if m > 0 and math.isfinite(m) else m


def _figures(t, u, r, e, t_from, time_unit, value_unit):
    """Every figure of the module docstring, as a dict, plus the peak and first-mode details."""
    d = u - r
    rmax = float(np.max(np.abs(r)))
    rl2 = _l2(r)
    scale_max = rmax if rmax > 0 else 1.0
    scale_l2 = rl2 if rl2 > 0 else 1.0
    pointwise = int(np.sum(np.abs(d) > e))  # points outside the reference's error bar
    fig = {
        "max_abs_error": _figure(np.max(np.abs(d)), np.max(e), value_unit, above=pointwise > 0),
        "max_rel_error": _figure(np.max(np.abs(d)) / scale_max, np.max(e) / scale_max, "1", above=pointwise > 0),
        "l2_rel_error": _figure(_l2(d) / scale_l2, _l2(e) / scale_l2, "1"),
    }
    ku, kr = int(np.argmax(np.abs(u))), int(np.argmax(np.abs(r)))
    tu, pu, _ = _vertex(t, u, ku)
    tr, pr, curv = _vertex(t, r, kr)
    fig["peak_value_error"] = _figure(abs(pu) - abs(pr), e[kr], value_unit)
    fig["peak_rel_error"] = _figure((abs(pu) - abs(pr)) / (abs(pr) or 1.0), e[kr] / (abs(pr) or 1.0), "1")
    step = float(np.max(np.diff(t[max(kr - 1, 0):kr + 2])))
    t_est = math.sqrt(2 * e[kr] / abs(curv)) if curv else step
    fig["peak_time_error"] = _figure(tu - tr, t_est, time_unit)
    per = f"rad/{'s' if time_unit == 's' else 'dimensionless time'}"
    first = {"reference_frequency": None, "user_frequency": None, "crossings": 0, "events": None, "t_from": float(t_from)}
    for events, find in (("zero crossings", _crossings), ("extrema", _extrema)):
        cu, _ = find(t, u, e, t_from)
        cr, sig = find(t, r, e, t_from)
        pairs = _pairs(cr, cu)
        if len(pairs) >= MIN_CROSSINGS:
            break
    if len(pairs) >= MIN_CROSSINGS:
        trj, tuj, js = (np.array(x) for x in zip(*pairs))
        b, a = np.polyfit(trj, tuj - trj, 1)
        span = float(trj[-1] - trj[0])
        fig["zero_crossing_shift"] = _figure(np.mean(tuj - trj), np.max(sig[js]), time_unit)
        fig["frequency_error"] = _figure(1 / (1 + b) - 1, 2 * np.max(sig[js]) / span if span else np.inf, "1")
        first = {"reference_frequency": math.pi * (len(trj) - 1) / span if span else None,
                 "user_frequency": math.pi * (len(tuj) - 1) / float(tuj[-1] - tuj[0]) if tuj[-1] > tuj[0] else None,
                 "crossings": len(pairs), "events": events, "t_from": float(t_from)}
    else:
        why = (f"{len(pairs)} paired zero crossings or extrema after t = {t_from:.6g} (at least {MIN_CROSSINGS}): "
               "the window ends too early for the first mode")
        fig["zero_crossing_shift"] = _figure(None, None, time_unit, why)
        fig["frequency_error"] = _figure(None, None, "1", why)
    finite = lambda x: x if x is None or math.isfinite(x) else None  # noqa: E731 (JSON has no inf)
    peak = {"user": {"t": finite(tu), "value": finite(pu)}, "reference": {"t": tr, "value": pr}}
    return fig, peak, first, per, pointwise


@dataclass
class Comparison:
    """The result of :func:`compare`: the report (``report``, the JSON object) and the arrays."""

    report: dict
    t: np.ndarray
    user: np.ndarray
    reference: np.ndarray
    error_estimate: np.ndarray


def compare(spec, against, quantity=None, source=None):
    """Compare a results file with the reference of ``spec`` (a :data:`fsilib.reference.CASES` entry or
    :func:`fsilib.reference.load_spec`'s result) at the file's times: a :class:`Comparison`."""
    results = read_results(against, quantity)
    res, _, r, e, t_max = _reference(spec, results)
    t = results.t
    u = results.values
    omega = res.dimensional.si["omega_i"] if results.si else 1.0
    t_from = _excitation_end(res, results.quantity) / omega
    with np.errstate(all="ignore"):  # values near the double range: those figures become None, with why
        fig, peak, first, per, pointwise = _figures(t, u, r, e, t_from, results.time_unit, results.value_unit)
    above = [k for k, f in fig.items() if f["above_reference_accuracy"]]
    report = {
        "case": res.name, "source": source or {}, "fluid": res.fluid, "quantity": results.quantity,
        "column": results.value_column, "against": results.path, "points": int(t.size),
        "t_first": float(t[0]), "t_last": float(t[-1]), "window": {"t_max": float(t_max)},
        "N": res.N, "method": res.method,
        "units": {"time": results.time_unit, "value": results.value_unit,
                  **{k: f["unit"] for k, f in fig.items()}, "frequency": per},
        "figures": fig, "points_above_error_estimate": pointwise, "peak": peak, "first_mode": first,
        "verdict": "differs from the reference above its accuracy" if above else "within the reference's accuracy",
        "above": above, "figure": None,
    }
    return Comparison(report, t, u, r, e)


def figure(comp):
    """A matplotlib Figure (Agg canvas, no pyplot state): the histories overlaid, their difference with
    the reference's error band ±e, and |u − r| against e on a log scale."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rep = comp.report
    t, u, r, e = comp.t, comp.user, comp.reference, comp.error_estimate
    tu, vu = rep["units"]["time"], rep["units"]["value"]
    fig = Figure(figsize=(8, 7.5), dpi=80, layout="constrained")
    FigureCanvasAgg(fig)
    a, b, c = fig.subplots(3, 1, sharex=True)
    a.plot(t, r, "k-", lw=1.2, label="reference (fsilib)")
    a.plot(t, u, "C1--", lw=1.0, label=f"results ({os.path.basename(rep['against'])})")
    a.set_ylabel(f"{rep['column']}")
    a.legend(fontsize=8, loc="upper right")
    a.set_title(f"{rep['case']} ({rep['fluid']}, N = {rep['N']}): {rep['quantity']}", fontsize=10)
    b.fill_between(t, -e, e, color="C0", alpha=0.35, lw=0, label="reference error estimate ±e")
    b.plot(t, u - r, "C3-", lw=0.8, label="results − reference")
    b.set_ylabel(f"difference [{vu}]")
    b.legend(fontsize=8, loc="best")
    ad = np.abs(u - r)
    c.semilogy(t, np.where(ad > 0, ad, np.nan), "C3-", lw=0.8, label="|results − reference|")
    c.semilogy(t, np.where(e > 0, e, np.nan), "C0-", lw=0.8, label="reference error estimate e")
    exact = int(np.sum(ad == 0))
    if exact:  # zeros have no place on a log axis: say how many there are
        c.text(0.01, 0.04, f"results = reference exactly at {exact} of {t.size} points", transform=c.transAxes, fontsize=8)
    c.set_xlabel(f"t [{tu}]")
    c.set_ylabel(f"[{vu}]")
    c.legend(fontsize=8, loc="lower right")
    f = rep["figures"]
    c.set_title(f"max rel {f['max_rel_error']['value']:.3g} (ref. {f['max_rel_error']['reference_error_estimate']:.1e}), "
                f"L2 rel {f['l2_rel_error']['value']:.3g}, peak time {f['peak_time_error']['value']:.3g} {tu}"
                + (f", frequency {f['frequency_error']['value']:+.3g}" if f["frequency_error"]["value"] is not None else ""),
                fontsize=9)
    return fig


def _write_png(comp, out):
    """The figure as <case>_<quantity>_compare.png in ``out``, written under a temporary name first."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    final = out / f"{comp.report['case']}_{comp.report['quantity']}_compare.png"
    return atomic_write(final, lambda tmp: figure(comp).savefig(tmp, format="png"))


# ---------------------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------------------
FIGURE_LABELS = {"max_abs_error": "max |u - r|", "max_rel_error": "max |u - r| / max |r|",
                 "l2_rel_error": "||u - r||_2 / ||r||_2", "peak_value_error": "peak |u| - peak |r|",
                 "peak_rel_error": "(peak |u| - peak |r|) / peak |r|", "peak_time_error": "t(peak u) - t(peak r)",
                 "zero_crossing_shift": "zero-crossing shift", "frequency_error": "first-mode frequency error"}


def add_parser(sub):
    """Register ``compare`` on the subcommand parsers of fsilib.__main__."""
    p = sub.add_parser("compare", help="validate a time history against a reference case, with its error bars")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--case", default=None, help="a catalogued case (python -m fsilib reference --list)")
    g.add_argument("--spec", default=None, help="a TOML specification (see fsilib.reference)")
    p.add_argument("--against", required=True, help="CSV results: t_dimensionless|t_s, <quantity>_<unit> (see fsilib.compare)")
    p.add_argument("--quantity", default=None,
                   help="tip_displacement, tip_acceleration (absolute) or H1..HN (default: from the CSV header)")
    p.add_argument("--out", default=None, help="folder for the figure (PNG)")
    p.add_argument("--json", action="store_true", help="print one JSON object (keys: see fsilib.compare)")
    p.set_defaults(run=run)
    return p


def run(args):
    """The ``compare`` subcommand."""
    import json

    from . import reference

    q = args.quantity
    if q is not None and q not in QUANTITIES and not (q[:1] == "H" and q[1:].isdigit() and not q[1:].startswith("0")):
        raise ComparisonError(f"--quantity {q!r} is unknown: it must be tip_displacement, tip_acceleration or H1..HN")
    if args.case is not None:
        if args.case not in reference.CASES:
            raise ComparisonError(f"--case {args.case!r} is unknown: python -m fsilib reference --list shows the catalogue")
        spec, source = reference.CASES[args.case], {"case": args.case}
    else:
        spec = reference.load_spec(args.spec)
        source = {"spec_file": str(Path(args.spec).resolve())}
    comp = compare(spec, args.against, q, source)
    if args.out is not None:
        comp.report["figure"] = _write_png(comp, args.out)
    rep = comp.report
    if args.json:
        print(json.dumps(rep, allow_nan=False))
        return
    print(f"compare {rep['case']} ({rep['fluid']}, N = {rep['N']}, {rep['method']}): {rep['quantity']} [{rep['units']['value']}] "
          f"against {rep['against']} ({rep['points']} points, t = {rep['t_first']:.6g} .. {rep['t_last']:.6g} {rep['units']['time']})")
    print(f"{'figure':40s} {'value':>14s} {'reference error':>16s} {'unit':>14s}  above the reference's accuracy")
    for k, f in rep["figures"].items():
        if f["value"] is None:
            print(f"{FIGURE_LABELS[k]:40s} {'-':>14s} {'-':>16s} {f['unit']:>14s}  ({f['why']})")
        else:
            print(f"{FIGURE_LABELS[k]:40s} {f['value']:14.6g} {f['reference_error_estimate']:16.3g} {f['unit']:>14s}  "
                  f"{'yes' if f['above_reference_accuracy'] else 'no'}")
    fm = rep["first_mode"]
    if fm["reference_frequency"] is not None:
        print(f"first coupled mode from {fm['crossings']} {fm['events']} after t = {fm['t_from']:.6g}: "
              f"reference {fm['reference_frequency']:.6g}, results {fm['user_frequency']:.6g} {rep['units']['frequency']}")
    print(f"points outside the reference's error bar |u - r| > e: {rep['points_above_error_estimate']} of {rep['points']}")
    print(f"verdict: {rep['verdict']}" + (f" ({', '.join(rep['above'])})" if rep["above"] else ""))
    if rep["figure"]:
        print(rep["figure"])
