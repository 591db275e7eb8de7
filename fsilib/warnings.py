"""Warning categories of fsilib, and the validity checks that issue them.

A :class:`ValidityWarning` says that a model is used outside the domain where the paper's
asymptotic derivation holds (§3, §6), with the numbers. It is a warning, not an error: the
computation is what the model gives, but the model may not describe the physics.

Where they are issued:

* ``fluids.Viscous`` — β^{1/2}(α − 1) < 10: the boundary layer is not thin compared with the gap
  (§3.2.3; the conclusions' "β²(α−1)" is a typo for β^{1/2}(α−1), docs/errata.md);
* :func:`warn_viscous_layer_growth` (``Viscous.warn_validity``, called by ``responses.solve_shock``) — the unsteady layer
  of Eq. (51), of thickness 2√(t/β), has grown across the gap before the end of the window;
* ``advisor.advise`` — K not ≪ 1, ε = M_a²/K not ≪ 1, viscous and compressible effects both
  significant, a viscous case outside β^{1/2}(α − 1) ≫ 1.

A :class:`PrecisionWarning` says that a float input of a high-precision solve is not the decimal
it prints as (:func:`fsilib.precision.for_precision`).
"""
import math
import warnings

__all__ = ["ValidityWarning", "PrecisionWarning", "warn_viscous_layer_growth"]


class ValidityWarning(UserWarning):
    """A fluid model is used outside the domain where its asymptotic derivation holds.

    Example: the viscous boundary-layer model (paper §3.2.3) needs a layer much thinner than the
    radial clearance, β^{1/2}(α − 1) ≫ 1.
    """


class PrecisionWarning(UserWarning):
    """A float is given to a solve at ``digits``: it is taken as its exact binary value.

    0.45 is 0.450000000000000011102230246251565404236316680908203125 in binary, which moves a
    30-digit result by ~1e-16; the decimal string "0.45" is exact at every precision. (A
    UserWarning, not a RuntimeWarning: the test configuration turns fsilib's RuntimeWarnings into
    errors, and a float input is legitimate.)
    """


def warn_viscous_layer_growth(fluid, t_max, stacklevel=3):
    """ValidityWarning when the viscous layer has grown across the gap by the end of the window.

    The unsteady layer of Eq. (51) has thickness 2√(t/β) (erfc argument (r − 1)/2·√(β/t)); the
    model (§3.2.3) needs it thin compared with α − 1 at every t of the window, i.e.
    β^{1/2}(α − 1) ≫ 2√t_max, not only β^{1/2}(α − 1) ≫ 1 (the time scale 1/ω_i). Warns when
    2√(t_max/β) > α − 1. Returns the ratio β^{1/2}(α − 1)/(2√t_max) (None for other fluids).
    """
    from .fluids import Viscous

    if not isinstance(fluid, Viscous):
        return None
    beta, gap, t_max = float(fluid.beta), float(fluid.alpha) - 1, float(t_max)
    ratio = math.sqrt(beta) * gap / (2 * math.sqrt(t_max))
    if ratio < 1:
        warnings.warn(f"viscous boundary-layer model outside its domain by the end of the window: the layer "
                      f"thickness 2(t_max/beta)^(1/2) = {2 * math.sqrt(t_max / beta):.3g} exceeds the gap "
                      f"alpha - 1 = {gap:.3g} (t_max = {t_max:.4g}, beta = {fluid.beta!r}); the model assumes "
                      "beta^(1/2)(alpha-1) >> 2 t_max^(1/2)", ValidityWarning, stacklevel=stacklevel)
    return ratio
