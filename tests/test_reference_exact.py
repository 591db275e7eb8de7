"""Reference specs with dimensional input and exact decimals (fsilib.reference, fsilib.parameters).

Expected values: the formulas of Eqs. (3), (17) and Table 1(a) written out here; the Python API
with inputs made exactly (mpmath.mpf of the decimal string at the working precision); and the
float-input computation as the counter-example the exact path must differ from.
"""
from __future__ import annotations

import json
import math

import mpmath
import numpy as np
import pytest

from fsilib import reference
from fsilib.fluids import Acoustic, Potential
from fsilib.parameters import GivenFloat
from fsilib.responses import solve_shock
from fsilib.warnings import PrecisionWarning

ROD = """name = "rod"
fluid = "acoustic"
[dimensional]
R1 = "1 cm"
R2 = 0.02
L = "100 mm"
E = "200 GPa"
rho_s = 7800.0
rho_f = 1000.0
c_f = "1.5 km/s"
[excitation]
kind = "sine-shock"
peak_acceleration = "50 g0"
[outputs]
maxima = { param = "omega_i", values = [1000.0, 2500.0] }
[numerics]
N = 3
"""


def test_omega_i_sweep_from_dimensional_input_has_si_columns(tmp_path):
    (tmp_path / "rod.toml").write_text(ROD)
    side = reference.generate(reference.load_spec(tmp_path / "rod.toml"), tmp_path / "out")
    d = np.genfromtxt(tmp_path / "out" / "rod_maxima.csv", delimiter=",", names=True)
    peak = 50 * 9.80665
    for row in d:
        omega = row["omega_i_rad_s"]
        W = math.sqrt(2e11 * 0.01**2 / 4 / (7800 * 0.1**4)) / omega     # solid rod: I/S = R1^2/4
        Omega = 0.01 * omega / 1500
        assert row["W_dimensionless"] == pytest.approx(W, rel=1e-14)
        assert row["Omega_dimensionless"] == pytest.approx(Omega, rel=1e-14)
        r = solve_shock(Acoustic(2.0, 0.1, Omega), W, 1000 / 7800, N=3)
        assert row["max_tip_displacement_dimensionless"] == pytest.approx(r.max_tip_displacement, rel=1e-12)
        U = 2 * peak / omega                                              # Eq. (63)
        assert row["max_tip_displacement_m"] == pytest.approx(r.max_tip_displacement * U / omega, rel=1e-12)
        assert row["max_tip_acceleration_m_s2"] == pytest.approx(r.max_tip_acceleration_ratio * peak, rel=1e-12)
        assert row["time_of_max_tip_displacement_s"] == pytest.approx(r.time_of_max_displacement / omega, rel=1e-12)
        assert row["max_tip_displacement_error_estimate_m"] == pytest.approx(
            float(r.error_estimate["max_tip_displacement"]) * U / omega, rel=1e-12)
    cols = side["files"]["rod_maxima.csv"]["columns"]
    assert cols["max_tip_displacement_m"]["unit"] == "m" and cols["omega_i_rad_s"]["unit"] == "rad/s"
    assert side["parameters"]["given"]["R1"] == "1 cm"


@pytest.mark.parametrize("change, field", [
    (("[dimensional]", "[dimensional]\nomega_i = 100.0"), "dimensional.omega_i"),  # swept and given
    (('R2 = 0.02', 'R2 = "2 kg"'), "dimensional.R2"),
    (('peak_acceleration = "50 g0"', 'peak_acceleration = "50 g0"\nU_i = 1.0'), "excitation.peak_acceleration"),
])
def test_bad_dimensional_specs_are_named(tmp_path, change, field):
    (tmp_path / "rod.toml").write_text(ROD.replace(*change))
    with pytest.raises(reference.SpecError, match=field.replace(".", r"\.")):
        reference.resolve(reference.load_spec(tmp_path / "rod.toml"))


