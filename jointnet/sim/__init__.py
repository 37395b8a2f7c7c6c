"""Time-domain references that know nothing of the paper's closed-form laws.

- :mod:`jointnet.sim.bilinear` -- the bilinear joint oscillator of Eq. (1).
- :mod:`jointnet.sim.two_cantilever` -- two cantilever tips impacting across a clearance
  (the paper's Figs. 8-9, configuration 2).
- :mod:`jointnet.sim.microslip` -- the micro-slip (Iwan) element of a constricted joint.
- :mod:`jointnet.sim.extract` -- peaks, envelopes, frequencies and decrements from a
  sampled history.

Submodules are imported on use, so other stages can live in this package too.
"""
