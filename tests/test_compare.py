"""``python -m fsilib compare`` (fsilib.compare): a results file against a reference at its own times.

Expected values come from the known perturbation of a history (a scale (1 + eps), a time shift
delta, a time scale (1 + kappa), noise of a given RMS with a fixed seed), from the CSV's exact
round trip of repr(float) (a dataset against itself), from hand conversions of Eqs. (3), (16),
(17), and from a second method (the coupled frequency of fsilib.modal against the crossings).
"""
from __future__ import annotations

import copy
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fsilib import compare, reference
from fsilib.__main__ import main

ROOT = Path(__file__).resolve().parent.parent
CASE = "validation-potential"
T = np.linspace(0.0, 20.0, 2001)  # the case's [time] grid
DT = T[1]


def _compare_json(capsys, *argv):
    assert main(["compare", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _dataset(tmp_path, case, capsys):
    """The case's dataset via the command line: its histories CSV split into text columns."""
    out = tmp_path / "ds"
    assert main(["reference", "--case", case, "--out", str(out)]) == 0
    capsys.readouterr()  # the paths it printed
    lines = (out / f"{case}_histories.csv").read_text().splitlines()
    return [line.split(",") for line in lines]


def _columns(tmp_path, rows, names, fname="results.csv"):
    """A results file of the dataset's columns ``names``, cells copied as text (no float round trip)."""
    idx = [rows[0].index(n) for n in names]
    path = tmp_path / fname
    path.write_text("\n".join(",".join(r[i] for i in idx) for r in rows) + "\n")
    return path


def _write(path, t, v, name="tip_displacement_dimensionless", tname="t_dimensionless"):
    with open(path, "w") as fh:
        fh.write(f"{tname},{name}\n")
        for a, b in zip(t, v):
            fh.write(f"{float(a)!r},{float(b)!r}\n")
    return path


def _reference_at(times, quantity="tip_displacement", case=CASE):
    """The case's reference values at arbitrary times (a spec with time.values), dimensionless."""
    spec = copy.deepcopy(reference.CASES[case])
    spec["time"] = {"values": [float(x) for x in times]}
    spec["outputs"] = {quantity: True}
    files, _ = reference._compute(reference.resolve(spec))
    return np.asarray({c.name: c for c in files[0][2]}[f"{compare.QUANTITIES[quantity]}_dimensionless"].values, float)


# ---------------------------------------------------------------------------------------------
# a dataset against itself
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["validation-potential", "validation-viscous-beta1000"])
def test_own_dataset_errors_at_rounding_level_and_json_keys(case, tmp_path, capsys):
    rows = _dataset(tmp_path, case, capsys)
    for col in ("tip_displacement_dimensionless", "tip_absolute_acceleration_dimensionless"):
        path = _columns(tmp_path, rows, ["t_dimensionless", col])
        rep = _compare_json(capsys, "--case", case, "--against", str(path))
        f = rep["figures"]
        # repr(float) round-trips exactly and the reference is recomputed at the same doubles: the
        # figures are at most the rounding of one double (2^-53 relative)
        for k in ("max_rel_error", "l2_rel_error", "peak_rel_error", "frequency_error"):
            assert abs(f[k]["value"]) <= 2.0**-53, (col, k, f[k])
            assert f[k]["above_reference_accuracy"] is False
        assert abs(f["peak_time_error"]["value"]) <= 2.0**-53 * 20 and f["zero_crossing_shift"]["value"] == 0.0
        assert rep["verdict"] == "within the reference's accuracy" and rep["above"] == []
        assert rep["points_above_error_estimate"] == 0
        # the documented keys, and units for every figure
        for k in ("case", "source", "fluid", "quantity", "column", "against", "points", "t_first", "t_last", "window",
                  "N", "method", "units", "figures", "points_above_error_estimate", "peak", "first_mode", "verdict",
                  "above", "figure"):
            assert k in rep, k
        assert rep["units"]["time"] == "dimensionless" and rep["units"]["value"] == "dimensionless"
        assert set(compare.FIGURE_LABELS) == set(f) and all(rep["units"][k] == f[k]["unit"] for k in f)
        assert rep["points"] == len(rows) - 1 and rep["column"] == col and rep["figure"] is None
        assert rep["source"] == {"case": case} and rep["window"] == {"t_max": 20.0}


def test_own_si_dataset_within_the_rounding_of_the_times(tmp_path, capsys):
    rows = _dataset(tmp_path, CASE, capsys)
    path = _columns(tmp_path, rows, ["t_s", "tip_displacement_m"])
    rep = _compare_json(capsys, "--case", CASE, "--against", str(path))
    assert rep["units"] == dict(rep["units"], time="s", value="m")
    # t_s = t/omega_i and back t_s*omega_i move t by at most 2 ulp(20): the values move by at most
    # that times max|dx/dt| (bounded by the dataset's own differences, x 2 for the curvature)
    data = np.array([[float(c) for c in r] for r in rows[1:]])
    x = data[:, rows[0].index("tip_displacement_m")]
    slope = 2 * np.max(np.abs(np.diff(x))) / (DT / 1e4)
    bound = 2 * np.spacing(20.0) / 1e4 * slope / np.max(np.abs(x)) + 4 * 2.0**-53
    assert rep["figures"]["max_rel_error"]["value"] <= bound
    assert rep["figures"]["max_rel_error"]["above_reference_accuracy"] is False
    # the SI error estimate is the dimensionless one x U_i/omega_i = 2e-5 m (Table 1a)
    e_si = data[:, rows[0].index("tip_displacement_error_estimate_m")]
    assert math.isclose(rep["figures"]["max_abs_error"]["reference_error_estimate"], np.max(e_si), rel_tol=1e-12)


# ---------------------------------------------------------------------------------------------
# known perturbations
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def potential_r():
    return _reference_at(T)


def test_scale_error_recovered(potential_r, tmp_path):
    eps = 1e-3
    rep = compare.compare(reference.CASES[CASE], _write(tmp_path / "s.csv", T, (1 + eps) * potential_r)).report
    f = rep["figures"]
    for k in ("max_rel_error", "l2_rel_error", "peak_rel_error"):
        assert abs(f[k]["value"] - eps) <= 1e-6 * eps, (k, f[k])
        assert f[k]["above_reference_accuracy"] is True
    assert abs(f["peak_time_error"]["value"]) <= 1e-12 and f["frequency_error"]["value"] == 0.0
    assert rep["verdict"] == "differs from the reference above its accuracy"


@pytest.mark.parametrize("quantity, tol", [("tip_displacement", 0.01), ("tip_acceleration", 0.1)])
def test_time_shift_recovered(quantity, tol, tmp_path):
    """u(t) = r(t - delta), r = 0 before t = 0 (from rest): the peak moves by delta, within a fraction of
    the step (the 3-point vertex's bias, larger for the acceleration's sharper peak), the crossings too."""
    delta = 0.3 * DT
    ts = T - delta
    u = np.zeros_like(T)
    u[ts >= 0] = _reference_at(ts[ts >= 0], quantity)
    name = f"{compare.QUANTITIES[quantity]}_dimensionless"
    f = compare.compare(reference.CASES[CASE], _write(tmp_path / "d.csv", T, u, name)).report["figures"]
    assert abs(f["peak_time_error"]["value"] - delta) <= tol * DT
    assert abs(f["zero_crossing_shift"]["value"] - delta) <= tol * delta
    assert abs(f["frequency_error"]["value"]) <= 1e-5
    assert f["peak_time_error"]["above_reference_accuracy"] is True


def test_time_scale_gives_the_frequency_error(tmp_path):
    """u(t) = r((1 + kappa) t): every frequency, the first coupled mode's included, is (1 + kappa) times."""
    kappa = 1e-2
    u = _reference_at((1 + kappa) * T)
    rep = compare.compare(reference.CASES[CASE], _write(tmp_path / "k.csv", T, u)).report
    assert abs(rep["figures"]["frequency_error"]["value"] - kappa) <= 1e-4 * kappa
    fm = rep["first_mode"]
    assert abs(fm["user_frequency"] / fm["reference_frequency"] - (1 + kappa)) <= 1e-4 * kappa


def test_noise_rms_recovered_by_the_l2_error(potential_r, tmp_path):
    eta = 1e-3
    rng = np.random.default_rng(20261220)
    noise = eta * np.sqrt(np.mean(potential_r**2)) * rng.standard_normal(T.size)
    f = compare.compare(reference.CASES[CASE], _write(tmp_path / "n.csv", T, potential_r + noise)).report["figures"]
    # ||noise|| / ||r|| = eta ||z|| / sqrt(n): its relative spread is 1/sqrt(2n) (chi distribution); 4 sigma
    assert abs(f["l2_rel_error"]["value"] - eta) <= 4 / math.sqrt(2 * T.size) * eta


def test_crossing_frequency_is_the_first_coupled_mode(potential_r, tmp_path):
    """Second method: Omega_1 of the coupled modal eigenproblem (fsilib.modal) against pi / mean
    half-period of the reference's crossings after the shock (mode 2 enters x(1, t) ~ 1/Omega_2^2)."""
    from fsilib.fluids import Potential
    from fsilib.modal import ModalSolution

    rep = compare.compare(reference.CASES[CASE], _write(tmp_path / "r.csv", T, potential_r)).report
    p = reference.resolve(reference.CASES[CASE]).params
    Omega1 = float(ModalSolution(Potential(p["alpha"], p["gamma"]), 6, p["W"], p["M"]).coupled_frequencies[0])
    assert rep["first_mode"]["crossings"] >= 10
    assert abs(rep["first_mode"]["reference_frequency"] / Omega1 - 1) <= 1e-3


# ---------------------------------------------------------------------------------------------
# the validation cases
# ---------------------------------------------------------------------------------------------
def test_validation_cases_listed_with_their_si_definition_and_hand_conversions(capsys):
    assert main(["reference", "--list"]) == 0
    listed = capsys.readouterr().out
    fluids = set()
    for name, spec in compare.VALIDATION_CASES.items():
        line = next(x for x in listed.splitlines() if x.startswith(name + ":"))
        d = spec["dimensional"]
        for k in ("R1", "L", "E", "rho_s", "rho_f", "omega_i") + (("R2",) if spec["fluid"] != "vacuo" else ()):
            assert f"{k} = {d[k]:g}" in line, (name, k)
        for k in ("nu", "c_f"):
            if k in d:
                assert f"{k} = {d[k]:g}" in line, (name, k)
        assert "peak base acceleration 1000 m/s^2" in line and "Difficulty:" in line
        fluids.add(spec["fluid"])
        p = reference.resolve(spec).params
        # Eqs. 3, 16, 17 by hand: I/S = R1^2/4 for a solid rod
        W = math.sqrt(d["E"] * d["R1"] ** 2 / (4 * d["rho_s"] * d["L"] ** 4)) / d["omega_i"]
        assert math.isclose(p["W"], W, rel_tol=1e-14) and math.isclose(p["M"], d["rho_f"] / d["rho_s"], rel_tol=1e-15)
        if "beta" in p:
            assert math.isclose(p["beta"], d["R1"] ** 2 * d["omega_i"] / d["nu"], rel_tol=1e-14)
        if "Omega" in p:
            Om = d["R1"] * d["omega_i"] / d["c_f"]
            assert math.isclose(p["Omega"], Om, rel_tol=1e-14)
            # reflections from the outer wall inside the window: round trip 2 Omega (alpha - 1)
            assert 2 * Om * (d["R2"] / d["R1"] - 1) * 5 < spec["time"]["t_max"]
    assert fluids == {"vacuo", "potential", "viscous", "acoustic"}


def test_acoustic_case_against_its_own_dataset(tmp_path, capsys):
    rows = _dataset(tmp_path, "validation-acoustic-Omega1", capsys)
    path = _columns(tmp_path, rows, ["t_dimensionless", "tip_absolute_acceleration_dimensionless"])
    rep = _compare_json(capsys, "--case", "validation-acoustic-Omega1", "--against", str(path), "--out", str(tmp_path / "fig"))
    assert rep["figures"]["max_rel_error"]["value"] == 0.0 and rep["verdict"] == "within the reference's accuracy"
    assert rep["first_mode"]["events"] == "zero crossings" and rep["figures"]["frequency_error"]["value"] == 0.0
    png = Path(rep["figure"])
    assert png.parent == tmp_path / "fig" and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert os.listdir(tmp_path / "fig") == [png.name]  # no temporary left
    # the displacement's free vibration after the shock crosses zero too rarely before t = 12: extrema
    path = _columns(tmp_path, rows, ["t_dimensionless", "tip_displacement_dimensionless"], "x.csv")
    rep = _compare_json(capsys, "--case", "validation-acoustic-Omega1", "--against", str(path))
    assert rep["first_mode"]["events"] == "extrema" and rep["first_mode"]["crossings"] >= compare.MIN_CROSSINGS
    assert rep["figures"]["max_rel_error"]["value"] == 0.0 and rep["figures"]["frequency_error"]["value"] == 0.0


# ---------------------------------------------------------------------------------------------
# bad input: exit 2, one line naming the file, the line and the column; nothing written
# ---------------------------------------------------------------------------------------------
GOOD = "t_dimensionless,tip_displacement_dimensionless\n0.0,0.0\n0.5,0.01\n1.0,0.02\n"
BAD = [
    ("unsorted", GOOD + "0.9,0.0\n", "line 5, column 1"),
    ("repeated", GOOD + "1.0,0.0\n", "line 5, column 1"),
    ("negative", "t_dimensionless,tip_displacement_dimensionless\n-0.1,0.0\n0.5,0.01\n1.0,0.02\n", "line 2, column 1"),
    ("beyond", GOOD + "20.5,0.0\n", "line 5, column 1"),
    ("beyond-si", "t_s,tip_displacement_m\n0,0\n1e-4,0\n2.1e-3,0\n", "line 4, column 1"),
    ("nan", GOOD + "2.0,nan\n", "line 5, column 2"),
    ("inf", GOOD + "inf,0.0\n", "line 5, column 1"),
    ("non-numeric", GOOD + "2.0,0.0x\n", "line 5, column 2"),
    ("underscore", GOOD + "2.0,1_0\n", "line 5, column 2"),
    ("overflow", GOOD + "2.0,1e400\n", "line 5, column 2"),
    ("empty-cell", GOOD + "2.0,\n", "line 5, column 2"),
    ("missing-column", "t_dimensionless\n0.0\n0.5\n1.0\n", "line 1, column 2"),
    ("extra-column", "t_dimensionless,tip_displacement_dimensionless,x\n0,0,0\n", "line 1, column 3"),
    ("short-row", GOOD + "2.0\n", "line 5, column 2"),
    ("time-unit", GOOD.replace("t_dimensionless", "t_ms"), "line 1, column 1"),
    ("not-time", GOOD.replace("t_dimensionless", "time"), "line 1, column 1"),
    ("value-unit", GOOD.replace("displacement_dimensionless", "displacement_mm"), "line 1, column 2"),
    ("unknown-quantity", GOOD.replace("tip_displacement", "tip_velocity"), "line 1, column 2"),
    ("relative-acceleration", GOOD.replace("tip_displacement", "tip_acceleration"), "line 1, column 2"),
    ("mixed-units", GOOD.replace("t_dimensionless", "t_s"), "line 1, column 2"),
    ("empty", "", "line 1, column 1"),
    ("header-only", "t_dimensionless,tip_displacement_dimensionless\n", "line 2, column 1"),
    ("too-few", "t_dimensionless,tip_displacement_dimensionless\n0.0,0.0\n0.5,0.1\n", "line 4, column 1"),
    ("blank-line", "t_dimensionless,tip_displacement_dimensionless\n0.0,0.0\n\n1.0,0.02\n", "line 3, column 2"),
]


@pytest.mark.parametrize("text, where", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_results_file_exit_2_one_line_naming_file_line_column(text, where, tmp_path, capsys):
    path = tmp_path / "bad results.csv"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["compare", "--case", CASE, "--against", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr()
    assert err.out == "" and err.err.count("\n") == 1 and "Traceback" not in err.err
    assert repr(str(path)) in err.err and where in err.err, err.err
    assert "np." not in err.err  # numbers printed as Python floats
    assert not out.exists()


@pytest.mark.parametrize("argv, words", [
    (["--case", "fig2-potential", "--against", "SI"], ("line 1, column 1", "[dimensional]")),
    (["--case", CASE, "--against", "H", "--quantity", "tip_displacement"], ("line 1, column 2", "--quantity")),
    (["--case", CASE, "--against", "H7"], ("--quantity H7", "numerics.N = 6")),
    (["--case", "fig7a-potential", "--against", "GOOD"], ("no time window",)),
    (["--case", "fig99", "--against", "GOOD"], ("--case 'fig99'",)),
    (["--case", CASE, "--against", "GOOD", "--quantity", "velocity"], ("--quantity 'velocity'",)),
])
def test_bad_requests_exit_2_one_line(argv, words, tmp_path, capsys):
    files = {"SI": "t_s,tip_displacement_m\n0,0\n1e-5,0\n2e-5,0\n", "GOOD": GOOD,
             "H": "t_dimensionless,H1_dimensionless\n0,0\n1,0\n2,0\n", "H7": "t_dimensionless,H7_dimensionless\n0,0\n1,0\n2,0\n"}
    argv = [str(_write_text(tmp_path / f"{a}.csv", files[a])) if a in files else a for a in argv]
    assert main(["compare", *argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and all(w in err for w in words), err
    assert not (tmp_path / "out").exists()


def _write_text(path, text):
    path.write_text(text)
    return path


def test_command_line_real_exit_code_and_text_report(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    bad = _write_text(tmp_path / "r.csv", GOOD + "0.9,0\n")
    p = subprocess.run([sys.executable, "-m", "fsilib", "compare", "--case", CASE, "--against", str(bad)], cwd=ROOT,
                       env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stdout == "" and p.stderr.count("\n") == 1 and "line 5, column 1" in p.stderr
    good = _write(tmp_path / "g.csv", T[:50], np.zeros(50))
    p = subprocess.run([sys.executable, "-m", "fsilib", "compare", "--case", CASE, "--against", str(good)], cwd=ROOT,
                       env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "verdict: differs from the reference above its accuracy" in p.stdout
    assert "paired zero crossings" in p.stdout  # the window of 0.49 ends before the shock does


def test_pointwise_verdict_against_the_error_bar(tmp_path, capsys):
    """Within the dataset's own error bar (r + e/2, rounding of r ~ 1e-17 << e/2 ~ 1e-15) the verdict is
    'within'; one point moved by 2 e is outside it, and only that one."""
    rows = _dataset(tmp_path, CASE, capsys)
    h = rows[0]
    data = np.array([[float(c) for c in r] for r in rows[1:]])
    t = data[:, h.index("t_dimensionless")]
    r = data[:, h.index("tip_displacement_dimensionless")]
    e = data[:, h.index("tip_displacement_error_estimate_dimensionless")]
    rep = compare.compare(reference.CASES[CASE], _write(tmp_path / "in.csv", t, r + e / 2)).report
    assert rep["points_above_error_estimate"] == 0
    assert not rep["figures"]["max_abs_error"]["above_reference_accuracy"]
    k = 1234
    u = r.copy()
    u[k] += 2 * e[k]
    rep = compare.compare(reference.CASES[CASE], _write(tmp_path / "out.csv", t, u)).report
    assert rep["points_above_error_estimate"] == 1 and rep["figures"]["max_abs_error"]["above_reference_accuracy"]


VACUO_SI = """
name = "rod-vacuo-si"
fluid = "vacuo"
[dimensional]
R1 = "10 mm"
L = "50 mm"
E = "200 GPa"
rho_s = 8000.0
rho_f = 1000.0
omega_i = "10000 rad/s"
[excitation]
kind = "sine-shock"
peak_acceleration = 1000.0
[time]
t_max = 20.0
points = 11
[outputs]
tip_displacement = true
[numerics]
N = 6
"""


def test_spec_si_against_the_in_vacuo_closed_form(tmp_path, capsys):
    """Second method: in vacuo x_n'' + omega_n^2 x_n = -phi_n^0 x_i'' (Eq. 40 without fluid), x_i'' = sin(t)/2
    on [0, 2 pi] (Eq. 63) gives x_n = g_n(t) - g_n(t - 2 pi) u(t - 2 pi), g_n = -phi_n^0 (sin t - sin(omega_n t)/omega_n)
    / (2 (omega_n^2 - 1)); tip x(1, t) = sum phi_n(1) x_n (Eq. 41); SI by Table 1(a): t / omega_i, x U_i/omega_i
    with U_i = 2 a_peak / omega_i. Only the spec's window (t_max = 20) matters, not its 11 points."""
    from fsilib import beam

    spec = tmp_path / "vacuo.toml"
    spec.write_text(VACUO_SI)
    omega_i, a_peak = 1e4, 1000.0
    U = 2 * a_peak / omega_i
    t_s = np.linspace(0.0, 20.0 / omega_i, 1501)
    t = t_s * omega_i  # the dimensionless times compare uses
    om = beam.frequencies(6, 1.0)  # W = sqrt(E R1^2/(4 rho_s L^4))/omega_i = 1 exactly for these numbers
    phi0, tip = beam.phi0(6), np.array([beam.mode_shape(n, 1.0) for n in range(1, 7)])

    def g(tt):
        tt = np.asarray(tt)[:, None]
        return -phi0 * (np.sin(tt) - np.sin(om * tt) / om) / (2 * (om**2 - 1))

    late = t > 2 * np.pi
    x = g(t)
    x[late] -= g(t[late] - 2 * np.pi)
    path = _write(tmp_path / "si.csv", t_s, (x @ tip) * U / omega_i, "tip_displacement_m", "t_s")
    rep = _compare_json(capsys, "--spec", str(spec), "--against", str(path))
    assert rep["units"]["time"] == "s" and rep["units"]["value"] == "m" and rep["case"] == "rod-vacuo-si"
    # the closed form's own rounding: sin(omega_6 t) at omega_6 t <= 6e3 rad, ~1e-12 of its term
    assert rep["figures"]["max_rel_error"]["value"] < 1e-12
    assert abs(rep["figures"]["frequency_error"]["value"]) < 1e-10
    # in vacuo the first coupled mode is omega_1 = W lambda_1^2, here in rad/s
    assert rep["first_mode"]["reference_frequency"] == pytest.approx(om[0] * omega_i, rel=1e-3)


def test_response_function_column_of_a_dataset(tmp_path, capsys):
    """H_2 (Eq. 42) of fig2-potential against its own dataset: zero; crossings counted from t = 0 (impulse)."""
    rows = _dataset(tmp_path, "fig2-potential", capsys)
    path = _columns(tmp_path, rows, ["t_dimensionless", "H2_dimensionless"])
    rep = _compare_json(capsys, "--case", "fig2-potential", "--against", str(path), "--quantity", "H2")
    assert rep["quantity"] == "H2" and rep["figures"]["max_rel_error"]["value"] == 0.0
    assert rep["first_mode"]["t_from"] == 0.0 and rep["first_mode"]["crossings"] >= MIN_H_CROSSINGS


#: H_2 oscillates mostly at Omega_2 ~ 21 over 0 <= t <= 30: far more than 100 crossings
MIN_H_CROSSINGS = 100


def test_values_near_the_double_range_give_strict_json(tmp_path, capsys):
    path = _write_text(tmp_path / "huge.csv", "t_dimensionless,tip_displacement_dimensionless\n0,0\n1,1.7e308\n"
                                              "2,-1.7e308\n3,1.7e308\n")
    assert main(["compare", "--case", CASE, "--against", str(path), "--json"]) == 0
    out = capsys.readouterr()

    def refuse(name):
        raise AssertionError(f"{name} in the JSON")

    rep = json.loads(out.out, parse_constant=refuse)
    assert rep["figures"]["max_abs_error"]["value"] == 1.7e308 and rep["figures"]["l2_rel_error"]["value"] is None
    assert "double precision" in rep["figures"]["l2_rel_error"]["why"] and out.err == ""
