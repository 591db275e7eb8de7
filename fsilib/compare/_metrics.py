"""The figures of a comparison (the table of :mod:`fsilib.compare`) and :func:`compare`;
re-exported by :mod:`fsilib.compare`."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._results import _excitation_end, _reference, read_results

#: fewest paired zero crossings for the shift and frequency figures (a line through >= 3 points)
MIN_CROSSINGS = 3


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
