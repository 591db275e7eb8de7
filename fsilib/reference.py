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

import copy
import datetime
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import mpmath
import numpy as np

from . import __version__, beam, cases
from . import parameters as _parameters
from .parameters import GivenFloat, exact_mpf
from .validation import MAX_ALPHA, MAX_DIGITS, MAX_DIRECT_FLUID_MODES, MAX_MODES

__all__ = ["CASES", "FLUIDS", "load_spec", "resolve", "generate", "regenerate", "dimensionless_parameters"]

from . import fluids  # noqa: E402  (the registry of fluid models)
from .fluids import NAMES as FLUIDS  # noqa: E402
#: dimensionless parameters each fluid model needs (W and M only when a beam output is asked for)
from .fluids import PARAMETERS as FLUID_PARAMETERS  # noqa: E402
PARAMETER_RANGES = {  # name: (lo, lo_open, meaning); alpha is also <= validation.MAX_ALPHA
    "W": (0.0, True, "dimensionless frequency, Eq. 3"), "M": (0.0, False, "density ratio rho_f/rho_s, Eq. 3"),
    "alpha": (1.0, True, "confinement ratio R2/R1"), "gamma": (0.0, True, "aspect ratio R1/L"),
    "beta": (0.0, True, "Stokes number R1^2 omega_i/nu, Eq. 16"),
    "Omega": (0.0, True, "compressibility number R1 omega_i/c_f, Eq. 17"),
}
#: the SI fields of [dimensional]: name -> (unit, meaning) (fsilib.parameters.FIELDS)
DIMENSIONAL = {k: (u, m) for k, (u, _, m) in _parameters.FIELDS.items()
               if k not in ("U_i", "displacement", "peak_acceleration")}
#: limits of a spec (beyond them the arrays alone exhaust the memory, or the run takes days): times
#: per grid, heights of the field, values of the field (times x heights), points of a maxima sweep
MAX_TIMES = 10**6
MAX_Z_POINTS = 10**4
MAX_FIELD_VALUES = 10**7
MAX_SWEEP_POINTS = 10**5
#: longest file prefix (bytes of UTF-8): the longest file name written is ".{name}_histories.csv.XXXXXXXX.tmp",
#: which must stay within the 255 bytes of a file name
MAX_NAME_BYTES = 200
#: largest omega_N * t_max (omega_N = W lambda_N^2) of the exact modal histories in double precision:
#: their error estimate moves the coupled frequencies by 8 ulp, i.e. ~2e-15 omega_N t relative: at 5e11
#: that alone is 1e-3 of the values (and from ~1e300 the phases overflow to NaN)
MAX_MODAL_PHASE = 5e11
TOP_KEYS = ("name", "description", "fluid", "closure", "parameters", "dimensional", "excitation", "time", "outputs",
            "numerics")
OUTPUT_KEYS = ("tip_displacement", "tip_acceleration", "response_functions", "kernels", "field", "maxima")
METHODS = ("auto", "modal", "dehoog", "fourier", "talbot")
KERNELS = ("c_i", "C_i", "C")


class SpecError(ValueError):
    """A bad specification: the message is one line naming the field."""


# ---------------------------------------------------------------------------------------------
# the catalogue of the paper's cases (from fsilib.cases)
# ---------------------------------------------------------------------------------------------
def _case(fluid, params, description, outputs, time=None, N=6, excitation=None):
    spec = {"description": description, "fluid": fluid, "parameters": dict(params), "outputs": outputs,
            "numerics": {"N": N, "precision": "double", "method": "auto"}}
    if time is not None:
        spec["time"] = time
    if excitation is not None:
        spec["excitation"] = excitation
    return spec


def _catalogue():
    f2, f7, f9 = cases.FIG2, cases.FIG7, cases.FIG9
    H = {"response_functions": True}
    t30 = {"t_max": 30.0, "points": 1201}  # Fig. 2 and 6 show 0 <= t <= 30
    geo = lambda a, b, n: {"from": a, "to": b, "points": n, "log": True}
    out = {
        "fig2-potential": _case("potential", f2, "Fig. 2(a): H_n(t), potential flow", H, t30),
        "fig2-vacuo": _case("vacuo", {k: f2[k] for k in ("W", "M")}, "Fig. 2(a): H_n(t), in vacuo", H, t30),
    }
    for beta in (1000.0, 250.0):
        out[f"fig2b-viscous-beta{beta:g}"] = _case("viscous", dict(f2, beta=beta),
                                                   f"Fig. 2(b): H_n(t), viscous boundary layer, beta = {beta:g}", H, t30)
    for alpha in cases.FIG5A_ALPHAS:
        out[f"fig5a-alpha{alpha:g}"] = _case("acoustic", dict(cases.FIG4, alpha=alpha),
                                             f"Fig. 5(a): acoustic kernel c_i(t), Omega = 1, alpha = {alpha:g}",
                                             {"kernels": ["c_i"]}, {"t_max": 10.0, "points": 501}, N=1)
    out["fig5b-C2m"] = _case("acoustic", cases.FIG4, "Fig. 5(b): acoustic kernels C_m^n(t), n, m <= 3, Omega = 1",
                             {"kernels": ["C"]}, {"t_max": 10.0, "points": 501}, N=3)
    for Om in (0.05, 1.0):
        out[f"fig6{'a' if Om < 1 else 'b'}-Omega{Om:g}"] = _case(
            "acoustic", dict(f2, Omega=Om), f"Fig. 6: H_n(t), acoustic model, Omega = {Om:g}", H, t30)
    W7a = geo(0.02, 10.0, 200)
    out["fig7a-vacuo"] = _case("vacuo", {"M": f7["M"]}, "Fig. 7(a): sine-shock maxima over W, in vacuo",
                               {"maxima": dict(param="W", **W7a)})
    out["fig7a-potential"] = _case("potential", {k: f7[k] for k in ("M", "alpha", "gamma")},
                                   "Fig. 7(a): sine-shock maxima over W, potential flow", {"maxima": dict(param="W", **W7a)})
    out["fig7b-viscous-beta1000"] = _case("viscous", dict({k: f7[k] for k in ("M", "alpha", "gamma")}, beta=1000.0),
                                          "Fig. 7(b): sine-shock maxima over W, viscous, beta = 1000",
                                          {"maxima": dict(param="W", **geo(0.003, 10.0, 200))})
    for Om, tag in ((1.0, "a"), (0.4, "b")):
        out[f"fig8{tag}-Omega{Om:g}"] = _case("acoustic", dict({k: f7[k] for k in ("M", "alpha", "gamma")}, Omega=Om),
                                              f"Fig. 8({tag}): sine-shock maxima over W, acoustic, Omega = {Om:g}",
                                              {"maxima": dict(param="W", **W7a)})
    for alpha in cases.FIG9_ALPHAS:
        base = {"W": f9["W"], "M": f9["M"], "gamma": f9["gamma"], "alpha": alpha}
        out[f"fig9a-alpha{alpha:g}"] = _case("viscous", base, f"Fig. 9(a): sine-shock maxima over beta, alpha = {alpha:g}",
                                             {"maxima": dict(param="beta", **geo(1e2, 1e7, 200))})
        out[f"fig9b-alpha{alpha:g}"] = _case("acoustic", base, f"Fig. 9(b): sine-shock maxima over Omega, alpha = {alpha:g}",
                                             {"maxima": dict(param="Omega", **geo(1e-2, 1e2, 200))})
    shock = {"tip_displacement": True, "tip_acceleration": True, "field": {"z_points": 11}}
    tw = {"t_max": 40.0, "points": 2001}
    out["shock-potential-W0.3"] = _case("potential", {k: f9[k] for k in ("W", "M", "gamma")} | {"alpha": 2.0},
                                        "Sine shock (Eq. 63) at W = 0.3 (Figs. 7-9): tip histories and x(z, t), potential flow",
                                        shock, tw, excitation={"kind": "sine-shock"})
    out["shock-viscous-W0.3-beta1000"] = _case("viscous", {k: f9[k] for k in ("W", "M", "gamma")} | {"alpha": 2.0, "beta": 1000.0},
                                               "Sine shock at W = 0.3: tip histories and x(z, t), viscous, beta = 1000",
                                               shock, tw, excitation={"kind": "sine-shock"})
    for name, spec in out.items():
        spec["name"] = name
    return out


#: the paper's cases by name (each a spec dict in the TOML schema); acoustic cases need fsilib.fluids.Acoustic
CASES = _catalogue()
from .compare import VALIDATION_CASES  # noqa: E402 (solver-validation cases in SI, fsilib.compare)
CASES.update(VALIDATION_CASES)


