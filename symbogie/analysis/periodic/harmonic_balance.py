"""A vehicle on discrete supports: harmonic balance over the sleeper-passing harmonics (docs/periodic.md).

The wheels pass a support every ``d / V`` seconds, so the track they see is periodic in time:
a contact force at ``W`` moves the rail at ``W + n w_d`` (``w_d = 2 pi V / d``) too. With the contact
forces ``Q_{j,m}`` at ``W + m w_d``, ``|m| <= H`` (wheel ``j`` at ``x' = x0 - a_j + V t``), the rail under
wheel ``i`` at ``W + k w_d`` is ``sum_{j,m} A^{ij}_{km} Q_{j,m}`` with ``A^{ij}_{km} = a_{k-m}(W + m w_d)`` of
a load at ``x0 - a_j`` received at offset ``a_j - a_i`` (docs/periodic.md, :eq:`eq-harmonic-balance`), and the
wheels close
the system as in the continuous FRF:

.. math::

    \\sum_{j,m} A^{ij}_{km} Q_{j,m} + \\sum_j \\left(\\frac{\\delta_{ij}}{k_H} + H_{v,ij}(W + k\\omega_d)\\right)
    Q_{j,k} = -\\delta_{k0}\\, r_i .
"""

from __future__ import annotations

import math

import numpy as np

from ...model.validate import check_real
from ...model.vehicle import Model, check_model
from ...numeric.moving import transfer_harmonics
from ...numeric.vehicle import wheel_receptance
from .moving import DEFAULT_RTOL, MAX_HARMONICS, check_harmonics, check_method, check_rtol, check_speed_on_sleepers
from .results import PeriodicFRF, Sidebands, SleeperPassing
from .stationary import check_frequencies, discrete_track

__all__ = ["frf", "sleeper_passing", "resonances", "track_blocks", "HB_TOL", "GUARD_HARMONICS", "BAY_POINTS"]

TWO_PI = 2.0 * math.pi
#: The harmonic balance is converged when the excited contact forces change by less than this
#: (relative to their largest value) from ``H - 1`` to ``H`` harmonics; ``frf`` raises ``H`` until then.
HB_TOL = 1e-4
#: Harmonics solved beyond the ``H`` reported by :func:`frf` and dropped: a truncated harmonic balance is
#: least accurate in its outermost harmonics (on the preset at 450 Hz, ``n = +-3`` of ``H = 3`` were 4-7 %
#: off the ``H = 7`` values, with three more they agree to 0.1 %), so the sidebands reported are converged.
GUARD_HARMONICS = 3
#: Points of the rail deflection over one bay in :func:`sleeper_passing`.
BAY_POINTS = 121


def _model(model) -> Model:
    model = check_model(model)
    discrete_track(model, "model.track")
    return model


def track_blocks(model: Model, W, H: int, x0: float, rtol: float, slopes: bool = False, method: str = "poles"):
    """The track's harmonic receptance matrix ``A`` of the wheels at frequencies ``W`` (docs/periodic.md,
    :eq:`eq-harmonic-balance`).

    Parameters
    ----------
    model : Model
        Vehicle on a track on discrete supports, ``V > 0``.
    W : ndarray, shape (n,)
        Base frequencies [rad/s].
    H : int
        Harmonics ``-H..H``.
    x0 : float
        Leading wheel's position [m] at ``t = 0`` from support 0.
    rtol : float
        Tolerance of the integrals.
    slopes : bool, optional
        Also the matrix of the rail's slope under the wheels. Default False.
    method : str, optional
        ``'poles'`` (default) or ``'quadrature'``: how the wavenumber integrals are computed
        (:func:`symbogie.numeric.moving.transfer_harmonics`).

    Returns
    -------
    A : complex ndarray, shape (n, n_wheels (2H+1), n_wheels (2H+1))
        ``A[(i, k), (j, m)]`` [m/N], wheel-major (index ``i (2H + 1) + k + H``).
    dA : complex ndarray or None
        The same for the slope [1/N].
    error : ndarray, shape (n,)
        Estimated absolute error of the integrals [m/N].
    """
    track, V = model.track, float(model.speed)
    d = float(track.spacing)
    a = np.asarray(model.vehicle.offsets, dtype=float)
    nw, J = a.size, 2 * H + 1
    s = a[None, :] - a[:, None]  # receiver i ahead of source j by a_j - a_i
    uniq, inv = np.unique(np.round(s, 12), return_inverse=True)
    inv = inv.reshape(nw, nw)
    out = transfer_harmonics(track, W, V, H, uniq, rtol, slopes=slopes, method=method)
    k = np.arange(-H, H + 1)
    mats = []
    for D, G in (("D", "Gamma"), ("dD", "dGamma")) if slopes else (("D", "Gamma"),):
        A = np.zeros((W.size, nw * J, nw * J), dtype=complex)
        for i in range(nw):
            for j in range(nw):
                phase = np.exp(1j * TWO_PI * (k[:, None] - k[None, :]) * (x0 - a[j]) / d)
                block = -out[G][inv[i, j]] * phase[None]
                block[:, k + H, k + H] = out[D][inv[i, j]]
                A[:, i * J:(i + 1) * J, j * J:(j + 1) * J] = block
        mats.append(A)
    return mats[0], (mats[1] if slopes else None), out["error"]


