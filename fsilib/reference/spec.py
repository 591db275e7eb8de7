"""Checking a spec and converting it into a :class:`Resolved`: every key, value and combination of
outputs, and what the solvers would refuse later, each refused with one line naming the field."""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from .. import beam, fluids
from .._io import sha256_file
from ..parameters import exact_mpf
from ..validation import MAX_ALPHA, MAX_DIGITS, MAX_DIRECT_FLUID_MODES, MAX_MODES
from .compute import MODAL_GUARD_DIGITS, _fluid
from .schema import (DIMENSIONAL, FLUID_PARAMETERS, FLUIDS, KERNELS, MAX_FIELD_VALUES, MAX_MODAL_PHASE,
                     MAX_NAME_BYTES, MAX_SWEEP_POINTS, MAX_TIMES, MAX_Z_POINTS, METHODS, OUTPUT_KEYS, PARAMETER_RANGES,
                     TOP_KEYS, SpecError, _exclusive, _int, _parameters, _real, _short, _table, dimensional_case,
                     dimensionless_parameters)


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
        from ..fluids.viscous import CLOSURES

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


def _check_feasible(res, others):
    """What the solvers would refuse (or get wrong) later, named by the spec's fields, before any work.

    The fluid model is built (its constructor checks the parameters) and checked for the q-series
    (validation.check_fluid: Q0 for alpha -> 1, gamma -> 0 at the precision the outputs use); the
    exact modal histories in double precision are limited to omega_N t_max <= MAX_MODAL_PHASE.
    """
    from ..validation import check_fluid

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
        from ..inverted import MAX_INVERSION_PERIODS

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


def _record(res, ex, spec):
    from ..records import read_record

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
    res.record_sha256 = sha256_file(ex["file"])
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
