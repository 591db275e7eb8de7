"""The vocabulary of a reference spec: its keys, limits and parameter ranges, the spec error, reading a
TOML file, the checks of single values, and the SI conversion (through :mod:`fsilib.parameters`)."""
from __future__ import annotations

import math
import os
from pathlib import Path

from .. import parameters as _parameters
from .._checks import check_int
from ..fluids import NAMES as FLUIDS  # noqa: F401 (the fluid names a spec accepts)
from ..fluids import PARAMETERS as FLUID_PARAMETERS  # noqa: F401 (the parameters each fluid needs; W, M for beam outputs)
from ..parameters import GivenFloat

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


def _short(value, width=80):
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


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
    try:
        return check_int(where, value, lo=lo, hi=hi, shown=_short)
    except ValueError as exc:
        raise SpecError(str(exc)) from None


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