def _vehicle_terms(model: Model, Wk: np.ndarray) -> np.ndarray:
    """``I / kH + H_v(W_k)`` (n, n_wheels, n_wheels); rows with ``W_k = 0`` are left 0 (handled by the caller)."""
    v = model.vehicle
    nw = v.n_wheels
    out = np.zeros((Wk.size, nw, nw), dtype=complex)
    nz = Wk != 0.0
    if nz.any():
        out[nz] = wheel_receptance(v, Wk[nz])
    out[:, np.arange(nw), np.arange(nw)] += 1.0 / v.contact_stiffness
    return out


def _solve(model: Model, W, H, A, rhs, active):
    """Solve the harmonic balance for the unknowns ``active`` (bool, per (i, k)); the others are 0."""
    nw, J = model.vehicle.n_wheels, 2 * H + 1
    M = A.copy()
    d = float(model.track.spacing)
    wd = TWO_PI * float(model.speed) / d
    for k in range(-H, H + 1):
        Hv = _vehicle_terms(model, W + k * wd)
        idx = np.arange(nw) * J + k + H
        M[:, idx[:, None], idx[None, :]] += Hv
    q = np.zeros(rhs.shape, dtype=complex)
    for act in {tuple(a) for a in active}:  # rows sharing the same unknowns
        act = np.array(act)
        rows = np.flatnonzero((active == act[None]).all(axis=1))
        sub = np.flatnonzero(act)
        Msub = M[rows][:, sub][:, :, sub]
        q[rows[:, None], sub[None, :]] = np.linalg.solve(Msub, rhs[rows][:, sub, None])[:, :, 0]
    return q


def _truncated(H: int, Hs: int, nw: int) -> np.ndarray:
    """Indices of the harmonics |k| <= Hs inside the wheel-major layout of H."""
    J = 2 * H + 1
    return np.concatenate([i * J + np.arange(H - Hs, H + Hs + 1) for i in range(nw)])


