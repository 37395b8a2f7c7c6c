r"""The contact branch's offset: the slack of all a mode's joints, by virtual work
(docs/force-law.md §1.1).

With every clearance joint pressed in the direction of its contact force, the contact
state oscillates about the configuration ``q_0`` in which each joint's gap is taken up
and the structure is otherwise unloaded, ``K_c q_0 = sum_j B_j f^0_j`` with the gap
forces ``f^0_j`` that impose ``eps_j``. Its coordinate along the contact mode ``phi``
(1 at the reference DOF, modal stiffness ``k* = phi^T K_c phi``) is

.. math::

    S = \frac{\phi^T K_c q_0}{k^*} = \sum_j s_j, \qquad
    s_j = \frac{\varepsilon_j \, |f_j|}{k^*}

where ``f_j`` is the force the contact mode transmits across joint ``j`` per metre of
the reference in excess of the joint's floating spring (``f (1 - k_0/k_contact)``, N/m;
the radial force of a pin in a hole, whose translations share one clearance, as
``eps_ref`` reads it; each other clearance entry by itself). This is the virtual work of
the contact mode's joint forces through the clearances. A force law ``F(w)`` whose last
segment is ``F = k*(w - S_law)`` has the contact branch centred at ``S_law``, and its
frequency at a peak ``W`` far above every breakpoint tends to

.. math::

    f(W) \to \frac{f_1}{1 + (2/\pi)\, S_{law} / W}

whatever its breakpoints and inner slopes: the slack is what the large-amplitude
frequency measures. For one joint (Eq. 1) ``S = (1 - k_0/k_1) \varepsilon``, the law's
own offset.

With several clearance joints each ``eps_ref`` is read with the others in contact, and
the nested states follow one mode through releases that turn near-degenerate pairs, so
the law's offset ``S_law`` is not ``S``. :func:`offset_consistent` scales the law's
breakpoints by ``alpha = S / S_law``: the shape of the law (its segments' slopes, the
order of the releases, the breakpoints' ratios) is kept and its contact branch is put
where the structure's is. On the 2-bay mast example ``alpha = 2.68``, the 6-bay mast
1.07, the antenna 0.68. It makes the frequency at large peaks exact on every truss
measured, but the stretched inner segments are too soft at small peaks on the masts
not used in development, so :func:`jointnet.decay.from_model.decay_input` applies it
only when asked (``slack_offset=True``; docs/force-law.md §1.1 has the measurements).
"""

from __future__ import annotations

import numpy as np

from jointnet.decay.force_law import ForceLaw, force_law

__all__ = ["joint_slack", "total_slack", "law_slack", "offset_consistent"]


def joint_slack(jm) -> np.ndarray:
    """Each clearance joint's share ``s_j`` of the contact branch's offset (module notes).

    Parameters
    ----------
    jm : JointModes
        Of the mode (:func:`jointnet.reduction.joint_modes`), normalised at the
        reference DOF (``normalisation_contact == "reference"``).

    Returns
    -------
    ndarray, shape (n_joints,)
        ``s_j`` (m of the reference coordinate), >= 0, in ``jm``'s joint order; 0 for a
        joint without clearance.

    Examples
    --------
    >>> import tempfile, jointnet
    >>> from jointnet.catalogue import write_structure_files
    >>> from jointnet.reduction import joint_modes
    >>> files = write_structure_files("paper-config2", tempfile.mkdtemp(), options={"elements": 20})
    >>> jm = joint_modes(jointnet.load(files["model"]), 1)
    >>> s = joint_slack(jm)
    >>> s.shape, bool(0.0 < s[0] < jm.eps_ref[0])
    ((1,), True)
    """
    from jointnet.reduction.joint_modes import gap_groups, gap_norm

    cs = jm.system.clearance
    k0, kc = np.asarray(cs.k0, dtype=float), np.asarray(cs.k_contact, dtype=float)
    force = np.asarray(jm.joint_force, dtype=float)
    out = np.zeros(len(jm.entries))
    for p, ent in enumerate(jm.entries):
        ent = np.asarray(ent)
        eps, rel = np.asarray(cs.eps)[ent], np.asarray(cs.rel_dof)[ent]
        ratio = np.divide(k0[ent], kc[ent], out=np.zeros(ent.size), where=kc[ent] > 0)
        f_ex = force[p, rel] * (1.0 - ratio)  # beyond the floating spring (module notes)
        out[p] = sum(e * gap_norm(f_ex, i) for e, i in gap_groups(eps, rel))
    return out / float(jm.k_star_contact)


def total_slack(joints) -> float:
    """``S = sum_j s_j`` (m) of a mode's :class:`~jointnet.decay.inputs.JointDecayInput`
    (their ``slack_ref``)."""
    return float(sum(jt.slack_ref for jt in joints))


def law_slack(law: ForceLaw) -> float:
    """``S_law`` (m): where the law's last segment ``F = k* (w - S_law)`` is centred."""
    return -float(law.offset[-1]) / float(law.stiffness[-1])


def offset_consistent(law: ForceLaw, slack: float) -> tuple[ForceLaw, float]:
    """The law with its breakpoints scaled so that its contact branch is centred at
    ``slack`` (module notes).

    Parameters
    ----------
    law : ForceLaw
        Of a mode with at least two breakpoints > 0.
    slack : float
        ``S = sum_j s_j`` (m, :func:`joint_slack`).

    Returns
    -------
    law : ForceLaw
        ``force_law(alpha b, k, m*)``; the input itself when ``alpha`` is undefined
        (fewer than two breakpoints > 0, a law without slack ``S_law <= 0``, or
        ``slack <= 0``).
    alpha : float
        ``S / S_law`` (-), 1 when the law is returned as it is.

    Examples
    --------
    Two joints whose states keep the contact stiffness down to the inner one: the law
    carries 1 mm of slack, the structure's joints 2 mm.

    >>> law = force_law([1e-3, 2e-3], [0.0, 1000.0, 1000.0], 1.0)
    >>> new, alpha = offset_consistent(law, 2e-3)
    >>> round(alpha, 12), new.breakpoints.tolist()
    (2.0, [0.002, 0.004])
    >>> round(law_slack(new), 15)
    0.002
    """
    b = np.asarray(law.breakpoints, dtype=float)
    s_law = law_slack(law)
    if np.count_nonzero(b > 0) < 2 or not s_law > 0 or not slack > 0:
        return law, 1.0
    alpha = float(slack) / s_law
    return force_law(alpha * b, law.stiffness, law.modal_mass), alpha
