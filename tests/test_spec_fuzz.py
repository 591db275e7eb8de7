"""Bad-input fuzzing of ``python -m fsilib reference``: spec files, records, sidecars.

Every malformed input must end with exit code 2, exactly one line on stderr that names the field,
no traceback, and no output file left behind (the output folder absent or empty). The specs are
built as dicts from a valid, cheap base (potential flow, exact modal solution, N = 2, 11 times:
~40 ms when it runs), one field is made bad, and the dict is written as TOML; ``main(argv)`` runs in
this process (the code path of ``python -m fsilib``, minus the interpreter start).

Where the expected field comes from: the spec schema of fsilib.reference (module docstring) and the
paper's ranges (alpha > 1, gamma > 0, W > 0, M >= 0, beta > 0, Omega > 0, N >= 1, digits >= 15,
t >= 0, z in [0, 1]). The range r in [1, alpha] has no field in a spec (the reference
outputs are beam quantities and kernels, not the fluid field), so it is not fuzzed here.

Positive controls keep the properties honest: valid records in varied formatting are read back
exactly, and a corrupted-but-still-valid TOML file runs to a complete dataset.
"""
from __future__ import annotations

import contextlib
import copy
import datetime
import hashlib
import io
import json
import math
import os
import shutil
import tempfile
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from fsilib import reference
from fsilib.__main__ import main
from fsilib.records import read_record

#: one folder per example under ROOT (in memory where /dev/shm exists: removing ~1000 small folders
#: from a disk took 3 s, from tmpfs 0.03 s)
ROOT = Path(tempfile.mkdtemp(prefix="fsilib-spec-fuzz-", dir="/dev/shm" if os.access("/dev/shm", os.W_OK) else None))
FUZZ = dict(deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])