# ---------------------------------------------------------------------------------------------
# reading and checking a spec
# ---------------------------------------------------------------------------------------------
def load_spec(path):
    """Read a TOML spec (tomllib); relative record paths are taken relative to the spec's folder.

    Every TOML float is a :class:`~fsilib.parameters.GivenFloat`: the double for double-precision
    work, its exact decimal text for ``numerics.precision`` digits and for the sidecar.
    """
    import tomllib

    path = Path(path)
    try:
        with open(path, "rb") as fh:
            spec = tomllib.load(fh, parse_float=GivenFloat)  # each number keeps its decimal text
    except OSError as exc:
        raise SpecError(f"--spec {str(path)!r}: cannot read the file ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"--spec {str(path)!r}: invalid TOML: {str(exc).splitlines()[0]}") from None
    except UnicodeDecodeError as exc:  # TOML is UTF-8 text
        raise SpecError(f"--spec {str(path)!r}: invalid TOML: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    except RecursionError:
        raise SpecError(f"--spec {str(path)!r}: invalid TOML: nested too deeply") from None
    spec.setdefault("name", path.stem)
    exc_ = spec.get("excitation")
    if isinstance(exc_, dict) and isinstance(exc_.get("file"), str) and not os.path.isabs(exc_["file"]):
        exc_["file"] = str((path.parent / exc_["file"]).resolve())
    return spec


def _real(where, value, lo=None, lo_open=False, what="", hi=None):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f"{where} = {_short(value)} is not a number{f' ({what})' if what else ''}")
    try:
        v = value if isinstance(value, GivenFloat) else float(value)  # a GivenFloat keeps its decimal text
    except OverflowError:  # a TOML integer beyond double precision
        v = math.inf
    if not math.isfinite(v) or (lo is not None and (v <= lo if lo_open else v < lo)) or (hi is not None and v > hi):
        rng = " and ".join(([f"{'>' if lo_open else '>='} {lo:g}"] if lo is not None else [])
                           + ([f"<= {hi:g}"] if hi is not None else [])) or "finite"
        raise SpecError(f"{where} = {_short(value)} is out of range: {where} must be {rng}{f' ({what})' if what else ''}")
    return v


def _int(where, value, lo, hi=None):
    rng = f">= {lo}" + (f" and <= {hi}" if hi is not None else "")
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"{where} = {_short(value)} is not an integer: {where} must be an integer {rng}")
    if value < lo or (hi is not None and value > hi):
        raise SpecError(f"{where} = {_short(value)} is out of range: {where} must be an integer {rng}")
    return value


def _key(where, k):
    """``where.k`` for a key that prints as itself on one line, ``where[repr(k)]`` otherwise."""
    plain = isinstance(k, str) and k and k.isprintable() and not any(c.isspace() for c in k)
    return f"{where}.{k}" if plain else f"{where}[{k!r}]"


def _table(where, value, keys):
    if not isinstance(value, dict):
        raise SpecError(f"{where} = {value!r} is not a table")
    for k in value:
        if k not in keys:
            raise SpecError(f"{_key(where, k)} is an unknown key: {where} takes {', '.join(keys)}")
    return value


def _exclusive(where, table, *groups):
    """At most one of the key groups of ``table`` is given (e.g. values vs from/to/points)."""
    given = [g for g in groups if any(k in table for k in g)]
    if len(given) > 1:
        names = lambda g: "/".join(f"{where}.{k}" for k in g)
        raise SpecError(f"{names(given[0])} and {names(given[1])} exclude each other: give one of them")


def dimensional_case(dim):
    """The [dimensional] table as a :class:`fsilib.parameters.Dimensional` (numbers in SI, or strings
    with a unit such as "20 cm"); SpecError naming the field."""
    try:
        return _parameters.Dimensional.from_mapping(dim, "dimensional", fields=tuple(DIMENSIONAL))
    except _parameters.ParameterError as exc:
        raise SpecError(str(exc)) from None


def dimensionless_parameters(dim, fluid, digits=None):
    """Eqs. (3), (16), (17) from SI values: W, M, alpha, gamma and beta / Omega as the fluid needs.

    W = sqrt(E I / (rho_s S L^4 omega_i^2)) with S = π R1² (and I = π R1⁴/4 unless given),
    M = rho_f/rho_s, alpha = R2/R1, gamma = R1/L, beta = R1² omega_i/nu, Omega = R1 omega_i/c_f
    (:mod:`fsilib.parameters`). ``dim`` is the [dimensional] table or a Dimensional. Returns
    (dimensionless dict, derived dict with S and I used); with ``digits``, the dimensionless values
    are mpf computed from the exact inputs.
    """
    case = dim if isinstance(dim, _parameters.Dimensional) else dimensional_case(dim)
    try:
        values = case.dimensionless(fluid)
        if digits is not None:
            values = case.dimensionless(fluid, digits)
    except _parameters.ParameterError as exc:
        raise SpecError(str(exc)) from None
    return values, case.derived()


@dataclass
class Resolved:
    """A checked spec: everything needed to compute, in plain Python values."""

    spec: dict
    name: str
    fluid: str
    params: dict
    derived: dict
    t: np.ndarray | None
    outputs: dict
    N: int
    Q: int | None
    digits: int | None
    method: str
    excitation: dict
    record: object = None
    record_sha256: str | None = None
    sweep_values: np.ndarray | None = None
    z: np.ndarray | None = None
    notes: list = field(default_factory=list)
    dimensional: object = None   # the fsilib.parameters.Dimensional of a [dimensional] spec
    exact: dict | None = None    # with digits: the parameters as exact mpf values (the computation's inputs)
    amplitude: dict | None = None  # the sine shock's U_i or peak_acceleration (SI), for SI columns
    sweep_given: list | None = None  # outputs.maxima.values as given (GivenFloat keeps the decimal text)
    closure: str | None = None  # the viscous model's closure ("paper" or "two-wall"); None for the others


def _check_name(name):
    """The file prefix: a one-line, printable, non-hidden name without path separators, short enough."""
    usable = isinstance(name, str) and name and name.isprintable() and not name.startswith(".") \
        and not any(c in name for c in "/\\")
    if usable:
        try:
            usable = len(name.encode("utf-8")) <= MAX_NAME_BYTES
        except UnicodeEncodeError:  # a lone surrogate (possible from JSON, not from TOML)
            usable = False
    if not usable:
        shown = repr(name) if len(repr(name)) <= 80 else repr(name)[:77] + "..."
        raise SpecError(f"name = {shown} is not a usable file prefix: a printable string without '/' or '\\', "
                        f"not starting with '.', at most {MAX_NAME_BYTES} bytes")
    return name


def _wanted(outputs, k):
    """An output is asked for: a boolean output when true, a table/list output when present (and then
    not empty: ``field = {}`` or ``kernels = []`` are refused rather than silently ignored)."""
    if k in ("tip_displacement", "tip_acceleration", "response_functions"):
        return outputs.get(k) is True
    if k in outputs and not outputs[k] and outputs[k] is not None:
        raise SpecError(f"outputs.{k} = {outputs[k]!r} is empty: remove it or say what to compute "
                        + {"field": "(z = [...] or z_points = n)", "maxima": "(param, and values or from/to/points)",
                           "kernels": f"(a list of {', '.join(KERNELS)})"}[k])
    return k in outputs


