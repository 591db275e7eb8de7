"""What the subcommands share: the physics options and their validation, exact decimal inputs,
units, and the output as JSON or as a table."""
from __future__ import annotations

import argparse
import json
import re

from .. import fluids as _fluids  # the registry of fluid models
from ..fluids import NAMES as FLUIDS
#: the fluid parameters of each model (Eqs. 16-17; the registry fsilib.fluids.PARAMETERS); the others are refused
from ..fluids import PARAMETERS as FLUID_PARAMETERS  # noqa: E402
#: accepted with --fluid vacuo although the beam in vacuo does not depend on them (reported as not_used)
VACUO_IGNORED = _fluids.InVacuo.ignored_parameters
#: what each physics option is and its valid range (help texts and error messages)
PARAMETER_TEXT = {
    "W": "dimensionless frequency (Eq. 3), > 0",
    "M": "density ratio rho_f/rho_s (Eq. 3), >= 0",
    "alpha": "confinement ratio R2/R1 (Eq. 16), > 1",
    "gamma": "aspect ratio R1/L (Eq. 16), > 0",
    "beta": "Stokes number R1^2 omega_i/nu (Eq. 16; viscous model), > 0",
    "Omega": "compressibility number R1 omega_i/c_f (Eq. 17; acoustic model), > 0",
}
#: default relative tolerance of solve's (and design's) automatic N
from ..convergence import DEFAULT_TOL  # noqa: E402
#: exit code of a tolerance that was not reached (ConvergenceError)
EXIT_NOT_CONVERGED = 3
#: digits at which a decimal option is converted with --digits: above validation.MAX_DIGITS (1000),
#: so that the text, not a rounding of it, reaches the library's own precision
EXACT_DPS = 1020
#: why an acoustic solve/response at --digits is refused (response: without --allow-slow). Measured
#: (2 shared cores, --W 0.3 --M 0.125 --alpha 2 --gamma 0.2 --Omega 1 --modes 3 --digits 20): solve
#: did not finish in 5 minutes (killed: 277 s CPU, 1.4 GB resident; a 30-digit solve ran > 20
#: minutes, 3.6 GB); response --n 1 --t 1,5 took 18 s with error estimates 3.1e-8 and 2.1e-5; kernel
#: took 3.6 s (c_i, 2 times) and 7.8 s (C, m = n = 2, 1 time). The 2e-8 and the coverage^-5 are
#: README's acoustic coverage study (W = 0.3, N = 3, 20 digits)
ACOUSTIC_DIGITS_REFUSAL = (
    "--digits {digits} with --fluid acoustic is refused: the acoustic inversion's accuracy is limited by its "
    "frequency coverage, not by the digits (about 2e-8 relative at the default coverage, falling like "
    "coverage^-5 for the tip displacement), {cost}; run it in double precision and read error_estimate, or use "
    "kernel --digits (seconds); for 1 or 2 beam modes the research route fsilib.coupled_fronts (shock maxima with "
    "the coupled fronts subtracted; compare two coverages) reached 20-30 digits in 16-195 s CPU per setting at "
    "Omega = 0.5-2 (docs/acoustic_reference.md){tail}")
ACOUSTIC_DIGITS_COST = {
    "solve": "and a {digits}-digit acoustic solve takes very long (N = 3 at 20 digits did not finish in 5 minutes)",
    "response": "so a {digits}-digit acoustic response does not carry {digits} correct digits, and costs very long "
                "for more than a few times (N = 3, 20 digits, t = 1, 5: error estimates 3e-8 and 2e-5, 18 s)",
}
# units of the outputs (dimensionless; the unit in the paper's normalisation, Table 1a)
T_UNIT = "dimensionless (unit 1/omega_i, Table 1a)"
X_UNIT = "dimensionless (unit U_i/omega_i, Table 1a)"
A_UNIT = "dimensionless (unit U_i*omega_i, Table 1a)"
RATIO_UNIT = "dimensionless (ratio to the imposed peak 1/2 of Eq. 63; accelerations in unit U_i*omega_i, Table 1a)"
FREQ_UNIT = "dimensionless (unit omega_i, Table 1a)"
H_UNIT = "dimensionless (unit 1/omega_i, Table 1a: x_n per unit imposed acceleration and time, Eq. 42)"
KERNEL_UNIT = "dimensionless (fluid response function, Eqs. 47, 54-56, 62, in the normalisation of Table 1a)"
ERROR_UNIT = "absolute, in the unit of the quantity it estimates"
PARAMETER_UNITS = {"W": "dimensionless (Eq. 3)", "M": "dimensionless (Eq. 3)", "alpha": "dimensionless (Eq. 16)",
                   "gamma": "dimensionless (Eq. 16)", "beta": "dimensionless (Eq. 16)",
                   "Omega": "dimensionless (Eq. 17)", "t_max": T_UNIT}
