"""Resonances of the bogie on the track: the poles of the coupled system that show as peaks, at one speed or many.

The contact forces solve ``A(w) dQ = -r`` (docs/theory.md, :eq:`eq-bogie`) with

.. math::

    A_{ij}(\\omega) = G(x_i - x_j; \\omega) + \\delta_{ij}\\left(\\frac{1}{k_H} - \\frac{1}{\\omega^2 M_i}\\right).

The resonances are the poles of ``A^{-1}``: the complex frequencies where
``det A(w) = 0`` (docs/theory.md, :eq:`eq-poles`). With ``exp(i w t)`` a decaying mode has ``Im w > 0``. For
complex ``w`` the receptance ``G`` is the analytic continuation of the
real-axis one: every root of the track's characteristic polynomial keeps the
half-plane side it has on the real axis (limiting absorption for undamped
roots on the imaginary axis), see :mod:`symbogie.numeric.green` and docs/theory.md,
:ref:`theory-continuation`.

Method (all frequencies in Hz, ``p = w / 2 pi``):

1. *Candidates.* The smallest singular value of ``A`` on a fine real grid
   (local minima: the near-axis poles) and on a coarse grid of the complex
   search rectangle ``fmin <= Re p <= fmax``, ``-IM_BELOW <= Im p <= im_max``
   (local minima of ``sigma_min / sigma_max``: poles far from the axis).
2. *Newton on eigenvalue branches.* A pole is a zero of one eigenvalue
   ``mu_k(w)`` of ``A(w)``. Newton steps ``dp = mu_k / mu_k'`` with
   ``mu_k' = (X^{-1} A' X)_kk`` (``X`` right eigenvectors, ``A'`` by central
   differences) converge quadratically; the branch is followed by the overlap
   of eigenvectors. Nearly coincident poles (two far-apart bogies) sit on
   different branches with nearly orthogonal eigenvectors, so each is found
   separately; at every converged pole the other branches whose own Newton
   step is short are refined too, so that none of a cluster is lost.
3. *Counting.* Poles closer than ``MERGE_HZ`` are one cluster; its
   multiplicity is the argument principle's count on a small square around it,
   or, where that square's boundary meets a pole, the number of branches of ``A``
   at the cluster centre with ``|mu_k / mu_k'| < MERGE_HZ`` (the dimension of the
   near null space). The total is checked against the argument principle, the
   winding number of ``det A`` around the search rectangle.
4. *Peaks.* A pole is reported as a resonance if it shows as a peak of the
   gain ``1 / sigma_min(A(2 pi f))`` [N/m] on the real axis (the largest
   contact-force response to any roughness pattern): the gain is sampled on
   ``Re p +- (2 |Im p| + MERGE_HZ)`` and one of its local maxima there must
   have this pole as its nearest, or a pole coincident with it within
   ``MERGE_HZ + SHARE |Im p|`` (a double resonance, e.g. two decoupled
   bogies). Other poles are listed in ``suppressed`` with the reason. For an
   undamped track with ``V != 0`` the continuous sleeper layer radiates free
   waves; in the continued receptance these grow along the wheelbase like
   ``exp(2 pi Im p L / V)``, which gives rows of poles far from the real axis
   (about ``Im p ~ 50 Hz`` for the printed set) and no peak. The default
   search rectangle stops below them (:func:`symbogie.analysis.box.default_im_max`); pass
   ``im_max`` to include them.

   With damping, the gain (an envelope over all roughness patterns) still
   shows each mode of the printed set, while the FRF to one travelling
   roughness can merge them into one peak: that is what
   :func:`symbogie.analysis.damping.damping_study` reports (``peak_frequency_hz``).

Vehicles with bogie frames and a car body (docs/theory.md, :eq:`eq-coupled-vehicle`): ``diag(-1/(w^2 M_i))``
becomes the wheel receptance ``H_v(w)``, ``A = G + I/k_H + H_v``. The Newton convergence
scale uses ``|H_v,ii|`` instead of ``1/|w^2 M_i|``; the vehicle's modes with the wheels held
(zeros of ``det(K_rr + i w C_rr - w^2 M_rr)``) are added as seeds; the argument principle is
applied to ``det A det D_c`` (``D_c`` the vehicle's dynamic stiffness over the sprung wheels,
frames and body), because ``det A`` alone also has poles, the modes of the vehicle in the air.
Every pole is labelled by its modal participation
(:func:`symbogie.analysis.modes.mode_participation`, :func:`symbogie.analysis.modes.mode_label`):
the shares of the vehicle's kinetic energy and the phases of the motion, ``'body bounce'``,
``'frame 1 pitch'``, ``'wheels + - + (kinetic energy 30/49/21 %) on track (P2-type)'``.

Where each step lives:

* :mod:`symbogie.analysis.box` -- the search rectangle (:class:`~symbogie.analysis.box.SearchBox`);
* :mod:`symbogie.analysis.scan` -- ``sigma_min(A)`` on grids, within the memory budget (step 1);
* :mod:`symbogie.analysis.pole_search` -- seeds, Newton, clusters, and
  :func:`~symbogie.analysis.pole_search.coupled_poles` (steps 1-3);
* :mod:`symbogie.analysis.counting` -- the argument principle (step 3);
* :mod:`symbogie.analysis.peaks` -- the peak test (step 4) and :func:`~symbogie.analysis.peaks.frf_peaks`;
* :mod:`symbogie.analysis.modes` -- participation and labels;
* :mod:`symbogie.analysis.continuation` -- the poles followed from speed to speed
  (:func:`resonances_over_speeds`);
* :mod:`symbogie.analysis.damping` -- the damping study;
* this module -- :class:`Resonances`, :func:`resonances`, :func:`resonances_over_speeds`.
"""