def resolve(spec):
    """Check a spec dict (TOML schema, see the module docstring) and convert it: a :class:`Resolved`."""
    try:
        spec = copy.deepcopy(spec)
    except RecursionError:
        raise SpecError("spec: nested too deeply (arrays or tables within each other)") from None
    _table("spec", spec, TOP_KEYS)
    name = _check_name(spec.get("name", "reference"))
    if "description" in spec and not isinstance(spec["description"], str):
        raise SpecError(f"description = {spec['description']!r} is not a string")
    fluid = spec.get("fluid")
    if fluid is None:
        raise SpecError(f"fluid is missing: fluid must be one of {', '.join(FLUIDS)}")
    if not isinstance(fluid, str) or fluid not in FLUIDS:
        raise SpecError(f"fluid = {fluid!r} is unknown: fluid must be one of {', '.join(FLUIDS)}")
    closure = spec.get("closure")
    if closure is not None:
        from .fluids.viscous import CLOSURES

        if "closure" not in fluids.OPTIONS[fluid]:
            raise SpecError(f"closure = {closure!r} is an option of fluid 'viscous' only (its history term), not of {fluid!r}")
        if not isinstance(closure, str) or closure not in CLOSURES:
            raise SpecError(f"closure = {_short(closure)} is unknown: it must be one of {', '.join(map(repr, CLOSURES))}")
    outputs = _table("outputs", spec.get("outputs", {}), OUTPUT_KEYS)
    for k in ("tip_displacement", "tip_acceleration", "response_functions"):
        if k in outputs and not isinstance(outputs[k], bool):
            raise SpecError(f"outputs.{k} = {outputs[k]!r} is not true/false")
    wanted = {k for k in OUTPUT_KEYS if _wanted(outputs, k)}
    if not wanted:
        raise SpecError(f"outputs is empty: ask for at least one of {', '.join(OUTPUT_KEYS)}")
    histories = wanted & {"tip_displacement", "tip_acceleration", "response_functions", "field"}
    # parameters
    if "parameters" in spec and "dimensional" in spec:
        raise SpecError("parameters and dimensional are both given: give one of them (dimensionless or SI)")
    derived = {}
    case = None
    maxima = outputs.get("maxima")
    others = wanted - {"maxima"}
    swept_si = "maxima" in wanted and isinstance(maxima, dict) and maxima.get("param") == "omega_i"
    if "dimensional" in spec:
        case = dimensional_case(_table("dimensional", spec["dimensional"], tuple(DIMENSIONAL)))
        if swept_si:  # the dimensionless numbers are made per swept omega_i
            if "omega_i" in case.si:
                raise SpecError("dimensional.omega_i is the swept parameter of outputs.maxima: remove it from [dimensional]")
            if others:
                raise SpecError(f"dimensional.omega_i is missing: outputs.{', outputs.'.join(sorted(others))} need it "
                                "(only outputs.maxima sweeps omega_i)")
            params, derived = dimensionless_parameters(case.with_value("omega_i", 1.0), fluid)
            params = {"M": params["M"], **{k: v for k, v in params.items() if k in ("alpha", "gamma")}}
        else:
            params, derived = dimensionless_parameters(case, fluid)
    else:
        raw = _table("parameters", spec.get("parameters", {}), tuple(PARAMETER_RANGES))
        params = {}
        for k, v in raw.items():
            lo, lo_open, what = PARAMETER_RANGES[k]
            params[k] = _real(f"parameters.{k}", v, lo=lo, lo_open=lo_open, what=what,
                              hi=MAX_ALPHA if k == "alpha" else None)
        allowed = set(FLUID_PARAMETERS[fluid]) | {"W", "M"}
        for k in params:
            if k not in allowed:
                raise SpecError(f"parameters.{k} is not a parameter of fluid {fluid!r}: it takes {', '.join(sorted(allowed))}")
    # every output but the maxima needs all its parameters; the maxima sweep one of them
    swept = _maxima_param(maxima, fluid, case is not None) if "maxima" in wanted else None
    need = list(FLUID_PARAMETERS[fluid]) + (["W", "M"] if histories or "maxima" in wanted else [])
    if swept == "omega_i":  # W and beta / Omega come with each swept omega_i
        need = [k for k in need if k not in ("W", "beta", "Omega")]
    for k in need:
        if k not in params and (k != swept or others):
            because = f" (outputs.{', outputs.'.join(sorted(others))} need it: only outputs.maxima sweeps {k})" \
                if k == swept else ""
            raise SpecError(f"parameters.{k} is missing: fluid {fluid!r} with these outputs needs {', '.join(need)} "
                            f"({PARAMETER_RANGES[k][2]}){because}")
    # numerics
    num = _table("numerics", spec.get("numerics", {}), ("N", "Q", "precision", "method"))
    N = _int("numerics.N", num.get("N", 6), 1, MAX_MODES)
    prec = num.get("precision", "double")
    if prec == "double":
        digits = None
    elif isinstance(prec, int) and not isinstance(prec, bool) and 15 <= prec <= MAX_DIGITS:
        digits = prec
    else:
        raise SpecError(f"numerics.precision = {prec!r} is invalid: it must be \"double\" or a number of digits "
                        f">= 15 and <= {MAX_DIGITS}")
    method = num.get("method", "auto")
    if not isinstance(method, str) or method not in METHODS:
        raise SpecError(f"numerics.method = {method!r} is unknown: it must be one of {', '.join(METHODS)}")
    instantaneous = fluids.REGISTRY[fluid].instantaneous
    if method == "auto":
        method = "modal" if instantaneous else "dehoog"
    if method == "modal" and not instantaneous:
        raise SpecError(f"numerics.method = 'modal' is exact only for vacuo and potential flow, not {fluid!r}: "
                        "use 'dehoog', 'fourier' or 'talbot'")
    # the q-series is summed at mpmath precision when digits are asked for or by the modal decomposition
    mp_series = digits is not None or method == "modal"
    Q_limit = MAX_DIRECT_FLUID_MODES["mpmath" if mp_series else "double"]
    Q = _int("numerics.Q", num["Q"], 1, Q_limit) if "Q" in num else None
    res = Resolved(spec=spec, name=name, fluid=fluid, params=params, derived=derived, t=None, outputs=outputs,
                   N=N, Q=Q, digits=digits, method=method, excitation={}, dimensional=case,
                   closure=(closure or fluids.REGISTRY[fluid].option_defaults()["closure"])
                   if "closure" in fluids.OPTIONS[fluid] else None)
    if digits is not None:  # the exact values the D-digit computation uses
        res.exact = dimensionless_parameters(case, fluid, digits)[0] if case is not None and not swept_si else \
            {k: exact_mpf(v) for k, v in params.items()}
    # time grid
    if wanted & {"tip_displacement", "tip_acceleration", "response_functions", "kernels", "field"}:
        res.t = _time_grid(spec.get("time"))
    elif "time" in spec:
        _time_grid(spec["time"])
    # excitation
    if "excitation" in spec or wanted & {"tip_displacement", "tip_acceleration", "field"}:
        ex = _table("excitation", spec.get("excitation", {"kind": "sine-shock"}),
                    ("kind", "file", "units", "U_i", "peak_acceleration"))
        kind = ex.get("kind", "sine-shock")
        if not isinstance(kind, str) or kind not in ("sine-shock", "record"):
            raise SpecError(f"excitation.kind = {kind!r} is unknown: it must be 'sine-shock' or 'record'")
        res.excitation = {"kind": kind}
        if kind == "record":
            _record(res, ex, spec)
        elif any(k in ex for k in ("file", "units")):
            raise SpecError("excitation.file/units belong to kind = 'record', not 'sine-shock'")
        else:
            _shock_amplitude(res, ex)
    if "field" in wanted:
        fz = _table("outputs.field", outputs["field"], ("z", "z_points"))
        _exclusive("outputs.field", fz, ("z",), ("z_points",))
        if "z" in fz:
            z = fz["z"]
            if not isinstance(z, list) or not z or len(z) > MAX_Z_POINTS:
                raise SpecError(f"outputs.field.z = {_short(z)} is not a list of 1 to {MAX_Z_POINTS} heights in [0, 1]")
            res.z = np.array([_real("outputs.field.z", v, lo=0.0, hi=1.0, what="height along the beam") for v in z])
        else:
            res.z = np.linspace(0.0, 1.0, _int("outputs.field.z_points", fz.get("z_points", 11), 2, MAX_Z_POINTS))
        if res.t.size * res.z.size > MAX_FIELD_VALUES:
            raise SpecError(f"outputs.field: {res.t.size} times x {res.z.size} heights = {res.t.size * res.z.size} values "
                            f"(at most {MAX_FIELD_VALUES:.0e}): coarsen the time grid or outputs.field")
    if "kernels" in wanted:
        ks = outputs["kernels"]
        if not isinstance(ks, list) or not ks or any(not isinstance(k, str) or k not in KERNELS for k in ks):
            raise SpecError(f"outputs.kernels = {_short(ks)} is invalid: it must be a non-empty list of {', '.join(KERNELS)}")
        if not fluids.REGISTRY[fluid].kernel_names:
            raise SpecError(f"outputs.kernels: fluid {fluid!r} has no fluid kernels")
        if "c_i" in ks and "c_i" not in fluids.REGISTRY[fluid].kernel_names:
            raise SpecError(f"outputs.kernels: 'c_i' is the acoustic kernel of Eq. (61), not one of fluid {fluid!r}")
    if "maxima" in wanted:
        _sweep(res, maxima)
    if digits is not None and method == "fourier":
        raise SpecError("numerics.method = 'fourier' is double precision only: use 'dehoog' with numerics.precision digits")
    _check_feasible(res, others)
    return res


