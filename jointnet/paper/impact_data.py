"""The calibrated constants of Eq. (28) and the amplitude law shipped with jointnet.

Both live in ``jointnet/data/impact_calibration.json`` (written by
``jointnet calibrate-impact``, :mod:`jointnet.calibration`); the paper's constants are
:data:`jointnet.laws.PAPER_IMPACT`.
"""

from __future__ import annotations

from pathlib import Path

from jointnet.errors import InputError
from jointnet.laws.impact import (
    ImpactAmplitudeLaw,
    ImpactAmplitudeTable,
    ImpactCalibration,
    load_amplitude_law,
    load_amplitude_table,
    load_impact_calibration,
)

__all__ = ["CALIBRATION_FILE", "calibrated_impact", "calibrated_amplitude_law"]

#: The shipped calibration file.
CALIBRATION_FILE = Path(__file__).resolve().parent.parent / "data" / "impact_calibration.json"


def calibrated_impact() -> ImpactCalibration:
    """The calibrated constants of Eq. (28) shipped in ``jointnet/data/impact_calibration.json``.

    Raises
    ------
    InputError
        When the file is missing or invalid (naming it).
    """
    path = CALIBRATION_FILE
    return load_impact_calibration(path)


def calibrated_amplitude_law(
    kind: str = "table",
) -> ImpactAmplitudeLaw | ImpactAmplitudeTable | None:
    """The amplitude law shipped in ``jointnet/data/impact_calibration.json`` (or None).

    Parameters
    ----------
    kind : {"table", "fit"}
        ``"table"``: the tabulated ``G, H`` of the two-tip model (falls back to the fit
        when the file has no table); ``"fit"``: the closed-form fit.
    """
    path = CALIBRATION_FILE
    if kind == "table":
        table = load_amplitude_table(path)
        if table is not None:
            return table
    elif kind != "fit":
        raise InputError(f'must be "table" or "fit", got {kind!r}', item="kind")
    return load_amplitude_law(path)
