"""The impact decrement gradient of a joint from its own sides (issue: impact law).

- :mod:`jointnet.impact.sides` -- the structure reduced onto one joint's gap;
- :mod:`jointnet.impact.measure` -- its drop per cycle, measured by exact simulation;
- :mod:`jointnet.impact.law` -- every joint of a mode, cached by signature.
"""
