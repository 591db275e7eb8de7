r"""A dimensional case in SI units, its dimensionless numbers, and the way back (Table 1(a)).

The one home of the conversions of the paper. From the geometry (R₁, R₂, L), the beam (E, I, ρ_s),
the fluid (ρ_f, ν, c_f) and the imposed motion (angular frequency ω_i, velocity scale U_i)::

    W = sqrt(E I / (ρ_s S L⁴ ω_i²)),  M = ρ_f/ρ_s,  S = π R₁², I = π R₁⁴/4 unless given    (Eq. 3)
    α = R₂/R₁,  γ = R₁/L,  K = U_i/(R₁ω_i),  β = R₁²ω_i/ν,  M_a = U_i/c_f                 (Eq. 16)
    Ω = M_a/K = R₁ω_i/c_f                                                                 (Eq. 17)

and back to SI by the scales of Table 1(a): time × 1/ω_i, displacement × U_i/ω_i, acceleration
× U_i ω_i. The sine-wave shock of Eq. (63) has the peak acceleration U_i ω_i/2, so a shock given by
its peak acceleration a_peak has U_i = 2 a_peak/ω_i; the design quantity
``max_tip_acceleration_ratio`` (max |ẍ_a(1, t)| over the peak of the shock) times a_peak is the
peak tip acceleration in m/s².

Values are SI numbers, or strings with a unit where a person would write one (``"10 mm"``,
``"210 GPa"``, ``"7.8 g/cm^3"``, ``"1 cSt"``, ``"50 g0"`` for standard gravity): units are parsed
by pint with exact decimal arithmetic, so ``"10 mm"`` is exactly 1/100 m. ω_i is an angular
frequency (``"3000 rad/s"``, ``"3000 1/s"``, ``"480 rpm"``); a value in hertz (``"2 kHz"``) is a
cyclic frequency f and is converted as ω_i = 2πf — pint alone would read 1 Hz as 1 rad/s. pint's
``g`` is the gram: ``"50 g"`` for an acceleration is refused with a pointer to ``g0``.

Every value keeps its exact decimal text. In double precision the numbers are computed in IEEE
arithmetic from the doubles nearest the inputs; with ``digits`` they are computed with mpmath from
the exact decimals at ``digits`` + :data:`GUARD_DIGITS` digits, so a D-digit solve sees them exact.

>>> case = Dimensional.from_mapping({"R1": "1 cm", "R2": "2 cm", "L": "10 cm", "E": "200 GPa",
...                                  "rho_s": 7800, "rho_f": 1000, "nu": 1e-6, "c_f": 1500,
...                                  "omega_i": "2000 rad/s"})
>>> numbers = case.dimensionless()
>>> round(numbers["W"], 6), round(numbers["alpha"], 12), round(numbers["beta"], 6)
(1.265924, 2.0, 200000.0)
>>> case.si["R1"], case.given["R1"]
(0.01, '1 cm')
"""
from __future__ import annotations

import decimal
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import mpmath

__all__ = ["FIELDS", "STANDARD_GRAVITY", "GUARD_DIGITS", "ParameterError", "GivenFloat", "Dimensional",
           "parse_quantity", "scales", "stokes_number", "compressibility_number"]

#: standard gravity (m/s²), the g of "peak acceleration in g" (CGPM 1901, exact)
STANDARD_GRAVITY = 9.80665
#: extra digits of the dimensionless numbers computed at ``digits``: their rounding is then far
#: below the D-digit rounding of every later step
GUARD_DIGITS = 20
#: digits at which an exact decimal input is held as an mpf (above any working precision fsilib accepts)
EXACT_DIGITS = 1020