def frf(model, frequency_hz, load_position=0.0, *, harmonics=None, rtol=DEFAULT_RTOL,
        guard_harmonics=GUARD_HARMONICS, method="poles") -> PeriodicFRF:
    """Wheel/rail response to harmonic roughness on discrete supports, by harmonic balance (docs/periodic.md,
    :eq:`eq-harmonic-balance`).

    Roughness ``r(x') = r0 exp(i 2 pi f x' / V)``: wheel ``i`` meets ``r0 exp(i 2 pi f t) exp(-i 2 pi f a_i / V)``
    (phase zero at the leading wheel), the leading wheel being at ``x' = load_position`` (from support 0)
    at ``t = 0``. The response holds every ``f + n V / d``; the FRF's fields are the excited harmonic
    (``n = 0``), :attr:`PeriodicFRF.sidebands` all of them. The truncation ``H`` is raised until the
    excited contact forces change by less than ``HB_TOL`` from ``H - 1`` to ``H`` (or ``MAX_HARMONICS``);
    each truncation ``H`` is solved with ``GUARD_HARMONICS`` more harmonics, dropped from the result, so that
    the reported sidebands ``n = -H..H`` are converged too.

    Parameters
    ----------
    model : Model
        The vehicle on a track on discrete supports, ``vehicle.speed > 0``.
    frequency_hz : array_like
        Frequencies [Hz], finite, >= 0, at most ``FREQUENCY_MAX_HZ``.
    load_position : float, optional
        The leading wheel's position [m] at ``t = 0`` from support 0. Default 0.
    harmonics : int, optional
        A fixed truncation ``H`` (1 to ``MAX_HARMONICS``); default None: chosen to converge, from 3.
    rtol : float, optional
        Tolerance of the wavenumber integrals (``[1e-12, 1e-2]``). Default ``DEFAULT_RTOL``.
    guard_harmonics : int, optional
        Harmonics solved beyond ``H`` and dropped (0 to ``MAX_HARMONICS``). Default ``GUARD_HARMONICS``;
        0 shows the bare truncation's convergence.
    method : str, optional
        ``'poles'`` (default): the Floquet zeros subtracted in the wavenumber integrals;
        ``'quadrature'``: the plain adaptive quadrature (slower; the reference). docs/periodic.md, numerics.

    Returns
    -------
    PeriodicFRF
        ``contact_force`` [N/m], ``wheel``, ``rail`` [m/m] at the excited frequency (n_freq, n_wheels);
        ``sidebands`` (n_freq, n_wheels, 2H + 1); ``harmonics_used``, ``truncation_change``.

    Raises
    ------
    ValueError
        For a continuous track, ``V <= 0`` or beyond the speed limit, or a bad frequency, load position,
        number of harmonics, tolerance or method.
    """
    model = _model(model)
    V = check_speed_on_sleepers("vehicle.speed", model.speed, model.track)
    if V <= 0:
        raise ValueError(f"vehicle.speed: an FRF to moving roughness needs V > 0 (travel in +x), got {model.speed!r}")
    f = check_frequencies(frequency_hz, positive=False)
    x0 = check_real("load_position", load_position)
    H = 3 if harmonics is None else check_harmonics("harmonics", harmonics, minimum=1)
    rt = check_rtol("rtol", rtol)
    G = check_harmonics("guard_harmonics", guard_harmonics)
    how = check_method("method", method)
    while True:
        result, change = _frf_at(model, f, x0, H + G, rt, report=H, method=how)
        if harmonics is not None or change <= HB_TOL or H >= MAX_HARMONICS:
            return result
        H = min(MAX_HARMONICS, H + 2)


def _frf_at(model: Model, f, x0, H, rtol, report=None, method="poles"):
    """The harmonic balance truncated at ``H``; the result keeps the harmonics ``-report..report``."""
    W = TWO_PI * f
    nw, J = model.vehicle.n_wheels, 2 * H + 1
    V, d = float(model.speed), float(model.track.spacing)
    wd = TWO_PI * V / d
    q = np.zeros((f.size, nw * J), dtype=complex)
    rail = np.zeros_like(q)
    wheel = np.zeros_like(q)
    moving = W > 0
    r0 = np.exp(-1j * W[:, None] * np.asarray(model.vehicle.offsets)[None, :] / V)
    wheel[~moving] = 0.0
    change = 0.0
    if moving.any():
        Wm = W[moving]
        A, _, _ = track_blocks(model, Wm, H, x0, rtol, method=method)
        rhs = np.zeros((Wm.size, nw * J), dtype=complex)
        rhs[:, np.arange(nw) * J + H] = -r0[moving]
        k = np.tile(np.arange(-H, H + 1), nw)
        active = (Wm[:, None] + k[None, :] * wd) != 0.0
        q[moving] = _solve(model, Wm, H, A, rhs, active)
        sub = _truncated(H, H - 1, nw)
        q_low = _solve_sub(model, Wm, H, A, rhs, active, sub)
        excited = np.arange(nw) * J + H
        scale = np.abs(q[moving][:, excited]).max()
        change = float(np.abs(q[moving][:, excited] - q_low[:, excited]).max() / scale) if scale > 0 else 0.0
        rail[moving] = np.einsum("nab,nb->na", A, q[moving])
        for kk in range(-H, H + 1):
            Wk = Wm + kk * wd
            idx = np.arange(nw) * J + kk + H
            nz = Wk != 0
            Hv = np.zeros((Wm.size, nw, nw), dtype=complex)
            Hv[nz] = wheel_receptance(model.vehicle, Wk[nz])
            wheel[np.flatnonzero(moving)[:, None], idx[None, :]] = -np.einsum("nab,nb->na", Hv, q[moving][:, idx])
    wheel[~moving, :] = 0.0
    wheel[np.flatnonzero(~moving)[:, None], (np.arange(nw) * J + H)[None, :]] = r0[~moving]
    shape = (f.size, nw, J)
    R = H if report is None else report
    keep = slice(H - R, H + R + 1)
    sb = Sidebands(frequency_hz=f, harmonics=np.arange(-R, R + 1), contact_force=q.reshape(shape)[..., keep],
                   wheel=wheel.reshape(shape)[..., keep], rail=rail.reshape(shape)[..., keep], speed=V, spacing=d)
    exc = np.arange(nw) * J + H
    result = PeriodicFRF(f, q[:, exc], wheel[:, exc], rail[:, exc], speed=V, sidebands=sb, harmonics_used=R,
                         truncation_change=change)
    return result, change