from __future__ import annotations

import numpy as np

from ..model.validate import check_positive
from ..model.vehicle import Model, check_model
from ..numeric.parallel import with_blas_single_thread
from ..results import ArrayResult, plot_poles
from .box import SearchBox, check_band, default_im_max
from .continuation import continued_poles, pole_velocity
from .modes import mode_labels
from .peaks import shows_as_peak
from .pole_search import find_poles
from .tolerance import check_resonance_search, zero_within_error

__all__ = ["Resonances", "resonances", "resonances_over_speeds"]


class Resonances(ArrayResult):
    """Resonances of the coupled system: an array of their frequencies [Hz] that carries the poles.

    An array result (:class:`symbogie.results.ArrayResult`): ``numpy.asarray(resonances)`` is
    ``frequency_hz``; the poles, damping ratios, labels and the search are attributes. Printed, it
    says whether the system was damped.

    Parameters
    ----------
    frequency_hz : array_like
        The values, as below.
    poles_hz, damping_ratio, suppressed, count, undamped, band_hz, labels, participation
        As below (positional after ``frequency_hz``, or by keyword).

    Attributes
    ----------
    frequency_hz : ndarray
        ``Re p`` [Hz] of the poles that show as peaks, ascending (with multiplicity).
    poles_hz : complex ndarray
        Those poles ``p = w / 2 pi`` [Hz] (``Im p > 0`` decays).
    damping_ratio : ndarray
        ``Im p / |p|`` [-] of those poles.
    suppressed : list of dict
        ``{"pole_hz": complex, "reason": str}`` for poles found in the search
        rectangle that give no peak.
    count : int or None
        Poles in the search rectangle by the argument principle (None if it
        could not be evaluated).
    undamped : bool
        Whether these are the resonances of the undamped system: the dampings were set to zero
        (``resonances(model, undamped=True)``) or the model has none. :attr:`damping_label` says
        it in a word, for titles and tables.
    band_hz : tuple
        ``(fmin, fmax, im_max)`` of the search rectangle [Hz].
    labels : list of str
        For each pole of ``poles_hz``, which bodies move most and how (:func:`symbogie.analysis.modes.mode_labels`):
        ``'body bounce'``, ``'frame 1 pitch'``, ``'wheels + 0 - (kinetic energy 44/0/56 %) on track
        (P2-type)'`` (the wheels' phase pattern), ... (suppressed poles carry theirs under the key ``"label"``).
    participation : list of dict
        For each pole of ``poles_hz``, ``{coordinate: share of the vehicle's kinetic
        energy}`` (:func:`symbogie.analysis.modes.mode_participation`).
    """

    VALUES = "frequency_hz"
    META = ("poles_hz", "damping_ratio", "suppressed", "count", "undamped", "band_hz", "labels", "participation")
    DEFAULTS = {"suppressed": [], "count": None, "undamped": True, "band_hz": (), "labels": [], "participation": []}
    #: ``to_dict()``: complex numbers as ``[re, im]`` pairs, the units of the numbers in ``units``.
    FIELDS = ("units", "frequency_hz", *META)
    UNITS = {"frequency_hz": "Hz", "poles_hz": "Hz", "damping_ratio": "-", "band_hz": "Hz", "participation": "-"}

    @property
    def frequency_hz(self) -> np.ndarray:
        """``Re p`` [Hz] of the resonances, ascending: the bare array (``numpy.asarray(self)``)."""
        return np.asarray(self)

    @property
    def damping_label(self) -> str:
        """``'undamped'`` or ``'damped'``: which system these resonances are of (:attr:`undamped`), for titles."""
        return "undamped" if self.undamped else "damped"

    #: The same as :attr:`damping_label`.
    kind = damping_label

    def __repr__(self) -> str:
        f = ", ".join(f"{v:.4f}" for v in np.asarray(self).ravel())
        band = f", {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz" if len(self.band_hz or ()) >= 2 else ""
        return f"Resonances({self.damping_label}{band}: [{f}] Hz)"

    __str__ = __repr__

    def plot(self, ax=None):
        """The poles in the complex frequency plane, numbered, each with its mode in the legend.

        Drawn by :func:`symbogie.results.plot_poles`; the title says whether the system is damped.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.
        """
        band = f", {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz" if len(self.band_hz or ()) >= 2 else ""
        return plot_poles(ax, self.poles_hz, labels=self.labels, suppressed=[s["pole_hz"] for s in self.suppressed],
                          title=f"resonances of the {self.kind} coupled system{band}")


