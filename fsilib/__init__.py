"""fsilib: a clamped-free elastic cylinder in a rigid coaxial tube of fluid, under transient motion.

A reference implementation of the semi-analytical model of the paper "A semi-analytical approach
to the study of an elastic circular cylinder confined in a cylindrical fluid domain subjected to
small-amplitude transient motions": beam modes, potential / viscous boundary-layer / acoustic
fluid models, the coupled Laplace-domain modal system, numerical Laplace inversion and the
responses to a sine-wave shock. Its errata are in ``docs/errata.md``.
"""
__version__ = "0.1.0"
