"""Struct-of-arrays particle sets (float64 positions and fields)."""
from dataclasses import dataclass, field

import numpy as np

FIELDS = ("x", "y", "u", "v", "rho", "p", "m")


def _f64(a):
    return np.ascontiguousarray(a, dtype=np.float64)


@dataclass
class ParticleSet:
    """Particles as contiguous 1-D arrays: position x, y [m], velocity u, v [m/s],
    density rho [kg/m^3], pressure p [Pa], mass m [kg], id (int64), kind (int8; free
    for a scheme's own tags, 0 for fluid).

    Virtual particles may also set ``uc``, ``vc``: the velocity their fluid
    neighbours see in the continuity equation (Adami, Hu & Adams 2012 use the
    wall's own velocity there and the slip-rule velocity in the viscous terms);
    None means u, v.  ``alpha_factor`` (a number >= 0, default 1) scales the
    artificial-viscosity coefficient alpha in their pairs with the fluid (the
    boundary viscosity factor of DualSPHysics, Dominguez et al. 2022); ``nu_factor``
    likewise scales the laminar viscosity ``numerics.nu`` there (0: no viscous
    fluid-wall interaction, a free-slip wall's).

    ``body`` (int64, optional): for virtual particles, the index in ``sim.walls`` of the
    wall each belongs to -- the body whose load (:mod:`sphbc.core.loads`) its pairs with
    the fluid enter; None: unknown, and the core then takes each particle's nearest wall
    (:func:`sphbc.core.moving.nearest_wall`).
    """

    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    m: np.ndarray
    id: np.ndarray = field(default=None)
    kind: np.ndarray = field(default=None)
    uc: np.ndarray = field(default=None)
    vc: np.ndarray = field(default=None)
    alpha_factor: float = 1.0
    nu_factor: float = 1.0
    body: np.ndarray = field(default=None)

    def __post_init__(self):
        for name in FIELDS:
            setattr(self, name, _f64(getattr(self, name)))
        n = self.x.shape[0]
        for name in FIELDS:
            if getattr(self, name).shape != (n,):
                raise ValueError(f"ParticleSet.{name} has shape {getattr(self, name).shape}, "
                                 f"expected ({n},)")
        self.id = np.arange(n, dtype=np.int64) if self.id is None else np.asarray(self.id, np.int64)
        self.kind = np.zeros(n, np.int8) if self.kind is None else np.asarray(self.kind, np.int8)
        for name in ("uc", "vc"):
            if getattr(self, name) is not None:
                setattr(self, name, _f64(getattr(self, name)))
                if getattr(self, name).shape != (n,):
                    raise ValueError(f"ParticleSet.{name} has shape {getattr(self, name).shape}, "
                                     f"expected ({n},)")
        if self.body is not None:
            self.body = np.ascontiguousarray(self.body, dtype=np.int64)
            if self.body.shape != (n,):
                raise ValueError(f"ParticleSet.body has shape {self.body.shape}, expected ({n},)")

    @property
    def n(self):
        return self.x.shape[0]

    @classmethod
    def empty(cls):
        z = np.zeros(0)
        return cls(z, z, z, z, z, z, z)

    def copy(self):
        """An independent copy, every field included (uc, vc, body and the factors too)."""
        return self.subset(slice(None))

    def id_order(self):
        """The indices that put the set in increasing id, or None when it is so already
        (the fluid a run made; in cell order with ``numerics.cell_order``, the writers put
        it back)."""
        if np.all(self.id[1:] > self.id[:-1]):
            return None
        return np.argsort(self.id, kind="stable")

    def permute(self, index):
        """Reorder every per-particle field in place by the index array ``index``."""
        for name in FIELDS + ("id", "kind", "uc", "vc", "body"):
            a = getattr(self, name)
            if a is not None:
                setattr(self, name, np.ascontiguousarray(a[index]))

    def subset(self, index):
        """The particles selected by ``index`` (a slice, mask or index array), as new arrays."""
        def pick(a):
            return None if a is None else np.array(a[index], copy=True)
        return ParticleSet(*(pick(getattr(self, f)) for f in FIELDS),
                           id=pick(self.id), kind=pick(self.kind),
                           uc=pick(self.uc), vc=pick(self.vc), alpha_factor=self.alpha_factor,
                           nu_factor=self.nu_factor, body=pick(self.body))