@with_blas_single_thread
def resonances(
    model: Model,
    undamped: bool = False,
    *,
    fmin: float = 5.0,
    fmax: float = 200.0,
    im_max: float | None = None,
    df: float | None = None,
    check: bool = True,
) -> Resonances:
    """Resonance frequencies of the bogie on the track, by root finding on ``det A(w) = 0``.

    Parameters
    ----------
    model : Model
        Track and vehicle (any number of wheels; any speed ``V``, including 0).
    undamped : bool
        False (default): the resonances of the model as given, with its track and suspension
        damping (what ``symbogie resonances MODEL`` prints too). True: all dampings are set to
        zero first, the track's and the suspension's
        (:meth:`~symbogie.model.vehicle.Model.without_damping`): the undamped resonances, such
        as the paper's printed 43.1, 44.2 and 44.9 Hz. The result says which
        (:attr:`Resonances.undamped`, :attr:`Resonances.damping_label`).
    fmin, fmax : float
        Band [Hz] of the real parts of the poles searched, ``0 < fmin < fmax``.
    im_max : float, optional
        Upper edge [Hz] of the complex search rectangle; default ``0.1 fmax``, and for an
        undamped track with ``V != 0`` at most ``ln(1e4) |V| / (2 pi L)`` (``L`` the wheelbase).
    df : float, optional
        Spacing [Hz] of the real-axis scan; default ``min(0.05, (fmax - fmin) / 2000)``.
    check : bool
        Count the poles by the argument principle and warn on a mismatch.

    Returns
    -------
    Resonances
        ``frequency_hz`` ascending; poles to ``STEP_TOL_HZ`` (Newton), far
        better than the 1e-4 Hz asked for; each pole labelled by the bodies that
        move most (``labels``, ``participation``). With bogie frames and a body the
        poles include the vehicle's modes (body and frame bounce and pitch: pass a
        ``fmin`` below 1 Hz for the body).
    """
    check_model(model)
    fmin, fmax = check_band(fmin, fmax)
    if df is not None:
        df = check_positive("df", df)
    m = model.without_damping() if undamped else model
    box = SearchBox(fmin, fmax, default_im_max(m, fmax) if im_max is None else check_positive("im_max", im_max))
    check_resonance_search(m, fmin, fmax, df)  # the memory budget and the valid band, up front
    poles, pmodes, f, gain, count = find_poles(m, box, df, check)
    return _result(m, poles, pmodes, count, undamped or _has_no_damping(model), box)


def _has_no_damping(model: Model) -> bool:
    """True if ``model`` has no damping at all (its undamped copy is the model itself)."""
    try:
        return bool(model.without_damping() == model)
    except (TypeError, ValueError):  # a field that does not compare (a user's equations): say damped
        return False


