"""Following poles of the coupled system from known ones: Newton on the eigenvalue branches of ``A``.

:func:`symbogie.analysis.pole_search.coupled_poles` finds every pole of the coupled
bogie-track system in a search rectangle from scratch. When the model changes a little
(a slider of notebook 03 moves, a parameter of the audit is scanned, the dampings are
scaled), the poles of the new model are found faster, and without any choice between
candidates, by *following* the known ones: the same Newton iteration on the eigenvalue
branches that :mod:`~symbogie.analysis.resonance` uses (its method step 2), warm-started
at the old poles, on the branch whose eigenvector overlaps most with the old one.

A pole ``p`` [Hz] is a zero of one eigenvalue ``mu_k(p)`` of
``A(2 pi p) = G + diag(1/k_H - 1/(w^2 M_i))`` (docs/theory.md, :eq:`eq-poles`). Newton's step is

.. math::

    p \\leftarrow p - \\frac{\\mu_k(p)}{\\mu_k'(p)}, \\qquad
    \\mu_k' = (X^{-1} A' X)_{kk},

with ``X`` the right eigenvectors and ``A'`` a central difference in ``p``.

:func:`follow_poles` walks a path of models ``t -> model(t)``, ``t`` from 0 to 1, and
bisects any segment where Newton does not converge, where two poles would fall onto one,
or where a pole jumps farther than half its distance to its nearest neighbour (at most 20 % of
its ``|p|``, at least 1 %).
"""

from __future__ import annotations

import dataclasses
import numbers

import numpy as np

from ..model.vehicle import Model, check_model
from ..numeric.parallel import map_pieces, pieces, with_blas_single_thread
from ..numeric.vehicle import wheel_receptance
from .frf import system_matrix

__all__ = [
    "STEP_TOL_HZ",
    "MERGE_HZ",
    "eigen_branches",
    "newton",
    "pole_modes",
    "interpolate_models",
    "follow_poles",
]

#: Newton stops when the step is below this [Hz] (the brief asks for 1e-4 Hz).
STEP_TOL_HZ = 1e-9
#: Poles closer than this [Hz] are one cluster (reported with multiplicity).
MERGE_HZ = 1e-6
#: Newton with ``patience``: a step counts as progress when it is below this fraction of the smallest so far.
PROGRESS = 0.9


@with_blas_single_thread
def eigen_branches(model: Model, p_hz):
    """Eigenvalues of ``A`` at complex frequencies, their derivatives and the right eigenvectors.

    Parameters
    ----------
    model : Model
        Track and vehicle (``A`` as :func:`symbogie.analysis.frf.system_matrix`).
    p_hz : array_like of complex, shape (n,)
        Complex frequencies ``p = w / 2 pi`` [Hz].

    Returns
    -------
    mu : complex ndarray, shape (n, n_wheels)
        Eigenvalues ``mu_k`` of ``A`` [m/N].
    dmu : complex ndarray, shape (n, n_wheels)
        ``d mu_k / dp = (X^-1 A' X)_kk`` [m/N per Hz], ``A'`` by a central difference of
        step ``1e-6 max(|p|, 1)`` Hz.
    X : complex ndarray, shape (n, n_wheels, n_wheels)
        Right eigenvectors, ``X[:, :, k]`` belongs to ``mu[:, k]``.
    """
    p = np.atleast_1d(np.asarray(p_hz, dtype=complex))
    uniq, inverse = np.unique(p, return_inverse=True)
    if uniq.size < p.size:  # repeated points (seeds on several branches): one eigendecomposition each
        mu, dmu, X = eigen_branches(model, uniq)
        inverse = inverse.ravel()
        return mu[inverse], dmu[inverse], X[inverse]
    nw = model.vehicle.n_wheels
    parts = map_pieces(lambda s: _branches(model, p[s]), pieces(p.size, p.size, 3 * nw * nw))
    return tuple(np.concatenate([q[i] for q in parts]) for i in range(3))


