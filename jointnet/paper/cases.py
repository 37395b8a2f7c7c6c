r"""Single-joint inputs of the paper's configurations (Sec. II.E, III): pure functions.

:func:`config1_case` and :func:`config2_case` turn a configuration
(:mod:`jointnet.paper.configurations`) into the inputs of
:func:`jointnet.decay.predict_single_joint` and the system of its time-domain
reference, as a :class:`SingleJointCase`.

Configuration 1 (a vertical cantilever whose root is the joint)
---------------------------------------------------------------
The reference coordinate is the tip deflection. ``f1`` is the clamped cantilever's
first frequency and ``f0 = 0`` (floating, the beam turns as a rigid body: Eq. 3); the
modal mass, stiffness, root moment and shear are those of
:func:`jointnet.paper.beams.cantilever_mode`.

- Small-clearance joint (Fig. 15): ``eps = theta0 L`` at the tip; Eqs. (3), (17) with
  ``n = 0`` and (25) (friction), (37) (gravity, the beam's whole weight ``m g`` on the
  joint, which is vertical); structural damping.
- Constricted joint (Fig. 14): Eqs. (3), (17) and (23) with the joint length ``l``
  (the paper caps the effective length of Eq. 21 at the actual length, and the
  reaction law of Eq. 20 needs constants ``k_alpha, k_beta`` that the paper identified
  experimentally and does not print); ``eps`` is our reading
  (:meth:`jointnet.paper.configurations.Config1.clearance`). It only sets how the
  frequency of Eq. (3) falls at small amplitudes; ``eps`` can be given instead.

Configuration 2 (a beam fixed at both ends with a pin joint)
------------------------------------------------------------
While the pin floats each half is a clamped-free cantilever with its own
tip-normalised modal mass ``m* = rho A L_i / 4`` and frequency; the tips collide across
``eps``. The model is the two-tip system of :mod:`jointnet.sim.two_cantilever`. The
reference coordinate is the **mass centre of the two tips**,
``(m_a x_a + m_b x_b)/(m_a + m_b)``: its velocity is continuous through an impact, and
it is the displacement whose envelope measured ``C`` in the calibration
(:mod:`jointnet.calibration`). The paper takes ``f = f0 = f1`` (Sec. III); we use the
stuck pair's frequency ``f1 = sqrt((k_a + k_b)/(m_a + m_b)) / 2 pi``. The clearance lies
in the *relative* coordinate ``x_a - x_b``, not in the reference one, so the peak of the
reference displacement is the amplitude itself (``peak = a``); ``eps`` enters only
Eq. (28). Eq. (28) uses the calibrated constants (:mod:`jointnet.paper.impact_data`) by
default, or the paper's.

The references use viscous damping whose per-cycle ratio is ``1 - delta_SL``: the
paper's ``xi_SL = 1 - (1 - delta_SL)^2`` is exact for ``delta_SL = 1 - a1/a0``
(Eq. 36's approximate form), so that is the decrement the reference is given.
"""

# ruff: noqa: E741  (l and I are the paper's symbols)
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from jointnet.decay.single import (
    ConstrictedFriction,
    GravityFriction,
    Impact,
    SingleJointDecay,
    SmallClearanceFriction,
    predict_single_joint,
)
from jointnet.errors import InputError
from jointnet.laws.impact import PAPER_IMPACT, ImpactCalibration
from jointnet.paper.beams import cantilever_mode
from jointnet.paper.beams import nonnegative as _nonneg
from jointnet.paper.configurations import Config1, Config2
from jointnet.paper.impact_data import calibrated_amplitude_law, calibrated_impact

__all__ = [
    "SingleJointCase",
    "reference_damping_ratio",
    "config1_case",
    "config2_case",
    "case_from_config",
    "predict_case",
]


