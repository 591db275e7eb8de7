"""Computing a resolved spec: the columns of the histories and maxima files and the field, each value
with its per-point error estimate, and the guard against writing a non-finite value."""
from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np

from .. import beam, fluids
from .. import parameters as _parameters
from ..parameters import GivenFloat, exact_mpf
from .schema import OUTPUT_KEYS, PARAMETER_RANGES, SpecError, dimensionless_parameters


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
        from ..modal import ModalSolution, instantaneous_kernels

        self.digits = res.digits
        D = res.digits or MODAL_GUARD_DIGITS
        kern = instantaneous_kernels(fluid, res.N, Q=res.Q, digits=D)
        W, M = _values(res)["W"], _values(res)["M"]
        sol = ModalSolution(fluid, res.N, W, M, Q=res.Q, digits=D, kernels=kern)
        self.other = None
        if res.digits is None:
            self.sol = sol.double()
            self.other = self.sol.with_frequencies_scaled(1 + 8 * _eps(None))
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
            from ..records import record_response

            rec = record_response(fluid, res.N, _values(res)["W"], _values(res)["M"], res.record, t, Q=res.Q,
                                  method=res.method)
            info["settings"]["record"] = rec.settings
            info["Q"] = rec.settings.get("Q")
        if res.method == "modal" and (rec is None or o.get("response_functions")):
            modal = _Modal(res, fluid)
            info["Q"] = modal.info["Q"]
            info["settings"]["modal"] = modal.info
        elif rec is None or o.get("response_functions"):
            from ..inverted import InvertedSolution

            inv = InvertedSolution(fluid, res.N, _values(res)["W"], _values(res)["M"], max(float(t.max()), 1e-3),
                                   Q=res.Q, digits=res.digits, method=res.method)
    from ..excitations import SineShock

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
    from ..kernels import fluid_kernel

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
        from ..laplace import invert_delayed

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
    from ..responses import solve_shock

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
