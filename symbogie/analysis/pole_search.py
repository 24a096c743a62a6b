"""The pole search in a rectangle: seeds from the A(w) scans and the vehicle's modes, Newton, clusters.

Method (frequencies in Hz, ``p = w / 2 pi``; the overview is in :mod:`symbogie.analysis.resonance`):

1. *Candidates.* The local minima of ``sigma_min(A)`` on a fine real grid (near-axis poles) and
   of ``sigma_min / sigma_max`` on coarse grids of the complex rectangle (poles far from the
   axis; :mod:`symbogie.analysis.scan`), and the vehicle's modes with the wheels held (frames
   and body on a rigid track), which with damping need not show as minima.
2. *Newton on eigenvalue branches* (:func:`symbogie.analysis.poles.newton`): a pole is a zero
   of one eigenvalue ``mu_k(w)`` of ``A(w)``; at every converged pole the other branches whose
   own Newton step is short are refined too, so that none of a cluster of nearly coincident
   poles (two far-apart bogies) is lost.
3. *Clusters.* Poles closer than ``MERGE_HZ`` are one cluster; its multiplicity is the
   argument principle's count on a small square around it
   (:func:`symbogie.analysis.counting.square_count`), or the dimension of the near null space
   where that square's boundary meets a pole. The total is checked against the count of the
   whole rectangle (:func:`symbogie.analysis.counting.piecewise_count`), which runs on a second
   thread beside Newton; the complex grid is refined while they disagree, and if they still do,
   Newton runs from the finest grid's minima on every eigenvalue branch (two heavily damped
   poles less than a half-width apart can share the shortest branch at a grid minimum: the
   audit's soft-ballast candidate at 43.9 + 6.1i and 44.7 + 6.1i Hz).
"""

from __future__ import annotations

import warnings

import numpy as np

from ..model.validate import check_positive
from ..model.vehicle import Model, check_model
from ..numeric.parallel import MIN_ELEMENTS, background, with_blas_single_thread
from ..numeric.results import Poles
from ..numeric.vehicle import matrices
from .box import IM_BELOW, SearchBox, check_band, default_im_max
from .counting import CUT_GAP_HZ, cut_on_frequencies, n_checked, piecewise_count, square_count
from .poles import MERGE_HZ, eigen_branches, newton
from .scan import local_minima_1d, local_minima_2d, scan_grid, smin_at

__all__ = ["coupled_poles", "find_poles", "clusters", "NEWTON_PATIENCE", "KNOWN_REACH"]

#: Newton from a seed is given up when its step has not shrunk to a new minimum for this many
#: iterations (a cycle), or once it leaves the search rectangle by more than its margin
#: (:meth:`symbogie.analysis.box.SearchBox.newton_limits`).
NEWTON_PATIENCE = 8
#: A secondary seed whose first Newton iterate lands within this fraction of its step of a pole
#: already found, on that pole's eigenvector (overlap > 0.99), is not run: it would find that pole again.
KNOWN_REACH = 0.1


