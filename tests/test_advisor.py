"""fsilib.advisor: Eqs. (16)–(18) from dimensional inputs and the model choice of §3, §5.4, §6.

Expected values are the definitions (computed by hand here), the statements of §5.4 about
Fig. 10 (R1 = 0.2 m, water: viscous effects for ω_i ≲ 0.1 s⁻¹, potential flow for
0.1 ≲ ω_i ≲ 10³ s⁻¹, compressibility for ω_i ≳ 10³ s⁻¹) and, for fsilib's own 2 % bounds, their
definition: the solvers' deviation from potential flow is 2 % there.
"""
import math
import warnings

import pytest

from fsilib import fluids
from fsilib import cases
from fsilib.advisor import BETA_2PERCENT, OMEGA_2PERCENT, PAPER_BETA_2PERCENT, PAPER_OMEGA_2PERCENT, advise
from fsilib.responses import solve_shock
from fsilib.warnings import ValidityWarning

WATER = dict(R1=0.2, R2=0.4, L=1.0, nu=1e-6, c_f=1500.0)   # Fig. 10: R1 = 0.2 m, alpha = 2, gamma = 0.2


def test_dimensionless_numbers_are_eqs_16_to_18():
    a = advise(R1=0.1, R2=0.15, L=2.0, nu=2e-6, c_f=1000.0, omega_i=50.0, U_i=0.01)
    assert a.alpha == pytest.approx(1.5)
    assert a.gamma == pytest.approx(0.05)
    assert a.K == pytest.approx(0.01 / (0.1 * 50))          # U_i/(R1 ω_i) = 2e-3
    assert a.beta == pytest.approx(0.1**2 * 50 / 2e-6)       # 2.5e5
    assert a.Ma == pytest.approx(1e-5)
    assert a.Omega == pytest.approx(0.1 * 50 / 1000)         # 5e-3
    assert a.Omega == pytest.approx(a.Ma / a.K)              # Eq. (17)
    assert a.epsilon == pytest.approx(a.Ma**2 / a.K)         # Eq. (18)
    assert a.viscous_validity == pytest.approx(math.sqrt(2.5e5) * 0.5)


def test_displacement_amplitude_is_U_over_omega():
    by_u = advise(**WATER, omega_i=20.0, U_i=0.002)
    by_x = advise(**WATER, omega_i=20.0, displacement=0.002 / 20.0)
    assert by_x.K == pytest.approx(by_u.K) and by_x.Ma == pytest.approx(by_u.Ma)


def test_fig10_bounds_restated():
    a = advise(**WATER, omega_i=1.0, displacement=1e-4)
    assert a.paper_omega_bounds == pytest.approx((0.1, 1e3))  # §5.4: ω_i <= 1e-1 viscous, 1e3 <= ω_i acoustic
    assert PAPER_BETA_2PERCENT == pytest.approx(4000) and PAPER_OMEGA_2PERCENT == pytest.approx(0.2 / 1.5)
    assert a.omega_viscous_bound == pytest.approx(BETA_2PERCENT * 1e-6 / 0.2**2)
    assert a.omega_acoustic_bound == pytest.approx(OMEGA_2PERCENT * 1500 / 0.2)


@pytest.mark.parametrize("model, value", [("viscous", BETA_2PERCENT), ("acoustic", OMEGA_2PERCENT)])
def test_measured_bounds_are_two_percent(model, value):
    """fsilib's bounds are where the model's max tip displacement leaves potential flow by 2 % (§5.4's case)."""
    p = cases.FIG9
    ref = solve_shock(fluids.Potential(2.0, p["gamma"]), p["W"], p["M"]).max_tip_displacement
    fluid = fluids.from_name(model, alpha=2.0, gamma=p["gamma"], **{"beta" if model == "viscous" else "Omega": value})
    x = solve_shock(fluid, p["W"], p["M"]).max_tip_displacement
    assert abs(abs(x / ref - 1) - 0.02) < 1e-4
    # a factor 2 further inside the potential domain the deviation is below 2 %
    fluid = fluids.from_name(model, alpha=2.0, gamma=p["gamma"],
                             **({"beta": 2 * value} if model == "viscous" else {"Omega": value / 2}))
    assert abs(solve_shock(fluid, p["W"], p["M"]).max_tip_displacement / ref - 1) < 0.02


@pytest.mark.parametrize("omega_i, model", [(0.01, "viscous"), (0.02, "viscous"), (0.2, "potential"),
                                            (10.0, "potential"), (900.0, "potential"), (2e3, "acoustic"),
                                            (1e4, "acoustic")])
def test_model_choice_follows_section_5_4(omega_i, model):
    with warnings.catch_warnings():
        warnings.simplefilter("error", ValidityWarning)       # these are all inside the domains
        a = advise(**WATER, omega_i=omega_i, displacement=1e-4)
    assert a.model == model
    assert a.reasons and not a.concerns
    assert type(a.fluid_model()).__name__.lower() == {"viscous": "viscous", "potential": "potential",
                                                       "acoustic": "acoustic"}[model]


def test_recommended_fluid_carries_the_numbers():
    a = advise(**WATER, omega_i=0.02, displacement=1e-4)
    f = a.fluid_model()
    assert isinstance(f, fluids.Viscous) and f.beta == pytest.approx(a.beta) and f.alpha == pytest.approx(2)
    a = advise(**WATER, omega_i=5e3, displacement=1e-6)
    f = a.fluid_model()
    assert isinstance(f, fluids.Acoustic) and f.Omega == pytest.approx(0.2 * 5e3 / 1500)


