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

# the names outside __all__ are the constants of the module docstring and those read as compare.<name>
from ._cases import VALIDATION_CASES
from ._cli import FIGURE_LABELS, add_parser, run  # noqa: F401
from ._metrics import MIN_CROSSINGS, Comparison, compare  # noqa: F401
from ._plot import figure
from ._results import MIN_POINTS, QUANTITIES, SI_UNITS, ComparisonError, Results, read_results  # noqa: F401

__all__ = ["VALIDATION_CASES", "ComparisonError", "read_results", "compare", "figure", "add_parser", "run"]