def test_si_amplitude_needs_a_dimensional_table(tmp_path):
    spec = {"fluid": "vacuo", "parameters": {"M": 0.1}, "excitation": {"kind": "sine-shock", "peak_acceleration": 9.8},
            "outputs": {"maxima": {"param": "W", "values": [0.3]}}}
    with pytest.raises(reference.SpecError, match="excitation.peak_acceleration"):
        reference.resolve(spec)


EXACT = """name = "exact"
fluid = "potential"
[parameters]
M = 0.3
alpha = 1.4
gamma = 0.15
[outputs]
maxima = { param = "W", values = [0.45] }
[numerics]
N = 3
precision = 30
"""


def test_digits_take_the_toml_decimals_exactly(tmp_path):
    (tmp_path / "exact.toml").write_text(EXACT)
    reference.generate(reference.load_spec(tmp_path / "exact.toml"), tmp_path / "out")
    text = (tmp_path / "out" / "exact_maxima.csv").read_text().splitlines()
    header, row = text[0].split(","), text[1].split(",")
    with mpmath.workdps(40):
        value = mpmath.mpf(row[header.index("max_tip_displacement_dimensionless")])
    exact = solve_shock(Potential("1.4", "0.15"), "0.45", "0.3", N=3, digits=30).max_tip_displacement
    with pytest.warns(PrecisionWarning) as said:  # the doubles' binary values, and the warnings that say so
        binary = solve_shock(Potential(1.4, 0.15), 0.45, 0.3, N=3, digits=30).max_tip_displacement
    assert {str(w.message).split(" = ")[0] for w in said} == {"W", "M", "alpha", "gamma"}
    with mpmath.workdps(40):
        assert abs(value - exact) <= 1e-28 * abs(exact)
        assert abs(binary - exact) > 1e-20 * abs(exact)    # the doubles nearest the decimals give another answer
    # the sidecar regenerates the same 30-digit file
    new, same = reference.regenerate(tmp_path / "out" / "exact.json", tmp_path / "again")
    assert same == {f: True for f in same} and "exact_maxima.csv" in same


def test_sidecar_keeps_decimals_beyond_double_precision(tmp_path):
    spec = EXACT.replace("alpha = 1.4", "alpha = 1.40000000000000000000001").replace("precision = 30", 'precision = "double"')
    (tmp_path / "exact.toml").write_text(spec)
    side = reference.generate(reference.load_spec(tmp_path / "exact.toml"), tmp_path / "out")
    raw = (tmp_path / "out" / "exact.json").read_text()
    assert "1.40000000000000000000001" in raw
    back = json.loads(raw, parse_float=GivenFloat)
    assert back["spec"]["parameters"]["alpha"].text == "1.40000000000000000000001"
    assert side["spec"]["parameters"]["M"] == 0.3
    new, same = reference.regenerate(tmp_path / "out" / "exact.json", tmp_path / "again")
    assert all(same.values())


def test_dimensional_histories_have_si_columns(tmp_path):
    spec = ROD.replace('fluid = "acoustic"', 'fluid = "potential"').replace('c_f = "1.5 km/s"', 'omega_i = "2000 rad/s"')
    spec = spec.replace('maxima = { param = "omega_i", values = [1000.0, 2500.0] }',
                        "tip_displacement = true\ntip_acceleration = true\n[time]\nt_max = 10.0\npoints = 5")
    (tmp_path / "h.toml").write_text(spec)
    reference.generate(reference.load_spec(tmp_path / "h.toml"), tmp_path / "out")
    d = np.genfromtxt(tmp_path / "out" / "rod_histories.csv", delimiter=",", names=True)
    omega, peak = 2000.0, 50 * 9.80665
    U = 2 * peak / omega                                                  # Eq. (63)
    assert np.allclose(d["t_s"], d["t_dimensionless"] / omega, rtol=1e-15, atol=0)
    assert np.allclose(d["tip_displacement_m"], d["tip_displacement_dimensionless"] * U / omega, rtol=1e-14, atol=0)
    assert np.allclose(d["tip_absolute_acceleration_m_s2"], d["tip_absolute_acceleration_dimensionless"] * U * omega,
                       rtol=1e-14, atol=0)
