"""Mode tracking by MAC: the mode of a state that continues a given mode.

A released state's eigenpairs are searched for the mode (or cluster of repeated modes)
that continues the followed one: largest MAC, at or below a bound (interlacing), with
the followed mode's near-degenerate group ranking the candidates when the shape splits
(:func:`track` Notes). Used by the joint modes and the nested release states
(:mod:`jointnet.reduction.joint_modes`, :mod:`jointnet.reduction.nested`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "Tracked",
    "TrackingError",
    "track",
    "group_of",
    "cluster_labels",
    "TRACK_RTOL",
    "PAIR_RTOL",
    "CLUSTER_RTOL",
]

#: Eigenvalues within this relative distance form one (repeated) cluster. 1e-5: a
#: square mast's two bending modes are split by ~2e-6 and their shapes inside the pair
#: swing with perturbations of that size (the rigid penalty's 1e-8 rotates them by 1e-3).
CLUSTER_RTOL = 1e-5
#: Relative tolerance on the bound of :func:`track` (a released state's followed
#: eigenvalue is at most the followed one of the state before). It must cover what
#: separates two computed eigenvalues of the same unchanged mode: a cluster's mean over
#: members within :data:`CLUSTER_RTOL` (1e-5), and the eigensolvers' errors, far below
#: (warm solver: residual <= 1e-9 relative, so the eigenvalue is within that by
#: Krylov-Weinstein; dense and ARPACK solves: ~1e-12).
TRACK_RTOL = CLUSTER_RTOL
#: Consecutive eigenvalues within this relative gap form the followed mode's group (a
#: near-degenerate pair) for :func:`track`. A clearance release moves the followed
#: eigenvalue by up to tens of percent (a mast's knee: 66 to 35 Hz), far more than a
#: pair's split (0.1-1 % on the masts), so the pair's members mix; modes 5 % apart are
#: still turned by such a release. The group only ranks the candidates when the shape
#: has split (:func:`track` Notes), so its width is not critical.
PAIR_RTOL = 0.05


@dataclass(frozen=True)
class Tracked:
    """The mode of a state that continues a given mode.

    Attributes
    ----------
    y : ndarray, shape (d,)
        Its shape in the state's coordinates, unit modal mass.
    theta : float
        Its eigenvalue, rad^2/s^2 (0 when ``floating``), at most the bound of
        :func:`track` (see ``capped``).
    mac : float
        MAC against the mode followed.
    floating : bool
        It is a zero-frequency mode (the released joint floats as a mechanism).
    mechanism : bool
        The state has more zero-frequency modes than the contact state.
    theta_mode : float
        The eigenvalue of the chosen mode (or cluster mean) itself; differs from
        ``theta`` only when ``capped``.
    capped : bool
        The chosen mode lies above the bound, within the followed group; ``theta`` is
        the bound (:func:`track` Notes).
    """

    y: np.ndarray
    theta: float
    mac: float
    floating: bool
    mechanism: bool
    theta_mode: float = np.nan
    capped: bool = False


class TrackingError(RuntimeError):
    """Internal: a followed mode above the bound that interlacing sets (a bug, not input)."""


def group_of(theta: np.ndarray, i: int, rtol: float | None = None) -> np.ndarray:
    """Indices of the (near-)degenerate group of eigenvalue ``i``: a chain of neighbours.

    Consecutive ascending eigenvalues whose relative gap is at most ``rtol``
    (:data:`PAIR_RTOL`) belong to one group.

    Examples
    --------
    >>> group_of(np.array([1.0, 2.0, 2.02, 2.05, 3.0]), 2).tolist()
    [1, 2, 3]
    """
    rtol = PAIR_RTOL if rtol is None else rtol
    theta = np.asarray(theta, float)
    lo = hi = int(i)
    while lo > 0 and theta[lo] - theta[lo - 1] <= rtol * abs(theta[lo]):
        lo -= 1
    while hi + 1 < theta.size and theta[hi + 1] - theta[hi] <= rtol * abs(theta[hi + 1]):
        hi += 1
    return np.arange(lo, hi + 1)


def cluster_labels(theta, lam_ref: float, mech_rtol: float) -> np.ndarray:
    """Cluster number of each ascending eigenvalue: repeated ones share a number.

    Neighbours within :data:`CLUSTER_RTOL`, or both zero-frequency
    (``theta <= mech_rtol * lam_ref``), are one cluster.

    Examples
    --------
    >>> cluster_labels(np.array([0.0, 1e-9, 1.0, 1.0 + 1e-7, 2.0]), 1.0, 1e-6).tolist()
    [0, 0, 1, 1, 2]
    """
    theta = np.asarray(theta, float)
    zero = theta <= mech_rtol * lam_ref
    label = np.zeros(theta.size, int)
    for i in range(1, theta.size):
        same = (zero[i] and zero[i - 1]) or (
            abs(theta[i] - theta[i - 1]) <= CLUSTER_RTOL * max(abs(theta[i]), abs(theta[i - 1]))
        )
        label[i] = label[i - 1] + (0 if same else 1)
    return label


def track(
    theta,
    X,
    c,
    lam_ref: float,
    n_zero_contact: int,
    mech_rtol: float,
    *,
    bound: float | None = None,
    top: float | None = None,
    group=None,
    rtol: float | None = None,
) -> Tracked:
    """Follow a mode into a state: by MAC, cluster by cluster, at or below a bound.

    .. math::

        \\mathrm{MAC}_i = \\frac{(x_i^T M x_{ref})^2}{(x_i^T M x_i)(x_{ref}^T M x_{ref})}
        = c_i^2

    Repeated eigenvalues (within :data:`CLUSTER_RTOL`, or all below the mechanism
    threshold) are one cluster: its MAC is the sum of its members' and the tracked
    shape is the M-projection of the followed mode onto it, so that the choice does not
    depend on the arbitrary basis the eigensolver returns inside a cluster.

    Parameters
    ----------
    theta : ndarray, shape (p,)
        Eigenvalues of the state, ascending, rad^2/s^2.
    X : ndarray, shape (d, p)
        Eigenvectors, M-orthonormal.
    c : ndarray, shape (p,)
        ``X^T M x_ref / |x_ref|_M``.
    lam_ref : float
        Eigenvalue of the followed contact mode, rad^2/s^2 (scale of the zero test).
    n_zero_contact : int
        Zero-frequency modes of the contact state (rigid-body modes).
    mech_rtol : float
        A mode is zero-frequency when ``theta <= mech_rtol * lam_ref``.
    bound : float, optional
        The followed mode's eigenvalue in the state it comes from (rad^2/s^2): the state
        here releases more, so its followed eigenvalue is at most this (Notes). None:
        no bound (the plain largest MAC).
    top : float, optional
        The highest eigenvalue (rad^2/s^2) the followed shape's own continuation may
        have: the top of the followed mode's (near-)degenerate group in the state it
        comes from, and never above the top of the contact mode's group (Notes).
        Default ``bound``.
    group : ndarray, shape (p,), optional
        Each mode's overlap with the followed mode's (near-)degenerate group in the
        state it comes from, ``sum_g (x_i^T M y_g)^2`` (:func:`group_of`); default
        ``c**2`` (a group of one).
    rtol : float, optional
        Relative tolerance on the bound (:data:`TRACK_RTOL`).

    Returns
    -------
    Tracked

    Raises
    ------
    TrackingError
        No mode at or below the bound (cannot happen for a correct eigensolution: the
        state has at least as many eigenvalues at or below the bound as the state it
        comes from has up to the followed one).

    Notes
    -----
    Releasing a joint (a constraint removed, or a spring softened) lowers every
    eigenvalue: the ``k``-th eigenvalue of the released state is at most the ``k``-th
    of the state before (Courant-Fischer; the Ritz problems keep it exactly, their
    bases nest). A single released eigenvector that resembles the followed shape may
    still lie above the followed eigenvalue: inside a near-degenerate pair the release
    turns the pair, and a mode that drops from above mixes into it. The rule:

    1. the cluster with the largest MAC is followed if it lies at or below
       ``bound (1 + rtol)``;
    2. if it lies above the bound but not above ``top`` (the pair that the followed
       mode belongs to has turned: its members trade shape), its shape is still
       followed and its eigenvalue is capped at the bound (``capped``); the excess is
       at most the pair's split;
    3. above ``top`` it is another mode (one pulled down from above, which took part
       of the shape): among the elastic clusters at or below the bound, the one with
       the largest overlap with the followed group (``group``: the subspace of the
       contact mode's pair) plus MAC is followed (a zero-frequency cluster only when no
       elastic one is left: a mechanism continues the mode only if it holds most of
       it, rule 1).

    So the followed eigenvalue never exceeds the bound, and never follows a mode
    above the followed group.

    Examples
    --------
    >>> t = track(np.array([1.0, 2.0]), np.eye(2), np.array([0.6, 0.8]), 1.0, 0, 1e-6)
    >>> round(t.mac, 2), t.theta
    (0.64, 2.0)
    >>> t = track(np.array([1.0, 2.0]), np.eye(2), np.array([0.6, 0.8]), 1.0, 0, 1e-6,
    ...           bound=1.9, top=2.0)
    >>> round(t.mac, 2), t.theta, t.capped
    (0.64, 1.9, True)
    >>> c = np.sqrt([0.3, 0.25, 0.45])
    >>> t = track(np.array([1.0, 2.0, 3.0]), np.eye(3), c, 1.0, 0, 1e-6, bound=1.5)
    >>> round(t.mac, 2), t.theta, t.capped
    (0.3, 1.0, False)
    """
    theta = np.asarray(theta, float)
    c = np.asarray(c, float)
    zero = theta <= mech_rtol * lam_ref
    label = cluster_labels(theta, lam_ref, mech_rtol)
    weight = np.bincount(label, weights=c**2)
    best = int(np.argmax(weight))
    capped = False
    if bound is not None:
        tol = TRACK_RTOL if rtol is None else float(rtol)
        n_cl = int(label[-1]) + 1 if theta.size else 0
        # bincount with weights gives floats (numpy's stubs say intp)
        cl_theta: np.ndarray = np.bincount(
            label, weights=np.where(zero, 0.0, theta), minlength=n_cl
        )
        cl_theta = cl_theta / np.maximum(np.bincount(label, minlength=n_cl), 1)
        cl_zero = np.bincount(label, weights=(~zero).astype(float), minlength=n_cl) == 0
        ok = cl_zero | (cl_theta <= float(bound) * (1.0 + tol))
        top_ = float(bound) if top is None else max(float(top), float(bound))
        if not ok[best]:
            if weight[best] > 0.5 or cl_theta[best] <= top_ * (1.0 + tol):
                capped = True
            else:
                if not ok.any():
                    raise TrackingError(
                        f"no mode at or below the followed eigenvalue {bound:.6g} rad^2/s^2 "
                        f"(lowest {theta.min():.6g}): the eigensolution is inconsistent"
                    )
                g = c**2 if group is None else np.asarray(group, float)
                score = np.bincount(label, weights=g, minlength=n_cl) + weight
                # a mechanism continues the mode only when it holds the most of it
                cand = ok & ~cl_zero if np.any(ok & ~cl_zero) else ok
                best = int(np.flatnonzero(cand)[np.argmax(score[cand])])
    sel = label == best
    nc = float(np.linalg.norm(c[sel]))
    if nc == 0.0:
        y = X[:, sel][:, 0]
    else:
        y = X[:, sel] @ c[sel] / nc
    floating = bool(zero[sel].all())
    theta_mode = 0.0 if floating else float(np.mean(theta[sel]))
    th = theta_mode
    if bound is not None and not floating:
        tol = TRACK_RTOL if rtol is None else float(rtol)
        if capped:
            th = float(bound)
        elif theta_mode > float(bound) * (1.0 + tol):
            raise TrackingError(
                f"followed eigenvalue {theta_mode:.9g} above the bound {bound:.9g} rad^2/s^2"
            )
    return Tracked(
        y=y,
        theta=th,
        mac=float(min(1.0, weight[best])),
        floating=floating,
        mechanism=bool(np.count_nonzero(zero) > n_zero_contact),
        theta_mode=theta_mode,
        capped=capped,
    )