def _steps_at(model: Model, p: np.ndarray):
    """Newton steps ``mu_k / mu_k'`` [Hz] of every branch at ``p``: shape (n, nw)."""
    mu, dmu, _ = eigen_branches(model, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = mu / dmu
    return np.where(np.isfinite(s), s, np.inf)


def _steps_and_modes(model: Model, p: np.ndarray):
    """Newton steps ``mu_k / mu_k'`` [Hz] (n, nw) and unit eigenvectors (n, nw, nw) of every branch at ``p``."""
    mu, dmu, X = eigen_branches(model, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = mu / dmu
    return np.where(np.isfinite(s), s, np.inf), X / np.linalg.norm(X, axis=1, keepdims=True)


def _heads_to_known(target: complex, size: float, x: np.ndarray, known_p: np.ndarray, known_x: np.ndarray) -> bool:
    """Does a Newton step to ``target`` (length ``size`` [Hz], eigenvector ``x``) end on a pole already found?"""
    near = np.abs(known_p - target) < KNOWN_REACH * size
    return bool(near.any() and np.any(np.abs(known_x[near].conj() @ x) > 0.99))


def _grid_seeds(model: Model, box: SearchBox, grid):
    """Seeds from local minima of sigma_min over a complex grid of spacing ``grid`` [Hz]."""
    fmin, fmax, im_max = box.fmin, box.fmax, box.im_max
    fr = np.linspace(fmin, fmax, max(int((fmax - fmin) / grid) + 1, 3))
    fi = np.linspace(grid / 2, im_max, max(int(im_max / grid) + 1, 3))
    F = fr[None, :] + 1j * fi[:, None]
    G = smin_at(model, F.ravel()).reshape(F.shape)
    ii, jj = local_minima_2d(G)
    p_c = F[ii, jj]
    if p_c.size == 0:
        return [], []
    st = _steps_at(model, p_c)
    return list(p_c), [int(k) for k in np.argmin(np.abs(st), axis=1)]


def _all_branches(model: Model, seeds, branches):
    """Every seed once per eigenvalue branch of ``A`` (a pole whose branch is not the shortest step there)."""
    n = model.vehicle.n_wheels
    return [q for q in seeds for _ in range(n)], [k for _ in seeds for k in range(n)]


def _refine_seeds(model, seeds, branches, found, modes, box: SearchBox, step):
    """Newton from the seeds; add new poles (and their short-step sibling branches) to ``found``."""
    seeds_arr = np.array(seeds, dtype=complex)
    br_arr = np.array(branches, dtype=int)
    limits = box.newton_limits()
    for _round in range(4):
        if seeds_arr.size == 0:
            break
        p, x, ok = newton(model, seeds_arr, branch=br_arr, box=limits, patience=NEWTON_PATIENCE)
        inside = ok & box.contains(p)
        new = []
        for pi, xi in zip(p[inside], x[inside]):
            dup = any(abs(pi - q) < MERGE_HZ and abs(np.vdot(xq, xi)) > 0.99 for q, xq in zip(found, modes))
            if not dup:
                found.append(complex(pi))
                modes.append(xi)
                new.append(complex(pi))
        if not new:
            break
        # secondary seeds: other branches with a short step at each new pole
        new_arr = np.array(new)
        st, X = _steps_and_modes(model, new_arr)
        known_p, known_x = np.array(found, dtype=complex), np.array(modes, dtype=complex)
        s2, b2 = [], []
        for r, row in enumerate(st):
            k0 = int(np.argmin(np.abs(row)))
            for k in np.where(np.abs(row) < 10 * step)[0]:
                if k != k0 and not _heads_to_known(new_arr[r] - row[k], abs(row[k]), X[r, :, k], known_p, known_x):
                    s2.append(new_arr[r])
                    b2.append(int(k))
        seeds_arr = np.array(s2, dtype=complex)
        br_arr = np.array(b2, dtype=int)


def _rigid_track_poles(model: Model) -> np.ndarray:
    """Complex frequencies ``p`` [Hz], ``Re p > 0``, of the vehicle's frame and body modes with the wheels held.

    Zeros of ``det(K_rr + i w C_rr - w^2 M_rr)`` over the frame and body
    coordinates (docs/theory.md, :eq:`eq-rigid-track`), from the companion matrix of
    ``s^2 M + s C + K`` with ``s = i w``.
    """
    v = model.vehicle
    if not v.has_suspension:
        return np.zeros(0, dtype=complex)
    M, C, K = matrices(v)
    r = np.arange(v.n_wheels, v.n_coordinates)
    Mi = 1.0 / np.diag(M)[r]
    n = r.size
    comp = np.zeros((2 * n, 2 * n))
    comp[:n, n:] = np.eye(n)
    comp[n:, :n] = -Mi[:, None] * K[np.ix_(r, r)]
    comp[n:, n:] = -Mi[:, None] * C[np.ix_(r, r)]
    s_ = np.linalg.eigvals(comp)
    p = -1j * s_ / (2.0 * np.pi)
    return p[p.real > 0]


def find_poles(model: Model, box: SearchBox, df: float | None = None, check: bool = True):
    """All poles in the search rectangle, with multiplicity, and what the search saw on the way.

    The method of the module docstring: seeds, Newton, clusters, checked (``check``) against the
    argument principle's count, which runs on a second thread beside Newton; a mismatch is a
    ``RuntimeWarning``, a count that cannot be taken (a boundary through a pole) too.

    Parameters
    ----------
    model : Model
        Track and vehicle (as searched: the dampings as given).
    box : SearchBox
        The search rectangle [Hz].
    df : float, optional
        Spacing [Hz] of the real-axis scan; default :func:`symbogie.analysis.scan.scan_grid`'s.
    check : bool, optional
        Count the poles by the argument principle and warn on a mismatch. Default True.

    Returns
    -------
    poles : complex ndarray
        The poles [Hz], sorted by real then imaginary part, each repeated by its multiplicity.
    modes : list of complex ndarray
        For each pole, its eigenvector: the contact forces of the mode (unit norm).
    f : ndarray
        The real-axis grid [Hz].
    gain : ndarray
        ``sigma_min(A(2 pi f))`` [m/N] on that grid.
    count : int or None
        The argument principle's count (None without ``check`` or where it failed).
    """
    f = scan_grid(box.fmin, box.fmax, df)
    step = f[1] - f[0]
    cuts = cut_on_frequencies(model, f) if check else []
    g_real = smin_at(model, f)  # on two threads
    # the count needs neither the scan nor the poles: on a second thread it runs beside Newton (whose
    # eigendecompositions leave the interpreter free; beside the scan it starved the scan's threads)
    large = f.size * model.vehicle.n_wheels**2 >= MIN_ELEMENTS
    with background(piecewise_count, model, box, cuts, large=large and check) as counting:
        return _search(model, f, g_real, step, cuts, counting, box, check)


def _search(model: Model, f, g_real, step, cuts, counting, box: SearchBox, check):
    """:func:`find_poles` from the real-axis scan ``g_real`` on ``f``; ``counting`` gives the count."""
    seeds, branches = [], []
    # near-axis candidates: every branch with a short Newton step at a local minimum
    i_min = local_minima_1d(g_real)
    if i_min.size:
        p_c = f[i_min].astype(complex)
        st = _steps_at(model, p_c)
        for r, row in enumerate(st):
            ks = np.where(np.abs(row) < 10 * step)[0]
            if ks.size == 0:
                ks = [int(np.argmin(np.abs(row)))]
            for k in ks:
                seeds.append(p_c[r])
                branches.append(int(k))
    # the vehicle's own modes (frame and body on a rigid track) seed the poles near them: with damping
    # they need not show as minima of sigma_min on the real axis, and sit below the coarse complex grid
    for q in _rigid_track_poles(model):
        if box.contains(q):
            for k in range(model.vehicle.n_wheels):
                seeds.append(q)
                branches.append(k)
    found: list[complex] = []
    modes: list[np.ndarray] = []
    _refine_seeds(model, seeds, branches, found, modes, box, step)
    count, clustered = None, None
    for grid in (2.0, 1.0, 0.5):  # far candidates: complex grid, refined while the count disagrees
        if box.im_max > grid:
            n_before = len(found)
            _refine_seeds(model, *_grid_seeds(model, box, grid), found, modes, box, step)
            clustered = None if len(found) != n_before else clustered
        if not check:
            break
        if count is None:
            try:
                count = counting.result()
            except ArithmeticError as exc:  # boundary through a pole: report, do not fail
                warnings.warn(str(exc), RuntimeWarning, stacklevel=3)
                break
        clustered = clusters(model, found, modes) if clustered is None else clustered
        if n_checked(clustered[0], cuts) == count:
            break
    if count is not None and clustered is not None and n_checked(clustered[0], cuts) != count:
        n_before = len(found)  # still short: Newton on every branch from the finest grid's minima, not the shortest
        _refine_seeds(model, *_all_branches(model, *_grid_seeds(model, box, 0.5)), found, modes, box, step)
        clustered = None if len(found) != n_before else clustered
    poles, pmodes = clusters(model, found, modes) if clustered is None else clustered
    if count is not None and count != n_checked(poles, cuts):
        warnings.warn(
            f"resonances: found {n_checked(poles, cuts)} poles but the argument principle counts {count} "
            f"in {box.fmin}..{box.fmax} Hz x {-IM_BELOW}..{box.im_max} Hz"
            + (
                f" (excluding +-{CUT_GAP_HZ} Hz around the cut-on frequencies {[round(c, 3) for c in cuts]})"
                if cuts
                else ""
            )
            + "; the winding number counts zeros minus singularities of det A, and the continued receptance"
            " is singular where a free wave ahead of the load and one behind it pinch (near cut-ons of an"
            " undamped moving track), so the poles found may still be complete",
            RuntimeWarning,
            stacklevel=3,
        )
    return poles, pmodes, f, g_real, count


def clusters(model: Model, found, modes):
    """Merge poles closer than ``MERGE_HZ`` into clusters; repeat each cluster by its multiplicity.

    The multiplicity of a cluster of several poles (or of one pole with several short Newton
    steps at it) is the argument principle's count on a square around it, less the other
    clusters inside that square (:func:`symbogie.analysis.counting.square_count`); where the
    square's boundary passes through a pole, the dimension of the near null space of ``A``.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    found : list of complex
        Poles found [Hz].
    modes : list of complex ndarray
        Their eigenvectors (contact forces), in the same order.

    Returns
    -------
    poles : complex ndarray
        The poles [Hz], sorted by real then imaginary part, with multiplicity.
    modes : list of complex ndarray
        An eigenvector for each.
    """
    if not found:
        return np.zeros(0, complex), []
    order = np.argsort(np.real(found))
    found = [found[i] for i in order]
    modes = [modes[i] for i in order]
    groups: list[list[int]] = []
    for i, p in enumerate(found):
        for g in groups:
            if any(abs(p - found[j]) < MERGE_HZ for j in g):
                g.append(i)
                break
        else:
            groups.append([i])
    centres = np.array([np.mean([found[j] for j in g]) for g in groups])
    steps = np.abs(_steps_at(model, centres))
    # multiplicity of a cluster by the argument principle on a small square around it (the squares
    # are not counted on two threads: building A off the real axis holds the interpreter, no faster)
    squares = {}
    for gi, (g, c, row) in enumerate(zip(groups, centres, steps)):
        if len(g) > 1 or int(np.sum(row < 1e-3)) > 1:
            r = max(10 * MERGE_HZ, 3 * max(abs(found[j] - c) for j in g))
            # other clusters inside the same square are distinct poles already found: the count is shared
            others = sum(
                1
                for k, c2 in enumerate(centres)
                if k != gi and abs(c2.real - c.real) <= r and abs(c2.imag - c.imag) <= r
            )
            squares[gi] = (c, r, others)
    counts = {gi: square_count(model, c, r) for gi, (c, r, _) in squares.items()}
    out, out_modes = [], []
    for gi, (g, c, row) in enumerate(zip(groups, centres, steps)):
        mult = len(g)
        if gi in squares:
            others = squares[gi][2]
            if counts[gi] is not None:
                mult = max(1, counts[gi] - others)
            else:  # the square's boundary passes through a pole: the near null space instead
                mult = max(len(g), int(np.sum(row < MERGE_HZ)) - others)
        for j in g[:mult]:
            out.append(found[j])
            out_modes.append(modes[j])
        for _ in range(mult - len(g)):
            out.append(c)
            out_modes.append(modes[g[0]])
    out = np.array(out, dtype=complex)
    order = np.lexsort((out.imag, out.real))
    return out[order], [out_modes[i] for i in order]


@with_blas_single_thread
def coupled_poles(model: Model, fmin: float = 5.0, fmax: float = 200.0, im_max: float | None = None) -> Poles:
    """Poles of the coupled bogie-track system [Hz] in the search rectangle.

    Parameters
    ----------
    model : Model
    fmin, fmax : float
        Band of ``Re p`` [Hz], ``0 < fmin < fmax``.
    im_max : float, optional
        Upper edge of the search rectangle in ``Im p`` [Hz]; default
        ``0.1 fmax``.

    Returns
    -------
    Poles
        A complex array (:class:`symbogie.numeric.results.Poles`) of the poles
        ``p = w / 2 pi`` [Hz], sorted by real part, with multiplicity; ``Im p > 0``
        decays (``exp(i w t)``). It carries ``speed``, ``band_hz``, ``im_max_hz`` and
        ``undamped`` (the model has no damping) and has ``to_dict()`` and ``plot()``.
    """
    check_model(model)
    fmin, fmax = check_band(fmin, fmax)
    im_max = default_im_max(model, fmax) if im_max is None else check_positive("im_max", im_max)
    poles = find_poles(model, SearchBox(fmin, fmax, im_max))[0]
    undamped = model.track.undamped and model.vehicle.with_damping_scaled(0.0) == model.vehicle
    return Poles(poles, speed=float(model.speed), band_hz=(float(fmin), float(fmax)), im_max_hz=float(im_max),
                 undamped=bool(undamped))