@dataclass(frozen=True)
class SingleJointCase:
    """Everything :func:`jointnet.decay.predict_single_joint` needs, with its meaning.

    Attributes
    ----------
    name : str
        Short name (used for output folders).
    title : str
        One line for plots and summaries.
    clearance : float
        ``eps`` of Eq. (2) and Eq. (28) (m).
    f0, f1 : float
        Noncontact and contact frequencies (Hz).
    stiffness : float
        Modal stiffness in the reference coordinate (N/m), ``E_I = k a^2 / 2``.
    a0 : float
        Initial amplitude (overshoot beyond the clearance) (m).
    peak_offset : float
        ``peak = a + peak_offset`` (m): the clearance for configuration 1, 0 for
        configuration 2 (the clearance is not in the reference coordinate).
    mechanisms : tuple
        Loss mechanisms (:mod:`jointnet.decay.single`).
    delta_sl : float
        Structural decrement (-).
    n_cycles : int or None
        Cycle cap.
    a_floor : float or None
        Stop below this amplitude (m).
    reference : str
        ``"bilinear"`` (Eq. 1), ``"two_cantilever"`` or ``"none"``.
    reference_system : object
        The reference's system (a ``BilinearOscillator`` or ``TwoCantilever``) or None.
    parameters : Mapping
        The configuration's parameters for reports (SI, named).
    notes : tuple of str
        Readings and choices to print with the results.
    structural_at_mean : bool
        Passed to :func:`jointnet.decay.predict_single_joint` (structural loss at the
        cycle's mean amplitude); False is the paper's Eqs. (33)-(35).
    """

    name: str
    title: str
    clearance: float
    f0: float
    f1: float
    stiffness: float
    a0: float
    peak_offset: float
    mechanisms: tuple[Any, ...]
    delta_sl: float
    n_cycles: int | None
    a_floor: float | None
    reference: str
    reference_system: Any = field(default=None, repr=False)
    parameters: Mapping[str, Any] = field(default_factory=dict, repr=False)
    notes: tuple[str, ...] = ()
    structural_at_mean: bool = False

    @property
    def peak0(self) -> float:
        """Initial peak of the reference displacement (m)."""
        return self.a0 + self.peak_offset


def reference_damping_ratio(delta_sl: float) -> float:
    """Viscous damping ratio whose free decay loses the fraction ``delta_sl`` per cycle.

    .. math:: \\zeta = \\frac{d}{\\sqrt{4\\pi^2 + d^2}}, \\quad d = -\\ln(1 - \\delta_{SL})

    The paper's ``xi_SL = 1 - (1 - delta_SL)^2`` is exact for ``a1 = (1 - delta_SL) a0``.

    Examples
    --------
    >>> round(reference_damping_ratio(0.01), 8)
    0.00159956
    """
    from jointnet.sim.bilinear import damping_ratio_from_log_decrement

    d = _nonneg(delta_sl, "delta_sl")
    if d >= 1.0:
        raise InputError("must lie in [0, 1)", item="delta_sl")
    return damping_ratio_from_log_decrement(-math.log1p(-d))