def _solve_sub(model, W, H, A, rhs, active, sub):
    """The harmonic balance truncated to the unknowns ``sub`` (a smaller H), embedded back in the layout of H."""
    act = np.zeros_like(active)
    act[:, sub] = active[:, sub]
    return _solve(model, W, H, A, rhs, act)


def sleeper_passing(model, harmonics=3, load_position=0.0, *, rtol=DEFAULT_RTOL,
                    guard_harmonics=GUARD_HARMONICS, method="poles") -> SleeperPassing:
    """The steady state of a vehicle under its static loads on a smooth rail over discrete supports.

    Passing a support every ``d / V`` seconds, the wheels see a stiffness periodic in time: even on a
    smooth rail the contact force of wheel ``i`` is ``P_i(t) = sum_n P_{i,n} exp(i 2 pi n V t / d)``, two
    sided, ``P_{i,-n} = conj(P_{i,n})``, ``P_{i,0}`` its static load (the parametric excitation,
    docs/periodic.md, :eq:`eq-sleeper-passing`). At ``t = 0`` the leading wheel is at ``x' = load_position``.

    Parameters
    ----------
    model : Model
        The vehicle on a track on discrete supports, ``vehicle.speed > 0``.
    harmonics : int, optional
        ``H``, harmonics ``n = -H..H`` (1 to ``MAX_HARMONICS``). Default 3.
    load_position : float, optional
        The leading wheel's position [m] at ``t = 0`` from support 0. Default 0.
    rtol : float, optional
        Tolerance of the wavenumber integrals (``[1e-12, 1e-2]``). Default ``DEFAULT_RTOL``.
    guard_harmonics : int, optional
        Harmonics solved beyond ``H`` (0 to ``MAX_HARMONICS``), left out of the reported harmonics but
        kept in the bay's deflection and the mean power. Default ``GUARD_HARMONICS``.
    method : str, optional
        ``'poles'`` (default): the Floquet zeros subtracted in the wavenumber integrals;
        ``'quadrature'``: the plain adaptive quadrature (slower; the reference). docs/periodic.md, numerics.

    Returns
    -------
    SleeperPassing
        ``contact_force`` [N] (n_wheels, 2H + 1), ``frequency_hz`` = ``n V / d`` [Hz], the rail and wheel
        harmonics [m], the rail deflection under each wheel over one bay, ``mean_power`` [W] fed into
        the track by each contact force, ``truncation_change`` (the largest change of the harmonics
        ``0 < |n| <= H + G - 1`` from ``H + G - 1`` to ``H + G`` harmonics, ``G`` the guard, relative to the
        largest of them).

    Raises
    ------
    ValueError
        For a continuous track, ``V <= 0`` or beyond the speed limit, a bad number of harmonics, load
        position, tolerance or method.
    """
    model = _model(model)
    V = check_speed_on_sleepers("vehicle.speed", model.speed, model.track)
    if V <= 0:
        raise ValueError(f"vehicle.speed: sleeper passing needs a moving vehicle (V > 0), got {model.speed!r}")
    report = check_harmonics("harmonics", harmonics, minimum=1)
    x0 = check_real("load_position", load_position)
    rt = check_rtol("rtol", rtol)
    G = check_harmonics("guard_harmonics", guard_harmonics)
    how = check_method("method", method)
    H = report + G
    nw, J = model.vehicle.n_wheels, 2 * H + 1
    W = np.zeros(1)
    A, dA, _ = track_blocks(model, W, H, x0, rt, slopes=True, method=how)
    Q0 = np.asarray(model.vehicle.loads, dtype=float)
    static = np.arange(nw) * J + H
    P = np.zeros((1, nw * J), dtype=complex)
    P[:, static] = Q0
    rhs = -(A[:, :, static] @ Q0)
    active = np.ones((1, nw * J), dtype=bool)
    active[:, static] = False
    P = P + _solve(model, W, H, A, rhs * active, active)
    act_low = np.zeros_like(active)
    act_low[:, _truncated(H, H - 1, nw)] = active[:, _truncated(H, H - 1, nw)]
    P_low = np.where(active, 0, P) + _solve(model, W, H, A, rhs * act_low, act_low)
    both = act_low[0]  # the dynamic harmonics of both truncations
    dyn = np.abs(P[0, both]).max() if both.any() else 0.0
    change = float(np.abs(P[0, both] - P_low[0, both]).max() / dyn) if dyn > 0 else 0.0
    return _passing_result(model, H, x0, A, dA, P[0], change, report)