# ----------------------------------------------------------------------------------------------
# helpers: a TOML writer, an in-process run, the refusal check
# ----------------------------------------------------------------------------------------------
def _toml_str(s):
    # JSON string escapes are TOML basic-string escapes; DEL must be escaped in TOML, not in JSON
    return json.dumps(s, ensure_ascii=False).replace("\x7f", "\\u007f")


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _toml_str(v)
    if isinstance(v, (datetime.date, datetime.datetime)):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_str(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def toml_dumps(spec):
    """Top-level scalars first, then one [table] per dict (nested dicts as inline tables)."""
    lines = [f"{_toml_str(k)} = {_toml_value(v)}" for k, v in spec.items() if not isinstance(v, dict)]
    for k, v in spec.items():
        if isinstance(v, dict):
            lines.append(f"[{_toml_str(k)}]")
            lines += [f"{_toml_str(kk)} = {_toml_value(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"


def new_dir():
    return Path(tempfile.mkdtemp(dir=ROOT))


def run(argv):
    """(exit code, stdout, stderr lines) of main(argv) in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as exc:
            rc = exc.code
    return rc, out.getvalue(), err.getvalue().splitlines()


def run_spec(spec_text, files=None):
    """Write the spec (and the files it refers to) into a fresh folder and run the CLI on it."""
    d = new_dir()
    path = d / "spec.toml"
    (path.write_bytes if isinstance(spec_text, bytes) else path.write_text)(spec_text)
    for name, content in (files or {}).items():
        ((d / name).write_bytes if isinstance(content, bytes) else (d / name).write_text)(content)
    out = d / "out"
    rc, stdout, err = run(["reference", "--spec", path, "--out", out])
    return rc, stdout, err, out, d


def assert_refused(rc, stdout, err, out, *fields):
    assert rc == 2, (rc, stdout, err)
    assert len(err) == 1 and err[0].strip(), err
    assert not any("Traceback" in line for line in err)
    for f in fields:
        assert f in err[0], (f, err[0])
    assert not out.exists() or not any(out.iterdir()), sorted(os.listdir(out))


def assert_complete(folder, name):
    """The sidecar exists and every file it lists is there with its sha256 (a complete dataset)."""
    side = json.loads((folder / f"{name}.json").read_text())
    for f, meta in side["files"].items():
        assert hashlib.sha256((folder / f).read_bytes()).hexdigest() == meta["sha256"], f
    return side


# ----------------------------------------------------------------------------------------------
# valid bases (cheap when they run)
# ----------------------------------------------------------------------------------------------
PARAMS = {"W": 1.0, "M": 0.125, "alpha": 2.0, "gamma": 0.2}
BASES = {
    "potential": {"name": "b", "fluid": "potential", "parameters": dict(PARAMS),
                  "time": {"t_max": 5.0, "points": 11},
                  "outputs": {"tip_displacement": True, "tip_acceleration": True, "field": {"z_points": 3}},
                  "numerics": {"N": 2}},
    "vacuo": {"name": "v", "fluid": "vacuo", "parameters": {"W": 1.0, "M": 0.125}, "time": {"t_max": 5.0, "points": 11},
              "outputs": {"response_functions": True}, "numerics": {"N": 2}},
    "viscous": {"name": "vi", "fluid": "viscous", "parameters": dict(PARAMS, beta=1000.0),
                "time": {"t_max": 5.0, "points": 11}, "outputs": {"tip_displacement": True}, "numerics": {"N": 2}},
    "acoustic": {"name": "ac", "fluid": "acoustic", "parameters": dict(PARAMS, Omega=1.0),
                 "time": {"t_max": 5.0, "points": 11}, "outputs": {"tip_displacement": True}, "numerics": {"N": 2}},
    "dimensional": {"name": "si", "fluid": "potential",
                    "dimensional": {"R1": 0.01, "R2": 0.02, "L": 0.1, "E": 2.0e11, "rho_s": 7800.0, "rho_f": 1000.0,
                                    "omega_i": 2000.0},
                    "time": {"t_max": 5.0, "points": 11}, "outputs": {"tip_displacement": True}, "numerics": {"N": 2}},
    "maxima": {"name": "mx", "fluid": "potential", "parameters": {k: PARAMS[k] for k in ("M", "alpha", "gamma")},
               "outputs": {"maxima": {"param": "W", "from": 1.0, "to": 2.0, "points": 2}}, "numerics": {"N": 2}},
}
RECORD_SPEC = dict(copy.deepcopy(BASES["potential"]), excitation={"kind": "record", "file": "rec.csv"})
GOOD_RECORD = "t,acceleration\n0.0,0.0\n0.5,0.25\n1.0,0.5\n1.5,0.25\n2.0,0.0\n"


def test_bases_are_valid_and_cheap():
    # the positive control of every property below: without the bad value each base resolves
    for name, spec in BASES.items():
        res = reference.resolve(spec)
        assert res.name == spec["name"]
    for name in ("potential", "vacuo", "maxima", "dimensional"):
        rc, stdout, err, out, _ = run_spec(toml_dumps(BASES[name]))
        assert rc == 0 and not err, (name, err)
        assert_complete(out, BASES[name]["name"])
    rc, _, err, out, _ = run_spec(toml_dumps(RECORD_SPEC), {"rec.csv": GOOD_RECORD})
    assert rc == 0 and not err, err
    assert_complete(out, "b")


# ----------------------------------------------------------------------------------------------
# 1. out-of-range values, wrong types, non-finite numbers, bad grids: the field is named
# ----------------------------------------------------------------------------------------------
NAN, INF = float("nan"), float("inf")
NONFINITE = st.sampled_from([NAN, INF, -INF])
WRONG_TYPES = st.one_of(st.text(max_size=5), st.booleans(), st.lists(st.integers(0, 3), max_size=2),
                        st.dictionaries(st.sampled_from(["a", "b"]), st.integers(0, 3), max_size=1),
                        st.dates(min_value=datetime.date(1900, 1, 1), max_value=datetime.date(2100, 1, 1)))
NOT_INT = st.one_of(WRONG_TYPES, st.floats(allow_nan=True), NONFINITE)


def real_le(x):
    """Reals <= x (and the non-finite ones), or values that are not numbers at all."""
    return st.one_of(st.floats(max_value=x), NONFINITE, WRONG_TYPES)


def _not_a_quantity(v):
    """False for a string that starts like a number: [dimensional] takes "10 mm" (fsilib.parameters)."""
    import re

    return not (isinstance(v, str) and re.match(r"\s*[+-]?(\d|\.\d)", v))


def real_lt(x):
    return st.one_of(st.floats(max_value=x, exclude_max=True), NONFINITE, WRONG_TYPES)


def ints_outside(lo, hi=None):
    parts = [st.integers(max_value=lo - 1), NOT_INT]
    if hi is not None:
        parts.append(st.integers(min_value=hi + 1, max_value=2**63 - 1))
    return st.one_of(*parts)


def times(min_size=1):
    return st.lists(st.floats(0, 100), min_size=min_size, max_size=6)


def bad_time_values():
    """Lists of times that are not a strictly increasing grid of finite t >= 0."""
    negative = st.tuples(times(0), st.floats(max_value=-5e-324), times(0)).map(lambda x: x[0] + [x[1]] + x[2])
    nonfinite = st.tuples(times(0), NONFINITE, times(0)).map(lambda x: x[0] + [x[1]] + x[2])
    unsorted = times(2).filter(lambda v: any(b <= a for a, b in zip(v, v[1:])))
    return st.one_of(negative, nonfinite, unsorted, st.just([]), WRONG_TYPES.filter(lambda v: not isinstance(v, list)))


def set_path(spec, path, value):
    d = spec
    for k in path[:-1]:
        d = d[k]
    d[path[-1]] = value


# field -> (base, path in the spec, strategy of bad values, text the error line must contain)
BAD_FIELDS = {
    "W": ("potential", ("parameters", "W"), real_le(0.0), "parameters.W"),
    "M": ("potential", ("parameters", "M"), real_lt(0.0), "parameters.M"),
    "alpha<=1": ("potential", ("parameters", "alpha"), real_le(1.0), "parameters.alpha"),
    "alpha>MAX": ("potential", ("parameters", "alpha"), st.floats(min_value=1e6, exclude_min=True), "parameters.alpha"),
    "alpha->1 (Q0)": ("potential", ("parameters", "alpha"), st.floats(1.0, 1.0 + 1e-6, exclude_min=True), "parameters"),
    "gamma": ("potential", ("parameters", "gamma"), real_le(0.0), "parameters.gamma"),
    "gamma->0 (Q0)": ("potential", ("parameters", "gamma"), st.floats(5e-324, 1e-6), "parameters"),
    "beta": ("viscous", ("parameters", "beta"), real_le(0.0), "parameters.beta"),
    "Omega": ("acoustic", ("parameters", "Omega"), real_le(0.0), "parameters.Omega"),
    "vacuo alpha": ("vacuo", ("parameters", "alpha"), st.floats(1.5, 3.0), "parameters.alpha"),
    "N": ("potential", ("numerics", "N"), ints_outside(1, 200), "numerics.N"),
    "Q": ("potential", ("numerics", "Q"), ints_outside(1, 20000), "numerics.Q"),
    "precision": ("potential", ("numerics", "precision"),
                  st.one_of(ints_outside(15, 1000).filter(lambda v: v != "double")), "numerics.precision"),
    "method": ("potential", ("numerics", "method"), st.one_of(st.text(max_size=8), WRONG_TYPES).filter(
        lambda v: v not in reference.METHODS), "numerics.method"),
    "method modal with memory": ("viscous", ("numerics", "method"), st.just("modal"), "numerics.method"),
    "t_max": ("potential", ("time", "t_max"), real_le(0.0), "time.t_max"),
    "t_max * omega_N": ("potential", ("time", "t_max"), st.floats(1e12, 1e307), "time"),
    "points": ("potential", ("time", "points"), ints_outside(2, 10**6), "time.points"),
    "step": ("potential", ("time",), st.one_of(real_le(0.0), st.floats(5e-324, 4e-6)).map(
        lambda s: {"t_max": 5.0, "step": s}), "time.step"),
    "values": ("potential", ("time",), bad_time_values().map(lambda v: {"values": v}), "time.values"),
    "z": ("potential", ("outputs", "field"), st.one_of(
        st.tuples(st.lists(st.floats(0, 1), max_size=3),
                  st.one_of(st.floats(max_value=-5e-324), st.floats(min_value=1.0, exclude_min=True), NONFINITE))
        .map(lambda x: x[0] + [x[1]]), st.just([]), WRONG_TYPES.filter(lambda v: not isinstance(v, list))).map(
        lambda z: {"z": z}),
        "outputs.field.z"),
    "z_points": ("potential", ("outputs", "field", "z_points"), ints_outside(2, 10**4), "outputs.field.z_points"),
    "tip_displacement": ("potential", ("outputs", "tip_displacement"), WRONG_TYPES.filter(
        lambda v: not isinstance(v, bool)), "outputs.tip_displacement"),
    "kernels": ("potential", ("outputs", "kernels"), st.one_of(
        st.lists(st.text(max_size=3).filter(lambda k: k not in reference.KERNELS), min_size=1, max_size=2),
        st.just(["c_i"]), st.just([])), "outputs.kernels"),
    "maxima.from": ("maxima", ("outputs", "maxima", "from"), real_le(0.0), "outputs.maxima.from"),
    "maxima.points": ("maxima", ("outputs", "maxima", "points"), ints_outside(1, 10**5), "outputs.maxima.points"),
    "maxima.param": ("maxima", ("outputs", "maxima", "param"), st.one_of(st.text(max_size=6), WRONG_TYPES).filter(
        lambda v: v != "W"), "outputs.maxima.param"),
    "maxima.values": ("maxima", ("outputs", "maxima"), st.lists(real_le(0.0), min_size=1, max_size=3).map(
        lambda v: {"param": "W", "values": v}), "outputs.maxima.values"),
    "maxima W with histories": ("maxima", ("outputs", "tip_displacement"), st.just(True), "parameters.W"),
    "dimensional": ("dimensional", None, st.tuples(st.sampled_from(["R1", "R2", "L", "E", "rho_s", "rho_f", "omega_i"]),
                                                    real_le(0.0).filter(_not_a_quantity)), "dimensional."),
    "R2 <= R1": ("dimensional", ("dimensional", "R2"), st.floats(1e-300, 0.01), "dimensional.R2"),
    "SI overflow": ("dimensional", ("dimensional",), st.tuples(st.floats(1e200, 1.7e308), st.floats(1e200, 1.7e308)).map(
        lambda EI: dict(BASES["dimensional"]["dimensional"], E=EI[0], I=EI[1])), "dimensional.E"),
    "fluid": ("potential", ("fluid",), st.one_of(st.text(max_size=10), WRONG_TYPES).filter(
        lambda v: v not in reference.FLUIDS), "fluid"),
    "name": ("potential", ("name",), st.one_of(
        st.text(min_size=1, max_size=5).map(lambda s: "." + s), st.text(max_size=5).map(lambda s: s + "/x"),
        st.text(max_size=3).map(lambda s: s + "\n" + s), st.text(min_size=201, max_size=210, alphabet="xy"),
        st.just(""), WRONG_TYPES.filter(lambda v: not isinstance(v, str))), "name"),
    "description": ("potential", ("description",), WRONG_TYPES.filter(lambda v: not isinstance(v, str)), "description"),
    "excitation.kind": ("potential", ("excitation",), st.one_of(st.text(max_size=8), WRONG_TYPES).filter(
        lambda v: v not in ("sine-shock", "record")).map(lambda k: {"kind": k}), "excitation.kind"),
    "excitation.units": ("record", ("excitation", "units"), st.one_of(st.text(max_size=8), WRONG_TYPES).filter(
        lambda v: v not in ("SI", "dimensionless")), "excitation.units"),
}
FIELD_COUNTS = {}


@st.composite
def bad_specs(draw):
    label = draw(st.sampled_from(sorted(BAD_FIELDS)))
    base, path, values, field = BAD_FIELDS[label]
    spec = copy.deepcopy(RECORD_SPEC if base == "record" else BASES[base])
    value = draw(values)
    if label == "dimensional":
        key, value = value
        path, field = ("dimensional", key), f"dimensional.{key}"
    set_path(spec, path, value)
    return label, spec, field


SPEC_EXAMPLES = 200


@settings(max_examples=SPEC_EXAMPLES, **FUZZ)
@given(bad_specs())
def test_bad_values_are_refused_naming_the_field(case):
    label, spec, field = case
    FIELD_COUNTS[label] = FIELD_COUNTS.get(label, 0) + 1
    event(label)
    rc, stdout, err, out, _ = run_spec(toml_dumps(spec), {"rec.csv": GOOD_RECORD})
    assert_refused(rc, stdout, err, out, field)


# ----------------------------------------------------------------------------------------------
# 2. unknown keys, missing keys
# ----------------------------------------------------------------------------------------------
KEY_TEXT = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=8)


@settings(max_examples=80, **FUZZ)
@given(st.sampled_from(sorted(BASES)), st.data())
def test_unknown_keys_are_refused(base, data):
    spec = copy.deepcopy(BASES[base])
    tables = [()] + [(k,) for k, v in spec.items() if isinstance(v, dict)] + \
        [("outputs", k) for k, v in spec["outputs"].items() if isinstance(v, dict)]
    where = data.draw(st.sampled_from(tables))
    d = spec
    for k in where:
        d = d[k]
    key = data.draw(KEY_TEXT.filter(lambda k: k not in d and k not in reference.TOP_KEYS + reference.OUTPUT_KEYS +
                                    ("N", "Q", "precision", "method", "t_max", "points", "step", "values", "z",
                                     "z_points", "param", "from", "to", "log") + tuple(reference.PARAMETER_RANGES) +
                                    tuple(reference.DIMENSIONAL)))
    d[key] = data.draw(st.one_of(st.integers(0, 3), st.text(max_size=3)))
    event(".".join(where) or "top level")
    rc, stdout, err, out, _ = run_spec(toml_dumps(spec))
    assert_refused(rc, stdout, err, out, "is an unknown key", (".".join(where) or "spec"))
    # the key itself is named, on the one line (repr-quoted when it is not printable on one line)
    assert reference._key(".".join(where) or "spec", key) in err[0]


def _required(base):
    """(path, the field the message names) of the keys a base cannot do without."""
    spec = BASES[base]
    out = [(("fluid",), "fluid"), (("outputs",), "outputs")]
    if "parameters" in spec:
        out += [(("parameters", k), f"parameters.{k}") for k in spec["parameters"]]
    if "dimensional" in spec:
        out += [(("dimensional", k), f"dimensional.{k}") for k in spec["dimensional"]]
    if "time" in spec:
        out += [(("time",), "time"), (("time", "t_max"), "time.t_max"), (("time", "points"), "time")]
    if base == "maxima":
        out += [(("outputs", "maxima", k), f"outputs.maxima.{k}") for k in ("from", "to", "points")]
        out += [(("outputs", "maxima", "param"), "outputs.maxima.param")]
    return out


@settings(max_examples=60, **FUZZ)
@given(st.sampled_from(sorted(BASES)), st.data())
def test_missing_keys_are_named(base, data):
    spec = copy.deepcopy(BASES[base])
    path, field = data.draw(st.sampled_from(_required(base)))
    d = spec
    for k in path[:-1]:
        d = d[k]
    del d[path[-1]]
    event(field)
    rc, stdout, err, out, _ = run_spec(toml_dumps(spec))
    assert_refused(rc, stdout, err, out, field)


# ----------------------------------------------------------------------------------------------
# 3. invalid TOML syntax: corruptions of a valid file
# ----------------------------------------------------------------------------------------------
@settings(max_examples=60, **FUZZ)
@given(st.data())
def test_corrupted_toml_never_leaves_a_partial_dataset(data):
    text = toml_dumps(BASES["potential"])
    kind = data.draw(st.sampled_from(["insert", "delete", "truncate", "duplicate line", "bytes"]))
    pos = data.draw(st.integers(0, len(text) - 1))
    if kind == "insert":
        text = text[:pos] + data.draw(st.sampled_from(list('[]{}="=,#\n.\\') + ["[[", "'''", '"""'])) + text[pos:]
    elif kind == "delete":
        text = text[:pos] + text[pos + 1:]
    elif kind == "truncate":
        text = text[:pos]
    elif kind == "duplicate line":
        lines = text.splitlines(keepends=True)
        k = data.draw(st.integers(0, len(lines) - 1))
        text = "".join(lines[:k + 1] + [lines[k]] + lines[k + 1:])
    else:
        raw = text.encode()
        text = raw[:pos] + data.draw(st.binary(min_size=1, max_size=3)) + raw[pos:]
    rc, stdout, err, out, _ = run_spec(text)
    event(f"{kind}: exit {rc}")
    assert rc in (0, 2) and not any("Traceback" in line for line in err), (rc, err)
    if rc == 2:
        assert_refused(rc, stdout, err, out)
    else:  # the corruption left a valid spec (e.g. a changed digit): a complete dataset
        names = [p.name for p in out.iterdir() if p.suffix == ".json"]
        assert len(names) == 1 and not [p for p in out.iterdir() if p.name.startswith(".")]
        assert_complete(out, names[0][:-5])


@pytest.mark.parametrize("text, word", [
    ("fluid = \n", "invalid TOML"), ("[parameters\nW = 1.0\n", "invalid TOML"), ('name = "b\n', "invalid TOML"),
    ("a = 1\na = 2\n", "invalid TOML"), ("[time]\n[time]\n", "invalid TOML"), (b"\xff\xfe name", "not UTF-8"),
    ("a = " + "[" * 3000 + "]" * 3000 + "\n", "invalid TOML"), ("x = 1979-13-45\n", "invalid TOML"),
])
def test_toml_syntax_errors_one_line(text, word):
    rc, stdout, err, out, _ = run_spec(text)
    assert_refused(rc, stdout, err, out, "--spec", word)


# ----------------------------------------------------------------------------------------------
# 4. sampled acceleration records (CSV of t, x_i'')
# ----------------------------------------------------------------------------------------------
@st.composite
def good_rows(draw, min_size=2):
    n = draw(st.integers(min_size, 8))
    steps = draw(st.lists(st.floats(1e-3, 10.0), min_size=n - 1, max_size=n - 1))
    t0 = draw(st.floats(0.0, 1.0))
    t = list(np.cumsum([t0] + steps))
    a = draw(st.lists(st.floats(-10.0, 10.0), min_size=n, max_size=n))
    return [(float(x), float(y)) for x, y in zip(t, a)]


def csv_text(rows, header=True):
    return ("t,acceleration\n" if header else "") + "".join(f"{t!r},{a!r}\n" for t, a in rows)


def corrupt(draw, rows):
    """One corruption of a valid record: (csv text or bytes, text the error line must contain)."""
    kind = draw(st.sampled_from(["swap", "repeat t", "nan", "inf", "extra column", "missing column", "empty field",
                                 "empty", "header only", "text cell", "second header", "binary", "negative t0",
                                 "one sample", "slope overflow", "trailing comma", "semicolons"]))
    k = draw(st.integers(0, len(rows) - 1))
    rows = list(rows)
    if kind == "swap":
        j = draw(st.integers(0, len(rows) - 2))
        rows[j], rows[j + 1] = rows[j + 1], rows[j]
        return kind, csv_text(rows), "not monotone"
    if kind == "repeat t":
        j = draw(st.integers(1, len(rows) - 1))
        rows[j] = (rows[j - 1][0], rows[j][1])
        return kind, csv_text(rows), "not monotone"
    if kind in ("nan", "inf"):
        col = draw(st.integers(0, 1))
        bad = draw(st.sampled_from(["nan", "NaN"] if kind == "nan" else ["inf", "-inf", "Infinity"]))
        lines = csv_text(rows).splitlines()
        cells = lines[k + 1].split(",")
        cells[col] = bad
        lines[k + 1] = ",".join(cells)
        return kind, "\n".join(lines) + "\n", "finite"
    if kind in ("extra column", "missing column", "empty field", "trailing comma", "semicolons"):
        lines = csv_text(rows).splitlines()
        t, a = rows[k]
        lines[k + 1] = {"extra column": f"{t!r},{a!r},1.0", "missing column": f"{t!r}", "empty field": f"{t!r},,{a!r}",
                        "trailing comma": f"{t!r},{a!r},", "semicolons": f"{t!r};{a!r}"}[kind]
        return kind, "\n".join(lines) + "\n", "line"
    if kind == "empty":
        return kind, draw(st.sampled_from(["", "\n", "# only a comment\n", "  \n\n"])), "at least 2 samples"
    if kind == "header only":
        return kind, "t,acceleration\n", "at least 2 samples"
    if kind == "text cell":
        lines = csv_text(rows).splitlines()
        lines[k + 1] = f"{rows[k][0]!r},{draw(st.sampled_from(['abc', '1_0', '0x10', '1.0.0', '--1', '١']))}"
        return kind, "\n".join(lines) + "\n", f"line {k + 2}"
    if kind == "second header":
        lines = csv_text(rows).splitlines()
        lines.insert(k + 1, "time,acc")
        return kind, "\n".join(lines) + "\n", "line"
    if kind == "binary":
        return kind, csv_text(rows).encode() + draw(st.sampled_from([b"\xff\xfe", b"\xe9", b"\x80\x81"])), "UTF-8"
    if kind == "negative t0":
        rows[0] = (-draw(st.floats(1e-300, 10.0)), rows[0][1])
        return kind, csv_text(rows), "t >= 0"
    if kind == "one sample":
        return kind, csv_text(rows[:1]), "at least 2 samples"
    if kind == "slope overflow":  # finite samples, finite steps, but (a1 - a0)/(t1 - t0) is not a double
        return kind, csv_text([(0.0, 0.0), (5e-324, 1.0), (1.0, 0.0)]), "overflows"
    raise AssertionError(kind)


RECORD_EXAMPLES = 120


@settings(max_examples=RECORD_EXAMPLES, **FUZZ)
@given(good_rows(min_size=3), st.data())
def test_bad_records_are_refused(rows, data):
    kind, content, word = corrupt(data.draw, rows)
    event(kind)
    rc, stdout, err, out, _ = run_spec(toml_dumps(RECORD_SPEC), {"rec.csv": content})
    assert_refused(rc, stdout, err, out, "excitation.file", word)


@settings(max_examples=100, **FUZZ)
@given(good_rows(), st.booleans(), st.booleans(), st.booleans(), st.sampled_from(["", " ", "  "]))
def test_good_records_in_any_formatting_are_read_exactly(rows, header, comments, bom, pad):
    # the strict reader must still take every well-formed file: header or not, comments, blank
    # lines, spaces around the numbers, a byte-order mark, CRLF line ends
    lines = (["# a comment"] if comments else []) + (["t,acc"] if header else [])
    lines += [f"{pad}{t!r}{pad},{pad}{a!r}{pad}" for t, a in rows] + ([""] if comments else [])
    text = ("\ufeff" if bom else "") + "\r\n".join(lines) + "\r\n"
    path = new_dir() / "r.csv"
    path.write_bytes(text.encode("utf-8"))
    rec = read_record(path)
    assert rec.t.tolist() == [t for t, _ in rows] and rec.a.tolist() == [a for _, a in rows]


def test_record_si_units_errors_name_the_field():
    spec = copy.deepcopy(RECORD_SPEC)
    spec["excitation"]["units"] = "SI"
    rc, stdout, err, out, _ = run_spec(toml_dumps(spec), {"rec.csv": GOOD_RECORD})
    assert_refused(rc, stdout, err, out, "excitation.units = 'SI' needs the [dimensional] table")


# ----------------------------------------------------------------------------------------------
# 5. sidecars given to --from-sidecar
# ----------------------------------------------------------------------------------------------
JSON = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(), st.floats(allow_nan=False), st.text(max_size=4)),
                    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=4), inner, max_size=3)),
                    max_leaves=8)