def _result(m: Model, poles, pmodes, count, undamped: bool, box: SearchBox) -> Resonances:
    """The Resonances of the poles found: which show as peaks, Im within its error set to 0, labels."""
    shows, reasons = shows_as_peak(m, poles)
    kept = zero_within_error(m, poles[shows])  # an Im below the pole's error bound is 0, not a sign
    labels, parts = mode_labels(m, poles, pmodes)
    sup = [
        {"pole_hz": complex(p), "reason": r, "label": lab}
        for p, s, r, lab in zip(poles, shows, reasons, labels)
        if not s
    ]
    return Resonances(
        frequency_hz=kept.real.copy(),
        poles_hz=kept,
        damping_ratio=kept.imag / np.abs(kept) if kept.size else np.zeros(0),
        suppressed=sup,
        count=count,
        undamped=bool(undamped),
        band_hz=box.band_hz,
        labels=[lab for lab, s in zip(labels, shows) if s],
        participation=[d for d, s in zip(parts, shows) if s],
    )


@with_blas_single_thread
def resonances_over_speeds(
    model: Model,
    speeds,
    undamped: bool = False,
    *,
    fmin: float = 5.0,
    fmax: float = 200.0,
    df: float | None = None,
    info: bool = False,
):
    """:func:`resonances` at each speed of a sweep, each speed's poles followed from the previous speed's.

    At the first speed, and wherever the check below fails, the poles come from the full
    search of :func:`resonances` (``check=False``). Elsewhere the previous speed's poles are
    followed to the new speed by Newton on their eigenvalue branches
    (:func:`symbogie.analysis.continuation.continued_poles`, one step, at most one bisection), and the
    result is checked against coarse scans of the search rectangle: every local minimum of
    ``sigma_min(A)`` on the real axis (spacing ``SWEEP_REAL_STEP_HZ``) lies within
    ``SWEEP_MATCH`` spacings plus ``|Im p|`` of a followed pole's ``Re p``, every local minimum
    of ``sigma_min / sigma_max`` on a complex grid (spacing ``SWEEP_GRID_HZ``) within
    ``SWEEP_MATCH`` grid spacings of one, and every followed pole next to such a minimum. A
    pole lost, a new one (through the edges of the rectangle, or from a cut-on of an
    undamped moving track) or a disagreement sends that speed to the full search. The poles
    then go through the same clustering, peak test and error bound as in :func:`resonances`.

    Parameters
    ----------
    model : Model
        Track and vehicle; its speed is replaced by each of ``speeds``.
    speeds : array_like, shape (n_V,)
        ``V`` [m/s], finite; neighbouring speeds should be close (a sweep).
    undamped : bool
        Set all dampings to zero first, as :func:`resonances`. Default False (the model as given).
    fmin, fmax : float
        Band [Hz] of the real parts of the poles, ``0 < fmin < fmax``.
    df : float, optional
        Spacing [Hz] of the full search's real-axis scan (as :func:`resonances`).
    info : bool
        Also return ``{"continued": n, "searched": n, "searched_speeds": [...]}``. Default False.

    Returns
    -------
    list of Resonances or (list, dict)
        One per speed, as ``resonances(model.with_speed(V), undamped, fmin=fmin, fmax=fmax,
        check=False)`` gives (``count`` None).
    """
    check_model(model)
    fmin, fmax = check_band(fmin, fmax)
    if df is not None:
        df = check_positive("df", df)
    check_resonance_search(model, fmin, fmax, df)
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    out, stats = [], {"continued": 0, "searched": 0, "searched_speeds": []}
    prev, velocity = None, None
    for V in v:
        m = model.with_speed(float(V))
        m = m.without_damping() if undamped else m
        box = SearchBox(fmin, fmax, default_im_max(m, fmax))
        if velocity is not None:  # the last step's change, scaled to this step
            velocity = velocity[0] * (float(V) - prev[0].speed) / velocity[1]
        found = None if prev is None else continued_poles(prev[0], m, prev[1], prev[2], velocity, box)
        if found is None:
            found = find_poles(m, box, df, check=False)[:2]
            stats["searched"] += 1
            stats["searched_speeds"].append(float(V))
        else:
            stats["continued"] += 1
        poles = np.asarray(found[0], dtype=complex)
        velocity = pole_velocity(prev, m, poles)
        prev = (m, poles, np.array(found[1], dtype=complex).reshape(poles.size, m.vehicle.n_wheels))
        out.append(_result(m, poles, found[1], None, undamped or _has_no_damping(m), box))
    return (out, stats) if info else out