def config1_case(cfg: Config1) -> SingleJointCase:
    """Single-joint inputs of configuration 1 (module notes).

    Parameters
    ----------
    cfg : Config1

    Returns
    -------
    SingleJointCase

    Examples
    --------
    >>> c = config1_case(Config1(theta0=0.02))
    >>> round(c.clearance * 1e3, 3), c.f0, round(c.f1, 3)
    (10.0, 0.0, 6.627)
    """
    from jointnet.sim.bilinear import BilinearOscillator

    if not isinstance(cfg, Config1):
        raise InputError("must be a Config1", item="cfg")
    mode = cantilever_mode(cfg.beam)
    eps = cfg.clearance()
    peak0 = cfg.initial_peak()
    a0 = peak0 - eps
    if not a0 > 0.0:
        raise InputError(
            f"the initial peak ({peak0:g} m) must exceed the tip clearance ({eps:g} m)",
            item="peak",
        )
    mechs: list[Any] = []
    notes = [
        "dimensions are ours: Fig. 13 of the paper is missing",
        "f0 = 0 (Eq. 3); f1 = clamped cantilever (Euler-Bernoulli)",
        "modal root moment EI phi''(0)/phi(L) = 3.516 EI/L^2 and shear 4.840 EI/L^3 per "
        "unit tip amplitude; modal stiffness k* = (2 pi f1)^2 rho A L / 4",
    ]
    if cfg.root == "small_clearance":
        mechs.append(
            SmallClearanceFriction(
                mu=cfg.mu,
                h=cfg.h,
                E=cfg.joint_E,
                I=cfg.joint_I,
                l=cfg.l,
                moment_per_amplitude=mode.moment_per_tip,
                force_per_amplitude=mode.shear_per_tip,
                name="friction",
            )
        )
        if cfg.gravity > 0.0:
            mechs.append(
                GravityFriction(
                    mu=cfg.mu,
                    m=cfg.beam.mass,
                    g=cfg.gravity,
                    d=cfg.d,
                    theta0=eps / cfg.beam.length,
                    name="gravity",
                )
            )
        notes.append("eps = theta0 L (tip); Eqs. (3), (17) n = 0, (25), (37)")
        title = f"configuration 1, small-clearance joint, theta0 = {eps / cfg.beam.length:g} rad"
        name = "paper-config1-small-clearance"
    else:
        mechs.append(
            ConstrictedFriction(
                mu=cfg.mu,
                b=cfg.b,
                h=cfg.h,
                n=cfg.n,
                E=cfg.joint_E,
                I=cfg.joint_I,
                moment_per_amplitude=mode.moment_per_tip,
                force_per_amplitude=mode.shear_per_tip,
                l=cfg.l,
                name="friction",
            )
        )
        notes.append(
            "Eqs. (3), (17), (23) with l = the joint length (Eq. 20's k_alpha, k_beta "
            "are not printed); eps = tip travel of the joint's compliance under the "
            "prestress friction alone (our reading)"
            if cfg.eps is None
            else "Eqs. (3), (17), (23) with l = the joint length; eps given"
        )
        title = f"configuration 1, constricted joint, n = {cfg.n / 1e6:g} N/mm^2"
        name = "paper-config1-constricted"
    osc = BilinearOscillator(
        f0=0.0,
        f1=mode.freq_hz,
        eps=eps,
        mass=mode.m_star,
        damping_ratio=reference_damping_ratio(cfg.delta_sl),
    )
    params = {
        "configuration": 1,
        "root": cfg.root,
        "beam_length_m": cfg.beam.length,
        "beam_width_m": cfg.beam.width,
        "beam_thickness_m": cfg.beam.thickness,
        "E_Pa": cfg.beam.E,
        "rho_kg_m3": cfg.beam.rho,
        "beam_mass_kg": cfg.beam.mass,
        "theta0_rad": eps / cfg.beam.length if cfg.root == "small_clearance" else None,
        "n_Pa": cfg.n if cfg.root == "constricted" else None,
        "mu": cfg.mu,
        "joint_b_m": cfg.b,
        "joint_h_m": cfg.h,
        "joint_l_m": cfg.l,
        "d_m": cfg.d,
        "gravity_m_s2": cfg.gravity,
        "m_star": mode.m_star,
        "k_star": mode.k_star,
        "moment_per_amplitude_Nm_m": mode.moment_per_tip,
        "force_per_amplitude_N_m": mode.shear_per_tip,
    }
    return SingleJointCase(
        name=name,
        title=title,
        clearance=eps,
        f0=0.0,
        f1=mode.freq_hz,
        stiffness=mode.k_star,
        a0=a0,
        peak_offset=eps,
        mechanisms=tuple(mechs),
        delta_sl=cfg.delta_sl,
        n_cycles=100_000,
        a_floor=cfg.a_floor_fraction * a0,
        reference="bilinear",
        reference_system=osc,
        parameters=MappingProxyType(params),
        notes=tuple(notes),
    )