def _json_ok(obj):
    try:
        json.dumps(obj)
        return True
    except TypeError:
        return False


@st.composite
def bad_sidecars(draw):
    kind = draw(st.sampled_from(["random JSON", "spec not a table", "files not a table", "file entry not a table",
                                 "bad spec value", "record file not a string", "not JSON"]))
    valid = {"spec": copy.deepcopy(BASES["potential"]), "files": {"b_histories.csv": {"sha256": "0" * 64}}}
    if kind == "random JSON":
        obj = draw(JSON.filter(lambda o: not (isinstance(o, dict) and "spec" in o)))
    elif kind == "spec not a table":
        obj = dict(valid, spec=draw(JSON.filter(lambda o: not isinstance(o, dict))))
    elif kind == "files not a table":
        obj = dict(valid, files=draw(JSON.filter(lambda o: not isinstance(o, dict))))
    elif kind == "file entry not a table":
        obj = dict(valid, files={"x": draw(JSON.filter(lambda o: not isinstance(o, dict)))})
    elif kind == "bad spec value":
        # (a TOML date has no JSON form: str() of it would make a valid name or description)
        label, spec, _ = draw(bad_specs().filter(lambda c: BAD_FIELDS[c[0]][0] != "record" and _json_ok(c[1])))
        obj = dict(valid, spec=spec)
    elif kind == "record file not a string":
        obj = dict(valid, spec=dict(copy.deepcopy(RECORD_SPEC), excitation={"kind": "record", "file": draw(
            st.one_of(st.integers(0, 5), st.none(), st.lists(st.integers(0, 2), max_size=2), st.just("/nonexistent/r.csv")))}))
    else:
        return kind, draw(st.sampled_from([b"{", b"\xff\xfe{}", b"[" * 100000, b"", b'{"spec": }']))
    return kind, json.dumps(obj).encode()


