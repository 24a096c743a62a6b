"""Which bodies move in a mode of the coupled system: their shares of the vehicle's kinetic energy, and a label.

At a pole the mode's contact forces drive the vehicle; the share of each coordinate (wheels,
frames, body) in the vehicle's kinetic energy (:func:`mode_participation`) names the mode
(:func:`mode_label`): ``'body bounce'``, ``'frame 1 pitch'``, ``'wheel 2 on track (P2-type)'``.
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.vehicle import vehicle_response

__all__ = ["mode_participation", "mode_label", "mode_labels", "LABEL_SHARE"]

#: Coordinates whose share of the vehicle's kinetic energy is at least this fraction of the largest share
#: are named together in a mode's label.
LABEL_SHARE = 0.5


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


def mode_label(participation: dict) -> str:
    """A short name for a mode from its kinetic-energy shares (:func:`mode_participation`).

    The coordinates whose share is at least ``LABEL_SHARE`` (0.5) times the
    largest are named: wheels as ``'wheel 2 on track (P2-type)'`` or
    ``'wheels 1, 3 on track (P2-type)'`` (the unsprung mass bouncing on the track
    stiffness), frame and body coordinates by name (``'frame 1 pitch'``,
    ``'body bounce'``), joined by ``' + '``.

    Parameters
    ----------
    participation : dict
        ``{coordinate name: share}``.

    Returns
    -------
    str
        The label (``''`` for an empty dict).
    """
    if not participation:
        return ""
    top = max(participation.values())
    names = [k for k, x in participation.items() if x >= LABEL_SHARE * top]
    wheels = [k.split()[1] for k in names if k.startswith("wheel ")]
    parts = [k for k in names if not k.startswith("wheel ")]
    # the dominant group first
    lead = max(names, key=lambda k: participation[k])
    if wheels:
        w = ("wheel " if len(wheels) == 1 else "wheels ") + ", ".join(wheels) + " on track (P2-type)"
        parts = [w] + parts if lead.startswith("wheel ") else parts + [w]
    return " + ".join(parts)


def mode_labels(model: Model, poles, modes):
    """The label and the kinetic-energy shares of every mode (``{}`` and ``''`` where they cannot be computed).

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
        :func:`mode_label` of each.
    participation : list of dict
        :func:`mode_participation` of each.
    """
    parts, labels = [], []
    for p, x in zip(poles, modes):
        try:
            d = mode_participation(model, p, x)
        except (ValueError, np.linalg.LinAlgError):
            d = {}
        parts.append(d)
        labels.append(mode_label(d))
    return labels, parts
