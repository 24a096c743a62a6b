"""The poles at the next speed of a sweep, followed from the last speed's and checked against coarse scans.

:func:`symbogie.analysis.resonance.resonances_over_speeds` searches the first speed in full
(:func:`symbogie.analysis.pole_search.find_poles`) and follows the poles from each speed to the
next (:func:`continued_poles`: Newton on their eigenvalue branches,
:func:`symbogie.analysis.poles.follow_poles`). The followed set is accepted only if coarse scans
of the search rectangle agree with it: every local minimum of ``sigma_min(A)`` on the real axis
(spacing ``SWEEP_REAL_STEP_HZ``) lies within ``SWEEP_MATCH`` spacings plus ``|Im p|`` of a
followed pole's ``Re p``, every local minimum of ``sigma_min / sigma_max`` on a complex grid
(spacing ``SWEEP_GRID_HZ``) within ``SWEEP_MATCH`` grid spacings of one, every followed pole sits
next to such a minimum, and Newton from the minima no pole explains finds no new pole. Otherwise
that speed is searched afresh.
"""

from __future__ import annotations

import numpy as np

from ..model.vehicle import Model
from .box import SearchBox
from .pole_search import NEWTON_PATIENCE, clusters
from .poles import MERGE_HZ, follow_poles, newton
from .scan import local_minima_1d, local_minima_2d, smin_at

__all__ = ["continued_poles", "pole_velocity", "SWEEP_REAL_STEP_HZ", "SWEEP_GRID_HZ", "SWEEP_MATCH"]

#: Spacing [Hz] of the coarse real-axis scan that checks a set of poles continued from the previous speed.
SWEEP_REAL_STEP_HZ = 0.25
#: Spacing [Hz] of the coarse complex grid of the same check.
SWEEP_GRID_HZ = 2.0
#: A scan minimum within this many scan spacings of a pole (plus ``|Im p|`` on the real axis) is that pole's.
SWEEP_MATCH = 1.5


def _coarse_minima(m: Model, box: SearchBox):
    """Local minima of sigma_min(A) on a coarse real-axis scan and of sigma_min/sigma_max on a coarse grid."""
    fmin, fmax, im_max = box.fmin, box.fmax, box.im_max
    n_r = max(int(np.ceil((fmax - fmin) / SWEEP_REAL_STEP_HZ)) + 1, 3)
    fr = np.linspace(fmin, fmax, n_r)
    real = fr[local_minima_1d(smin_at(m, fr))]
    grid = np.zeros(0, complex)
    if im_max > SWEEP_GRID_HZ:
        g = SWEEP_GRID_HZ
        fc = np.linspace(fmin, fmax, max(int((fmax - fmin) / g) + 1, 3))
        fi = np.linspace(g / 2, im_max, max(int(im_max / g) + 1, 3))
        F = fc[None, :] + 1j * fi[:, None]
        ii, jj = local_minima_2d(smin_at(m, F.ravel(), normalise=True).reshape(F.shape))
        grid = F[ii, jj]
    return real, grid, fr[1] - fr[0]


def _unexplained(m: Model, poles: np.ndarray, box: SearchBox):
    """Coarse scan minima that no pole explains, and whether every pole sits next to a minimum.

    A real-axis minimum is a pole's if the pole lies below the grid (``|Im p| <= SWEEP_GRID_HZ / 2``)
    and within ``SWEEP_MATCH`` scan spacings plus ``|Im p|`` of the minimum in ``Re p``; a grid
    minimum is a pole's if within ``SWEEP_MATCH`` grid spacings in both directions.
    """
    real, grid, hr = _coarse_minima(m, box)
    near = np.abs(poles.imag) <= 0.5 * SWEEP_GRID_HZ  # below the grid: the real-axis scan sees these
    reach = np.where(near, SWEEP_MATCH * hr + np.abs(poles.imag), -1.0)  # a near pole's dip on the real axis
    on_real = np.abs(poles.real[:, None] - real[None, :]) <= reach[:, None]  # (poles, real minima)
    h = SWEEP_MATCH * SWEEP_GRID_HZ
    d = poles[:, None] - grid[None, :]
    on_grid = (np.abs(d.real) <= h) & (np.abs(d.imag) <= h)  # (poles, grid minima)
    seeds = np.concatenate([real[~on_real.any(axis=0)].astype(complex), grid[~on_grid.any(axis=0)]])
    supported = bool((on_real.any(axis=1) | on_grid.any(axis=1)).all())
    return seeds, supported


