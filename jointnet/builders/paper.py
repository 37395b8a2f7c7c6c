"""Deprecated: the paper's configurations as FE models are :mod:`jointnet.paper.models`.

This module keeps the names of jointnet 0.1 for one release; each warns
(:class:`~jointnet.errors.JointnetDeprecationWarning`) and is removed in the next one.
``Config1Spec`` / ``Config2Spec`` were a second definition of the configurations;
they are now built on :class:`jointnet.paper.Config1` / :class:`jointnet.paper.Config2`
(the one definition) plus the number of beam elements.

=====================================  ==========================================
old                                    new
=====================================  ==========================================
``Config1Spec(...)``, ``Config2Spec``  ``jointnet.paper.Config1``, ``Config2``
``configuration_1(spec, name)``        ``jointnet.paper.fe_model(cfg, elements=,
                                       name=)``
``write_configuration_1(spec, d, n)``  ``jointnet.paper.write_fe_model(cfg, d,
                                       elements=, name=)``
``from_single_joint(cfg, elements)``   (not needed: the configuration is the spec)
``cantilever_frequency``, ``BETA1``    ``jointnet.paper.cantilever_frequency``,
                                       ``BETA1L``
=====================================  ==========================================
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from jointnet.errors import InputError, JointnetDeprecationWarning
from jointnet.paper.beams import BETA1L, cantilever_frequency
from jointnet.paper.configurations import Config1, Config2
from jointnet.paper.models import DEFAULT_ELEMENTS, fe_model, peak_floor, write_fe_model

__all__ = [
    "Config1Spec",
    "Config2Spec",
    "configuration_1",
    "configuration_2",
    "write_configuration_1",
    "write_configuration_2",
    "cantilever_frequency",
    "from_single_joint",
    "BETA1",
]

#: Deprecated alias of :data:`jointnet.paper.BETA1L`.
BETA1 = BETA1L

_BEAM = {"length": "length", "width": "width", "thickness": "thickness", "E": "E", "nu": "nu",
         "rho": "rho"}  # fmt: skip


def _warn(old: str, new: str) -> None:
    warnings.warn(
        f"jointnet.builders.paper.{old} is deprecated and will be removed in the next "
        f"release; use {new}",
        JointnetDeprecationWarning,
        stacklevel=3,
    )


@dataclass(frozen=True)
class PaperSpec:
    """A configuration and its beam elements: what ``Config1Spec`` / ``Config2Spec`` return.

    The old flat attributes (``length``, ``amplitude``, ``E``, ...) read through to the
    configuration.
    """

    config: Config1 | Config2
    elements: int = DEFAULT_ELEMENTS

    def peak(self) -> float:
        """Initial peak of the reference displacement, m."""
        c = self.config
        return c.initial_peak() if isinstance(c, Config1) else float(c.peak)

    def peak_floor(self) -> float:
        """``[analysis] amplitude_floor``, m."""
        return peak_floor(self.config)

    def __getattr__(self, item: str) -> Any:
        cfg = object.__getattribute__(self, "config")
        if item == "amplitude":
            return cfg.peak
        if isinstance(cfg, Config1) and item in _BEAM:
            return getattr(cfg.beam, item)
        if hasattr(cfg, item):
            return getattr(cfg, item)
        raise AttributeError(item)


def Config1Spec(root: str | None = None, *, elements: int = DEFAULT_ELEMENTS, **fields: Any):  # noqa: N802
    """Deprecated: :class:`jointnet.paper.Config1` (flat beam fields, ``amplitude`` = peak)."""
    _warn("Config1Spec", "jointnet.paper.Config1 and jointnet.paper.fe_model")
    base = Config1() if root is None else Config1(root=root)
    beam = {k: fields.pop(k) for k in list(fields) if k in _BEAM}
    if "amplitude" in fields:
        fields["peak"] = fields.pop("amplitude")
    bad = sorted(k for k in fields if not hasattr(base, k))
    if bad:
        raise InputError("not a parameter of configuration 1", item=bad[0])
    return PaperSpec(replace(base, beam=replace(base.beam, **beam), **fields), int(elements))


def Config2Spec(*, elements: int = DEFAULT_ELEMENTS, **fields: Any):  # noqa: N802
    """Deprecated: :class:`jointnet.paper.Config2` (``amplitude`` = peak)."""
    _warn("Config2Spec", "jointnet.paper.Config2 and jointnet.paper.fe_model")
    if "amplitude" in fields:
        fields["peak"] = fields.pop("amplitude")
    bad = sorted(k for k in fields if not hasattr(Config2(), k))
    if bad:
        raise InputError("not a parameter of configuration 2", item=bad[0])
    return PaperSpec(Config2(**fields), int(elements))


def _spec(spec: Any, kind: type[Config1] | type[Config2]) -> PaperSpec:
    if spec is None:
        return PaperSpec(kind())
    if isinstance(spec, kind):
        return PaperSpec(spec)
    if isinstance(spec, PaperSpec) and isinstance(spec.config, kind):
        return spec
    raise InputError(f"must be a {kind.__name__} of jointnet.paper", item="spec")


def configuration_1(spec: Any = None, name: str = "config1") -> tuple[Any, str]:
    """Deprecated: :func:`jointnet.paper.fe_model` of configuration 1."""
    _warn("configuration_1", "jointnet.paper.fe_model")
    s = _spec(spec, Config1)
    return fe_model(s.config, elements=s.elements, name=name)


def configuration_2(spec: Any = None, name: str = "config2") -> tuple[Any, str]:
    """Deprecated: :func:`jointnet.paper.fe_model` of configuration 2."""
    _warn("configuration_2", "jointnet.paper.fe_model")
    s = _spec(spec, Config2)
    return fe_model(s.config, elements=s.elements, name=name)


def write_configuration_1(
    spec: Any = None, directory: str | Path = ".", name: str = "config1"
) -> tuple[Path, Path]:
    """Deprecated: :func:`jointnet.paper.write_fe_model` of configuration 1."""
    _warn("write_configuration_1", "jointnet.paper.write_fe_model")
    s = _spec(spec, Config1)
    return write_fe_model(s.config, directory, elements=s.elements, name=name)


def write_configuration_2(
    spec: Any = None, directory: str | Path = ".", name: str = "config2"
) -> tuple[Path, Path]:
    """Deprecated: :func:`jointnet.paper.write_fe_model` of configuration 2."""
    _warn("write_configuration_2", "jointnet.paper.write_fe_model")
    s = _spec(spec, Config2)
    return write_fe_model(s.config, directory, elements=s.elements, name=name)


def from_single_joint(cfg: Any, elements: int | None = None) -> PaperSpec:
    """Deprecated: the configuration is the FE spec (:func:`jointnet.paper.fe_model`)."""
    _warn("from_single_joint", "jointnet.paper.fe_model(cfg, elements=...)")
    if not isinstance(cfg, Config1 | Config2):
        raise InputError("must be a Config1 or Config2 of jointnet.paper", item="cfg")
    return PaperSpec(cfg, DEFAULT_ELEMENTS if elements is None else int(elements))