def config2_case(cfg: Config2, calibration: ImpactCalibration | None = None) -> SingleJointCase:
    """Single-joint inputs of configuration 2 (module notes).

    Parameters
    ----------
    cfg : Config2
    calibration : ImpactCalibration, optional
        Constants of Eq. (28); default from ``cfg.impact_constants``.

    Returns
    -------
    SingleJointCase

    Examples
    --------
    >>> c = config2_case(Config2(), calibration=PAPER_IMPACT)
    >>> round(c.f1, 3), c.peak_offset, round(c.mechanisms[0].mass_ratio, 4)
    (10.242, 0.0, 0.8182)
    """
    from jointnet.sim.two_cantilever import TwoCantilever

    if not isinstance(cfg, Config2):
        raise InputError("must be a Config2", item="cfg")
    if calibration is None:
        calibration = calibrated_impact() if cfg.impact_constants == "calibrated" else PAPER_IMPACT
    left, right = cfg.halves()
    ma_, mb_ = cantilever_mode(left), cantilever_mode(right)
    k_sum = ma_.k_star + mb_.k_star
    m_sum = ma_.m_star + mb_.m_star
    f_c = math.sqrt(k_sum / m_sum) / (2.0 * math.pi)
    rho_m = min(ma_.m_star, mb_.m_star) / max(ma_.m_star, mb_.m_star)
    law = None
    if cfg.impact_constants == "calibrated" and cfg.amplitude_law:
        law = calibrated_amplitude_law(cfg.amplitude_law_kind)
    impact = Impact(
        mass_ratio=rho_m,
        f_a=ma_.freq_hz,
        f_b=mb_.freq_hz,
        restitution=cfg.restitution,
        calibration=calibration,
        name="impact",
        amplitude_law=law,
        pair=(ma_.m_star, ma_.freq_hz, mb_.m_star, mb_.freq_hz),
    )
    system = TwoCantilever(
        m1=ma_.m_star,
        m2=mb_.m_star,
        f1=ma_.freq_hz,
        f2=mb_.freq_hz,
        eps=cfg.eps,
        restitution=cfg.restitution,
        # delta_SL is the decrement of the structure in contact (the pinned beam: the
        # stuck pair, Sec. III); viscous c_i = 2 zeta m_i w_i per tip gives the pair the
        # ratio zeta (m_a w_a + m_b w_b) / (M w_c) (0.98 zeta here), so scale it back
        damping_ratio=reference_damping_ratio(cfg.delta_sl)
        * m_sum
        * f_c
        / (ma_.m_star * ma_.freq_hz + mb_.m_star * mb_.freq_hz),
    )
    params = {
        "configuration": 2,
        "length_m": cfg.length,
        "pin_position": cfg.pin_position,
        "half_lengths_m": [left.length, right.length],
        "width_m": cfg.width,
        "thickness_m": cfg.thickness,
        "E_Pa": cfg.E,
        "rho_kg_m3": cfg.rho,
        "eps_m": cfg.eps,
        "restitution": cfg.restitution,
        "f_a_hz": ma_.freq_hz,
        "f_b_hz": mb_.freq_hz,
        "m_a_kg": ma_.m_star,
        "m_b_kg": mb_.m_star,
        "mass_ratio": rho_m,
        "impact_calibration": calibration.to_dict(),
        "decrement_gradient_m_s": impact.gradient(cfg.eps),
        "amplitude_law": None if law is None else law.source,
    }
    notes = (
        "dimensions are ours: Fig. 13 of the paper is missing; the pin is off centre so "
        "that f_a != f_b (identical halves give no impact by Eq. 28)",
        "reference coordinate: mass centre of the two tips; peak = a (the clearance is "
        "in the relative coordinate)",
        "f = f0 = f1 = stuck pair's frequency sqrt((k_a + k_b)/(m_a + m_b))/(2 pi) (Sec. III)"
        + ("" if law is None else ", times the amplitude law's frequency ratio"),
        f"Eq. (28) constants: {calibration.source}",
    ) + (
        ()
        if law is None
        else (
            "amplitude law (jointnet's extension of Eqs. 27-29, docs/theory.md): "
            f"decrement per cycle eps q G(s) and f = f1 (1 - q eps H(s)/a); {law.source}",
            "structural loss taken at the cycle's mean amplitude (as Eq. 32 takes the "
            "impact loss); the reference's per-tip damping is scaled so that the stuck "
            "pair decays by delta_SL per cycle",
        )
    )
    return SingleJointCase(
        name="paper-config2",
        title=f"configuration 2, pin joint, eps = {cfg.eps * 1e3:g} mm",
        clearance=cfg.eps,
        f0=f_c,
        f1=f_c,
        stiffness=(2.0 * math.pi * f_c) ** 2 * m_sum,
        a0=cfg.peak,
        peak_offset=0.0,
        mechanisms=(impact,),
        delta_sl=cfg.delta_sl,
        n_cycles=100_000,
        a_floor=cfg.a_floor_fraction * cfg.peak,
        reference="two_cantilever",
        reference_system=system,
        parameters=MappingProxyType(params),
        notes=notes,
        structural_at_mean=law is not None,
    )


def case_from_config(
    cfg: Config1 | Config2, calibration: ImpactCalibration | None = None
) -> SingleJointCase:
    """:func:`config1_case` or :func:`config2_case`, whichever fits ``cfg``."""
    if isinstance(cfg, Config1):
        return config1_case(cfg)
    if isinstance(cfg, Config2):
        return config2_case(cfg, calibration)
    raise InputError("must be a Config1 or Config2", item="cfg")


def predict_case(case: SingleJointCase) -> SingleJointDecay:
    """Run :func:`jointnet.decay.predict_single_joint` on a case.

    Examples
    --------
    >>> d = predict_case(config1_case(Config1()))
    >>> d.ended, bool(d.freq_hz[-1] < 0.5 * d.freq_hz[0])
    (True, True)
    """
    return predict_single_joint(
        case.clearance,
        case.f0,
        case.f1,
        case.stiffness,
        a0=case.a0,
        mechanisms=case.mechanisms,
        delta_sl=case.delta_sl,
        n_cycles=case.n_cycles,
        a_floor=case.a_floor,
        structural_at_mean=case.structural_at_mean,
    )