def _branches(model: Model, p: np.ndarray):
    """:func:`eigen_branches` at distinct points ``p`` [Hz] (one piece of a batch)."""
    h = 1e-6 * np.maximum(np.abs(p), 1.0)
    A_all = system_matrix(model, 2.0 * np.pi * np.concatenate([p, p + h, p - h]))
    n = p.size
    A, Ap, Am = A_all[:n], A_all[n : 2 * n], A_all[2 * n :]
    dA = (Ap - Am) / (2.0 * h[:, None, None])
    mu, X = np.linalg.eig(A)
    Xi = np.linalg.inv(X)
    dmu = np.einsum("nki,nij,njk->nk", Xi, dA, X)
    return mu, dmu, X


def _unit(X: np.ndarray) -> np.ndarray:
    return X / np.linalg.norm(X, axis=1, keepdims=True)


def _choose_branch(it, branch, modes, idx, steps, x, Xn):
    """The branch each iterate follows: given, else the shortest step, then by eigenvector overlap."""
    if it == 0 and branch is not None:
        return np.asarray(branch, dtype=int)[idx]
    if it == 0 and modes is None:
        return np.argmin(np.where(np.isfinite(steps), np.abs(steps), np.inf), axis=1)
    return np.argmax(np.abs(np.einsum("ni,nik->nk", x[idx].conj(), Xn)), axis=1)  # eigenvector overlap