@settings(max_examples=80, **FUZZ)
@given(bad_sidecars())
def test_bad_sidecars_are_refused(case):
    kind, content = case
    event(kind)
    d = new_dir()
    (d / "side.json").write_bytes(content)
    out = d / "out"
    rc, stdout, err = run(["reference", "--from-sidecar", d / "side.json", "--out", out])
    assert_refused(rc, stdout, err, out)


# ----------------------------------------------------------------------------------------------
# 6. writes interrupted at any rename never leave a dataset that looks complete but is not
# ----------------------------------------------------------------------------------------------
@settings(max_examples=25, **FUZZ)
@given(st.integers(0, 4), st.booleans())
def test_interrupted_renames_leave_no_complete_looking_partial_dataset(fail_at, previous):
    """A previous dataset of the same name (other data: a longer window) may sit in the folder;
    the k-th rename of the new one fails. Afterwards the folder holds either no sidecar, or a
    sidecar whose every file has its sha256 (and no temporaries). Without the removal of the old
    sidecar before the renames this failed: the old sidecar survived over the new data files."""
    out = new_dir() / "out"
    spec = copy.deepcopy(BASES["potential"])
    if previous:
        reference.generate(dict(copy.deepcopy(spec), time={"t_max": 7.0, "points": 11}), out)
    real_replace, calls = os.replace, []

    def failing_replace(src, dst):
        calls.append(dst)
        if len(calls) > fail_at:
            raise OSError(28, "No space left on device", str(dst))
        real_replace(src, dst)

    with mock.patch.object(os, "replace", failing_replace):
        try:
            reference.generate(spec, out)
            completed = True
        except OSError:
            completed = False
    files = sorted(p.name for p in out.iterdir())
    event(f"{'completed' if completed else 'interrupted'}, previous dataset: {previous}")
    assert not [f for f in files if f.startswith(".")], files  # no temporaries left
    assert completed == (fail_at >= 4)  # histories, field, columns, sidecar
    if "b.json" in files:
        side = assert_complete(out, "b")
        assert side["time_grid"]["t_max"] == (5.0 if completed else 7.0)
    assert completed == ("b.json" in files)


