"""``python -m fsilib design`` and fsilib.parameters: SI in, SI out (Table 1(a), Eqs. 3, 16, 17, 63).

The expected values are computed here by the formulas of the paper, with no code shared with
fsilib.parameters: W = sqrt(E I/(rho_s S L^4 omega_i^2)), M = rho_f/rho_s, alpha = R2/R1,
gamma = R1/L, beta = R1^2 omega_i/nu, Omega = R1 omega_i/c_f, and back: time / omega_i,
displacement x U_i/omega_i, acceleration ratio x the peak U_i omega_i/2 of the sine shock.
"""
import json
import math

import pytest

from fsilib.__main__ import main

G0 = 9.80665
SI = dict(R1=0.01, R2=0.02, L=0.3, E=2.0e11, rho_s=7800.0, rho_f=1000.0, nu=1e-6, c_f=1500.0, omega_i=3000.0)
PEAK = 50 * G0


def _spec(tmp_path, dimensional=None, excitation=None, numerics="N = 3", drop=()):
    dim = dict(dimensional or {k: repr(v) for k, v in SI.items()})
    for k in drop:
        dim.pop(k, None)
    lines = ["[dimensional]"] + [f"{k} = {v}" for k, v in dim.items()]
    lines += ["[excitation]", 'kind = "sine-shock"', excitation or f"peak_acceleration = {PEAK!r}"]
    if numerics:
        lines += ["[numerics]", numerics]
    path = tmp_path / "case.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def _by_hand():
    v = SI
    S, I = math.pi * v["R1"] ** 2, math.pi * v["R1"] ** 4 / 4
    return {"W": math.sqrt(v["E"] * I / (v["rho_s"] * S * v["L"] ** 4 * v["omega_i"] ** 2)), "M": v["rho_f"] / v["rho_s"],
            "alpha": v["R2"] / v["R1"], "gamma": v["R1"] / v["L"], "beta": v["R1"] ** 2 * v["omega_i"] / v["nu"],
            "Omega": v["R1"] * v["omega_i"] / v["c_f"]}


def test_design_matches_a_hand_conversion_and_solve(tmp_path, capsys):
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path), "--json")
    assert rc == 0, err
    d = json.loads(out)
    hand = _by_hand()
    for k, v in hand.items():
        assert d["dimensionless"][k] == pytest.approx(v, rel=1e-14), k
    U = 2 * PEAK / SI["omega_i"]                  # Eq. (63): the peak acceleration is U_i omega_i / 2
    assert d["inputs"]["U_i_m_s"] == pytest.approx(U, rel=1e-15)
    assert d["recommended"] in ("potential", "viscous", "acoustic")
    flags = {"vacuo": [], "potential": ["--alpha", "--gamma"], "viscous": ["--alpha", "--gamma", "--beta"],
             "acoustic": ["--alpha", "--gamma", "--Omega"]}
    for fluid, names in flags.items():
        m = d["models"][fluid]
        for key in ("max_tip_acceleration_m_s2", "max_tip_acceleration_g", "max_tip_displacement_m",
                    "time_of_max_tip_acceleration_s", "time_of_max_tip_displacement_s", "error_estimate"):
            assert key in m, (fluid, key)
        argv = ["solve", "--fluid", fluid, "--W", repr(d["dimensionless"]["W"]), "--M", repr(d["dimensionless"]["M"]),
                "--modes", "3", "--json"]
        for n in names:
            argv += [n, repr(d["dimensionless"][n.lstrip("-")])]
        rc, sout, err = _run(capsys, *argv)
        assert rc == 0, err
        s = json.loads(sout)
        omega = SI["omega_i"]
        assert m["max_tip_acceleration_m_s2"] == pytest.approx(s["max_tip_acceleration_ratio"] * PEAK, rel=1e-12)
        assert m["max_tip_acceleration_g"] == pytest.approx(s["max_tip_acceleration_ratio"] * PEAK / G0, rel=1e-12)
        assert m["max_tip_displacement_m"] == pytest.approx(s["max_tip_displacement"] * U / omega, rel=1e-12)
        assert m["time_of_max_tip_acceleration_s"] == pytest.approx(s["time_of_max_tip_acceleration"] / omega, rel=1e-12)
        assert m["time_of_max_tip_displacement_s"] == pytest.approx(s["time_of_max_tip_displacement"] / omega, rel=1e-12)
        assert m["error_estimate"]["max_tip_displacement_m"] == pytest.approx(
            s["error_estimate"]["max_tip_displacement"] * U / omega, rel=1e-12)


