"""Models the sweep tests share."""

from __future__ import annotations

import dataclasses

import jointnet
from jointnet.catalogue import write_structure_files


def paper_law_mast(directory):
    """The bundled 6-bay mast with Eq. (28) (``impact_law = "paper"``): no impact tables
    to measure, so a prepare is short. Returns ``(model file path, model)``."""
    path = write_structure_files("mast", directory)["model"]
    model = jointnet.load(path)
    model = dataclasses.replace(
        model, analysis=dataclasses.replace(model.analysis, impact_law="paper")
    )
    return path, model