#: every dimensional field: SI unit, pint dimensionality, meaning
#:
#: :meta hide-value:
FIELDS = {
    "R1": ("m", "[length]", "beam radius"),
    "R2": ("m", "[length]", "outer tube radius"),
    "L": ("m", "[length]", "beam length"),
    "E": ("Pa", "[mass] / [length] / [time] ** 2", "elastic modulus"),
    "I": ("m^4", "[length] ** 4", "area moment of inertia (default pi R1^4/4)"),
    "rho_s": ("kg/m^3", "[mass] / [length] ** 3", "beam density"),
    "rho_f": ("kg/m^3", "[mass] / [length] ** 3", "fluid density"),
    "nu": ("m^2/s", "[length] ** 2 / [time]", "kinematic viscosity"),
    "c_f": ("m/s", "[length] / [time]", "speed of sound"),
    "omega_i": ("rad/s", "1 / [time]", "angular frequency of the imposed motion"),
    "U_i": ("m/s", "[length] / [time]", "velocity scale of the imposed motion"),
    "displacement": ("m", "[length]", "displacement amplitude U_i/omega_i of the imposed motion"),
    "peak_acceleration": ("m/s^2", "[length] / [time] ** 2", "peak acceleration of the sine shock"),
}
BEAM_NEEDS = ("R1", "L", "E", "rho_s", "rho_f", "omega_i")


class _Needs(Mapping):
    """name -> the SI fields beyond BEAM_NEEDS that the dimensionless parameters of the fluid model
    ``name`` (:data:`fsilib.fluids.PARAMETERS`) come from, by the formulas of Eqs. (16)-(17)."""

    def __getitem__(self, fluid):
        from .fluids import PARAMETERS

        fields = Dimensional._formulas({}, None, None, None)  # formulas not evaluated: their fields only
        out = []
        for k in PARAMETERS[fluid]:
            out += [f for f in fields[k][1] if f not in BEAM_NEEDS and f not in out]
        return tuple(out)

    def __iter__(self):
        from .fluids import NAMES

        return iter(NAMES)

    def __len__(self):
        from .fluids import NAMES

        return len(NAMES)


#: the SI fields each fluid model needs to be made dimensionless (W and M need R1, L, E, rho_s,
#: rho_f, omega_i for every model): vacuo (), potential (R2,), viscous (R2, nu), acoustic (R2, c_f)
#:
#: :meta hide-value:
NEEDS = _Needs()
#: the dimensionless ranges the conversions are checked against: lower bound, open, meaning
#:
#: :meta hide-value:
RANGES = {
    "W": (0.0, True, "dimensionless frequency, Eq. 3"), "M": (0.0, False, "density ratio rho_f/rho_s, Eq. 3"),
    "alpha": (1.0, True, "confinement ratio R2/R1"), "gamma": (0.0, True, "aspect ratio R1/L"),
    "beta": (0.0, True, "Stokes number R1^2 omega_i/nu, Eq. 16"),
    "Omega": (0.0, True, "compressibility number R1 omega_i/c_f, Eq. 17"),
}
_NUMBER = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


class ParameterError(ValueError):
    """A bad dimensional input: the message is one line naming the field."""


class GivenFloat(float):
    """A float that remembers the decimal text it was read from (a TOML number, a command-line value).

    It is the double nearest the text for every float operation; :attr:`text` is the exact value,
    used at high precision and echoed in outputs.

    >>> x = GivenFloat("0.45")
    >>> x == 0.45, x.text, repr(x)
    (True, '0.45', '0.45')
    """

    __slots__ = ("text",)

    def __new__(cls, text):
        text = str(text).strip().replace("_", "")  # TOML allows 1_000.0
        self = super().__new__(cls, text)
        self.text = text
        return self

    def __reduce__(self):  # copies and pickles keep the text
        return (GivenFloat, (self.text,))


def exact_text(value):
    """The exact decimal text of a number: a GivenFloat's text, a float's exact binary value, an int."""
    if isinstance(value, GivenFloat):
        return value.text
    if isinstance(value, float):
        return repr(value) if decimal.Decimal(value) == decimal.Decimal(repr(value)) else str(decimal.Decimal(value))
    return str(value)


def exact_mpf(value):
    """An exact number (int, float, GivenFloat, decimal text, mpf) as an mpf at :data:`EXACT_DIGITS`."""
    if isinstance(value, mpmath.mpf):
        return value
    with mpmath.workdps(EXACT_DIGITS):
        return mpmath.mpf(exact_text(value) if isinstance(value, float) else value)


@lru_cache(maxsize=1)
def _units():
    import pint

    return pint.UnitRegistry(non_int_type=decimal.Decimal)