def _short(value, width=80):
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


def _check_feasible(res, others):
    """What the solvers would refuse (or get wrong) later, named by the spec's fields, before any work.

    The fluid model is built (its constructor checks the parameters) and checked for the q-series
    (validation.check_fluid: Q0 for alpha -> 1, gamma -> 0 at the precision the outputs use); the
    exact modal histories in double precision are limited to omega_N t_max <= MAX_MODAL_PHASE.
    """
    from .validation import check_fluid

    if not others:  # maxima only: each sweep point is checked by solve_shock itself
        return
    source = "parameters" if "dimensional" not in res.spec else "dimensional"
    try:
        fluid = _fluid(res)
        check_fluid(fluid, res.N, res.digits if res.digits is not None else
                    (MODAL_GUARD_DIGITS if res.method == "modal" else None))
    except SpecError:
        raise
    except ValueError as exc:
        raise SpecError(f"{source} (fluid {res.fluid!r}, numerics.N = {res.N}): {str(exc).splitlines()[0]}") from None
    if res.t is not None and others & {"tip_displacement", "tip_acceleration", "response_functions", "field"}:
        from .responses import MAX_INVERSION_PERIODS

        omega_N = res.params["W"] * float(beam.eigenvalue(res.N)) ** 2
        phase = (omega_N if res.method == "modal" else max(omega_N, 1.0)) * float(res.t.max())  # as InvertedSolution
        limit, why = (MAX_MODAL_PHASE, "the rounding of the modal phases exceeds 1e-3 of the values") \
            if res.method == "modal" else (MAX_INVERSION_PERIODS, f"the Laplace inversion ({res.method}) needs too many terms")
        if phase > limit:
            raise SpecError(f"time: the last time {float(res.t.max())!r} with {source} W = {res.params['W']!r} and "
                            f"numerics.N = {res.N} gives omega_N t = {phase:.3g} (omega_N = W lambda_N^2; at most {limit:.0e}: "
                            f"beyond, {why})")


def _time_grid(tspec):
    if tspec is None:
        raise SpecError("time is missing: give time.t_max with time.points or time.step, or time.values")
    _table("time", tspec, ("t_max", "points", "step", "values"))
    if "values" in tspec:
        if any(k in tspec for k in ("t_max", "points", "step")):
            raise SpecError("time.values excludes time.t_max/points/step")
        vals = tspec["values"]
        if not isinstance(vals, list) or not vals or len(vals) > MAX_TIMES:
            raise SpecError(f"time.values = {_short(vals)} is not a list of 1 to {MAX_TIMES} times >= 0")
        t = np.array([_real("time.values", v, lo=0.0, what="times") for v in vals])
        where = "time.values"
    else:
        if "t_max" not in tspec:
            raise SpecError("time.t_max is missing: the end of the time grid (dimensionless, > 0)")
        t_max = _real("time.t_max", tspec["t_max"], lo=0.0, lo_open=True, what="end of the time grid")
        if ("points" in tspec) == ("step" in tspec):
            raise SpecError("time: give exactly one of time.points and time.step")
        if "points" in tspec:
            t = np.linspace(0.0, t_max, _int("time.points", tspec["points"], 2, MAX_TIMES))
            where = "time.points"
        else:
            step = _real("time.step", tspec["step"], lo=0.0, lo_open=True, what="time step")
            ratio = t_max / step * (1 + 1e-12)
            if not ratio <= MAX_TIMES:  # also inf (t_max/step overflows)
                raise SpecError(f"time.step = {step!r} gives {ratio:.3g} times up to t_max = {t_max!r}: at most {MAX_TIMES:.0e}")
            t = np.arange(int(math.floor(ratio)) + 1) * step
            where = "time.step"
    steps = np.diff(t)
    if np.any(steps <= 0):  # unsorted or repeated values, or a grid finer than double precision resolves
        k = int(np.argmax(steps <= 0)) + 1
        raise SpecError(f"{where}: the times must increase strictly, but t[{k}] = {float(t[k])!r} follows "
                        f"t[{k - 1}] = {float(t[k - 1])!r}")
    return t


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _record(res, ex, spec):
    from .records import read_record

    if "file" not in ex or not isinstance(ex["file"], str):
        raise SpecError("excitation.file is missing: kind = 'record' needs a CSV file of t, acceleration")
    units = ex.get("units", "dimensionless")
    if not isinstance(units, str) or units not in ("dimensionless", "SI"):
        raise SpecError(f"excitation.units = {units!r} is unknown: it must be 'dimensionless' or 'SI'")
    omega_i = res.dimensional.si.get("omega_i") if res.dimensional is not None else None
    if units == "SI" and "dimensional" not in spec:
        raise SpecError("excitation.units = 'SI' needs the [dimensional] table (omega_i) to convert the record")
    U_i = ex.get("U_i")
    if units == "SI":
        U_i = _real("excitation.U_i", U_i if U_i is not None else float("nan"), lo=0.0, lo_open=True,
                    what="characteristic velocity of the imposed motion, m/s")
    elif "U_i" in ex:
        raise SpecError("excitation.U_i is only used with excitation.units = 'SI'")
    try:
        res.record = read_record(ex["file"], units=units, omega_i=omega_i, U_i=U_i, name=f"excitation.file {ex['file']!r}")
    except ValueError as exc:
        raise SpecError(str(exc).splitlines()[0]) from None
    res.record_sha256 = _sha256(ex["file"])
    res.excitation = {"kind": "record", "file": ex["file"], "units": units, "sha256": res.record_sha256, "U_i": U_i,
                      "samples": int(res.record.t.size), "t_first": float(res.record.t[0]), "t_last": float(res.record.t[-1])}
    if res.digits is not None:
        raise SpecError(f"numerics.precision = {res.digits!r}: records are evaluated in double precision only")
    if res.method == "talbot":
        raise SpecError("numerics.method = 'talbot' cannot invert the record's delayed pieces: use 'dehoog'")


def _shock_amplitude(res, ex):
    """The sine shock's amplitude in SI (excitation.peak_acceleration or excitation.U_i): for SI columns."""
    given = [k for k in ("peak_acceleration", "U_i") if k in ex]
    if not given:
        return
    if res.dimensional is None:
        raise SpecError(f"excitation.{given[0]} is an SI amplitude: it needs the [dimensional] table "
                        "(dimensionless results are in units of U_i, Table 1a)")
    if len(given) > 1:
        raise SpecError("excitation.peak_acceleration and excitation.U_i exclude each other: give one of them "
                        "(the sine shock's peak acceleration is U_i omega_i / 2, Eq. 63)")
    try:
        si = _parameters.parse_quantity(given[0], ex[given[0]], "excitation")[0]
    except _parameters.ParameterError as exc:
        raise SpecError(str(exc)) from None
    res.amplitude = {given[0]: si}
    res.excitation.update({given[0]: si})


def _maxima_param(mx, fluid, dimensional=False):
    """The swept parameter of outputs.maxima (checked before the parameters it replaces)."""
    _table("outputs.maxima", mx, ("param", "values", "from", "to", "points", "log"))
    p = mx.get("param")
    allowed = ("W", "beta", "Omega") + (("omega_i",) if dimensional else ())
    if not isinstance(p, str) or p not in allowed:
        names = ", ".join(repr(a) for a in allowed)
        raise SpecError(f"outputs.maxima.param = {_short(p)} is invalid: it must be one of {names}"
                        + ("" if dimensional else " ('omega_i' with a [dimensional] table)"))
    if p in ("beta", "Omega") and p not in fluids.REGISTRY[fluid].swept_parameters:
        raise SpecError(f"outputs.maxima.param = {p!r} is not a parameter of fluid {fluid!r}")
    return p