# ----------------------------------------------------------------------------------------------
# 7. regressions: each bug the fuzzing found (before the fix: a traceback, a hang or a silent
#    wrong file; now exit 2 and one line naming the field)
# ----------------------------------------------------------------------------------------------
def _with(base="potential", **changes):
    spec = copy.deepcopy(BASES[base] if base != "record" else RECORD_SPEC)
    for path, value in changes.items():
        set_path(spec, tuple(path.split("__")), value)
    return spec


REGRESSIONS = [  # (id, spec, record content, word in the line)
    ("time.points 1e12: MemoryError", _with(time__points=10**12), None, "time.points"),
    ("time.points 2**63-1: IndexError", _with(time__points=2**63 - 1), None, "time.points"),
    ("time.step 5e-324 with t_max 1e300: OverflowError", _with(time={"t_max": 1e300, "step": 5e-324}), None, "time.step"),
    ("t_max 1e300: NaN written with exit 0", _with(time__t_max=1e300), None, "time"),
    ("W 1e300: overflow, file written with exit 0", _with(parameters__W=1e300), None, "W = 1e+300"),
    ("t_max 5e-324: repeated times written", _with(time__t_max=5e-324), None, "time.points"),
    ("time.values unsorted: accepted", _with(time={"values": [3.0, 1.0, 2.0]}), None, "time.values"),
    ("numerics.N 1e9: hang", _with(numerics__N=10**9), None, "numerics.N"),
    ("alpha 1 + 1e-13: hang in the q-series tables", _with(parameters__alpha=1.0 + 1e-13), None, "Q0"),
    ("gamma 1e-300: hang in the q-series tables", _with(parameters__gamma=1e-300), None, "Q0"),
    ("alpha 1e300 accepted by the modal path", _with(parameters__alpha=1e300), None, "parameters.alpha"),
    ("name of 300 bytes: OSError naming a path", _with(name="x" * 300), None, "name = "),
    ("name with a newline: files with newlines", _with(name="a\nb"), None, "name = 'a\\nb'"),
    ("description not a string: accepted", _with(description=3), None, "description"),
    ("field.z_points 1e12: MemoryError", _with(outputs__field={"z_points": 10**12}), None, "outputs.field.z_points"),
    ("field z and z_points: z_points ignored", _with(outputs__field={"z": [0.5], "z_points": 3}), None, "exclude"),
    ("field = {}: silently no field", _with(outputs__field={}), None, "outputs.field = {} is empty"),
    ("maxima.points 1e12: MemoryError", _with("maxima", outputs__maxima__points=10**12), None, "outputs.maxima.points"),
    ("maxima values with from/to: from/to ignored", _with("maxima", outputs__maxima__values=[1.0]), None, "exclude"),
    ("maxima over W with histories: KeyError 'W'", _with("maxima", outputs__tip_displacement=True), None, "parameters.W"),
    ("dimensional E*I overflow: ZeroDivisionError", _with("dimensional", dimensional__E=1e308, dimensional__omega_i=1e-300),
     None, "dimensional.E"),
    ("dimensional R1 1e-300: ZeroDivisionError", _with("dimensional", dimensional__R1=1e-300), None, "dimensional.R1"),
    ("dimensional R2 < R1: message named alpha only", _with("dimensional", dimensional__R2=0.005), None, "dimensional.R2"),
    ("excitation.units unknown: reported as a missing file", _with("record", excitation__units="imperial"), GOOD_RECORD,
     "excitation.units"),
    ("record not UTF-8: message without the field", _with("record"), "t,\xe9\n0,0\n1,1\n".encode("latin-1"), "excitation.file"),
    ("record field > 131072 chars: csv.Error traceback", _with("record"), "0," + "1" * 200000 + "\n1,1\n", "not CSV"),
    ("record '1,,1': empty field skipped (two columns read from three)", _with("record"), "0,0\n1,,1\n2,0\n", "line 2"),
    ("record bad first row '0,abc': skipped as a header", _with("record"), "0,abc\n1,1\n2,0\n", "line 1"),
    ("record two header lines: both skipped", _with("record"), "t,a\nx,y\n0,0\n1,1\n", "line 2"),
    ("record '1_0' read as 10", _with("record"), "0,0\n1,1_0\n", "line 2"),
    ("record slope overflow: NaN written with exit 0", _with("record"), "0,0\n5e-324,1\n1,0\n", "overflows"),
    ("record |a| 1e308: NaN written with exit 0", _with("record"), "0,-1e308\n1,1e308\n", "overflows"),
    ("record slope change 3e308: NaN written with exit 0", _with("record"), "0,0\n1,1.5e308\n2,0\n", "change of slope"),
    ("record Arabic-Indic digit read as 1", _with("record"), "0,0\n1,\u0661\n", "line 2"),
    ("maxima.param invalid: reported as parameters.W missing", _with("maxima", outputs__maxima__param=""), None,
     "outputs.maxima.param"),
    ("record with a BOM and no header: first row skipped", None, None, None),
]


