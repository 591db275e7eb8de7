"""fsilib.advisor: Eqs. (16)–(18) from dimensional inputs and the model choice of §3, §5.4, §6.

Expected values are the definitions (computed by hand here) and the statements of §5.4 about
Fig. 10 (R1 = 0.2 m, water): viscous effects must be considered for ω_i ≲ 0.1 s⁻¹, potential flow
dominates for 0.1 ≲ ω_i ≲ 10³ s⁻¹, compressibility for ω_i ≳ 10³ s⁻¹.
"""
import math
import warnings

import pytest

from fsilib import fluids
from fsilib.advisor import BETA_2PERCENT, OMEGA_2PERCENT, advise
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
    assert a.omega_viscous_bound == pytest.approx(0.1)       # §5.4: ω_i <= 1e-1 1/s viscous
    assert a.omega_acoustic_bound == pytest.approx(1e3)      # §5.4: 1e3 1/s <= ω_i acoustic
    assert BETA_2PERCENT == pytest.approx(4000) and OMEGA_2PERCENT == pytest.approx(0.2 / 1.5)


@pytest.mark.parametrize("omega_i, model", [(0.01, "viscous"), (0.05, "viscous"), (0.2, "potential"),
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
    a = advise(**WATER, omega_i=0.05, displacement=1e-4)
    f = a.fluid_model()
    assert isinstance(f, fluids.Viscous) and f.beta == pytest.approx(a.beta) and f.alpha == pytest.approx(2)
    a = advise(**WATER, omega_i=5e3, displacement=1e-6)
    f = a.fluid_model()
    assert isinstance(f, fluids.Acoustic) and f.Omega == pytest.approx(0.2 * 5e3 / 1500)


def test_thick_boundary_layer_warns_with_the_number():
    # beta = 0.04**... : omega_i = 1e-4 1/s gives beta = 4, beta^(1/2)(alpha-1) = 2 (not >> 1)
    with pytest.warns(ValidityWarning, match=r"beta\^\(1/2\)\(alpha-1\) = 2 "):
        a = advise(**WATER, omega_i=1e-4, displacement=1e-4)
    assert a.model == "viscous" and a.concerns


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
    assert a.model == "acoustic"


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
    with pytest.raises(ValueError, match="^U_i = "):
        advise(**WATER, omega_i=1.0, U_i=-1.0)
