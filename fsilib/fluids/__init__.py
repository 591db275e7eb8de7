"""The fluid models of the paper, one module each, behind the interface of :mod:`.base`.

``InVacuo()``, ``Potential(alpha, gamma)``, ``Viscous(alpha, gamma, beta)``,
``Acoustic(alpha, gamma, Omega)``; :func:`from_name` builds one from its name (:func:`from_values`:
with its parameters picked from a mapping), and :data:`NAMES`
and :data:`PARAMETERS` list the models and the dimensionless parameters each takes — the one
registry that the command line, spec files, sweeps and the advisor read. :data:`NAMES`,
:data:`PARAMETERS` and :data:`OPTIONS` are views of :data:`REGISTRY`: a model added by
:func:`register` appears in all of them, wherever they were imported.

>>> from_name("viscous", alpha=2, gamma=0.2, beta=1000).parameters()
{'alpha': 2, 'gamma': 0.2, 'beta': 1000}
>>> PARAMETERS["acoustic"]
('alpha', 'gamma', 'Omega')
>>> tuple(NAMES)
('vacuo', 'potential', 'viscous', 'acoustic')
"""
from collections.abc import Mapping, Sequence

from .acoustic import Acoustic
from .base import FluidKernels, FluidModel
from .potential import Potential
from .vacuo import InVacuo
from .viscous import Viscous

__all__ = ["FluidKernels", "FluidModel", "InVacuo", "Potential", "Viscous", "Acoustic", "REGISTRY", "NAMES",
           "PARAMETERS", "OPTIONS", "from_name", "from_values", "register", "unregister"]

#: name -> model class, in the paper's order (simplest first)
REGISTRY = {"vacuo": InVacuo, "potential": Potential, "viscous": Viscous, "acoustic": Acoustic}


class _Names(Sequence):
    """The registered models' names, in registry order (a live view of :data:`REGISTRY`)."""

    def __getitem__(self, i):
        return tuple(REGISTRY)[i]

    def __len__(self):
        return len(REGISTRY)

    def __eq__(self, other):
        return tuple(self) == (tuple(other) if isinstance(other, Sequence) else other)

    def __hash__(self):
        return hash(tuple(self))

    def __repr__(self):
        return repr(tuple(self))


class Attribute(Mapping):
    """name -> a class attribute of each registered model (a live view of :data:`REGISTRY`);
    ``memory=True``: of the models with memory only (not ``instantaneous``)."""

    def __init__(self, attribute, memory=False):
        self.attribute, self.memory = attribute, memory

    def _models(self):
        return {k: c for k, c in REGISTRY.items() if not (self.memory and c.instantaneous)}

    def __getitem__(self, name):
        return getattr(self._models()[name], self.attribute)

    def __iter__(self):
        return iter(self._models())

    def __len__(self):
        return len(self._models())

    def __repr__(self):
        return repr(dict(self))


#: the models' names
NAMES = _Names()
#: the dimensionless parameters of each model's constructor, in order (``parameter_names``)
PARAMETERS = Attribute("parameter_names")
#: the non-numeric options of each model's constructor, keyword arguments with a default (``option_names``)
OPTIONS = Attribute("option_names")


def register(cls):
    """Add the model class ``cls`` (a :class:`FluidModel` subclass) under ``cls.name``; returns ``cls``.

    The command line, spec files, sweeps and the advisor then accept it by name. Raises ValueError
    when the name is taken or ``cls`` is not a FluidModel.
    """
    if not (isinstance(cls, type) and issubclass(cls, FluidModel)):
        raise ValueError(f"cls = {cls!r} is not a fluid model: it must be a subclass of fsilib.fluids.FluidModel")
    if cls.name in REGISTRY:
        raise ValueError(f"fluid name {cls.name!r} is taken by {REGISTRY[cls.name].__name__}")
    REGISTRY[cls.name] = cls
    return cls


def unregister(name):
    """Remove the model ``name`` added by :func:`register` (the paper's four models stay)."""
    if name in _BUILT_IN:
        raise ValueError(f"fluid {name!r} is one of the paper's models: it cannot be removed")
    REGISTRY.pop(name)


_BUILT_IN = tuple(REGISTRY)


def from_values(name, values):
    """:func:`from_name` with the model's parameters and options taken from the mapping ``values``
    (other keys ignored; an option that is None takes its default).

    >>> from_values("potential", {"W": 0.3, "alpha": 2, "gamma": 0.2, "beta": None})
    Potential(alpha=2, gamma=0.2)
    """
    if name not in REGISTRY:
        from_name(name)  # the unknown-model message
    options = {k: values[k] for k in OPTIONS[name] if values.get(k) is not None}
    return from_name(name, **{k: values[k] for k in PARAMETERS[name] if k in values}, **options)


def from_name(name, **params):
    """The fluid model ``name`` (one of :data:`NAMES`) with its parameters (:data:`PARAMETERS`).

    Raises ValueError naming an unknown model, a missing parameter or one the model does not take.
    """
    if name not in REGISTRY:
        raise ValueError(f"fluid = {name!r} is unknown: fluid must be one of {', '.join(NAMES)}")
    need = PARAMETERS[name]
    options = {k: params.pop(k) for k in list(params) if k in OPTIONS[name] and params[k] is not None}
    for k in params:
        if k not in need:
            takes = ", ".join(need) if need else "no parameters"
            raise ValueError(f"{k} is not a parameter of fluid {name!r}: it takes {takes}")
    for k in need:
        if params.get(k) is None:
            raise ValueError(f"{k} is missing: fluid {name!r} needs {', '.join(need)}")
    return REGISTRY[name](*(params[k] for k in need), **options)
