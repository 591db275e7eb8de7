"""The inversion methods by name, the settings each accepts, and the settings common to all of them."""
from __future__ import annotations

from dataclasses import dataclass

from .._checks import check_digits, check_real
from ._accelerators import ACCELERATORS

METHODS = ("dehoog", "fourier", "talbot")
#: what the caller declares about the singularities of F (Talbot needs it; informative otherwise)
SINGULARITIES = ("negative-real-axis", "imaginary-axis", "imaginary-axis-infinite", "delay")

_COMMON_KEYS = frozenset({"max_frequency", "poles_bound", "singularities", "delay"})
_FOURIER_KEYS = _COMMON_KEYS | {"sigma", "t_max", "scale", "band_ratio", "tol", "M", "p", "head_margin",
                                "estimate", "check_coverage"}
_TALBOT_KEYS = _COMMON_KEYS | {"degree"}


@dataclass(frozen=True)
class Method:
    """One inversion method: its name, the settings it accepts and whether it works at mpmath precision.

    ``accelerator`` is the accelerator of a Fourier-series method (None for Talbot, whose
    contour is per t; Talbot refuses double precision itself, after its checks of the singularities).
    """

    name: str
    keys: frozenset
    mpmath: bool
    accelerator: object = None

    @property
    def fourier_series(self):
        return self.accelerator is not None


REGISTRY = {
    "dehoog": Method("dehoog", _FOURIER_KEYS, mpmath=True, accelerator=ACCELERATORS["dehoog"]),
    "fourier": Method("fourier", _FOURIER_KEYS, mpmath=False, accelerator=ACCELERATORS["fourier"]),
    "talbot": Method("talbot", _TALBOT_KEYS, mpmath=True),
}


def lookup(method):
    """The :class:`Method` named ``method`` (ValueError listing :data:`METHODS` otherwise)."""
    if method not in METHODS:
        raise ValueError(f"method = {method!r} is not known: method must be one of {METHODS}")
    return REGISTRY[method]


def check_precision(spec, digits):
    """``digits`` checked (None: double precision) and supported by the Fourier-series method ``spec``.

    Talbot refuses double precision itself, after its checks of the singularities.
    """
    if digits is not None:
        digits = check_digits(digits)
    if spec.fourier_series and digits is not None and not spec.mpmath:
        raise ValueError(f"digits = {digits!r} is not supported by method {spec.name!r} (double precision "
                         "only): use method='dehoog' with digits for high precision")
    return digits


@dataclass(frozen=True)
class Common:
    """The settings every method reads: ω_max (from ``max_frequency`` / ``poles_bound``), the declared
    singularities and the delay τ declared inside F."""

    max_frequency: float
    singularities: str | None
    delay: float


def common_settings(spec, settings):
    """Refuse settings ``spec`` does not know; the :class:`Common` part of the others (validated)."""
    for key in settings:
        if key not in spec.keys:
            raise ValueError(f"setting {key!r} is not known for method {spec.name!r}: "
                             f"valid settings are {sorted(spec.keys)}")
    wmax = 0.0
    for key in ("max_frequency", "poles_bound"):
        if settings.get(key) is not None:
            wmax = max(wmax, float(check_real(key, settings[key], lo=0,
                                              what="highest frequency |Im s| of the singularities")))
    sing = settings.get("singularities", None)
    if sing is not None and sing not in SINGULARITIES:
        raise ValueError(f"singularities = {sing!r} is not known: singularities must be one of {SINGULARITIES}")
    delay = float(check_real("delay", settings.get("delay", 0.0), lo=0, what="delay τ inside F"))
    return Common(wmax, sing, delay)