def _sweep(res, mx):
    p = _maxima_param(mx, res.fluid, res.dimensional is not None)
    if p in res.params:
        raise SpecError(f"parameters.{p} is the swept parameter of outputs.maxima: remove it from the parameters")
    _exclusive("outputs.maxima", mx, ("values",), ("from", "to", "points", "log"))
    what = f"swept {p} ({PARAMETER_RANGES[p][2] if p in PARAMETER_RANGES else 'angular frequency of the shock, rad/s'})"
    if "values" in mx:
        vals = mx["values"]
        if not isinstance(vals, list) or not vals or len(vals) > MAX_SWEEP_POINTS:
            raise SpecError(f"outputs.maxima.values = {_short(vals)} is not a list of 1 to {MAX_SWEEP_POINTS} values")
        given = [_real("outputs.maxima.values", v, lo=0.0, lo_open=True, what=what) for v in vals]
        res.sweep_values = np.array(given, dtype=float)
        res.sweep_given = given  # the values with their decimal text, for digits
    else:
        for k in ("from", "to", "points"):
            if k not in mx:
                raise SpecError(f"outputs.maxima.{k} is missing: give values = [...] or from, to, points")
        a = _real("outputs.maxima.from", mx["from"], lo=0.0, lo_open=True, what=what)
        b = _real("outputs.maxima.to", mx["to"], lo=0.0, lo_open=True, what=what)
        n = _int("outputs.maxima.points", mx["points"], 1, MAX_SWEEP_POINTS)
        log = mx.get("log", False)
        if not isinstance(log, bool):
            raise SpecError(f"outputs.maxima.log = {log!r} is not true/false")
        res.sweep_values = np.geomspace(a, b, n) if log else np.linspace(a, b, n)


# ---------------------------------------------------------------------------------------------
# computing
# ---------------------------------------------------------------------------------------------
@dataclass
class Column:
    name: str
    values: np.ndarray
    description: str
    error: np.ndarray | None = None  # per-point error estimate (absolute)
    singular: np.ndarray | None = None  # where an infinite value is the documented answer (viscous C at t = 0)
    unit: str = "dimensionless"  # "dimensionless" or an SI unit; the name ends with its tag (UNIT_TAGS)

    @property
    def error_name(self):
        """The name of the error-estimate column: ``<quantity>_error_estimate_<unit tag>``."""
        tag = UNIT_TAGS[self.unit]
        return self.name[:-len(tag)] + "error_estimate_" + tag


#: the suffix of a column name for each unit
UNIT_TAGS = {"dimensionless": "dimensionless", "m": "m", "s": "s", "m/s^2": "m_s2", "rad/s": "rad_s", "1": "dimensionless"}


def _values(res):
    """The parameters the computation uses: doubles, or with digits the exact mpf values."""
    return res.exact if res.exact is not None else res.params


def _fluid(res, overrides=None):
    p = dict(_values(res), **(overrides or {}))
    return fluids.from_values(res.fluid, dict(p, closure=res.closure))


def _eps(digits):
    return 2.220446049250313e-16 if digits is None else float(mpmath.mpf(10) ** (-digits))


def _abs_float(a):
    return np.array([float(abs(v)) for v in np.asarray(a).ravel()]).reshape(np.shape(a))


def _diff_float(a, b, digits):
    if digits is None:
        return np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))
    with mpmath.workdps(digits + 5):
        return _abs_float(np.asarray(a) - np.asarray(b))


#: guard precision of the modal decomposition behind double-precision output: scipy's generalised
#: eigh leaves ~1e-14 absolute in H_n (up to 4e4 ulp of max|H_2|, measured against 30 digits for
#: W = 0.3, 1); decomposed at 25 digits and evaluated in double, the error is ~1e-15
MODAL_GUARD_DIGITS = 25


class _Modal:
    """Exact modal solution, with per-point error estimates (paper Eqs. 42, 46; fsilib.modal).

    Double precision: the decomposition (added mass, generalised eigenproblem) is done at
    MODAL_GUARD_DIGITS and the time functions evaluated in double; the estimate is the change when
    the coupled frequencies move by 4 ulp (the rounding of Ω_k t, which grows with t) plus
    8 eps (|f| + max_t |f|) for the sums. High precision: the second solution has the added mass
    moved by its q-series tail bound, plus 100·10^-D (|f| + max_t |f|).
    """

    def __init__(self, res, fluid):
        from .modal import ModalSolution, instantaneous_kernels

        self.digits = res.digits
        D = res.digits or MODAL_GUARD_DIGITS
        kern = instantaneous_kernels(fluid, res.N, Q=res.Q, digits=D)
        W, M = _values(res)["W"], _values(res)["M"]
        sol = ModalSolution(fluid, res.N, W, M, Q=res.Q, digits=D, kernels=kern)
        self.other = None
        if res.digits is None:
            self.sol = sol.double()
            other = object.__new__(ModalSolution)
            for name in ("fluid", "N", "W", "M", "Q", "kernels", "digits"):
                object.__setattr__(other, name, getattr(self.sol, name))
            d = self.sol._data
            object.__setattr__(other, "_data", dict(d, Omega=d["Omega"] * (1 + 8 * _eps(None))))
            self.other = other
        else:
            self.sol = sol
            if kern.tail_estimate:
                with mpmath.workdps(D):  # object-array arithmetic rounds to the current precision
                    moved = kern.C + mpmath.mpf(kern.tail_estimate)
                self.other = ModalSolution(fluid, res.N, W, M, Q=res.Q, digits=D,
                                           kernels=type(kern)(C_i=kern.C_i, C=moved, Q=kern.Q))
        self.info = {"Q": int(kern.Q), "added_mass_error_bound": float(kern.tail_estimate),
                     "decomposition_digits": D,
                     "coupled_frequencies": [float(w) for w in self.sol.coupled_frequencies]}

    def evaluate(self, f):
        """(values, per-point error estimate) of f(solution), see the class docstring."""
        v = f(self.sol)
        mag = _abs_float(v)
        floor = 8 * _eps(None) if self.digits is None else 100 * _eps(self.digits)
        err = floor * (mag + np.max(mag, axis=0, initial=0.0))
        if self.other is not None:
            err = err + _diff_float(f(self.other), v, self.digits)
        return v, err


def _compute(res):
    """All outputs: (list of (file kind, suffix, payload)), info dict for the sidecar."""
    info = {"Q": None, "method": res.method, "settings": {}}
    files = []
    t = res.t
    cols = [Column("t_dimensionless", t, "time t = omega_i t~ (Table 1a)")] if t is not None else []
    o = res.outputs
    fluid = _fluid(res) if any(o.get(k) for k in OUTPUT_KEYS if k != "maxima") else None
    beam_hist = any(o.get(k) for k in ("tip_displacement", "tip_acceleration", "response_functions", "field"))
    modal = inv = rec = None
    if beam_hist:
        if res.excitation.get("kind") == "record":
            from .records import record_response

            rec = record_response(fluid, res.N, _values(res)["W"], _values(res)["M"], res.record, t, Q=res.Q,
                                  method=res.method)
            info["settings"]["record"] = rec.settings
            info["Q"] = rec.settings.get("Q")
        if res.method == "modal" and (rec is None or o.get("response_functions")):
            modal = _Modal(res, fluid)
            info["Q"] = modal.info["Q"]
            info["settings"]["modal"] = modal.info
        elif rec is None or o.get("response_functions"):
            from .responses import InvertedSolution

            inv = InvertedSolution(fluid, res.N, _values(res)["W"], _values(res)["M"], max(float(t.max()), 1e-3),
                                   Q=res.Q, digits=res.digits, method=res.method)
    from .excitations import SineShock

    exc = SineShock(res.digits)
    kind = res.excitation.get("kind")
    label = "the record's piecewise-linear interpolant" if kind == "record" else "the sine shock of Eq. (63)"
    if o.get("tip_displacement"):
        if rec is not None:
            v, e = rec.tip_displacement()
        elif modal is not None:
            v, e = modal.evaluate(lambda s: s.tip(s.modal_response(exc, t, 0)))
        else:
            r = inv.tip_displacement(t)
            v, e = r.values, r.error_estimate
        cols.append(Column("tip_displacement_dimensionless", v, f"relative tip displacement x(1, t) (Eq. 41), response to {label}; unit U_i/omega_i", e))
    if o.get("tip_acceleration"):
        if rec is not None:
            v, e = rec.tip_acceleration()
        elif modal is not None:
            def acc(s):
                with mpmath.workdps(res.digits or 15):
                    return s.tip(s.modal_response(exc, t, 2)) + exc.acceleration(s._times(t))
            v, e = modal.evaluate(acc)
        else:
            r = inv.tip_acceleration(t)
            v, e = r.values, r.error_estimate
        cols.append(Column("tip_absolute_acceleration_dimensionless", v,
                           f"absolute tip acceleration x_a''(1, t) = x''(1, t) + x_i''(t) (section 5.1), response to {label}; unit U_i omega_i", e))
    if o.get("response_functions"):
        if modal is not None:
            v, e = modal.evaluate(lambda s: s.response_function(t))
        else:
            r = inv.response_functions(t)
            v, e = r.values, r.error_estimate
            info["Q"] = inv.fluid_modes
        for n in range(res.N):
            cols.append(Column(f"H{n + 1}_dimensionless", v[:, n], f"response function H_{n + 1}(t) of Eq. (42) (response of x_{n + 1} to x_i'' = delta(t))", e[:, n]))
    if o.get("kernels"):
        _kernel_columns(res, fluid, t, cols, info)
    if res.dimensional is not None and t is not None:
        cols += _si_history_columns(res, cols)
    if inv is not None:
        info["Q"] = inv.fluid_modes if info["Q"] is None else info["Q"]
        info["settings"]["inversion"] = {"method": res.method, "max_frequency": float(inv.omega_max),
                                         "samples_drawn": int(inv.samples_drawn), "t_max": float(inv.t_max)}
    if len(cols) > 1:
        files.append(("csv", "_histories.csv", cols))
    if o.get("field"):
        files.append(("netcdf", "_field.nc", _field(res, t, exc, modal, inv, rec)))
    if o.get("maxima"):
        mcols, minfo = _maxima(res)
        files.append(("csv", "_maxima.csv", mcols))
        info["settings"]["maxima"] = minfo
        info["Q"] = info["Q"] if info["Q"] is not None else minfo.get("Q")
    return files, info