def test_thick_boundary_layer_has_no_model():
    # omega_i = 1e-4 1/s gives beta = 4, beta^(1/2)(alpha-1) = 2 (not >> 1): the viscous model is out of its
    # domain and potential flow misses the viscous effects
    with pytest.warns(ValidityWarning, match=r"beta\^\(1/2\)\(alpha-1\) = 2 "):
        a = advise(**WATER, omega_i=1e-4, displacement=1e-4)
    assert a.model is None and a.concerns
    assert not a.domains["viscous"][0] and "fills the gap" in a.domains["viscous"][1]
    assert not a.domains["potential"][0]


def test_large_amplitude_has_no_model():
    with pytest.warns(ValidityWarning, match=r"K = 0\.5 is not << 1"):
        a = advise(**WATER, omega_i=10.0, displacement=0.1)   # K = 0.1/0.2
    assert a.model is None
    with pytest.raises(ValueError, match="no fluid model"):
        a.fluid_model()


def test_viscous_and_compressible_together_is_a_concern():
    # a very viscous, slow-sound fluid: beta small and Omega large at once
    with pytest.warns(ValidityWarning, match="no model of the paper has both"):
        a = advise(R1=0.2, R2=0.4, L=1.0, nu=1.0, c_f=1.0, omega_i=10.0, displacement=1e-5)
    assert a.model is None
    assert not any(ok for ok, _ in a.domains.values())
    assert "no model contains this case" in str(a)


def test_report_names_the_numbers_and_the_choice():
    text = str(advise(**WATER, omega_i=10.0, displacement=1e-4))
    for piece in ("K = U_i/(R1 omega_i) = 0.0005", "beta = R1^2 omega_i/nu = 4e+05", "Omega = R1 omega_i/c_f",
                  "recommended model: potential", "§5.4"):
        assert piece in text


@pytest.mark.parametrize("kwargs, name", [
    (dict(R1=-1.0), "R1"), (dict(R2=0.1), "R2"), (dict(L=0.0), "L"), (dict(nu=float("nan")), "nu"),
    (dict(c_f=float("inf")), "c_f"), (dict(omega_i=0.0), "omega_i"), (dict(margin=1.0), "margin"),
])
def test_bad_input_names_the_parameter(kwargs, name):
    args = dict(WATER, omega_i=1.0, displacement=1e-4)
    args.update(kwargs)
    with pytest.raises(ValueError, match=rf"^{name} = "):
        advise(**args)


def test_exactly_one_amplitude():
    with pytest.raises(ValueError, match="exactly one of U_i"):
        advise(**WATER, omega_i=1.0)
    with pytest.raises(ValueError, match="exactly one of U_i"):
        advise(**WATER, omega_i=1.0, U_i=1.0, displacement=1.0)
    with pytest.raises(ValueError, match="exactly one of U_i"):
        advise(**WATER, omega_i=1.0, U_i=1.0, peak_acceleration=1.0)
    with pytest.raises(ValueError, match="^U_i = "):
        advise(**WATER, omega_i=1.0, U_i=-1.0)


def test_beam_inputs_give_W_and_M_by_hand():
    """With E, rho_s, rho_f: W = sqrt(E I/(rho_s S L^4 omega_i^2)), M = rho_f/rho_s (Eq. 3)."""
    E, rho_s, rho_f, omega = 2.1e11, 7800.0, 1000.0, 3000.0
    a = advise(**WATER, omega_i=omega, peak_acceleration=50 * 9.80665, E=E, rho_s=rho_s, rho_f=rho_f)
    # solid rod: I/S = R1^2/4
    assert a.W == pytest.approx(math.sqrt(E * 0.2**2 / 4 / (rho_s * 1.0**4)) / omega, rel=1e-14)
    assert a.M == pytest.approx(1000 / 7800, rel=1e-15)
    assert a.U_i == pytest.approx(2 * 50 * 9.80665 / omega, rel=1e-15)    # Eq. (63): peak = U_i omega_i / 2
    assert a.K == pytest.approx(a.U_i / (0.2 * omega), rel=1e-15)
    assert advise(**WATER, omega_i=omega, U_i=1.0).W is None


def test_units_are_converted():
    si = advise(**WATER, omega_i=2 * math.pi * 100, displacement=1e-4, E=2e11, rho_s=7800, rho_f=1000)
    given = advise(R1="20 cm", R2="400 mm", L="1 m", nu="1 cSt", c_f="1.5 km/s", omega_i="100 Hz",
                   displacement="0.1 mm", E="200 GPa", rho_s="7.8 g/cm^3", rho_f="1 kg/L")
    for k in ("alpha", "gamma", "K", "beta", "Omega", "W", "M"):
        assert getattr(given, k) == pytest.approx(getattr(si, k), rel=1e-14), k


@pytest.mark.parametrize("kwargs, name, what", [
    (dict(R1="2 kg"), "R1", r"units of \[mass\]"), (dict(E="3 m"), "E", r"units of \[length\]"),
    (dict(omega_i="10 furlongz"), "omega_i", "unknown unit"), (dict(R1="ten cm"), "R1", "not a number"),
])
def test_bad_units_name_the_field(kwargs, name, what):
    args = dict(WATER, omega_i=1.0, displacement=1e-4)
    args.update(kwargs)
    with pytest.raises(ValueError, match=rf"^{name} = .*{what}"):
        advise(**args)
