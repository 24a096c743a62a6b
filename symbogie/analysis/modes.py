"""Which bodies move in a mode of the coupled system, and how: energy shares, phase pattern, a label.

At a pole the mode's contact forces drive the vehicle; the share of each coordinate (wheels,
frames, body) in the vehicle's kinetic energy (:func:`mode_participation`) and the relative
phases of their motion (:func:`mode_amplitudes`, :func:`phase_pattern`) name the mode
(:func:`mode_label`): ``'body bounce'``, ``'frame 1 pitch'``, and for the wheels bouncing on
the track the pattern of their phases with their shares,
``'wheels + - + (kinetic energy 29/50/21 %) on track (P2-type)'``: ``+`` in phase with the
first moving wheel, ``-`` in anti-phase, ``0`` at rest, ``~`` about a quarter period apart.
A vehicle of several bogies gets a pattern per bogie (``'+ - + | - + -'``) and how the bogies
combine (``'bogies in anti-phase'``). Where two modes differ only in that combination their
poles nearly coincide (the bogies couple weakly through the rail): :func:`mode_labels` says so
in both labels (a near-degenerate pair).
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.vehicle import vehicle_response

__all__ = [
    "mode_participation",
    "mode_amplitudes",
    "phase_pattern",
    "wheel_groups",
    "mode_label",
    "mode_labels",
    "LABEL_SHARE",
    "ZERO_AMPLITUDE",
    "PHASE_TOLERANCE_DEG",
    "SAME_SHAPE",
    "DEGENERATE_SHARE",
]

#: Coordinates whose share of the vehicle's kinetic energy is at least this fraction of the largest share
#: are named together in a mode's label.
LABEL_SHARE = 0.5
#: An amplitude below this fraction of the largest is ``0`` in a phase pattern (an energy share below 1 %
#: of the largest).
ZERO_AMPLITUDE = 0.1
#: [deg] A phase within this angle of the reference is ``+``, within it of the opposite ``-``; between, ``~``.
PHASE_TOLERANCE_DEG = 60.0
#: Bogies move in one pattern (up to a sign) if the normalised overlap of their wheels' motions is at least this.
SAME_SHAPE = 0.9
#: Two poles closer than this fraction of their frequency, whose labels name the same bodies, are a
#: near-degenerate pair.
DEGENERATE_SHARE = 1e-3


def mode_participation(model: Model, pole_hz, contact_force) -> dict:
    """Share of each vehicle coordinate in the kinetic energy of a mode of the coupled system.

    At the pole ``p`` (``w = 2 pi p``) the mode's contact forces ``dQ`` (a null
    vector of ``A(w)``) drive the vehicle: ``u = -D(w)^{-1} B dQ`` (docs/theory.md,
    :eq:`eq-dynamic-stiffness`). The share of coordinate ``k`` is (:eq:`eq-participation`)

    .. math::

        s_k = \\frac{M_{kk} |u_k|^2}{\\sum_l M_{ll} |u_l|^2},

    its part of the vehicle's kinetic energy (``M`` is diagonal: wheel, frame and
    body masses and pitch inertias). The track's own motion is not counted.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    pole_hz : complex
        The pole ``p = w / 2 pi`` [Hz].
    contact_force : array_like of complex, shape (n_wheels,)
        The mode's contact forces ``dQ`` (any normalisation).

    Returns
    -------
    dict
        ``{coordinate name: share}`` with the names of
        :meth:`~symbogie.model.vehicle.Vehicle.coordinate_names` (``'wheel 1'``,
        ``'frame 1 bounce'``, ``'body pitch'``, ...); the shares add up to 1.

    Raises
    ------
    ValueError
        If ``pole_hz`` is zero or not finite, or ``contact_force`` has the wrong length.
    """
    check_model(model)
    v = model.vehicle
    w = 2.0 * np.pi * complex(pole_hz)
    q = np.asarray(contact_force, dtype=complex).reshape(1, -1)
    u = vehicle_response(v, np.array([w]), q)[0]
    m = np.concatenate(
        [
            np.asarray(v.masses, dtype=float),
            np.array([x for b in v.bogies for x in (b.frame_mass, b.frame_pitch_inertia)]),
            np.array([] if v.body is None else [v.body.mass, v.body.pitch_inertia]),
        ]
    )
    e = m * np.abs(u) ** 2
    total = e.sum()
    e = e / total if total > 0 and np.isfinite(total) else np.full(e.shape, 1.0 / e.size)
    return {name: float(x) for name, x in zip(v.coordinate_names(), e)}


def mode_amplitudes(model: Model, pole_hz, contact_force) -> dict:
    """The complex amplitude of each vehicle coordinate in a mode: ``u = -D(w)^{-1} B dQ`` at the pole.

    The motion whose kinetic energy :func:`mode_participation` shares out; its phases give the
    mode's pattern (:func:`phase_pattern`). For free wheels ``u_i = dQ_i / (w^2 M_i)``: the
    wheels' phases are those of the mode's contact forces.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    pole_hz : complex
        The pole ``p = w / 2 pi`` [Hz].
    contact_force : array_like of complex, shape (n_wheels,)
        The mode's contact forces ``dQ`` (any normalisation).

    Returns
    -------
    dict
        ``{coordinate name: complex amplitude}`` [m, rad] (in the normalisation of
        ``contact_force``), names as :meth:`~symbogie.model.vehicle.Vehicle.coordinate_names`.

    Raises
    ------
    ValueError
        If ``pole_hz`` is zero or not finite, or ``contact_force`` has the wrong length.
    """
    check_model(model)
    v = model.vehicle
    q = np.asarray(contact_force, dtype=complex).reshape(1, -1)
    u = vehicle_response(v, np.array([2.0 * np.pi * complex(pole_hz)]), q)[0]
    return {name: complex(x) for name, x in zip(v.coordinate_names(), u)}


def phase_pattern(amplitudes) -> list:
    """The sign of each part of a motion relative to its first moving part: ``+``, ``-``, ``0`` or ``~``.

    The reference is the first amplitude of at least ``ZERO_AMPLITUDE`` (0.1) times the
    largest; a smaller amplitude is ``0``; the others are ``+`` within ``PHASE_TOLERANCE_DEG``
    (60 deg) of the reference's phase, ``-`` within it of the opposite phase, and ``~`` between
    (about a quarter period apart).

    Parameters
    ----------
    amplitudes : sequence of complex
        The complex amplitudes, e.g. the wheels' of :func:`mode_amplitudes`.

    Returns
    -------
    list of str
        One sign per amplitude (all ``0`` if every amplitude is zero).
    """
    a = np.asarray(list(amplitudes), dtype=complex)
    top = float(np.max(np.abs(a))) if a.size else 0.0
    if not (top > 0 and np.isfinite(top)):
        return ["0"] * a.size
    moving = np.abs(a) >= ZERO_AMPLITUDE * top
    ref = a[int(np.argmax(moving))]
    out = []
    for x, m in zip(a, moving):
        angle = abs(float(np.degrees(np.angle(x / ref)))) if m else 0.0
        if not m:
            out.append("0")
        elif angle <= PHASE_TOLERANCE_DEG:
            out.append("+")
        elif angle >= 180.0 - PHASE_TOLERANCE_DEG:
            out.append("-")
        else:
            out.append("~")
    return out


def wheel_groups(vehicle) -> list:
    """The wheels by bogie: each bogie frame's wheels, or free wheels split where a spacing exceeds twice the least.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its ``bogies``, or the ``axle_spacing`` [m] of free wheels).

    Returns
    -------
    list of list of int
        The wheel indices (leading wheel 0) of each group, in order; one group for one bogie.
        Wheels in no bogie frame of a vehicle with frames are groups of their own.
    """
    if vehicle.bogies:
        groups = [sorted(int(i) for i in b.wheels) for b in vehicle.bogies]
        held = {i for g in groups for i in g}
        return sorted(groups + [[i] for i in range(vehicle.n_wheels) if i not in held])
    spacing = list(vehicle.axle_spacing)
    least = min(spacing) if spacing else 0.0
    groups = [[0]]
    for i, a in enumerate(spacing):
        if a > 2.0 * least:
            groups.append([])
        groups[-1].append(i + 1)
    return groups


def _bogie_relation(wheels: np.ndarray, groups: list) -> str:
    """``'bogies in phase'``, ``'bogies in anti-phase'`` or ``'bogies + - +'`` where every bogie moves alike."""
    if len(groups) < 2 or len({len(g) for g in groups}) != 1:
        return ""
    first = wheels[groups[0]]
    signs = []
    for g in groups:
        u = wheels[g]
        norm = float(np.linalg.norm(first) * np.linalg.norm(u))
        overlap = complex(np.vdot(first, u)) / norm if norm > 0 else 0.0
        if abs(overlap) < SAME_SHAPE:
            return ""
        signs.append(phase_pattern([1.0, overlap])[1])
    if set(signs) == {"+"}:
        return "bogies in phase"
    if signs == ["+", "-"]:
        return "bogies in anti-phase"
    return "bogies " + " ".join(signs)


def _wheel_part(participation: dict, amplitudes: dict, groups) -> str:
    """``'wheels + - + (kinetic energy 29/50/21 %) on track (P2-type)'``, and how the bogies combine."""
    names = [k for k in participation if k.startswith("wheel ")]
    wheels = np.array([amplitudes.get(k, 0.0) for k in names], dtype=complex)
    share = [100.0 * participation[k] for k in names]
    groups = groups or [list(range(len(names)))]
    signs = phase_pattern(wheels)
    pattern = " | ".join(" ".join(signs[i] for i in g) for g in groups)
    energy = " | ".join("/".join(f"{share[i]:.0f}" for i in g) for g in groups)
    relation = _bogie_relation(wheels, groups)
    return f"wheels {pattern} (kinetic energy {energy} %) on track (P2-type)" + (f", {relation}" if relation else "")


def _pair_relation(names: list, amplitudes: dict) -> str:
    """``' in phase'`` or ``' in anti-phase'`` for two named coordinates of one kind (two frames' bounce)."""
    if len(names) != 2 or names[0].split()[-1] != names[1].split()[-1]:
        return ""
    sign = phase_pattern([amplitudes.get(names[0], 0.0), amplitudes.get(names[1], 0.0)])[1]
    return {"+": " in phase", "-": " in anti-phase"}.get(sign, "")


def mode_label(participation: dict, amplitudes: dict | None = None, groups=None) -> str:
    """A short name for a mode from its kinetic-energy shares (:func:`mode_participation`) and its phases.

    The coordinates whose share is at least ``LABEL_SHARE`` (0.5) times the largest are named,
    joined by ``' + '``: frame and body coordinates by name (``'frame 1 pitch'``,
    ``'body bounce'``), the wheels (the unsprung mass bouncing on the track stiffness) as
    ``'wheels 1, 3 on track (P2-type)'``. With ``amplitudes`` (:func:`mode_amplitudes`) the
    wheels are named by the pattern of their phases instead (:func:`phase_pattern`), every
    wheel with its share of the kinetic energy,
    ``'wheels + - + (kinetic energy 29/50/21 %) on track (P2-type)'``, one pattern per bogie
    of ``groups`` (``'+ - + | - + -'``) followed by how the bogies combine
    (``', bogies in anti-phase'``); two named coordinates of one kind get their relative
    phase (``'frame 1 bounce + frame 2 bounce in anti-phase'``).

    Parameters
    ----------
    participation : dict
        ``{coordinate name: share}``.
    amplitudes : dict, optional
        ``{coordinate name: complex amplitude}`` of the same mode.
    groups : list of list of int, optional
        The wheels of each bogie (:func:`wheel_groups`); all wheels one group by default.

    Returns
    -------
    str
        The label (empty for an empty dict).
    """
    if not participation:
        return ""
    top = max(participation.values())
    names = [k for k, x in participation.items() if x >= LABEL_SHARE * top]
    wheels = [k.split()[1] for k in names if k.startswith("wheel ")]
    parts = [k for k in names if not k.startswith("wheel ")]
    if amplitudes is not None and parts:
        parts[-1] += _pair_relation(parts, amplitudes)
    lead = max(names, key=lambda k: participation[k])  # the dominant group first
    if wheels:
        if amplitudes is not None and sum(k.startswith("wheel ") for k in participation) > 1:
            w = _wheel_part(participation, amplitudes, groups)
        else:
            w = ("wheel " if len(wheels) == 1 else "wheels ") + ", ".join(wheels) + " on track (P2-type)"
        parts = [w] + parts if lead.startswith("wheel ") else parts + [w]
    return " + ".join(parts)


def _named(participation: dict) -> frozenset:
    """The bodies a label names (the wheels as one): what the two modes of a near-degenerate pair share."""
    if not participation:
        return frozenset()
    top = max(participation.values())
    return frozenset("wheels" if k.startswith("wheel ") else k for k, x in participation.items()
                     if x >= LABEL_SHARE * top)


def _pair_notes(poles, parts: list, labels: list) -> list:
    """The labels, each with a note where its pole and one of the same named bodies nearly coincide."""
    p = np.asarray(poles, dtype=complex)
    out = list(labels)
    for i in range(p.size):
        for j in range(p.size):
            if i == j or not labels[i] or abs(p[i] - p[j]) > DEGENERATE_SHARE * abs(p[i]):
                continue
            if _named(parts[i]) != _named(parts[j]):
                continue
            split = abs(p[i] - p[j])
            apart = "at the same frequency" if split < 5e-7 else f"{split:.1g} Hz apart"
            out[i] += (f"; near-degenerate pair with {p[j].real:.4f} Hz, {apart} (one motion of each bogie, "
                       "in phase and in anti-phase: the bogies barely couple)")
            break
    return out


def mode_labels(model: Model, poles, modes):
    """The label and the kinetic-energy shares of every mode (``{}`` and an empty label where not computable).

    Each label is :func:`mode_label` with the mode's phases (:func:`mode_amplitudes`) and the
    vehicle's bogies (:func:`wheel_groups`). Where two poles lie within ``DEGENERATE_SHARE`` of
    their frequency and name the same bodies (one pattern in each of two bogies, combined in
    phase and in anti-phase), both labels say that they are a near-degenerate pair, and with
    which frequency.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    poles : sequence of complex
        The poles [Hz].
    modes : sequence of complex ndarray
        Their contact forces (eigenvectors of ``A``), in the same order.

    Returns
    -------
    labels : list of str
        The label of each.
    participation : list of dict
        :func:`mode_participation` of each.
    """
    groups = wheel_groups(model.vehicle)
    parts, labels = [], []
    for p, x in zip(poles, modes):
        try:
            d = mode_participation(model, p, x)
            amplitudes = mode_amplitudes(model, p, x)
        except (ValueError, np.linalg.LinAlgError):
            d, amplitudes = {}, None
        parts.append(d)
        labels.append(mode_label(d, amplitudes, groups))
    return _pair_notes(poles, parts, labels), parts