def _kernel_columns(res, fluid, t, cols, info):
    from .kernels import fluid_kernel

    method = "dehoog" if res.method in ("modal", "auto") else res.method
    deltas = {}
    tpos = t > 0
    for name in res.outputs["kernels"]:
        pairs = [(None, None)] if name == "c_i" else [(None, n) for n in range(1, res.N + 1)] if name == "C_i" else \
            [(m, n) for n in range(1, res.N + 1) for m in range(1, n + 1)]
        for m, n in pairs:
            tt = t[tpos] if name in fluids.REGISTRY[res.fluid].kernels_singular_at_zero else t
            k = fluid_kernel(fluid, name, tt, m=m, n=n, N=res.N, Q=res.Q, digits=res.digits, method=method)
            vals, err = np.asarray(k.regular), np.asarray(k.error_estimate, dtype=float)
            if tt is not t:  # the viscous history term 2/sqrt(pi beta t) is infinite at t = 0
                full = np.full(t.shape, np.inf, dtype=vals.dtype)
                full[tpos] = vals
                ferr = np.zeros(t.shape)
                ferr[tpos] = err
                vals, err = full, ferr
            label = {"c_i": "c_i", "C_i": f"C_i{n}", "C": f"C{m}_{n}"}[name]
            text = {"c_i": "acoustic kernel c_i(t) = c_i(1, t) (Eq. 61)",
                    "C_i": f"fluid kernel C_i^{n}(t): modal force on mode {n} from an impulse of x_i'' (Eqs. 47, 54, 62)",
                    "C": f"fluid kernel C_{m}^{n}(t) (= C_{n}^{m}): modal force on mode {n} from an impulse of x_{m}'' (Eqs. 47, 55-56, 62)"}[name]
            delta = float(k.delta)
            if delta:
                text += f"; regular part only, plus {delta!r} delta(t)"
            deltas[label] = delta
            cols.append(Column(f"{label}_dimensionless", vals, text + "; unit rho_f pi R1^2 (Table 1a)", err,
                               singular=None if tt is t else ~tpos))
    info["settings"]["kernels"] = {"method": method, "delta_coefficients": deltas}


def _field(res, t, exc, modal, inv, rec):
    """x(z, t) and its error on the (t, z) grid."""
    phi = [beam.mode_shape(n, res.z, digits=res.digits) for n in range(1, res.N + 1)]
    if rec is not None:
        x, e = rec.field(res.z)
        return t, res.z, np.asarray(x, dtype=float), e, "float64"
    if modal is not None:
        def f(s):
            with mpmath.workdps(res.digits or 15):
                return s.modal_response(exc, t, 0).dot(np.array(phi, dtype=object if res.digits else float))
        x, e = modal.evaluate(f)
    else:
        from .laplace import invert_delayed

        pieces = [(p.delay, (lambda s, p=p: inv._H(s) * p.transform(s)[:, None])) for p in exc.pieces]
        r = invert_delayed(pieces, t, method=res.method, digits=res.digits, **inv._settings())
        coeff = r.values
        coeff[np.asarray(t) == 0] = 0.0 if res.digits is None else mpmath.mpf(0)  # from rest
        err = np.array(r.error_estimate, dtype=float)
        err[np.asarray(t) == 0] = 0.0
        P = np.array(phi, dtype=object if res.digits else float)
        with mpmath.workdps(res.digits or 15):
            x = coeff.dot(P)
        e = err @ np.abs(np.array(phi, dtype=float))
    return t, res.z, np.array([[float(v) for v in row] for row in x]) if res.digits else np.asarray(x, float), \
        np.asarray(e, float), "float64"


def _maxima(res):
    from .responses import solve_shock

    p = res.outputs["maxima"]["param"]
    vals = res.sweep_values
    rows = {k: [] for k in ("xd", "td", "xa", "ta", "ed", "ea", "omega", "W", "beta", "Omega")}
    Q = None
    for i, v in enumerate(vals):
        params = _point_parameters(res, p, res.sweep_given[i] if res.sweep_given is not None else v)
        fluid = _fluid(res, {k: params[k] for k in ("beta", "Omega", "alpha", "gamma") if k in params})
        r = solve_shock(fluid, params["W"], params["M"], N=res.N, digits=res.digits, Q=res.Q,
                        method=None if res.method in ("auto",) else res.method)
        rows["xd"].append(r.max_tip_displacement)
        rows["td"].append(r.time_of_max_displacement)
        rows["xa"].append(r.max_tip_acceleration_ratio)
        rows["ta"].append(r.time_of_max_acceleration)
        rows["ed"].append(float(r.error_estimate["max_tip_displacement"]))
        rows["ea"].append(float(r.error_estimate["max_tip_acceleration_ratio"]))
        for k in ("W", "beta", "Omega"):
            rows[k].append(float(params[k]) if k in params else None)
        rows["omega"].append(float(v) if p == "omega_i" else
                             (res.dimensional.si["omega_i"] if res.dimensional is not None else None))
        Q = r.fluid_modes
    arr = lambda k: np.array(rows[k], dtype=object if res.digits else float)
    if p == "omega_i":
        cols = [Column("omega_i_rad_s", vals, "swept angular frequency of the shock omega_i", unit="rad/s"),
                Column("W_dimensionless", np.array(rows["W"]), "W at each omega_i (Eq. 3)")]
        cols += [Column(f"{k}_dimensionless", np.array(rows[k]), f"{k} at each omega_i ({PARAMETER_RANGES[k][2]})")
                 for k in ("beta", "Omega") if rows[k][0] is not None]
    else:
        cols = [Column(f"{p}_dimensionless", vals, f"swept parameter {p} ({PARAMETER_RANGES[p][2]})")]
    cols += [Column("max_tip_displacement_dimensionless", arr("xd"), "max over the window of |x(1, t)|, sine shock (Eq. 63); unit U_i/omega_i",
                    np.array(rows["ed"])),
             Column("time_of_max_tip_displacement_dimensionless", arr("td"), "time of that maximum"),
             Column("max_tip_acceleration_ratio_dimensionless", arr("xa"), "max over the window of |x_a''(1, t)| / (1/2) (section 5.2)",
                    np.array(rows["ea"])),
             Column("time_of_max_tip_acceleration_dimensionless", arr("ta"), "time of that maximum")]
    if res.dimensional is not None:
        cols += _si_maxima_columns(res, rows)
    return cols, {"param": p, "window": "0 <= t <= 2 pi + 3 (2 pi / omega_1), omega_1 = W lambda_1^2 (fsilib.responses.default_window)",
                  "Q": Q}


