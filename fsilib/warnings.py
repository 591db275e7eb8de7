"""Warning categories of fsilib."""

__all__ = ["ValidityWarning"]


class ValidityWarning(UserWarning):
    """A fluid model is used outside the domain where its asymptotic derivation holds.

    Example: the viscous boundary-layer model (paper §3.2.3) needs a layer much thinner than the
    radial clearance, β^{1/2}(α − 1) ≫ 1.
    """