def _term_scale(model: Model, w: np.ndarray, masses: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """The size of the terms that make up ``A`` at ``w``: ``1/k_H + max |H_v,ii|`` (or ``max |mu|``)."""
    if model.vehicle.has_suspension:  # the size of the wheel receptance H_v (docs/theory.md, :eq:`eq-hv`)
        hv = wheel_receptance(model.vehicle, w)
        scale = 1.0 / model.vehicle.contact_stiffness + np.max(np.abs(np.diagonal(hv, axis1=1, axis2=2)), axis=1)
    else:  # free wheels: H_v = diag(-1/(w^2 M_i))
        scale = 1.0 / model.vehicle.contact_stiffness + np.max(1.0 / np.abs(w[:, None] ** 2 * masses[None, :]), axis=1)
    return np.maximum(scale, np.max(np.abs(mu), axis=1))


@with_blas_single_thread
def newton(model: Model, p0, branch=None, modes=None, maxit: int = 60, tol: float = STEP_TOL_HZ,
           quadratic: bool = False, real_only: bool = False, box=None, patience: int | None = None):
    """Poles [Hz] by Newton on eigenvalue branches of ``A``, from starting points ``p0``.

    The branch of each start is ``branch[j]`` if given, else the eigenvector with the
    largest overlap ``|x_old^H x|`` with ``modes[j]`` if given, else the branch with the
    shortest Newton step. Afterwards each iterate follows its branch by eigenvector
    overlap. A step longer than 5 Hz is cut to 5 Hz. An iterate has converged when its
    step is below ``tol max(1, |p|)`` and ``|mu_k|`` is below ``1e-6`` of the size of the
    terms of ``A`` (``1/k_H + max_i 1/|w^2 M_i|``, or ``max |mu|``): a zero, not a flat spot.
    With ``quadratic`` an iterate has also converged when the iteration contracts
    quadratically and the error left, ``|s_k|^3 / |s_(k-1)|^2`` (``s_k`` the steps), is
    below ``tol max(1, |p|)``: that saves the last, confirming evaluation of ``A``.
    An iterate is given up (not converged) when it leaves ``box``, or when for ``patience``
    iterations its step ``|mu_k / mu_k'|`` has not fallen below ``PROGRESS`` (0.9) times its
    smallest so far (a cycle between two points, which would otherwise run to ``maxit``).

    Parameters
    ----------
    model : Model
        Track and vehicle.
    p0 : array_like of complex, shape (n,)
        Starting points [Hz].
    branch : array_like of int, shape (n,), optional
        Eigenvalue branch of each start.
    modes : array_like of complex, shape (n, n_wheels), optional
        Eigenvectors of the poles being followed (from an earlier call).
    maxit : int
        Largest number of Newton steps.
    tol : float
        Relative step tolerance [-] (times ``max(1, |p|)`` Hz).
    quadratic : bool
        Accept on the estimated error of a quadratically contracting iteration.
    real_only : bool
        Keep the iterate real (the real part of each step): ``Re p`` up to ``O((Im p)^2)``,
        exact to round-off for nearly undamped poles, without complex continuation.
    box : tuple of 4 float, optional
        ``(re_min, re_max, im_min, im_max)`` [Hz]; iterates that leave it are given up.
    patience : int, optional
        Iterations without progress before an iterate is given up (default: run to ``maxit``).

    Returns
    -------
    poles : complex ndarray, shape (n,)
        [Hz], ``Im p > 0`` decaying for ``exp(i w t)``.
    modes : complex ndarray, shape (n, n_wheels)
        Unit eigenvectors of the branches at the poles.
    converged : bool ndarray, shape (n,)

    Raises
    ------
    ValueError
        If ``model`` is not a Model or the shapes of ``branch``/``modes`` do not match ``p0``.
    """
    p, x = _start(model, p0, branch, modes, real_only)
    n = p.size
    done = np.zeros(n, dtype=bool)
    alive = np.ones(n, dtype=bool)
    masses = np.asarray(model.vehicle.masses, dtype=float)
    last, best = np.full(n, np.inf), np.full(n, np.inf)  # |previous step|, smallest |step| so far [Hz]
    since = np.zeros(n, dtype=int)  # iterations since the last progress
    for it in range(maxit):
        idx = np.where(alive & ~done)[0]
        if idx.size == 0:
            break
        mu, dmu, X = eigen_branches(model, p[idx])
        Xn = _unit(X)
        rows = np.arange(idx.size)
        with np.errstate(divide="ignore", invalid="ignore"):
            steps = mu / dmu
        kk = _choose_branch(it, branch, modes, idx, steps, x, Xn)
        step = steps[rows, kk]
        x[idx] = Xn[rows, :, kk]
        bad = ~np.isfinite(step)
        alive[idx[bad]] = False
        step = np.where(bad, 0.0, step)
        if real_only:
            step = step.real.astype(complex)
        big = np.abs(step) > 5.0
        step = np.where(big, step / np.abs(np.where(big, step, 1.0)) * 5.0, step)
        p[idx] -= step
        scale = _term_scale(model, 2 * np.pi * p[idx], masses, mu)
        small = np.abs(mu[rows, kk]) <= 1e-6 * scale
        limit = tol * np.maximum(1.0, np.abs(p[idx]))
        done[idx] |= (np.abs(step) < limit) & ~bad & small
        if quadratic:
            a, b = np.abs(step), last[idx]
            with np.errstate(divide="ignore", invalid="ignore"):
                contracted = np.isfinite(b) & (a < 0.01 * b) & (a**3 < limit * b**2)
            done[idx] |= contracted & ~bad & ~big
        last[idx] = np.abs(step)
        _give_up(p, idx, np.abs(steps[rows, kk]), best, since, alive, done, box, patience)
    return p, x, done & alive


def _start(model: Model, p0, branch, modes, real_only: bool):
    """Checked copies of the starting points and of the modes (zeros if not given)."""
    check_model(model)
    p = np.atleast_1d(np.asarray(p0, dtype=complex)).copy()
    n, nw = p.size, model.vehicle.n_wheels
    if branch is not None and np.shape(branch) != (n,):
        raise ValueError(f"branch: expected {n} branch indices, got shape {np.shape(branch)}")
    if modes is not None and np.shape(modes) != (n, nw):
        raise ValueError(f"modes: expected shape {(n, nw)}, got {np.shape(modes)}")
    if real_only:
        p = p.real.astype(complex)
    x = np.zeros((n, nw), dtype=complex) if modes is None else np.asarray(modes, dtype=complex).copy()
    return p, x


def _give_up(p, idx, size, best, since, alive, done, box, patience) -> None:
    """Mark as dead (in place) the iterates ``idx`` that left ``box`` or stopped making progress."""
    if box is not None:
        q = p[idx]
        out = (q.real < box[0]) | (q.real > box[1]) | (q.imag < box[2]) | (q.imag > box[3])
        alive[idx[out & ~done[idx]]] = False
    if patience is not None:
        better = size < PROGRESS * best[idx]
        best[idx] = np.where(better, size, best[idx])
        since[idx] = np.where(better, 0, since[idx] + 1)
        alive[idx[(since[idx] >= patience) & ~done[idx]]] = False


def pole_modes(model: Model, poles_hz) -> np.ndarray:
    """Unit eigenvectors of ``A`` that belong to known poles (the branch with the smallest ``|mu_k / mu_k'|``).

    Coincident poles (within :data:`MERGE_HZ`, e.g. two far-apart bogies) get distinct
    branches, in the order of their Newton step lengths.

    Parameters
    ----------
    model : Model
    poles_hz : array_like of complex, shape (n,)
        Poles [Hz] of ``model``.

    Returns
    -------
    complex ndarray, shape (n, n_wheels)
        ``modes`` for :func:`newton` and :func:`follow_poles`.
    """
    check_model(model)
    p = np.atleast_1d(np.asarray(poles_hz, dtype=complex))
    if p.size == 0:
        return np.zeros((0, model.vehicle.n_wheels), dtype=complex)
    mu, dmu, X = eigen_branches(model, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        steps = np.abs(mu / dmu)
    steps = np.where(np.isfinite(steps), steps, np.inf)
    out = np.empty((p.size, model.vehicle.n_wheels), dtype=complex)
    for j in range(p.size):
        same = [i for i in range(j) if abs(p[i] - p[j]) < MERGE_HZ]  # earlier coincident poles
        order = np.argsort(steps[j])
        out[j] = _unit(X[j : j + 1])[0, :, order[min(len(same), order.size - 1)]]
    return out


def _mix(a, b, t: float, where: str):
    if isinstance(a, bool) or a is None or isinstance(a, str):
        if a != b:
            raise ValueError(f"{where}: cannot interpolate {a!r} and {b!r}")
        return a
    if isinstance(a, numbers.Integral) and a == b:
        return a  # counts and indices stay integers
    if isinstance(a, numbers.Real) and isinstance(b, numbers.Real):
        return (1.0 - t) * a + t * b
    if isinstance(a, tuple) and isinstance(b, tuple):
        if len(a) != len(b):
            raise ValueError(f"{where}: cannot interpolate {len(a)} values and {len(b)}")
        return tuple(_mix(x, y, t, f"{where}[{i}]") for i, (x, y) in enumerate(zip(a, b)))
    if dataclasses.is_dataclass(a) and type(a) is type(b):
        values = {
            f.name: _mix(getattr(a, f.name), getattr(b, f.name), t, f"{where}.{f.name}")
            for f in dataclasses.fields(a)
            if f.init
        }
        return dataclasses.replace(a, **values)
    if a != b:
        raise ValueError(f"{where}: cannot interpolate {a!r} and {b!r}")
    return a


def interpolate_models(a: Model, b: Model, t: float) -> Model:
    """The model with every numeric parameter ``(1 - t) a + t b`` (same structure).

    Parameters
    ----------
    a, b : Model
        Models of the same structure (layers, wheels, names).
    t : float
        Path parameter [-], 0 gives ``a`` and 1 gives ``b``.

    Returns
    -------
    Model

    Raises
    ------
    ValueError
        If the two models differ in anything but numbers (the message names the field).
    """
    check_model(a)
    check_model(b)
    if t == 0.0:
        return a
    if t == 1.0:
        return b
    return _mix(a, b, float(t), "model")


def _separation(z: np.ndarray) -> float:
    if z.size < 2:
        return np.inf
    d = np.abs(z[:, None] - z[None, :])
    np.fill_diagonal(d, np.inf)
    return float(d.min())


def _nearest(z: np.ndarray) -> np.ndarray:
    """Distance from each point to its nearest other one (inf for a single point)."""
    if z.size < 2:
        return np.full(z.size, np.inf)
    d = np.abs(z[:, None] - z[None, :])
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


def _acceptable(p0: np.ndarray, p1: np.ndarray, ok: np.ndarray) -> bool:
    """Converged, no two poles fallen onto one, each move within half that pole's distance to its nearest
    neighbour (and 20 % of its ``|p|``; 1 % of ``|p|`` is always allowed)."""
    if p1.size == 0:
        return True
    if not np.all(ok):
        return False
    if _separation(p1) < MERGE_HZ <= _separation(p0):
        return False
    size = np.abs(p0)
    limit = np.maximum(np.minimum(0.5 * _nearest(p0), 0.2 * size), 0.01 * size)
    return bool(np.all(np.abs(p1 - p0) <= limit))


@with_blas_single_thread
def follow_poles(
    path, start_hz, modes=None, max_depth: int = 8, patience: int | None = None, velocity_hz=None,
    real_only: bool = False,
):
    """Follow poles [Hz] along a path of models, bisecting where a step is not safe.

    Parameters
    ----------
    path : callable or (Model, Model)
        ``t -> Model`` for ``t`` in [0, 1], with ``start_hz`` the poles of ``path(0)``; a
        pair ``(a, b)`` means :func:`interpolate_models` between them.
    start_hz : array_like of complex, shape (n,)
        Poles [Hz] of ``path(0)``.
    modes : array_like of complex, shape (n, n_wheels), optional
        Their eigenvectors (default :func:`pole_modes` at ``path(0)``).
    max_depth : int
        Largest number of bisections of a step (``2**-max_depth`` of the path).
    patience : int, optional
        Passed to :func:`newton`: give up a Newton iterate that stops making progress (the
        step then bisects, or fails), instead of running it to ``maxit``. Default None.
    velocity_hz : array_like of complex, shape (n,), optional
        Predicted ``dp/dt`` [Hz] of each pole (e.g. from the two previous models of a sweep):
        each Newton starts at ``p(t0) + velocity (t1 - t0)`` instead of ``p(t0)``. Default None.
    real_only : bool, optional
        Passed to :func:`newton`: keep the poles real (``Re p`` of nearly undamped poles, to
        ``O((Im p)^2)``, without complex continuation across the radiation branch cut of an
        undamped track). Default False.

    Returns
    -------
    poles : complex ndarray, shape (n,)
        Poles of ``path(1)`` [Hz], in the order of ``start_hz``.
    modes : complex ndarray, shape (n, n_wheels)
        Their eigenvectors.

    Raises
    ------
    RuntimeError
        If a step does not pass even at the finest subdivision.
    ValueError
        If ``path`` is neither a callable nor a pair of models.
    """
    if isinstance(path, tuple) and len(path) == 2:
        a, b = path

        def path(t):
            return interpolate_models(a, b, t)

    elif not callable(path):
        raise ValueError(f"path: expected a callable t -> Model or a pair of Models, got {path!r}")
    p = np.atleast_1d(np.asarray(start_hz, dtype=complex))
    x = pole_modes(path(0.0), p) if modes is None else np.asarray(modes, dtype=complex)
    if p.size == 0:
        return p.copy(), x

    vel = None if velocity_hz is None else np.asarray(velocity_hz, dtype=complex)
    if vel is not None and vel.shape != p.shape:
        raise ValueError(f"velocity_hz: expected shape {p.shape}, got {vel.shape}")

    def walk(p0, x0, t0, t1, depth):
        guess = p0 if vel is None else p0 + vel * (t1 - t0)
        p1, x1, ok = newton(path(t1), guess, modes=x0, quadratic=True, patience=patience, real_only=real_only)
        if _acceptable(p0, p1, ok):
            return p1, x1
        if depth >= max_depth:
            raise RuntimeError(f"pole following did not converge between t = {t0:.6g} and t = {t1:.6g}")
        tm = 0.5 * (t0 + t1)
        pm, xm = walk(p0, x0, t0, tm, depth + 1)
        return walk(pm, xm, tm, t1, depth + 1)

    return walk(p, x, 0.0, 1.0, 0)
