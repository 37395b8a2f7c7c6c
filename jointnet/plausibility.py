"""Plausibility checks: legal values that are almost surely a unit slip.

Each check issues a :class:`jointnet.errors.PlausibilityWarning` through
:func:`warnings.warn` (library code never prints); the CLI turns each into a line
beginning ``warning:`` on stderr and a ``warnings`` list in ``--json`` output. The
ranges (documented in ``docs/model-file.md``):

- ``E`` and ``G`` outside 1e8..1e13 Pa (``E = 71`` typed for 71 GPa; polymers are
  above 1e8, diamond below 1.3e12);
- ``rho`` outside 10..30,000 kg/m^3 (foams to osmium), 0 (massless) allowed;
- a structure whose largest extent is below 5 mm or above 5 km (a mesh in metres
  read with ``length_unit = "mm"``, or the other way round);
- a start amplitude of a translation reference larger than a tenth of the structure;
- a translation clearance (half clearance, m) larger than the section size of a member
  that meets at the joint.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from jointnet.errors import PlausibilityWarning

__all__ = [
    "MODULUS_RANGE_PA",
    "DENSITY_RANGE_KG_M3",
    "SIZE_RANGE_M",
    "AMPLITUDE_FRACTION",
    "check_model",
    "check_amplitude",
    "span",
    "warn",
]

MODULUS_RANGE_PA = (1e8, 1e13)
DENSITY_RANGE_KG_M3 = (10.0, 30_000.0)
SIZE_RANGE_M = (5e-3, 5e3)
AMPLITUDE_FRACTION = 0.1


def warn(message: str, *, file: Any = None, item: str | None = None) -> None:
    """Issue one :class:`PlausibilityWarning` naming the file and the item."""
    parts = [str(p) for p in (file, item, message) if p]
    warnings.warn(": ".join(parts), PlausibilityWarning, stacklevel=3)


def span(model: Any) -> float:
    """Largest extent of the model's bounding box, m (0 for a single point)."""
    x = np.asarray(model.nodes, dtype=float)
    return float(np.ptp(x, axis=0).max()) if x.size else 0.0


def _section_size(sec: Any) -> float:
    """A section's outer size from its properties (m): 4 radii of gyration.

    Exact for a solid circle (``d = 4 r_g``); 1.4x the outer diameter of a thin tube,
    1.15x the height of a rectangle: an upper estimate, so that the clearance check
    warns only where the clearance is surely larger than the member.
    """
    A = float(sec.A)
    inertia = max(float(sec.Iy), float(sec.Iz))
    if not (A > 0 and inertia > 0 and math.isfinite(A) and math.isfinite(inertia)):
        return math.inf
    return 4.0 * math.sqrt(inertia / A)


def check_model(model: Any, *, unit: str = "m") -> None:
    """Warn about every implausible magnitude of a loaded model (see the module notes)."""
    src = str(model.source) if model.source else None
    used = {model.sections[int(k)].material for k in np.unique(model.element_section)}
    lo, hi = MODULUS_RANGE_PA
    for name in sorted(used):
        mat = model.materials[name]
        for key in ("E", "G"):
            v = float(getattr(mat, key))
            if not lo <= v <= hi:
                warn(
                    f"{v:.4g} Pa is outside {lo:.0e}..{hi:.0e} Pa: a unit slip? "
                    "(moduli are always Pa: 71e9 for aluminium)",
                    file=src,
                    item=f"materials.{name}.{key}",
                )
        rlo, rhi = DENSITY_RANGE_KG_M3
        rho = float(mat.rho)
        if rho != 0.0 and not rlo <= rho <= rhi:
            warn(
                f"{rho:.4g} kg/m^3 is outside {rlo:g}..{rhi:g} kg/m^3: a unit slip? "
                "(density is always kg/m^3: 2700 for aluminium)",
                file=src,
                item=f"materials.{name}.rho",
            )
    size = span(model)
    slo, shi = SIZE_RANGE_M
    if size > 0 and not slo <= size <= shi:
        warn(
            f"the structure is {_length(size, unit)} across (outside 5 mm..5 km): "
            "is mesh.length_unit right?",
            file=src,
            item="mesh.length_unit",
        )
    an = model.analysis
    if an.amplitude is not None:
        check_amplitude(model, an.amplitude, item="analysis.amplitude", unit=unit)
    _check_clearances(model, src, unit)


def _length(x: float, unit: str) -> str:
    return f"{x * 1e3:.4g} mm" if unit == "mm" else f"{x:.4g} m"


def check_amplitude(model: Any, amplitude: float, *, item: str, unit: str = "m") -> None:
    """Warn when a start amplitude (m) of a translation reference exceeds a tenth of the
    structure: the closed-form laws are small-motion laws."""
    ref = model.analysis.reference
    if ref is None or ref.dof >= 3:
        return
    size = span(model)
    a = float(amplitude)
    if size > 0 and math.isfinite(a) and a > AMPLITUDE_FRACTION * size:
        warn(
            f"start peak {_length(a, unit)} is more than a tenth of the structure "
            f"({_length(size, unit)} across): a unit slip?",
            file=str(model.source) if model.source else None,
            item=item,
        )


def _check_clearances(model: Any, src: str | None, unit: str) -> None:
    if not model.joints:
        return
    sizes = np.array([_section_size(s) for s in model.sections])
    elem_size = sizes[np.asarray(model.element_section, dtype=int)]
    smallest = np.full(model.n_nodes, np.inf)
    els = np.asarray(model.elements, dtype=int)
    for end in (0, 1):
        np.minimum.at(smallest, els[:, end], elem_size)
    seen: set[str] = set()
    for j in model.joints:
        jt = model.joint_types[j.type]
        if j.type in seen:
            continue
        eps = float(np.max(np.asarray(jt.clearance, dtype=float)[:3], initial=0.0))
        if not eps > 0:
            continue
        member = min(smallest[j.node_a], smallest[j.node_b])
        if eps > member:
            seen.add(j.type)
            warn(
                f"half clearance {_length(eps, unit)} is larger than the section of a member "
                f"at joint {j.name} (about {_length(member, unit)}): a unit slip?",
                file=src,
                item=f"joints.{j.type}.clearance",
            )
