"""Reference data: fsilib.reference, fsilib.records and ``python -m fsilib reference``.

Expected values come from closed forms (H_n in vacuo, the sine-shock modal solution, hand
conversions of Eqs. 3, 16, 17), from a second method (modal closed form vs Laplace inversion,
double vs 30 digits, field at z = 1 vs the tip history) or from the interpolation asymptotics
(the mean error of linear interpolation of ½ sin t is −h²/12 times the signal).
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fsilib import beam, cases, reference
from fsilib.__main__ import main
from fsilib.records import make_record, read_record, record_response

ROOT = Path(__file__).resolve().parent.parent


def _cli(*argv, cwd=ROOT):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "fsilib", "reference", *argv], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def _sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _write(path, text):
    Path(path).write_text(text)
    return str(path)


SMALL_VISCOUS = """
name = "small"
fluid = "viscous"
[parameters]
W = 0.3
M = 0.125
alpha = 2.0
gamma = 0.2
beta = 1000.0
[time]
t_max = 10.0
points = 201
[outputs]
tip_displacement = true
tip_acceleration = true
response_functions = true
field = { z = [0.0, 0.5, 1.0] }
[numerics]
N = 4
"""


# ---------------------------------------------------------------------------------------------
# catalogue
# ---------------------------------------------------------------------------------------------
def test_catalogue_names_and_parameters_come_from_cases():
    for name in ("fig2-potential", "fig2-vacuo", "fig2b-viscous-beta1000", "fig5a-alpha2", "fig5a-alpha1.5",
                 "fig6a-Omega0.05", "fig7a-potential", "fig9b-alpha1.5"):
        assert name in reference.CASES, name
    for name, spec in reference.CASES.items():  # every case resolves (acoustic ones included)
        res = reference.resolve(spec)
        assert res.name == name
    assert reference.CASES["fig2-potential"]["parameters"] == cases.FIG2
    assert reference.CASES["fig9b-alpha1.5"]["parameters"]["alpha"] == 1.5
    assert reference.CASES["fig6a-Omega0.05"]["parameters"]["Omega"] == 0.05


# ---------------------------------------------------------------------------------------------
# dimensional conversion (Eqs. 3, 16, 17) against hand computations
# ---------------------------------------------------------------------------------------------
def test_dimensional_conversion_by_hand():
    dim = dict(R1=0.01, R2=0.02, L=0.1, E=2.0e11, rho_s=7800.0, rho_f=1000.0, nu=1e-6, omega_i=2000.0, c_f=1500.0)
    # solid rod: I/S = R1²/4, so W = sqrt(E R1²/(4 rho_s L⁴))/omega_i = sqrt(2e7/3.12)/2000 = 2531.848.../2000
    p, derived = reference.dimensionless_parameters(dim, "viscous")
    assert p["W"] == pytest.approx(1.2659242, rel=1e-7)
    assert p["M"] == pytest.approx(1000 / 7800, rel=1e-15)
    assert p["alpha"] == pytest.approx(2.0) and p["gamma"] == pytest.approx(0.1)
    assert p["beta"] == pytest.approx(2.0e5, rel=1e-14)           # 1e-4 * 2000 / 1e-6
    assert "Omega" not in p
    p2, _ = reference.dimensionless_parameters(dim, "acoustic")
    assert p2["Omega"] == pytest.approx(0.01 * 2000 / 1500, rel=1e-15)  # 1/75
    assert derived["I_m4"] == pytest.approx(math.pi * 1e-8 / 4)
    # a given I (hollow tube, inner radius 5 mm) scales W by sqrt(I / I_solid) = sqrt(1 - 0.5**4)
    p3, _ = reference.dimensionless_parameters(dict(dim, I=math.pi * (0.01**4 - 0.005**4) / 4), "viscous")
    assert p3["W"] / p["W"] == pytest.approx(math.sqrt(1 - 0.5**4), rel=1e-14)
    # Fig. 10's data: R1 = 0.2 m, nu = 1e-6, c_f = 1500 at omega_i = 50/s: beta = 2e6, Omega = 1/150
    f10 = dict(dim, R1=0.2, R2=0.4, L=1.0, omega_i=50.0, **{k: cases.FIG10_SI[k] for k in ("nu", "c_f")})
    assert reference.dimensionless_parameters(f10, "viscous")[0]["beta"] == pytest.approx(2.0e6, rel=1e-14)
    assert reference.dimensionless_parameters(f10, "acoustic")[0]["Omega"] == pytest.approx(1 / 150, rel=1e-14)


def test_example_specs_resolve():
    for f in sorted((ROOT / "examples").glob("*.toml")):
        reference.resolve(reference.load_spec(f))
    res = reference.resolve(reference.load_spec(ROOT / "examples" / "steel_rod_in_water.toml"))
    assert res.params["W"] == pytest.approx(1.2659242, rel=1e-7)


# ---------------------------------------------------------------------------------------------
# CLI: a case, provenance, byte identity, --from-sidecar
# ---------------------------------------------------------------------------------------------
def test_case_vacuo_closed_form_sha256_and_from_sidecar(tmp_path):
    out = tmp_path / "a"
    r = _cli("--case", "fig2-vacuo", "--out", str(out))
    assert r.returncode == 0, r.stderr
    side = json.loads((out / "fig2-vacuo.json").read_text())
    # sha256 and sizes of every data file
    for f, meta in side["files"].items():
        assert _sha(out / f) == meta["sha256"] and (out / f).stat().st_size == meta["bytes"]
    # in vacuo H_n(t) = −φ_n⁰ sin(ω_n t)/ω_n (paper, §4.2): the CSV against the closed form
    d = np.genfromtxt(out / "fig2-vacuo_histories.csv", delimiter=",", names=True)
    t = d["t_dimensionless"]
    assert t[0] == 0 and t[-1] == 30 and t.size == 1201
    om, phi0 = beam.frequencies(6, 1.0), beam.phi0(6)
    for n in range(6):
        exact = -phi0[n] * np.sin(om[n] * t) / om[n]
        assert np.max(np.abs(d[f"H{n + 1}_dimensionless"] - exact)) < 1e-13
    # provenance
    assert side["fsilib_version"] and side["date_utc"].endswith("+00:00")
    git = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    if git.returncode == 0:
        assert side["git"]["commit"] == git.stdout.strip() and isinstance(side["git"]["dirty"], bool)
    assert side["command_line"][3:5] == ["reference", "--case"] and side["numerics"]["N"] == 6
    assert side["numerics"]["method"] == "modal" and side["parameters"]["dimensionless"] == {"W": 1.0, "M": 0.125}
    # the per-column maxima of the sidecar are the maxima of the error columns
    assert side["error_estimates"]["per_column"]["fig2-vacuo_histories.csv:H1_dimensionless"] == \
        pytest.approx(np.max(d["H1_error_estimate_dimensionless"]), rel=1e-15)
    assert not [p for p in os.listdir(out) if p.endswith(".tmp")]
    # re-run from the sidecar: byte-identical data files, exit 0
    r2 = _cli("--from-sidecar", str(out / "fig2-vacuo.json"), "--out", str(tmp_path / "b"))
    assert r2.returncode == 0, r2.stderr
    assert r2.stdout.count("identical") == len(side["files"])
    for f in side["files"]:
        assert (tmp_path / "b" / f).read_bytes() == (out / f).read_bytes()
    # a sidecar whose checksum does not match the re-run is reported (exit 1)
    side["files"]["fig2-vacuo_histories.csv"]["sha256"] = "0" * 64
    bad = _write(tmp_path / "tampered.json", json.dumps(side))
    r3 = _cli("--from-sidecar", bad, "--out", str(tmp_path / "c"))
    assert r3.returncode == 1 and "DIFFERS" in r3.stdout


def test_same_inputs_byte_identical_and_sidecar_round_trip(tmp_path):
    spec = _write(tmp_path / "small.toml", SMALL_VISCOUS)
    s1 = reference.generate(reference.load_spec(spec), tmp_path / "one")
    s2 = reference.generate(reference.load_spec(spec), tmp_path / "two")
    assert set(s1["files"]) == {"small_histories.csv", "small_field.nc", "small.columns.txt"}
    for f in s1["files"]:
        assert (tmp_path / "one" / f).read_bytes() == (tmp_path / "two" / f).read_bytes()
        assert s1["files"][f]["sha256"] == s2["files"][f]["sha256"] == _sha(tmp_path / "one" / f)
    # the sidecar on disk holds the spec: resolving it again gives the same parameters and grid
    side = json.loads((tmp_path / "one" / "small.json").read_text())
    again = reference.resolve(side["spec"])
    assert again.params == s1["parameters"]["dimensionless"] and again.N == 4
    assert side["numerics"]["Q"] >= 1 and side["numerics"]["method"] == "dehoog"
    new, same = reference.regenerate(tmp_path / "one" / "small.json", tmp_path / "three")
    assert all(same.values()) and len(same) == 3
    # two computation paths: the NetCDF field at z = 1 (inversion of the modal coefficients) and
    # the tip history (inversion of the tip transform) agree within their error estimates
    import xarray as xr

    d = np.genfromtxt(tmp_path / "one" / "small_histories.csv", delimiter=",", names=True)
    with xr.open_dataset(tmp_path / "one" / "small_field.nc", engine="scipy") as ds:
        x1 = ds["x"].sel(z=1.0).values
        e1 = ds["x_error_estimate"].sel(z=1.0).values
        assert ds["x"].attrs["units"] == "1" and np.max(np.abs(ds["x"].sel(z=0.0).values)) < 1e-15  # clamped end (φ_n(0) = 0 to rounding)
    diff = np.abs(x1 - d["tip_displacement_dimensionless"])
    assert np.all(diff <= e1 + d["tip_displacement_error_estimate_dimensionless"] + 1e-15)
    assert np.max(np.abs(x1)) > 1e-2  # not a trivially zero history


def test_high_precision_agrees_with_double(tmp_path):
    spec = reference.load_spec(ROOT / "examples" / "potential_30digits.toml")
    reference.generate(spec, tmp_path / "hp")
    spec_d = dict(spec, name="dbl", numerics={"N": 6, "precision": "double"})
    reference.generate(spec_d, tmp_path / "dbl")
    import csv

    rows_hp = list(csv.DictReader(open(tmp_path / "hp" / "potential-30digits_histories.csv")))
    rows_d = list(csv.DictReader(open(tmp_path / "dbl" / "dbl_histories.csv")))
    for col in ("tip_displacement", "tip_absolute_acceleration", "H1", "H6"):
        for a, b in zip(rows_hp, rows_d):
            hp, dv = a[col + "_dimensionless"], float(b[col + "_dimensionless"])
            e_hp, e_d = float(a[col + "_error_estimate_dimensionless"]), float(b[col + "_error_estimate_dimensionless"])
            assert e_hp < 1e-25 and abs(float(hp) - dv) <= e_d + 1e-17
            if float(hp) != 0:
                assert len(hp.replace("-", "").replace(".", "").split("e")[0].lstrip("0")) >= 28  # all digits written


# ---------------------------------------------------------------------------------------------
# records (Eq. 42 convolution)
# ---------------------------------------------------------------------------------------------
def _sine_record(K):
    tk = np.linspace(0.0, 2 * np.pi, K + 1)
    return make_record(tk, 0.5 * np.sin(tk)), tk[1]


def test_record_sampled_sine_shock_converges_like_h2_with_the_interpolation_constant():
    from fsilib.excitations import SineShock
    from fsilib.fluids import Potential
    from fsilib.modal import ModalSolution

    p = cases.FIG2
    fluid = Potential(p["alpha"], p["gamma"])
    sol, exc = ModalSolution(fluid, 6, p["W"], p["M"]), SineShock()
    errs, hs = [], []
    for K in (32, 64, 128, 256):
        rec, h = _sine_record(K)
        t = np.arange(int(20 / h) + 1) * h
        x, xe = record_response(fluid, 6, p["W"], p["M"], rec, t).tip_displacement()
        exact = sol.tip(sol.modal_response(exc, t, 0))
        errs.append(np.max(np.abs(x - exact)))
        hs.append(h)
        assert np.max(xe) < 1e-11  # the numerical step itself is exact for the interpolant
        if K >= 128:
            # linear interpolation of a = ½ sin t errs by −(h²/12) a'' = (h²/12) a on average over
            # each interval, so the interpolant is a (1 − h²/12) to leading order: x_h ≈ x (1 − h²/12)
            assert np.max(np.abs((x - exact) / h**2 + exact / 12)) < 0.01 * np.max(np.abs(exact)) / 12
    slopes = np.diff(np.log(errs)) / np.diff(np.log(hs))
    assert np.all(np.abs(slopes - 2) < 0.05), slopes


def test_record_viscous_matches_inverted_sine_shock_to_h2():
    from fsilib.fluids import Viscous
    from fsilib.responses import InvertedSolution

    p = cases.FIG2
    fluid = Viscous(p["alpha"], p["gamma"], 1000.0)
    rec, h = _sine_record(128)
    t = np.arange(int(15 / h) + 1) * h
    x, xe = record_response(fluid, 6, p["W"], p["M"], rec, t).tip_displacement()
    ref = InvertedSolution(fluid, 6, p["W"], p["M"], float(t.max())).tip_displacement(t)
    # same interpolation asymptotics as for potential flow (the constant −x/12 does not depend on the fluid)
    assert np.max(np.abs((x - ref.values) / h**2 + ref.values / 12)) < 0.01 * np.max(np.abs(ref.values)) / 12
    assert np.max(xe) < 1e-11  # measured 2.4e-13 with the static ramp subtracted


def test_record_closed_form_vs_inversion_with_jumps():
    from fsilib.fluids import Potential

    p = cases.FIG2
    fluid = Potential(p["alpha"], p["gamma"])
    # starts and stops with jumps (a_0, a_K ≠ 0), irregular knots
    rec = make_record([0.5, 1.0, 1.7, 3.0], [0.4, -0.2, 0.3, 0.5])
    t = np.linspace(0.0, 12.0, 121)
    a = record_response(fluid, 6, p["W"], p["M"], rec, t)
    b = record_response(fluid, 6, p["W"], p["M"], rec, t, method="dehoog")
    for q in ("tip_displacement", "tip_acceleration"):
        (va, ea), (vb, eb) = getattr(a, q)(), getattr(b, q)()
        assert np.all(np.abs(va - vb) <= ea + eb) and np.max(np.abs(va)) > 1e-2
    # the interpolant's transform is exact: compare with ∫ e^{-st} ẍ_i(t) dt by quadrature
    from scipy.integrate import quad

    for s in (0.7, 2.0 + 1.0j):
        re = quad(lambda u: (np.exp(-s * u) * rec.acceleration(np.array([u]))[0]).real, 0, 3, points=list(rec.t), limit=200)[0]
        im = quad(lambda u: (np.exp(-s * u) * rec.acceleration(np.array([u]))[0]).imag, 0, 3, points=list(rec.t), limit=200)[0]
        assert abs(rec.transform(s) - (re + 1j * im)) < 1e-10


def test_record_spec_and_si_units(tmp_path):
    csv_path = _write(tmp_path / "r.csv", "t_s,acc_m_s2\n" + "".join(
        f"{k * 1e-3!r},{50.0 * math.sin(k * 1e-3 * 1000.0)!r}\n" for k in range(0, 7)))
    rec = read_record(csv_path, units="SI", omega_i=1000.0, U_i=0.1)
    assert rec.t[1] == pytest.approx(1.0) and rec.a[1] == pytest.approx(50 * math.sin(1.0) / 100.0)


# ---------------------------------------------------------------------------------------------
# bad input: one stderr line naming the field, exit 2, nothing left behind
# ---------------------------------------------------------------------------------------------
BAD_SPECS = {
    "unknown-key": (SMALL_VISCOUS.replace("[numerics]", "[numerics]\nfoo = 1"), "numerics.foo"),
    "missing-parameter": (SMALL_VISCOUS.replace("beta = 1000.0\n", ""), "parameters.beta"),
    "invalid-range": (SMALL_VISCOUS.replace("alpha = 2.0", "alpha = 0.5"), "parameters.alpha"),
    "unknown-fluid": (SMALL_VISCOUS.replace('fluid = "viscous"', 'fluid = "honey"'), "fluid"),
    "bad-precision": (SMALL_VISCOUS.replace("N = 4", "N = 4\nprecision = 10"), "numerics.precision"),
    "modal-with-memory": (SMALL_VISCOUS.replace("N = 4", 'N = 4\nmethod = "modal"'), "numerics.method"),
    "bad-toml": ("fluid = \n", "invalid TOML"),
}


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_one_line_exit_2_no_files(case, tmp_path, capsys):
    text, field = BAD_SPECS[case]
    spec = _write(tmp_path / "bad.toml", text)
    out = tmp_path / "out"
    assert main(["reference", "--spec", spec, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err, err
    assert not out.exists() or os.listdir(out) == []


@pytest.mark.parametrize("rows, field", [
    ("0.0,0.0\n0.2,1.0\n0.1,0.5\n", "not monotone"),
    ("0.0,0.0\n0.1,1.0\n0.1,0.5\n", "not monotone"),
    ("-0.1,0.0\n0.1,1.0\n", "t >= 0"),
    ("0.0,0.0\n0.1,nan\n", "finite"),
    ("0.0,0.0\n", "at least 2"),
])
def test_bad_record_one_line_exit_2(rows, field, tmp_path, capsys):
    _write(tmp_path / "rec.csv", "t,acc\n" + rows)
    spec = SMALL_VISCOUS.replace("[time]", '[excitation]\nkind = "record"\nfile = "rec.csv"\n[time]')
    path = _write(tmp_path / "s.toml", spec)
    assert main(["reference", "--spec", path, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "excitation.file" in err and field in err, err
    assert not (tmp_path / "out").exists()


def test_unknown_case_real_exit_code(tmp_path):
    r = _cli("--case", "fig99-nothing", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--case" in r.stderr and "fig99-nothing" in r.stderr
    assert not (tmp_path / "o").exists()


def test_failure_while_writing_leaves_no_files(tmp_path, monkeypatch):
    def broken(path, payload, res):
        Path(path).write_text("half a file")
        raise RuntimeError("disk full")

    monkeypatch.setattr(reference.io, "_write_netcdf", broken)
    spec = reference.load_spec(_write(tmp_path / "s.toml", SMALL_VISCOUS.replace("N = 4", "N = 2")))
    with pytest.raises(RuntimeError):
        reference.generate(spec, tmp_path / "out")
    assert os.listdir(tmp_path / "out") == []  # neither the CSV written before nor any temporary


# ---------------------------------------------------------------------------------------------
# further outputs: acoustic kernels (catalogue), maxima over a sweep
# ---------------------------------------------------------------------------------------------
def test_acoustic_case_fig5a_causality(tmp_path):
    """Fig. 5(a): c_i(0+) = −1/Ω (radiation); before the rarefaction wave from the outer cylinder
    reaches the beam, at t = (α − 1)Ω (paper §4.4), c_i does not depend on α; then it jumps."""
    data = {}
    for a in ("2", "1.5"):
        spec = dict(reference.CASES[f"fig5a-alpha{a}"], time={"t_max": 2.0, "points": 41})
        reference.generate(spec, tmp_path)
        data[a] = np.genfromtxt(tmp_path / f"fig5a-alpha{a}_histories.csv", delimiter=",", names=True)
    t = data["2"]["t_dimensionless"]
    Omega = reference.CASES["fig5a-alpha2"]["parameters"]["Omega"]
    assert data["2"]["c_i_dimensionless"][0] == pytest.approx(-1 / Omega, abs=1e-12)
    diff = np.abs(data["2"]["c_i_dimensionless"] - data["1.5"]["c_i_dimensionless"])
    est = data["2"]["c_i_error_estimate_dimensionless"] + data["1.5"]["c_i_error_estimate_dimensionless"]
    before = t < (1.5 - 1) * Omega - 1e-9
    assert before.sum() == 10 and np.all(diff[before] <= est[before] + 1e-15)
    assert np.all(diff[~before] > 0.1)


def test_maxima_stiff_limit(tmp_path):
    """Large W (stiff beam, paper §5.2): the absolute tip acceleration follows the imposed one
    (ratio → 1) and the relative displacement is quasi-static, ∝ 1/W² (W = 50 → 100: a factor 1/4)."""
    spec = {"name": "stiff", "fluid": "vacuo", "parameters": {"M": 0.125},
            "outputs": {"maxima": {"param": "W", "values": [50.0, 100.0]}}, "numerics": {"N": 4}}
    side = reference.generate(spec, tmp_path)
    d = np.genfromtxt(tmp_path / "stiff_maxima.csv", delimiter=",", names=True)
    assert np.all(np.abs(d["max_tip_acceleration_ratio_dimensionless"] - 1) < 1e-2)
    ratio = d["max_tip_displacement_dimensionless"][1] / d["max_tip_displacement_dimensionless"][0]
    assert ratio == pytest.approx(0.25, rel=1e-2)
    assert side["numerics"]["settings"]["maxima"]["param"] == "W"
    assert side["files"]["stiff_maxima.csv"]["columns"]["max_tip_displacement_dimensionless"]["max_error_estimate"] < 1e-12


def test_record_spec_from_sidecar_and_changed_record(tmp_path):
    rows = "".join(f"{0.1 * k!r},{math.sin(0.1 * k) * math.exp(-0.1 * k)!r}\n" for k in range(41))
    _write(tmp_path / "shock.csv", "t,acc\n" + rows)
    spec_text = SMALL_VISCOUS.replace('fluid = "viscous"', 'fluid = "potential"').replace("beta = 1000.0\n", "") \
        .replace("[time]", '[excitation]\nkind = "record"\nfile = "shock.csv"\n[time]').replace("points = 201", "step = 0.05")
    spec = reference.load_spec(_write(tmp_path / "rec.toml", spec_text))
    side = reference.generate(spec, tmp_path / "one")
    assert side["excitation"]["sha256"] == _sha(tmp_path / "shock.csv") and side["excitation"]["samples"] == 41
    # at t = 0 the beam is at rest and x_i''(0) = 0: x(1, 0) = 0 and x_a''(1, 0) = (1 + φ(1)ᵀG∞) x_i''(0) = 0
    d = np.genfromtxt(tmp_path / "one" / "small_histories.csv", delimiter=",", names=True)
    assert d["tip_absolute_acceleration_dimensionless"][0] == 0 and d["tip_displacement_dimensionless"][0] == 0
    new, same = reference.regenerate(tmp_path / "one" / "small.json", tmp_path / "two")
    assert all(same.values())
    # the sidecar names the record relative to its own folder: the folders moved together regenerate
    stored = json.loads((tmp_path / "one" / "small.json").read_text())
    assert stored["spec"]["excitation"]["file"] == stored["excitation"]["file"] == "../shock.csv"
    moved = tmp_path / "moved"
    moved.mkdir()
    shutil.copytree(tmp_path / "one", moved / "one")
    shutil.copy(tmp_path / "shock.csv", moved / "shock.csv")
    new, same = reference.regenerate(moved / "one" / "small.json", moved / "two")
    assert all(same.values()) and new["excitation"]["file"] == "../shock.csv"
    _write(tmp_path / "shock.csv", "t,acc\n" + rows.replace("0.0,0.0", "0.0,0.001"))
    with pytest.raises(ValueError, match="has changed since the sidecar"):
        reference.regenerate(tmp_path / "one" / "small.json", tmp_path / "three")
    assert not (tmp_path / "three").exists()


# ---------------------------------------------------------------------------------------------
# the package's public names
# ---------------------------------------------------------------------------------------------
#: every name the library, tests, notebooks and docs take from fsilib.reference (and the other public ones)
PUBLIC_NAMES = ("CASES", "VALIDATION_CASES", "FLUIDS", "FLUID_PARAMETERS", "PARAMETER_RANGES", "DIMENSIONAL",
                "MAX_ALPHA", "MAX_DIGITS", "MAX_DIRECT_FLUID_MODES", "MAX_MODES", "MAX_TIMES", "MAX_Z_POINTS",
                "MAX_FIELD_VALUES", "MAX_SWEEP_POINTS", "MAX_NAME_BYTES", "MAX_MODAL_PHASE", "TOP_KEYS", "OUTPUT_KEYS",
                "METHODS", "KERNELS", "SpecError", "load_spec", "dimensional_case", "dimensionless_parameters",
                "Resolved", "resolve", "Column", "UNIT_TAGS", "MODAL_GUARD_DIGITS", "generate", "exact_json",
                "regenerate", "main",
                "_compute", "_key")  # used by fsilib.compare and the fuzz tests


def test_public_names_importable_from_the_package():
    missing = [n for n in PUBLIC_NAMES if not hasattr(reference, n)]
    assert not missing
    assert set(reference.__all__) <= set(PUBLIC_NAMES)
    from fsilib.reference import MAX_TIMES, main  # noqa: F401 (as fsilib.__main__ imports them)


def test_one_atomic_write_routine():
    """Every module that writes files goes through fsilib._io (no other mkstemp/os.replace pair)."""
    root = Path(reference.__file__).resolve().parents[1]
    writers = sorted(str(p.relative_to(root)) for p in root.rglob("*.py")
                     if p.name != "_io.py" and ("mkstemp" in p.read_text() or "os.replace" in p.read_text()))
    assert writers == []