def parse_quantity(name, value, where="dimensional"):
    """One dimensional field: ``(si, exact, given)``.

    ``value`` is an SI number or a string ``"<number> <unit>"`` (a bare number string is SI too).
    Returns the double nearest the SI value, the SI value as an mpf at :data:`EXACT_DIGITS` (exact
    for decimal units; ω_i from hertz carries 2π) and the text as given. Raises
    :class:`ParameterError` naming ``where.name`` for a non-number, an unknown unit, a unit of the
    wrong dimension or a value that is not finite and > 0.

    >>> si, exact, given = parse_quantity("omega_i", "2 kHz")
    >>> round(si, 6), given
    (12566.370614, '2 kHz')
    >>> parse_quantity("R1", "3 kg")[0]
    Traceback (most recent call last):
    ...
    fsilib.parameters.ParameterError: dimensional.R1 = '3 kg' has units of [mass]: dimensional.R1 is a beam radius in m ([length])
    """
    unit, dimensionality, meaning = FIELDS[name]
    label = f"{where}.{name}" if where else name
    need = f"{label} must be > 0 ({meaning}, {unit})"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ParameterError(f"{label} = {value!r} is not a number: {need}")
    if isinstance(value, str):
        m = _NUMBER.fullmatch(value)
        if not m:
            raise ParameterError(f"{label} = {value!r} is not a number with an optional unit (e.g. '10 mm'): {need}")
        number, unit_text = m.group(1), m.group(2)
    else:
        number, unit_text = exact_text(value), ""
    try:
        magnitude = decimal.Decimal(number)
    except decimal.InvalidOperation:
        raise ParameterError(f"{label} = {value!r} is not a number: {need}") from None
    if unit_text:
        exact = _convert(label, value, magnitude, unit_text, name, dimensionality, meaning, unit)
    else:
        exact = exact_mpf(number)
    if not (mpmath.isfinite(exact) and exact > 0):
        raise ParameterError(f"{label} = {value!r} is out of range: {need}")
    si = float(value) if isinstance(value, (int, float)) and not unit_text else float(exact)
    if not (math.isfinite(si) and si > 0):
        raise ParameterError(f"{label} = {value!r} leaves double precision: {need}, at most ~1.8e308")
    return si, exact, value if isinstance(value, str) else exact_text(value)


def _convert(label, value, magnitude, unit_text, name, dimensionality, meaning, unit):
    """The SI value of ``magnitude unit_text`` (an mpf), checked against the field's dimension."""
    import pint

    ureg = _units()
    try:
        q = ureg.Quantity(magnitude, unit_text)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError, TypeError,
            ValueError, SyntaxError) as exc:
        raise ParameterError(f"{label} = {value!r}: unknown unit {unit_text!r} ({type(exc).__name__}); "
                             f"{label} is a {meaning} in {unit}") from None
    got = str(q.dimensionality)
    want = str(ureg.Quantity(1, _PINT_UNIT[name]).dimensionality)
    if got != want:
        hint = " (pint's g is the gram; standard gravity is g0 = 9.80665 m/s^2)" \
            if name == "peak_acceleration" and got == "[mass]" else ""
        raise ParameterError(f"{label} = {value!r} has units of {got}: {label} is a {meaning} in {unit} "
                             f"({want}){hint}")
    cyclic = name == "omega_i" and "hertz" in str(q.units)
    si = q.to(_PINT_UNIT[name]).magnitude
    with mpmath.workdps(EXACT_DIGITS):
        out = mpmath.mpf(str(si))
        return 2 * mpmath.pi * out if cyclic else out


_PINT_UNIT = {"R1": "m", "R2": "m", "L": "m", "E": "Pa", "I": "m**4", "rho_s": "kg/m**3", "rho_f": "kg/m**3",
              "nu": "m**2/s", "c_f": "m/s", "omega_i": "rad/s", "U_i": "m/s", "displacement": "m", "peak_acceleration": "m/s**2"}