SHOCK_UNITS = {"max_tip_displacement": X_UNIT, "time_of_max_tip_displacement": T_UNIT,
               "max_tip_acceleration_ratio": RATIO_UNIT, "time_of_max_tip_acceleration": T_UNIT}
#: units of a record's design quantities (sweep --excitation)
RECORD_UNITS = {"max_tip_displacement": X_UNIT,
                "max_tip_acceleration_ratio": "dimensionless (ratio to the record's peak max|x_i''|, over "
                                              "0 <= t <= t_K + 3 (2 pi/omega_1))"}


class UsageError(Exception):
    """A bad command-line argument (exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        raise UsageError(f"{self.prog}: {message}")


# a decimal number as typed (nan and inf pass here so that validation names them with the range)
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf|infinity)", re.IGNORECASE)


def _decimal(option, text):
    """An argparse type: the decimal string itself, validated (converted later, see _value)."""

    def parse(value):
        if not _DECIMAL.fullmatch(value.strip()):
            raise UsageError(f"{option} = {value!r} is not a decimal number: {option} must be {text}")
        return value.strip()

    parse.__name__ = "decimal"
    return parse


def _decimal_list(option, text):
    """An argparse type: comma-separated decimal strings (empty items skipped), validated."""

    def parse(value):
        items = [x.strip() for x in value.split(",") if x.strip()]
        if not all(_DECIMAL.fullmatch(x) for x in items):
            raise UsageError(f"{option} = {value!r} is not a comma-separated list of decimal numbers: "
                             f"{option} must be {text}")
        return items

    parse.__name__ = "decimal list"
    return parse


def _value(text, digits):
    """The number of a decimal option: float(text) in double precision, exact at --digits (EXACT_DPS)."""
    if text is None:
        return None
    if digits is None:
        return float(text)
    import mpmath

    with mpmath.workdps(EXACT_DPS):
        return mpmath.mpf(text)


def _values(texts, digits, option):
    """A decimal list as numbers, validated as times (finite, >= 0) on its float values first."""
    import numpy as np

    from ..validation import check_times

    check_times(option.lstrip("-"), np.array([float(x) for x in texts]))
    if digits is None:
        return [float(x) for x in texts]
    return np.array([_value(x, digits) for x in texts], dtype=object)


def _number(x, digits):
    """JSON value: a float in double precision, a string carrying all the digits at high precision."""
    import mpmath

    if digits is None:
        return float(x)
    with mpmath.workdps(digits):  # mpf() rounds to the current precision: outside, to 53 bits
        return mpmath.nstr(mpmath.mpf(x), digits, min_fixed=-3, max_fixed=3)


def _prepare(args, swept=None):
    """Checks the model's parameters (required, refused, not used) before any computation.

    ``swept``: a parameter swept by sweep (not required, and refused as a fixed option).
    Returns the names given but not used (in vacuo: alpha, gamma, M).
    """
    from ..validation import check_digits

    if getattr(args, "digits", None) is not None:
        check_digits(args.digits)
    name = args.fluid
    own = FLUID_PARAMETERS[name]
    for p in ("beta", "Omega"):
        if getattr(args, p) is not None and p not in own:
            model = " or ".join(n for n in FLUIDS if p in FLUID_PARAMETERS[n])
            raise UsageError(f"--{p} = {getattr(args, p)} is not a parameter of --fluid {name}: --{p} is the "
                             f"{PARAMETER_TEXT[p]}, for --fluid {model} only; omit it")
        if p == swept and getattr(args, p) is not None:
            raise UsageError(f"--{p} is the swept parameter: give --from/--to instead of --{p}")
    if getattr(args, "closure", None) is not None and "closure" not in _fluids.OPTIONS[name]:
        model = " or ".join(n for n in FLUIDS if "closure" in _fluids.OPTIONS[n])
        raise UsageError(f"--closure = {args.closure} is an option of --fluid {model} only (the closure of its history "
                         f"term), not of --fluid {name}; omit it")
    missing = [p for p in own if getattr(args, p) is None and p != swept]
    if missing:
        opts = (", ".join(f"--{p}" for p in missing[:-1]) + " and " if len(missing) > 1 else "") + f"--{missing[-1]}"
        what = "; ".join(f"--{p}: {PARAMETER_TEXT[p]}" for p in missing)
        raise UsageError(f"{opts} {'is' if len(missing) == 1 else 'are'} required for --fluid {name} ({what})")
    return [p for p in _fluids.REGISTRY[name].ignored_parameters if getattr(args, p, None) is not None]


def _refuse_slow_acoustic(args, command):
    """response: refused unless --allow-slow; solve: always (its maxima search draws many inversions)."""
    if _fluids.REGISTRY[args.fluid].slow_at_digits and args.digits is not None and not getattr(args, "allow_slow", False):
        tail = ", or give --allow-slow to run it anyway" if command == "response" else \
            "; --allow-slow is for response (a few times), not for solve's maxima search"
        cost = ACOUSTIC_DIGITS_COST[command].format(digits=args.digits)
        raise UsageError(ACOUSTIC_DIGITS_REFUSAL.format(digits=args.digits, cost=cost, tail=tail))


def _fluid(args, N=None):
    """The fluid model of the options, its parameters exact at --digits.

    At --digits the model is first checked with double-precision parameters for ``N`` beam modes (the
    largest N the command uses; an N out of range is left to the library's own message):
    validation.check_fluid formats alpha - 1 with a float format when it refuses a geometry, which
    fails (TypeError) on mpf parameters.
    """
    from ..validation import MAX_MODES, check_fluid

    if args.digits is not None and N is not None and 1 <= N <= MAX_MODES and FLUID_PARAMETERS[args.fluid]:
        check_fluid(_fluid_model(args, None), N, args.digits)
    return _fluid_model(args, args.digits)


def _fluid_model(args, digits):
    name = args.fluid
    return _fluids.from_values(name, {k: _value(getattr(args, k), digits) for k in FLUID_PARAMETERS[name]}
                               | {k: getattr(args, k, None) for k in _fluids.OPTIONS[name]})


def _parameters(args, names=("W", "M", "alpha", "gamma", "beta", "Omega")):
    """The physics parameters as the strings given (null when not given): the exact inputs."""
    return {k: getattr(args, k, None) for k in names}


def _common_output(args, not_used):
    out = {"not_used": not_used, "parameters": _parameters(args)}
    for k, default in _fluids.REGISTRY[args.fluid].option_defaults().items():  # e.g. the viscous closure
        out[k] = getattr(args, k, None) or default
    return out


def _fluid_help():
    """The --fluid help from the registry: each model with the parameters it needs."""
    def one(name):
        need = FLUID_PARAMETERS[name]
        return name + (f" (needs {', '.join('--' + k for k in need)})" if need else "")
    names = [one(n) for n in FLUIDS]
    return "fluid model: " + ", ".join(names[:-1]) + " or " + names[-1]


def _model_arguments(p, with_W=True, auto_modes=False):
    p.add_argument("--fluid", required=True, choices=FLUIDS, help=_fluid_help())
    if with_W:
        p.add_argument("--W", type=_decimal("--W", "> 0"), required=True, help=PARAMETER_TEXT["W"])
        p.add_argument("--M", type=_decimal("--M", ">= 0"), required=True,
                       help=PARAMETER_TEXT["M"] + " (no effect with --fluid vacuo)")
    _fluid_arguments(p)
    if auto_modes:
        p.add_argument("--modes", type=int, default=None,
                       help="fixed number of beam modes N (default: N chosen to --tol by adding modes)")
        p.add_argument("--tol", type=float, default=None,
                       help=f"relative tolerance of the automatic N (default {DEFAULT_TOL:g}): both maxima change by "
                            "less for two added modes, and their error estimates are below it")
        p.add_argument("--max-modes", dest="max_modes", type=int, default=None,
                       help="largest N tried by the automatic N (default 20); not reached: exit 3")
    else:
        p.add_argument("--modes", type=int, default=6, help="number of beam modes N (default 6)")
    p.add_argument("--fluid-modes", type=int, default=None, help="vertical fluid modes Q (default: automatic)")
    _digits_arguments(p)


def _fluid_arguments(p):
    for name in ("alpha", "gamma"):
        p.add_argument(f"--{name}", type=_decimal(f"--{name}", PARAMETER_TEXT[name].rsplit(", ", 1)[1]), default=None,
                       help=PARAMETER_TEXT[name] + "; required for " + ", ".join(n for n in FLUIDS if name in FLUID_PARAMETERS[n])
                       + " (no effect in vacuo)")
    for name in ("beta", "Omega"):
        p.add_argument(f"--{name}", type=_decimal(f"--{name}", "> 0"), default=None, help=PARAMETER_TEXT[name])
    p.add_argument("--closure", choices=("paper", "two-wall"), default=None,
                   help="viscous model only: the history term of Eqs. (55)-(56) as published (paper, the default) or "
                        "with both walls' boundary layers (two-wall: 1.5x the paper's at alpha = 2)")


def _digits_arguments(p):
    from ..validation import MAX_DIGITS, MIN_DIGITS

    p.add_argument("--digits", type=int, default=None,
                   help=f"compute with mpmath at this many digits ({MIN_DIGITS}..{MAX_DIGITS}; default: double precision); "
                        "numeric options are then taken exactly from their decimal text")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")


def _allow_slow_argument(p):
    p.add_argument("--allow-slow", dest="allow_slow", action="store_true",
                   help="run an acoustic computation at --digits although it takes very long (refused otherwise)")


def _write_netcdf(curve, path):
    """The curve as NetCDF at ``path`` (None: nothing), written atomically (:func:`fsilib._io.atomic_write`)."""
    if not path:
        return
    import os

    from .._io import atomic_write

    atomic_write(os.path.abspath(path), curve.to_netcdf)


def _emit(out, as_json):
    if as_json:
        print(json.dumps(out))
    else:
        print(_table(out))


#: list entries shown in full in the table; longer lists show their ends and their length
TABLE_LIST_ITEMS = 6


def _cell(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        if any(isinstance(x, (dict, list)) for x in v):
            return f"{len(v)} entries (--json shows them)"
        items = [_cell(x) for x in v]
        if len(items) > TABLE_LIST_ITEMS:
            items = items[:3] + ["..."] + items[-2:] + [f"({len(v)} values)"]
        return ", ".join(items) if items else "(none)"
    return str(v)


def _table(out):
    """The output as aligned rows name | value | unit; nested dicts flattened as parent.child."""
    units = out.get("units", {})
    rows = []

    def walk(name, value, root):
        if isinstance(value, dict) and value:
            for k, v in value.items():
                walk(f"{name}.{k}", v, root)
            return
        parts = name.split(".")
        prefixes = [".".join(parts[:i]) for i in range(len(parts), 0, -1)]
        if root in ("error_estimate", "parameters"):  # an estimate has the unit of its quantity
            prefixes.insert(1, parts[-1])
        unit = next((units[k] for k in prefixes if k in units), "")
        rows.append((name, _cell(value) if value != {} else "-", unit))

    for k, v in out.items():
        if k != "units":
            walk(k, v, k)
    w0 = max(len(r[0]) for r in rows)
    w1 = min(max(len(r[1]) for r in rows), 60)
    return "\n".join(f"{a:<{w0}}  {b:<{w1}}  {c}".rstrip() for a, b, c in rows)