def _si_history_columns(res, cols):
    """SI columns of a dimensional spec's histories (Table 1(a)): t / omega_i in s and, with the
    shock's amplitude (excitation.peak_acceleration or U_i; a record's U_i), the tip displacement
    x U_i/omega_i in m and the absolute tip acceleration x U_i omega_i in m/s^2."""
    omega = res.dimensional.si["omega_i"]
    out = [Column("t_s", np.asarray(res.t, float) / omega, "time t / omega_i", unit="s")]
    amp = dict(res.amplitude or {})
    if res.excitation.get("kind") == "record" and res.excitation.get("U_i") is not None:
        amp = {"U_i": res.excitation["U_i"]}
    if not amp:
        return out
    U = amp["U_i"] if "U_i" in amp else 2 * amp["peak_acceleration"] / omega   # Eq. (63): peak = U_i omega_i / 2
    by_name = {c.name: c for c in cols}
    for name, si_name, factor, unit in (("tip_displacement_dimensionless", "tip_displacement_m", U / omega, "m"),
                                        ("tip_absolute_acceleration_dimensionless", "tip_absolute_acceleration_m_s2",
                                         U * omega, "m/s^2")):
        c = by_name.get(name)
        if c is not None:
            out.append(Column(si_name, np.array([float(v) for v in c.values]) * factor,
                              f"{c.description.split(';')[0]}, in {unit} (x {factor:.6g}, Table 1a)",
                              None if c.error is None else np.asarray(c.error, float) * factor, unit=unit))
    return out


def _point_parameters(res, p, v):
    """The dimensionless parameters of one point of a maxima sweep (exact mpf values with digits)."""
    if p != "omega_i":  # with digits the decimal as given, exact at the working precision
        return dict(_values(res), **{p: exact_mpf(v) if res.digits is not None else float(v)})
    numbers = dimensionless_parameters(res.dimensional.with_value("omega_i", _parameters.exact_text(float(v))
                                                                  if not isinstance(v, GivenFloat) else v.text),
                                       res.fluid, res.digits)[0]
    return dict(_values(res), **numbers)


def _si_maxima_columns(res, rows):
    """SI columns of a dimensional maxima sweep (Table 1(a)): times in s; with the shock's amplitude
    the peak tip displacement in m and the peak absolute tip acceleration in m/s²."""
    omega = np.array(rows["omega"], float)
    f = lambda k: np.array([float(x) for x in rows[k]])
    cols = [Column("time_of_max_tip_displacement_s", f("td") / omega, "time of max |x(1, t)|: t / omega_i", unit="s"),
            Column("time_of_max_tip_acceleration_s", f("ta") / omega, "time of max |x_a''(1, t)|: t / omega_i", unit="s")]
    amp = res.amplitude or {}
    if amp:
        U = amp["U_i"] if "U_i" in amp else 2 * amp["peak_acceleration"] / omega   # Eq. (63): peak = U_i omega_i / 2
        peak = U * omega / 2
        cols += [Column("max_tip_displacement_m", f("xd") * U / omega, "max |x(1, t)| in m: x U_i/omega_i (Table 1a)",
                        np.array(rows["ed"]) * U / omega, unit="m"),
                 Column("max_tip_acceleration_m_s2", f("xa") * peak,
                        "max |x_a''(1, t)| in m/s^2: ratio x peak acceleration U_i omega_i/2 (Eq. 63)",
                        np.array(rows["ea"]) * peak, unit="m/s^2")]
    return cols


# ---------------------------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------------------------
def _fmt(v, digits):
    if digits is None or not isinstance(v, (mpmath.mpf, mpmath.mpc)):
        return repr(float(v))
    return mpmath.nstr(v, digits)


def _write_csv(path, cols, digits):
    names = []
    series = []
    for c in cols:
        names.append(c.name)
        series.append((c.values, digits))
        if c.error is not None:
            names.append(c.error_name)
            series.append((c.error, None))
    n = len(cols[0].values)
    with open(path, "w", newline="\n") as fh:
        fh.write(",".join(names) + "\n")
        for i in range(n):
            fh.write(",".join(_fmt(vals[i], d) for vals, d in series) + "\n")
    return names


def _write_netcdf(path, payload, res):
    import xarray as xr

    t, z, x, e, _ = payload
    attrs = {"title": f"fsilib reference data {res.name}: displacement field x(z, t)",
             "source": f"fsilib {__version__}, python -m fsilib reference", "Conventions": "CF-1.8",
             "fluid": res.fluid, "N": res.N, "method": res.method,
             "precision": "double" if res.digits is None else f"{res.digits} digits (stored as float64)"}
    ds = xr.Dataset(
        {"x": (("t", "z"), x, {"long_name": "relative beam displacement x(z, t) (Eq. 41)", "units": "1",
                               "comment": "dimensionless, unit U_i/omega_i (Table 1a)"}),
         "x_error_estimate": (("t", "z"), e, {"long_name": "error estimate of x (absolute)", "units": "1"})},
        coords={"t": ("t", np.asarray(t, float), {"long_name": "dimensionless time omega_i t~", "units": "1"}),
                "z": ("z", np.asarray(z, float), {"long_name": "dimensionless height along the beam (0 clamped, 1 free)", "units": "1"})},
        attrs=attrs)
    ds.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    return ["x", "x_error_estimate"]


def _git_info():
    root = Path(__file__).resolve().parent.parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if commit.returncode != 0:
            return {"commit": "unknown", "dirty": None}
        status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                                capture_output=True, text=True, timeout=10)
        return {"commit": commit.stdout.strip(), "dirty": bool(status.stdout.strip()) if status.returncode == 0 else None}
    except (OSError, subprocess.SubprocessError):
        return {"commit": "unknown", "dirty": None}


def _versions():
    import scipy

    v = {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__, "mpmath": mpmath.__version__}
    try:
        import xarray

        v["xarray"] = xarray.__version__
    except ImportError:  # pragma: no cover
        pass
    return v


def generate(spec, out, command_line=None, source=None):
    """Compute a spec and write its dataset into the folder ``out``; returns the sidecar dict.

    Parameters
    ----------
    spec : dict in the TOML schema (a :data:`CASES` entry or :func:`load_spec`'s result)
    out : output folder (created)
    command_line : list of str recorded in the sidecar
    source : dict recorded in the sidecar (e.g. {"case": name} or {"spec_file": path})
    """
    res = resolve(spec)
    files, info = _compute(res)
    _check_finite(res, files)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    temps = []
    try:
        meta_files = {}
        col_lines = []
        for kind, suffix, payload in files:
            fname = res.name + suffix
            fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{fname}.", suffix=".tmp")
            os.close(fd)
            temps.append((tmp, out / fname))
            if kind == "csv":
                names = _write_csv(tmp, payload, res.digits)
                described = {}
                for c in payload:
                    entry = {"description": c.description, "unit": c.unit}
                    if c.error is not None:
                        finite = np.asarray(c.error, float)
                        entry["max_error_estimate"] = float(np.max(finite)) if finite.size else 0.0
                        entry["error_column"] = c.error_name
                    else:
                        entry["max_error_estimate"] = None
                    described[c.name] = entry
                    col_lines.append(f"{fname}: {c.name} [{c.unit}] {c.description}")
                    if c.error is not None:
                        col_lines.append(f"{fname}: {entry['error_column']} [{c.unit}] per-point error estimate (absolute) of {c.name}")
            else:
                names = _write_netcdf(tmp, payload, res)
                e = payload[3]
                described = {"x": {"description": "relative displacement x(z, t) (Eq. 41), dims (t, z)", "unit": "dimensionless",
                                   "max_error_estimate": float(np.max(e)), "error_variable": "x_error_estimate"},
                             "x_error_estimate": {"description": "per-point error estimate of x", "unit": "dimensionless"}}
                col_lines.append(f"{fname}: x(t, z) [dimensionless] relative displacement (Eq. 41); x_error_estimate(t, z); coordinates t, z")
            meta_files[fname] = {"format": "CSV" if kind == "csv" else "NetCDF3 (xarray, scipy backend)",
                                 "columns": described}
        fname = res.name + ".columns.txt"
        fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{fname}.", suffix=".tmp")
        os.close(fd)
        temps.append((tmp, out / fname))
        Path(tmp).write_text("\n".join(col_lines) + "\n")
        meta_files[fname] = {"format": "text", "columns": {}}
        for tmp, final in temps:
            meta_files[final.name]["sha256"] = _sha256(tmp)
            meta_files[final.name]["bytes"] = os.path.getsize(tmp)
        sidecar = _sidecar(res, info, meta_files, command_line, source)
        fname = res.name + ".json"
        fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{fname}.", suffix=".tmp")
        os.close(fd)
        temps.append((tmp, out / fname))
        Path(tmp).write_text(exact_json(sidecar) + "\n")
        umask = os.umask(0)
        os.umask(umask)
        for tmp, _ in temps:
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files
        # the sidecar's presence marks a complete dataset: an older sidecar of this name goes first (a
        # failure among the renames then leaves data files without any sidecar, never a sidecar whose
        # files are a mixture of two runs), the new one last
        old_sidecar = out / (res.name + ".json")
        if old_sidecar.is_file() or old_sidecar.is_symlink():
            os.remove(old_sidecar)
        for tmp, final in temps:
            os.replace(tmp, final)
        temps = []
        return sidecar
    finally:
        for tmp, _ in temps:
            if os.path.exists(tmp):
                os.remove(tmp)


