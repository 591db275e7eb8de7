"""Reading and checking the user's results file, and the reference computed at its times;
re-exported by :mod:`fsilib.compare`."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

#: fewest rows of a results file (the parabolic peak needs three)
MIN_POINTS = 3
#: a cell: a decimal number with optional exponent and surrounding blanks (no NaN, inf, or 1_000)
_NUMBER = re.compile(r"[ \t]*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?[ \t]*")
QUANTITIES = {"tip_displacement": "tip_displacement", "tip_acceleration": "tip_absolute_acceleration"}
SI_UNITS = {"tip_displacement": ("m", "m"), "tip_acceleration": ("m_s2", "m/s^2")}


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
    from ..reference import MAX_TIMES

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

    from .. import reference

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