@pytest.mark.parametrize("label, spec, record, word", [r for r in REGRESSIONS if r[1] is not None],
                         ids=[r[0] for r in REGRESSIONS if r[1] is not None])
def test_regression(label, spec, record, word):
    rc, stdout, err, out, _ = run_spec(toml_dumps(spec), {"rec.csv": record} if record is not None else None)
    assert_refused(rc, stdout, err, out, word)


def test_regression_bom_first_row_is_data():
    path = new_dir() / "r.csv"
    path.write_bytes("\ufeff0.0,0.0\n1.0,1.0\n".encode("utf-8"))  # was: 1 sample (the BOM row taken as a header)
    rec = read_record(path)
    assert rec.t.tolist() == [0.0, 1.0] and rec.a.tolist() == [0.0, 1.0]


def test_regression_sidecar_structures():
    # were AttributeError tracebacks: spec or files of the wrong type; os.path.exists(int) treated
    # the record "file" 3 as a file descriptor
    for obj in ({"spec": 1, "files": {}}, {"spec": {}, "files": []}, {"spec": {}, "files": {"a": 1}},
                {"spec": {"excitation": {"kind": "record", "file": 1}}, "files": {}}):
        d = new_dir()
        (d / "s.json").write_text(json.dumps(obj))
        rc, stdout, err = run(["reference", "--from-sidecar", d / "s.json", "--out", d / "out"])
        assert_refused(rc, stdout, err, d / "out", "--from-sidecar" if "kind" not in json.dumps(obj) else "excitation.file")


