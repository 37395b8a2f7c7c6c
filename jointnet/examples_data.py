"""Deprecated: the bundled structures are :mod:`jointnet.catalogue`.

Kept for one release (importing it warns, :class:`~jointnet.errors.JointnetDeprecationWarning`):

====================  =========================================
old                   new
====================  =========================================
``Example``           :class:`jointnet.catalogue.Structure`
``EXAMPLES``          :data:`jointnet.catalogue.STRUCTURES`
``build_example``     :func:`jointnet.catalogue.build_structure`
``example_files``     :func:`jointnet.catalogue.structure_files`
``write_example``     :func:`jointnet.catalogue.write_structure_files`
====================  =========================================
"""

from __future__ import annotations

import warnings

from jointnet.catalogue import STRUCTURES as EXAMPLES
from jointnet.catalogue import Structure as Example
from jointnet.catalogue import build_structure as build_example
from jointnet.catalogue import structure_files as example_files
from jointnet.catalogue import write_structure_files as write_example
from jointnet.errors import JointnetDeprecationWarning

warnings.warn(
    "jointnet.examples_data is deprecated and will be removed in the next release; "
    "use jointnet.catalogue (STRUCTURES, build_structure, write_structure_files)",
    JointnetDeprecationWarning,
    stacklevel=2,
)

__all__ = ["Example", "EXAMPLES", "build_example", "example_files", "write_example"]
