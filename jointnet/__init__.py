"""jointnet: dynamic characteristics of jointed space structures.

Yoshida's closed-form joint laws (frequency transition, friction and impact loss)
applied joint by joint to a 3D frame FE model, stepped cycle by cycle.
All quantities are SI inside (m, kg, s, N, Pa, rad, Hz).
"""

__version__ = "0.1.0"