def test_computed_nan_is_refused_not_written(monkeypatch):
    """The last guard: a NaN that passed every check (here injected into the computed columns) is
    refused with the column named, and nothing is written."""
    real = reference._compute

    def with_nan(res):
        files, info = real(res)
        kind, suffix, cols = files[0]
        cols[1].values[3] = np.nan
        return files, info

    monkeypatch.setattr(reference.io, "_compute", with_nan)
    rc, stdout, err, out, _ = run_spec(toml_dumps(BASES["potential"]))
    assert_refused(rc, stdout, err, out, "tip_displacement_dimensionless is not finite at t = 1.5")


def test_viscous_kernel_infinity_at_t0_is_still_written(tmp_path):
    # the documented exception of the guard: the viscous C_m^n(t) is infinite at t = 0
    spec = {"name": "k", "fluid": "viscous", "parameters": {"alpha": 2.0, "gamma": 0.2, "beta": 1000.0},
            "time": {"values": [0.0, 1.0]}, "outputs": {"kernels": ["C"]}, "numerics": {"N": 1}}
    reference.generate(spec, tmp_path)
    d = np.genfromtxt(tmp_path / "k_histories.csv", delimiter=",", names=True)
    assert np.isposinf(d["C1_1_dimensionless"][0]) and np.isfinite(d["C1_1_dimensionless"][1])


def teardown_module():
    shutil.rmtree(ROOT, ignore_errors=True)
    if FIELD_COUNTS:
        print("\nexamples per bad field:", json.dumps(dict(sorted(FIELD_COUNTS.items()))))
