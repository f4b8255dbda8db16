"""Material constants shared by the primitive objects and the mesh objects.

A module of its own so that ``geometry.mesh`` and ``geometry.objects`` both import it
and never each other at import time.
"""

from __future__ import annotations

#: Default density, kg/m^3: an injection-moulded plastic part (ABS ~1050, nylon ~1150,
#: PLA ~1250), the kind of small industrial part a bin-picking hand handles.
PLASTIC_DENSITY = 1100.0