def _finite_mask(values):
    a = np.asarray(values)
    if a.dtype == object:
        return np.array([bool(mpmath.isfinite(v)) for v in a.ravel()]).reshape(a.shape)
    return np.isfinite(a.astype(float))


def _check_finite(res, files):
    """Refuse to write a NaN or an infinity that is not the documented answer (no silent wrong numbers).

    Reached when the inputs pass every range check but the evaluation still leaves double precision
    (e.g. a record whose steps or samples make the slopes overflow); the message names the output.
    """
    for kind, suffix, payload in files:
        if kind == "csv":
            checks = []
            for c in payload:
                ok = _finite_mask(c.values)
                if c.singular is not None:
                    ok = ok | (c.singular & np.array([bool(mpmath.isinf(v) and v > 0) for v in np.asarray(c.values).ravel()]))
                checks.append((c.name, ok))
                if c.error is not None:
                    checks.append((c.error_name, _finite_mask(c.error)))
        else:
            t, z, x, e, _ = payload
            checks = [("x", _finite_mask(x).all(axis=1)), ("x_error_estimate", _finite_mask(e).all(axis=1))]
        for name, ok in checks:
            if not np.all(ok):
                k = int(np.argmax(~np.asarray(ok)))
                where = f" at t = {float(res.t[k])!r}" if res.t is not None and len(ok) == res.t.size else f" (row {k + 1})"
                raise SpecError(f"{res.name}{suffix}: column {name} is not finite{where} (NaN or inf): the inputs leave "
                                "double precision in the evaluation; nothing was written")


def _sidecar(res, info, files, command_line, source):
    given = res.spec.get("dimensional", res.spec.get("parameters", {}))
    return {
        "generated_by": "python -m fsilib reference (fsilib.reference)",
        "note": "generated file: do not edit; re-run with python -m fsilib reference --from-sidecar THIS_FILE --out DIR",
        "fsilib_version": __version__,
        "git": _git_info(),
        "versions": _versions(),
        "date_utc": datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat(),
        "command_line": list(command_line) if command_line else None,
        "source": source or {},
        "spec": res.spec,
        "name": res.name,
        "description": res.spec.get("description", ""),
        "fluid": res.fluid,
        "closure": res.closure,
        "parameters": {
            "given": given, "given_as": "dimensional (SI)" if "dimensional" in res.spec else "dimensionless",
            "dimensionless": res.params, "derived": res.derived,
            "conversions": ("W = sqrt(E I/(rho_s S L^4 omega_i^2)), M = rho_f/rho_s (Eq. 3); alpha = R2/R1, gamma = R1/L, "
                            "beta = R1^2 omega_i/nu (Eq. 16); Omega = R1 omega_i/c_f (Eq. 17); S = pi R1^2")
            if "dimensional" in res.spec else None},
        "excitation": res.excitation or None,
        "time_grid": None if res.t is None else {"points": int(res.t.size), "t_min": float(res.t.min()), "t_max": float(res.t.max())},
        "numerics": {"N": res.N, "Q": info["Q"], "Q_requested": res.Q, "method": res.method,
                     "precision": "double" if res.digits is None else res.digits,
                     "working_precision": ("IEEE double (53 bits)" + (f"; modal decomposition at {MODAL_GUARD_DIGITS} digits"
                                                                       if res.method == "modal" else "")) if res.digits is None
                     else f"mpmath {res.digits} digits (inversions raise it internally; see settings)",
                     "settings": info["settings"]},
        "error_estimates": {
            "covers": "numerical steps: Laplace inversion, q-series tail of the added mass, rounding, record superposition",
            "not_covered": "truncation to N beam modes; modelling (paper section 3); for a record, the difference between "
                           "the interpolant and the true signal between samples",
            "per_column": {f"{fn}:{c}": d["max_error_estimate"] for fn, m in files.items()
                           for c, d in m["columns"].items() if d.get("max_error_estimate") is not None}},
        "files": files,
    }


_JSON_NUMBER = __import__("re").compile(r"-?(0|[1-9]\d*)(\.\d+)?([eE][+-]?\d+)?")


def exact_json(obj):
    """JSON text in which every :class:`~fsilib.parameters.GivenFloat` is written as its decimal text.

    A number such as 0.4500000000000000000001 (more digits than a double holds) is thus kept exactly:
    JSON numbers have any number of digits, and :func:`regenerate` reads them back as GivenFloat.
    """
    marks = {}

    def mark(o):
        if isinstance(o, GivenFloat):
            if repr(float(o)) == o.text or not _JSON_NUMBER.fullmatch(o.text):
                return float(o)
            key = f"\x00{len(marks)}\x00"
            marks[key] = o.text
            return key
        if isinstance(o, dict):
            return {k: mark(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [mark(v) for v in o]
        return o

    text = json.dumps(mark(obj), indent=2, sort_keys=False, default=str)
    for key, value in marks.items():
        text = text.replace(json.dumps(key), value)
    return text


def regenerate(sidecar_path, out):
    """Re-run the spec stored in a sidecar into ``out``; returns (new sidecar, {file: matches})."""
    where = f"--from-sidecar {str(sidecar_path)!r}"
    try:
        with open(sidecar_path, encoding="utf-8") as fh:
            old = json.load(fh, parse_float=GivenFloat)  # the spec's numbers with their exact decimal text
    except OSError as exc:
        raise SpecError(f"{where}: cannot read the file ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise SpecError(f"{where}: invalid JSON: {exc.msg} (line {exc.lineno})") from None
    except UnicodeDecodeError as exc:
        raise SpecError(f"{where}: invalid JSON: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    except RecursionError:
        raise SpecError(f"{where}: invalid JSON: nested too deeply") from None
    if not isinstance(old, dict) or not isinstance(old.get("spec"), dict) or not isinstance(old.get("files"), dict) \
            or not all(isinstance(m, dict) for m in old["files"].values()):
        raise SpecError(f"{where}: not an fsilib reference sidecar (it needs a table 'spec' and a table 'files' of tables)")
    ex = old["spec"].get("excitation") or {}
    if isinstance(ex, dict) and ex.get("kind") == "record":
        want = old.get("excitation").get("sha256") if isinstance(old.get("excitation"), dict) else None
        file = ex.get("file")
        if not isinstance(file, str) or not os.path.isfile(file):
            raise SpecError(f"excitation.file {file!r} (from the sidecar) does not exist")
        if want and _sha256(file) != want:
            raise SpecError(f"excitation.file {file!r} has changed since the sidecar was written (sha256 differs)")
    cmd = ["python", "-m", "fsilib", "reference", "--from-sidecar", str(sidecar_path), "--out", str(out)]
    new = generate(old["spec"], out, command_line=cmd, source={"from_sidecar": str(sidecar_path), "original": old.get("source")})
    same = {f: new["files"].get(f, {}).get("sha256") == m.get("sha256") for f, m in old["files"].items()}
    return new, same


def main(args):
    """The ``reference`` subcommand (called by fsilib.__main__): returns the exit status."""
    if args.list:
        for name, spec in CASES.items():
            print(f"{name}: {spec['description']}")
        return 0
    if args.from_sidecar:
        new, same = regenerate(args.from_sidecar, args.out)
        for f, ok in same.items():
            print(f"{'identical' if ok else 'DIFFERS'}: {os.path.join(args.out, f)}")
        return 0 if all(same.values()) else 1
    if args.case:
        if args.case not in CASES:
            raise SpecError(f"--case {args.case!r} is unknown: python -m fsilib reference --list shows the catalogue")
        spec, source = CASES[args.case], {"case": args.case}
        cmd = ["python", "-m", "fsilib", "reference", "--case", args.case, "--out", args.out]
    else:
        spec = load_spec(args.spec)
        source = {"spec_file": str(Path(args.spec).resolve()), "spec_sha256": _sha256(args.spec)}
        cmd = ["python", "-m", "fsilib", "reference", "--spec", args.spec, "--out", args.out]
    side = generate(spec, args.out, command_line=cmd, source=source)
    for f in side["files"]:
        print(os.path.join(args.out, f))
    print(os.path.join(args.out, side["name"] + ".json"))
    return 0
