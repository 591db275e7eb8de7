r"""``python -m fsilib reference``: validation data with full provenance.

A *reference dataset* is a set of data files plus one JSON sidecar that says how they were made:

* ``<name>_histories.csv`` — time histories on the requested grid: tip displacement x(1, t), absolute
  tip acceleration ẍ_a(1, t) (§5.1), the response functions H_n(t) (Eq. 42) and the fluid kernels
  C_i^n(t), C_m^n(t), c_i(t) (Eqs. 47, 54–56, 61–62), each value column followed by its per-point
  error estimate; every column name carries its unit ("dimensionless", Table 1a).
* ``<name>_field.nc`` — the displacement field x(z, t) = Σ_n x_n(t) φ_n(z) (Eq. 41) on a (t, z) grid,
  NetCDF 3 written by xarray (scipy backend), with its error estimate and CF-style attributes.
* ``<name>_maxima.csv`` — sine-shock design quantities (§5.2–5.3) over a swept parameter.
* ``<name>.columns.txt`` — one line per column: name, unit, meaning.
* ``<name>.json`` — the sidecar: fsilib version, git commit and dirty flag, the specification as
  given and every parameter converted (Eqs. 3, 16, 17), N and Q, the method and its settings, the
  working precision, the largest error estimate of each column, the sha256 of each data file, the
  UTC date and the command line. ``--from-sidecar FILE.json`` re-runs exactly that specification and
  checks that every data file is byte-identical (the date lives only in the sidecar).

A dataset is described by a *spec*: a catalogued paper case (``--case NAME``, :data:`CASES`, built
from :mod:`fsilib.cases`) or a TOML file (``--spec FILE.toml``)::

    name = "my-beam"                     # file prefix (default: the spec file's stem)
    description = "free text"
    fluid = "viscous"                    # vacuo | potential | viscous | acoustic

    [parameters]                         # dimensionless (Eqs. 3, 16, 17) ...
    W = 0.3
    M = 0.125
    alpha = 2.0
    gamma = 0.2
    beta = 1000.0

    # ... or, instead of [parameters], dimensional SI values converted with Eqs. (3), (16), (17):
    # [dimensional]
    # R1 = 0.2      R2 = 0.4   L = 1.0  (m)       E = 2.1e11 (Pa)   I = 1.2566e-3 (m^4, default π R1⁴/4)
    # rho_s = 7800  rho_f = 1000 (kg/m^3)         nu = 1e-6 (m^2/s) c_f = 1500 (m/s)  omega_i = 100 (1/s)

    [excitation]                         # for the tip and field outputs
    kind = "sine-shock"                  # Eqs. (63)-(64); or "record" with file = "shock.csv"
    # file = "shock.csv"; units = "dimensionless" | "SI" (then U_i = ... m/s and [dimensional] omega_i)

    [time]
    t_max = 20.0
    points = 401                         # or step = 0.05, or values = [0.0, 0.5, ...]

    [outputs]
    tip_displacement = true
    tip_acceleration = true
    response_functions = true            # H_n(t), n = 1..N
    kernels = ["C_i", "C"]               # and "c_i" (acoustic)
    field = { z = [0.0, 0.25, 0.5, 0.75, 1.0] }   # or { z_points = 11 }
    maxima = { param = "W", from = 0.02, to = 10.0, points = 50, log = true }   # or values = [...]

    [numerics]
    N = 6                                # beam modes
    # Q = 200                            # vertical fluid modes (default: automatic)
    precision = "double"                 # or a number of digits, e.g. 30
    method = "auto"                      # modal | dehoog | fourier | talbot

Every key is checked: an unknown key, a missing or out-of-range parameter, a bad record ends with
one line naming the field (``ValueError``; exit code 2 on the command line). Times must increase
strictly; the sizes are bounded (:data:`MAX_TIMES`, :data:`MAX_Z_POINTS`, :data:`MAX_FIELD_VALUES`,
:data:`MAX_SWEEP_POINTS`, N <= 200, digits <= 1000); what the solvers would refuse later (the q-series
for alpha -> 1 or gamma -> 0, omega_N t beyond :data:`MAX_MODAL_PHASE` or the inversion's limit) is
refused before any work; SI values are converted and the dimensionless numbers range-checked with
the fields they come from; and a computed NaN or infinity (other than the documented viscous
C_m^n(0) = inf) is refused instead of written (tests/test_spec_fuzz.py). Files are written to
temporary names and renamed only when every file is complete — the sidecar last, after any older
sidecar of the same name is removed — and on an error the temporaries are removed: a folder never
holds a sidecar whose data files are incomplete or from another run.

Error estimates are those of the numerical steps (Laplace inversion, q-series tail of the added
mass, rounding, the record superposition); the truncation to N beam modes is *not* estimated (the
paper's convergence statement: three to nine modes) — run two N to see it.
"""
from __future__ import annotations

from .catalogue import CASES, VALIDATION_CASES
from .cli import main
from .compute import MODAL_GUARD_DIGITS, UNIT_TAGS, Column, _compute
from .io import generate, regenerate
from .provenance import exact_json
from .schema import (DIMENSIONAL, FLUID_PARAMETERS, FLUIDS, KERNELS, MAX_FIELD_VALUES, MAX_MODAL_PHASE,
                     MAX_NAME_BYTES, MAX_SWEEP_POINTS, MAX_TIMES, MAX_Z_POINTS, METHODS, OUTPUT_KEYS, PARAMETER_RANGES,
                     TOP_KEYS, SpecError, _key, dimensional_case, dimensionless_parameters, load_spec)
from .spec import MAX_ALPHA, MAX_DIGITS, MAX_DIRECT_FLUID_MODES, MAX_MODES, Resolved, resolve

__all__ = ["CASES", "FLUIDS", "load_spec", "resolve", "generate", "regenerate", "dimensionless_parameters"]
