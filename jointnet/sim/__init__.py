"""Time-domain references that know nothing of the paper's closed-form laws.

- :mod:`jointnet.sim.penalty` -- the whole structure with penalty contact
  (:func:`~jointnet.sim.penalty.simulate`), and :mod:`jointnet.sim.exact` -- with
  rigid gaps, event-driven (:func:`~jointnet.sim.exact.simulate_exact`). Their stages:
  :mod:`~jointnet.sim.setup` (reduced model, joint forces, damping, initial state; with
  :mod:`~jointnet.sim.static` and :mod:`~jointnet.sim.constricted`), then
  :mod:`~jointnet.sim.integrators` and the run loop of ``penalty``, or
  :mod:`~jointnet.sim.gaps` and :mod:`~jointnet.sim.events`, then
  :mod:`~jointnet.sim.history` (the :class:`~jointnet.sim.history.TimeHistory`).
- :mod:`jointnet.sim.bilinear` -- the bilinear joint oscillator of Eq. (1).
- :mod:`jointnet.sim.two_cantilever` -- two cantilever tips impacting across a clearance
  (the paper's Figs. 8-9, configuration 2).
- :mod:`jointnet.sim.microslip` -- the micro-slip (Iwan) element of a constricted joint.
- :mod:`jointnet.sim.extract` -- peaks, envelopes, frequencies and decrements from a
  sampled history.

Submodules are imported on use, so other stages can live in this package too.
"""