def _passing_result(model: Model, H, x0, A, dA, P, change, report) -> SleeperPassing:
    nw, J, d, V = model.vehicle.n_wheels, 2 * H + 1, float(model.track.spacing), float(model.speed)
    wd = TWO_PI * V / d
    k = np.arange(-H, H + 1)
    rail = (A[0] @ P).reshape(nw, J)
    slope = (dA[0] @ P).reshape(nw, J)
    Pm = P.reshape(nw, J)
    wheel = rail.copy()
    for kk in k[k != 0]:
        wheel[:, kk + H] = -wheel_receptance(model.vehicle, np.array([kk * wd]))[0] @ Pm[:, kk + H]
    velocity = 1j * k[None, :] * wd * rail - V * slope  # d w / d t at the material point under each wheel
    power = np.sum(Pm * np.conj(velocity), axis=1).real
    pos = x0 + np.linspace(0.0, d, BAY_POINTS)
    t = (pos - x0) / V
    defl = np.real(rail @ np.exp(1j * np.outer(k, wd * t)))
    keep = slice(H - report, H + report + 1)
    k, Pm, rail, wheel = k[keep], Pm[:, keep], rail[:, keep], wheel[:, keep]
    return SleeperPassing(harmonics=k, frequency_hz=k * V / d, contact_force=Pm, rail=rail, wheel=wheel,
                          position=pos, rail_deflection=defl, speed=V, spacing=d, load_position=x0,
                          mean_power=power, truncation_change=change)


def resonances(model, *args, **kwargs):
    """Refused for a track on discrete supports: the coupled system has no modes ``exp(i w t)``.

    The track a moving vehicle sees on discrete supports is periodic in time (period ``d / V``), so
    its free response is not a sum of ``exp(i w t)`` modes but of Floquet solutions, each a family
    ``w + n w_d``; the zeros of a truncated harmonic-balance determinant depend on the truncation.
    Use :func:`frf` (its peaks and sidebands) or :func:`sleeper_passing` instead.

    Parameters
    ----------
    model : Model
        The vehicle on a track on discrete supports.
    *args, **kwargs
        The arguments of :func:`symbogie.resonances` (not used).

    Raises
    ------
    ValueError
        Always, naming ``model.track.spacing``.
    """
    spacing = getattr(getattr(model, "track", None), "spacing", None)
    raise ValueError(
        f"model.track.spacing: resonances are not defined for a track on discrete supports (spacing = {spacing!r} "
        "m): the track a moving vehicle sees is periodic in time, so the coupled system has no modes exp(i w t); "
        "use symbogie.periodic.frf (its peaks and sidebands) or symbogie.periodic.sleeper_passing, or the "
        "continuous track's resonances with model.track.smeared()")