@dataclass(frozen=True)
class Dimensional:
    """A dimensional case: SI values (``si``, doubles), their exact values (``exact``, mpf) and the
    inputs as given (``given``), for any subset of :data:`FIELDS`.

    Build it with :meth:`from_mapping`; :meth:`dimensionless` gives Eqs. (3), (16), (17);
    :meth:`scales` the factors of Table 1(a) back to SI.
    """

    si: dict
    exact: dict = field(repr=False)
    given: dict = field(repr=False)
    where: str = "dimensional"

    @classmethod
    def from_mapping(cls, mapping, where="dimensional", fields=None):
        """Parse a mapping of field → value (number or string with unit); unknown keys are refused."""
        allowed = tuple(FIELDS) if fields is None else tuple(fields)
        if not isinstance(mapping, dict):
            raise ParameterError(f"{where} = {mapping!r} is not a table of SI values")
        si, exact, given = {}, {}, {}
        label = (lambda k: f"{where}.{k}") if where else (lambda k: k)
        for k, v in mapping.items():
            if k not in allowed:
                raise ParameterError(f"{label(k)} is an unknown key: {where or 'a case'} takes {', '.join(allowed)}")
            si[k], exact[k], given[k] = parse_quantity(k, v, where)
        if "R1" in si and "R2" in si and not exact["R2"] > exact["R1"]:
            raise ParameterError(f"{label('R2')} = {given['R2']!r} is out of range: {label('R2')} must be > "
                                 f"{label('R1')} = {given['R1']!r} (the outer tube encloses the beam; alpha = R2/R1 > 1)")
        return cls(si=si, exact=exact, given=given, where=where)

    def with_value(self, name, value):
        """The same case with the field ``name`` set to ``value`` (a number in SI or a string with unit)."""
        si, exact, given = parse_quantity(name, value, self.where)
        return Dimensional(si={**self.si, name: si}, exact={**self.exact, name: exact},
                           given={**self.given, name: given}, where=self.where)

    def _label(self, k):
        return f"{self.where}.{k}" if self.where else k

    def require(self, names, why):
        """Raise ParameterError naming the first of ``names`` that is missing."""
        for k in names:
            if k not in self.si:
                raise ParameterError(f"{self._label(k)} is missing: {why} needs {', '.join(names)} "
                                     f"({FIELDS[k][2]}, {FIELDS[k][0]})")

    def dimensionless(self, fluid=None, digits=None):
        """W, M, α, γ and β, Ω (Eqs. 3, 16, 17): those ``fluid`` needs, or every one the fields allow.

        ``fluid`` is a model name (:data:`fsilib.fluids.NAMES`) or None. Doubles in
        double precision; with ``digits``, mpf values computed at ``digits`` + GUARD_DIGITS from the
        exact inputs. Raises ParameterError naming a missing field, or a result out of its range with
        the fields it comes from.
        """
        if fluid is None:
            names = ["W", "M"] + (["alpha", "gamma"] if "R2" in self.si else []) + \
                (["beta"] if "nu" in self.si and "R2" in self.si else []) + \
                (["Omega"] if "c_f" in self.si and "R2" in self.si else [])
            self.require(BEAM_NEEDS, "a dimensional case")
        else:
            need = list(BEAM_NEEDS) + list(NEEDS[fluid])
            self.require(need, f"fluid {fluid!r}")
            from .fluids import PARAMETERS

            names = ["W", "M"] + list(PARAMETERS[fluid])
        if digits is None:
            return self._double(names)
        with mpmath.workdps(digits + GUARD_DIGITS):
            v = {k: +x for k, x in self.exact.items()}
            S = mpmath.pi * v["R1"] ** 2
            I = v.get("I", mpmath.pi * v["R1"] ** 4 / 4)
            formulas = self._formulas(v, S, I, mpmath.sqrt)
            return {k: formulas[k][2]() for k in names}

    @staticmethod
    def _formulas(v, S, I, sqrt):
        """Each dimensionless number: its formula, the SI fields it comes from, and its value."""
        return {
            "W": ("sqrt(E I/(rho_s S L^4 omega_i^2)) with S = pi R1^2", ("E", "I", "rho_s", "R1", "L", "omega_i"),
                  lambda: sqrt(v["E"] * I / (v["rho_s"] * S * v["L"] ** 4 * v["omega_i"] ** 2))),
            "M": ("rho_f/rho_s", ("rho_f", "rho_s"), lambda: v["rho_f"] / v["rho_s"]),
            "alpha": ("R2/R1", ("R2", "R1"), lambda: v["R2"] / v["R1"]),
            "gamma": ("R1/L", ("R1", "L"), lambda: v["R1"] / v["L"]),
            "beta": ("R1^2 omega_i/nu", ("R1", "omega_i", "nu"), lambda: v["R1"] ** 2 * v["omega_i"] / v["nu"]),
            "Omega": ("R1 omega_i/c_f", ("R1", "omega_i", "c_f"), lambda: v["R1"] * v["omega_i"] / v["c_f"]),
        }

    def _double(self, names):
        from .validation import MAX_ALPHA

        v = self.si
        S = math.pi * v["R1"] ** 2
        I = v.get("I", math.pi * v["R1"] ** 4 / 4)
        formulas = self._formulas(v, S, I, math.sqrt)
        out = {}
        for name in names:
            formula, sources, f = formulas[name]
            try:  # the products can leave double precision (overflow to inf, underflow to 0)
                x = f()
            except (OverflowError, ZeroDivisionError):
                x = math.nan
            lo, lo_open, what = RANGES[name]
            hi = MAX_ALPHA if name == "alpha" else None
            if not (math.isfinite(x) and x > 0) or (x <= lo if lo_open else x < lo) or (hi is not None and x > hi):
                given = ", ".join(f"{self._label(k)} = {v[k]!r}" for k in sources if k in v)
                rng = f"{'>' if lo_open else '>='} {lo:g}" + (f" and <= {hi:g}" if hi is not None else "")
                why = "" if math.isfinite(x) and x > 0 else " (the SI values leave double precision)"
                raise ParameterError(f"{name} = {formula} = {x!r}{why} from {given} is out of range: "
                                     f"{name} must be {rng} ({what})")
            out[name] = x
        if not (math.isfinite(S) and S > 0 and math.isfinite(I) and I > 0):
            raise ParameterError(f"{self._label('R1')} = {v['R1']!r}: S = pi R1^2 = {S!r}, I = {I!r} leave double precision")
        return out

    def derived(self):
        """S = π R₁² and the I used (m², m⁴), in double precision."""
        S = math.pi * self.si["R1"] ** 2
        return {"S_m2": S, "I_m4": self.si.get("I", math.pi * self.si["R1"] ** 4 / 4)}

    def velocity_scale(self):
        """U_i (m/s): given, or ω_i × the displacement amplitude U_i/ω_i (Table 1(a)), or 2 a_peak/ω_i
        from the sine shock's peak acceleration (Eq. 63)."""
        given = [k for k in ("U_i", "displacement", "peak_acceleration") if k in self.si]
        if len(given) != 1:
            raise ParameterError(f"{self._label('U_i')}, displacement, peak_acceleration: give exactly one of U_i "
                                 "(velocity scale, m/s), displacement (amplitude U_i/omega_i, m) and peak_acceleration "
                                 f"(the sine shock's peak U_i omega_i/2, m/s^2, Eq. 63); given: {', '.join(given) or 'none'}")
        if "U_i" in self.si:
            return self.si["U_i"]
        self.require(("omega_i",), "the velocity scale U_i")
        if "displacement" in self.si:
            return self.si["displacement"] * self.si["omega_i"]
        return 2 * self.si["peak_acceleration"] / self.si["omega_i"]

    def scales(self):
        """The SI factors of Table 1(a): see :func:`scales`."""
        return scales(self.si["omega_i"], self.velocity_scale())


def stokes_number(omega_i, R1, nu):
    """β = R₁² ω_i / ν (Eq. 16), elementwise over an array of ω_i (the operation order of :class:`Dimensional`)."""
    import numpy as np

    return R1**2 * np.asarray(omega_i) / nu


def compressibility_number(omega_i, R1, c_f):
    """Ω = R₁ ω_i / c_f (Eq. 17), elementwise over an array of ω_i."""
    import numpy as np

    return R1 * np.asarray(omega_i) / c_f


def scales(omega_i, U_i):
    """The factors from dimensionless to SI of Table 1(a): time 1/ω_i (s), displacement U_i/ω_i (m),
    acceleration U_i ω_i (m/s²), velocity U_i (m/s).

    >>> scales(2000.0, 0.5)
    {'time_s': 0.0005, 'displacement_m': 0.00025, 'acceleration_m_s2': 1000.0, 'velocity_m_s': 0.5}
    """
    return {"time_s": 1 / omega_i, "displacement_m": U_i / omega_i, "acceleration_m_s2": U_i * omega_i,
            "velocity_m_s": U_i}