def _nothing_new(m: Model, poles: np.ndarray, seeds: np.ndarray, box: SearchBox) -> bool:
    """Newton from every unexplained seed (on its shortest-step branch, as the full search's grid seeds):
    True if none converges inside the rectangle to a pole not already in ``poles``."""
    if seeds.size == 0:
        return True
    p, _, ok = newton(m, seeds, box=box.newton_limits(), patience=NEWTON_PATIENCE)  # the shortest step's branch
    inside = ok & box.contains(p)
    for q in p[inside]:
        if poles.size == 0 or np.min(np.abs(poles - q)) > 1e3 * MERGE_HZ:
            return False
    return True


def continued_poles(m_prev: Model, m: Model, prev_poles, prev_modes, velocity, box: SearchBox):
    """The poles of ``m`` followed from those of ``m_prev``, or None where a fresh search is needed.

    One step of :func:`symbogie.analysis.poles.follow_poles` (at most one bisection), then the
    checks of the module docstring; a pole lost, a failed step or a coarse scan that shows
    something new gives None.

    Parameters
    ----------
    m_prev, m : Model
        The models at the last speed and at this one (as searched: dampings as given).
    prev_poles : complex ndarray, shape (n,)
        The poles at the last speed [Hz].
    prev_modes : complex ndarray, shape (n, n_wheels)
        Their eigenvectors (contact forces).
    velocity : complex ndarray or None
        The predicted change of each pole over this step [Hz] (:func:`pole_velocity`), or None.
    box : SearchBox
        The search rectangle at this speed [Hz].

    Returns
    -------
    tuple or None
        ``(poles, modes)`` as :func:`symbogie.analysis.pole_search.clusters` gives them, or None.
    """
    p, x = prev_poles, prev_modes
    if p.size:
        try:
            p, x = follow_poles((m_prev, m), p, modes=x, max_depth=1, patience=NEWTON_PATIENCE,
                                velocity_hz=velocity)
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            return None
        inside = box.contains(p)
        p, x = p[inside], x[inside]
    seeds, supported = _unexplained(m, p, box)
    if not supported or not _nothing_new(m, p, seeds, box):
        return None
    return clusters(m, list(p), list(x))


def pole_velocity(prev, m: Model, poles: np.ndarray):
    """The change of each pole over the last speed step and that step [m/s], or None (not plainly the same poles).

    Parameters
    ----------
    prev : tuple or None
        ``(model, poles, modes)`` at the last speed, or None at the first.
    m : Model
        The model at this speed.
    poles : complex ndarray, shape (n,)
        The poles at this speed [Hz].

    Returns
    -------
    tuple or None
        ``(change of each pole [Hz], speed step [m/s])``, or None (no prediction).
    """
    if prev is None or prev[1].shape != poles.shape or not poles.size or m.speed == prev[0].speed:
        return None
    order_new, order_old = np.lexsort((poles.imag, poles.real)), np.lexsort((prev[1].imag, prev[1].real))
    if np.max(np.abs(poles[order_new] - prev[1][order_old])) > 0.05 * np.max(np.abs(poles)):
        return None  # not plainly the same poles: no prediction
    vel = np.empty_like(poles)
    vel[order_new] = poles[order_new] - prev[1][order_old]
    return vel, m.speed - prev[0].speed
