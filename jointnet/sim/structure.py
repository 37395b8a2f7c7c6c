"""Deprecated name of :mod:`jointnet.sim.penalty` (the penalty-contact time reference).

jointnet had two modules called ``structure`` (``jointnet.decay.structure``, the
prediction, and this one, the time reference), against the glossary's "one name per
thing". The time reference is :mod:`jointnet.sim.penalty` now (beside
:mod:`jointnet.sim.exact`); this name is kept for one release: every name taken from it
warns (:class:`~jointnet.errors.JointnetDeprecationWarning`) and is the object of
:mod:`jointnet.sim.penalty`.

>>> import warnings, jointnet.sim.penalty as penalty
>>> from jointnet.errors import JointnetDeprecationWarning
>>> with warnings.catch_warnings(record=True) as w:
...     warnings.simplefilter("always")
...     from jointnet.sim.structure import simulate
>>> simulate is penalty.simulate, w[0].category is JointnetDeprecationWarning
(True, True)
"""

from __future__ import annotations

import warnings
from typing import Any

from jointnet.errors import JointnetDeprecationWarning


def __getattr__(name: str) -> Any:
    from jointnet.sim import penalty

    try:
        value = getattr(penalty, name)
    except AttributeError:
        raise AttributeError(f"module 'jointnet.sim.structure' has no attribute {name!r}") from None
    warnings.warn(
        f"jointnet.sim.structure is deprecated and will be removed in the next release; "
        f"use jointnet.sim.penalty.{name} (the same object)",
        JointnetDeprecationWarning,
        stacklevel=2,
    )
    return value