def test_units_give_the_same_answer_as_si(tmp_path, capsys):
    with_units = dict(R1='"1 cm"', R2='"20 mm"', L='"0.3 m"', E='"200 GPa"', rho_s='"7.8 g/cm^3"', rho_f='"1 kg/L"',
                      nu='"1 cSt"', c_f='"1.5 km/s"', omega_i='"3000 rad/s"')
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path, with_units, 'peak_acceleration = "50 g0"'), "--json")
    assert rc == 0, err
    a = json.loads(out)
    (tmp_path / "si").mkdir()
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path / "si"), "--json")
    b = json.loads(out)
    for k in a["dimensionless"]:
        assert a["dimensionless"][k] == pytest.approx(b["dimensionless"][k], rel=1e-14)
    for fluid in a["models"]:
        assert a["models"][fluid]["max_tip_displacement_m"] == pytest.approx(b["models"][fluid]["max_tip_displacement_m"],
                                                                             rel=1e-12)


def test_human_output_is_a_table_with_units(tmp_path, capsys):
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path))
    assert rc == 0, err
    assert "recommended model:" in out and "(m/s^2)" in out and "(mm)" in out
    rows = [line for line in out.splitlines() if line.split()[:1] and line.split()[0] in ("vacuo", "potential",
                                                                                           "viscous", "acoustic")]
    assert len(rows) == 4


@pytest.mark.parametrize("change, field", [
    (dict(R1="-0.01"), "dimensional.R1"),
    (dict(R2="0.005"), "dimensional.R2"),
    (dict(L='"3 kg"'), "dimensional.L"),
    (dict(omega_i='"3 m"'), "dimensional.omega_i"),
    (dict(E='"lots"'), "dimensional.E"),
])
def test_bad_dimensional_input_is_named(tmp_path, capsys, change, field):
    dim = {k: repr(v) for k, v in SI.items()}
    dim.update(change)
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path, dim))
    lines = [line for line in err.splitlines() if line.strip()]
    assert rc == 2 and out == "" and len(lines) == 1 and field in lines[0], (rc, out, err)
    assert list(tmp_path.iterdir()) == [tmp_path / "case.toml"]      # nothing written


@pytest.mark.parametrize("drop, excitation, field", [
    (("E",), None, "dimensional.E"), (("c_f",), None, "dimensional.c_f"),
    ((), 'peak_acceleration = "50 g"', "excitation.peak_acceleration"),   # pint's g is the gram
    ((), 'speed = 3', "excitation.speed"),
])
def test_missing_fields_and_bad_shocks_are_named(tmp_path, capsys, drop, excitation, field):
    rc, out, err = _run(capsys, "design", "--spec", _spec(tmp_path, excitation=excitation, drop=drop))
    lines = [line for line in err.splitlines() if line.strip()]
    assert rc == 2 and out == "" and len(lines) == 1 and field in lines[0], (rc, out, err)


def test_example_design_spec_runs(capsys):
    from pathlib import Path

    spec = Path(__file__).resolve().parent.parent / "examples" / "design" / "rod_in_water.toml"
    from fsilib.design import design, load_design_spec

    s = load_design_spec(spec)
    s["numerics"] = {"N": 3}
    result = design(s)
    assert result.advice.model == "potential"
    # the fluid's added mass slows the beam down: lower peak acceleration than in vacuo
    assert result.models["potential"]["max_tip_acceleration_m_s2"] < result.models["vacuo"]["max_tip_acceleration_m_s2"]
