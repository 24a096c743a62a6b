r"""The HHT-alpha / Newmark stepper of track and vehicle, the moving contacts solved on the contact DOFs.

Track ``M u_tt + C u_t + K u = f`` (the finite elements of
:mod:`symbogie.timedomain.fem` or :mod:`symbogie.timedomain.discrete`), vehicle
``M_v q_tt + C_v q_t + K_v q = f_v`` (:mod:`symbogie.timedomain.vehicle`), wheel ``i``
touching the rail through the rail's shape functions at its position,
``w(x'_i) = N_i(t)^T u`` (the column ``N_i`` of ``B(t)``); contact compression and force
(positive in compression, displacements positive downward, ``r`` positive in a dip)::

    delta_i = z_i - (N_i^T u + g_i F_i) - r_i(t),
    F_i = kH delta_i                                   (linear)
    F_i = C_H max(delta_i, 0)^(3/2)                    (Hertz: F = 0 is loss of contact)
    f = B F,   f_v = P^T (Q0 - F)                      (P picks the wheel coordinates)

where ``g_i`` is the static deflection of the loaded element clamped at its nodes
(:meth:`~symbogie.timedomain.fem.TrackMesh.local_compliance`, zero at the nodes).

Time integration: HHT-alpha (``alpha = 0``: Newmark average acceleration,
``beta = 1/4``, ``gamma = 1/2``; ``alpha`` in (0, 1/3]: ``beta = (1 + alpha)^2 / 4``,
``gamma = 1/2 + alpha``). With the predictors ``u~ = u_n + dt v_n + dt^2 (1/2 - beta) a_n``,
``v~ = v_n + dt (1 - gamma) a_n`` the step is

.. math::

    S\,a_{n+1} = (1-\alpha) f_{n+1} + \alpha f_n - (1-\alpha)(C\tilde v + K\tilde u) - \alpha (C v_n + K u_n),
    \qquad S = M + (1-\alpha)\gamma\,dt\,C + (1-\alpha)\beta\,dt^2 K,

with the sparse, banded ``S`` factored once (banded Cholesky, LAPACK ``dpbtrf``;
``scipy.sparse.linalg.splu`` if it is not positive definite). The moving contacts
are a low-rank coupling solved on the contact DOFs only (a Schur complement, no
refactorisation): per step one solve ``S^-1 b``, and ``S^-1 B_{n+1}`` combined from
the columns ``S^-1 e_k`` of the rail DOFs under the wheels (each solved once, when a
wheel reaches its node, and kept while the wheel is near). This gives
``delta = delta_free - A F`` with the ``n_wheels x n_wheels`` matrix

.. math::

    A = (1-\alpha)\beta\,dt^2 \left(B^T S^{-1} B + P S_v^{-1} P^T\right) + \mathrm{diag}(g),

the discrete counterpart of ``G + H_v`` of docs/theory.md, :eq:`eq-coupled-vehicle`. Linear contact:
``(I + kH A) F = kH delta_free``; Hertz: Newton iterations on
``delta + A f(delta) = delta_free`` (``A`` positive definite, ``f`` monotone: one solution).
The state at ``t = 0`` (:func:`static_state`) is static under the static loads
(``K u = B Q0``, the wheels resting on the rail with ``F_i = Q0_i``). The docs' page on the
time domain gives the same equations (section "Time integration").

The names here are the package's own machinery, shared with
:mod:`symbogie.timedomain.simulate` (which checks the inputs and builds the mesh); the user's
entry point is :func:`~symbogie.timedomain.simulate.simulate`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.vehicle import Model
from .excitation import Excitation
from .fem import TrackMesh
from .vehicle import vehicle_matrices

__all__: list[str] = []  # the package's machinery (see the module docstring), no user API


@dataclass(frozen=True)
class Run:
    """The checked arguments of :func:`~symbogie.timedomain.simulate.simulate` (SI units, as documented there)."""

    duration: float
    dt: float
    n_steps: int
    excitation: Excitation
    contact: str
    element_length: float
    margin: float
    absorber_length: float
    absorber_damping: float
    start: float
    alpha: float
    hertz: np.ndarray | None
    snapshot_steps: list
    energy: bool
    progress: object
    loss_factor_frequency_hz: float | None = None


@dataclass
class Scheme:
    """The discretised system of one run: track mesh, matrices, integration constants, ``S`` factored."""

    mesh: TrackMesh
    Mt: object
    Ct: object
    Kt: object
    Mv: np.ndarray
    Cv: np.ndarray
    Kv: np.ndarray
    alpha: float
    beta: float
    gamma: float
    factor: object
    Svi: np.ndarray


def scheme(model: Model, run: Run, mesh: TrackMesh) -> Scheme:
    """The matrices of track (``mesh``) and vehicle, the HHT constants, ``S`` factored and ``S_v`` inverted."""
    Mt, Ct, Kt = mesh.mass.tocsr(), mesh.damping.tocsr(), mesh.stiffness.tocsr()
    Mv, Cv, Kv = vehicle_matrices(model.vehicle)
    alpha, dt = run.alpha, run.dt
    if alpha == 0.0:
        beta, gamma = 0.25, 0.5
    else:
        beta, gamma = (1 + alpha) ** 2 / 4, 0.5 + alpha
    ca = 1.0 - alpha
    S = (Mt + (ca * gamma * dt) * Ct + (ca * beta * dt * dt) * Kt).tocsc()
    Sv = Mv + ca * gamma * dt * Cv + ca * beta * dt * dt * Kv
    return Scheme(mesh=mesh, Mt=Mt, Ct=Ct, Kt=Kt, Mv=Mv, Cv=Cv, Kv=Kv, alpha=alpha, beta=beta, gamma=gamma,
                   factor=_Factor(S), Svi=np.linalg.inv(Sv))


@dataclass(frozen=True)
class ContactPath:
    """Where the wheels are at every time level: positions, irregularities, rail shape functions there."""

    time: np.ndarray
    X: np.ndarray
    r: np.ndarray
    dofs: np.ndarray
    N: np.ndarray
    g: np.ndarray


@dataclass
class State:
    """Track DOFs ``u, v, a``, vehicle coordinates ``q, qv, qa`` and contact forces ``F`` at one time level."""

    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q: np.ndarray
    qv: np.ndarray
    qa: np.ndarray
    F: np.ndarray
    w: np.ndarray


def static_state(model: Model, run: Run, sc: Scheme, path: ContactPath):
    """The state at ``t = 0``: ``K u = B Q0``, the wheels resting on the rail with ``F = Q0``.

    Returns the state and ``delta0``, the static contact compressions [m].
    """
    import scipy.sparse.linalg as spl

    veh = model.vehicle
    nw, nv = veh.n_wheels, sc.Mv.shape[0]
    Q0 = np.asarray(veh.loads, dtype=float)
    f0 = np.zeros(sc.mesh.n_dofs)
    np.add.at(f0, path.dofs[0], path.N[0] * Q0[:, None])
    u = spl.splu(sc.Kt.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(f0)
    w_c = np.einsum("ik,ik->i", path.N[0], u[path.dofs[0]]) + path.g[0] * Q0
    if run.contact == "linear":
        delta0 = Q0 / float(veh.contact_stiffness)
    else:
        delta0 = (Q0 / run.hertz) ** (2.0 / 3.0)
    q = np.zeros(nv)
    q[:nw] = w_c + path.r[0] + delta0
    if nv > nw:  # suspension at rest: K_v q = 0 on the sprung coordinates
        s = slice(nw, nv)
        q[s] = np.linalg.lstsq(sc.Kv[s, s], -sc.Kv[s, :nw] @ q[:nw], rcond=None)[0]  # lstsq: a free pitch
    state = State(u=u, v=np.zeros_like(u), a=np.zeros_like(u), q=q, qv=np.zeros(nv), qa=np.zeros(nv),
                   F=Q0.copy(), w=w_c)
    return state, delta0


@dataclass
class Histories:
    """What a run records: contact forces, wheels and rail under them per step, snapshots, energy."""

    F: np.ndarray
    z: np.ndarray
    w: np.ndarray
    snaps: list
    energy: dict | None


def _histories(run: Run, sc: Scheme, state: State, nw: int) -> Histories:
    """The arrays of the records, with the state at ``t = 0`` in them."""
    n = run.n_steps + 1
    out = Histories(F=np.empty((n, nw)), z=np.empty((n, nw)), w=np.empty((n, nw)), snaps=[], energy=None)
    out.F[0], out.z[0], out.w[0] = state.F, state.q[:nw], state.w
    if 0 in run.snapshot_steps:
        out.snaps.append(state.u[sc.mesh.rail_value_dofs].copy())
    if run.energy:
        out.energy = {k: np.zeros(n) for k in ("track_stored", "track_dissipated", "track_work",
                                               "vehicle_stored", "vehicle_dissipated", "vehicle_work")}
        out.energy["track_stored"][0] = 0.5 * state.u @ (sc.Kt @ state.u)
        out.energy["vehicle_stored"][0] = 0.5 * state.q @ (sc.Kv @ state.q)
    return out


class _Stepper:
    """One HHT-alpha / Newmark step of track and vehicle with the moving contacts (module docstring)."""

    def __init__(self, model: Model, run: Run, sc: Scheme, path: ContactPath, state: State, delta0):
        veh = model.vehicle
        self.run, self.sc, self.path = run, sc, path
        self.nw, self.nv = veh.n_wheels, sc.Mv.shape[0]
        self.kH = float(veh.contact_stiffness)
        self.columns = _Columns(sc.factor, sc.mesh.n_dofs, keep=8 * self.nw + 8)
        self.wslot = np.zeros(8 * self.nw + 8)
        self.PSviPT = sc.Svi[:self.nw, :self.nw]
        self.PTQ0 = np.zeros(self.nv)
        self.PTQ0[:self.nw] = np.asarray(veh.loads, dtype=float)
        self.f_prev = np.zeros(sc.mesh.n_dofs)  # B_n F_n (HHT only)
        if run.alpha:
            np.add.at(self.f_prev, path.dofs[0], path.N[0] * state.F[:, None])
        self.eye = np.eye(self.nw)
        self.tol = 1e-12 * max(float(np.max(np.abs(delta0))), 1e-9)

    def step(self, n: int, s: State) -> State:
        """The state at level ``n + 1`` from the state ``s`` at level ``n``."""
        sc, run, nw = self.sc, self.run, self.nw
        dt, alpha, beta, gamma = run.dt, run.alpha, sc.beta, sc.gamma
        ca = 1.0 - alpha
        Ct, Kt, Cv, Kv, Svi = sc.Ct, sc.Kt, sc.Cv, sc.Kv, sc.Svi
        ut = s.u + dt * s.v + (dt * dt * (0.5 - beta)) * s.a
        vt = s.v + (dt * (1 - gamma)) * s.a
        qt = s.q + dt * s.qv + (dt * dt * (0.5 - beta)) * s.qa
        qvt = s.qv + (dt * (1 - gamma)) * s.qa
        if alpha:
            b = -ca * (Ct @ vt + Kt @ ut) - alpha * (Ct @ s.v + Kt @ s.u) + alpha * self.f_prev
            bv = -ca * (Cv @ qvt + Kv @ qt) - alpha * (Cv @ s.qv + Kv @ s.q) + self.PTQ0
            bv[:nw] -= alpha * s.F
        else:
            b = -(Ct @ vt + Kt @ ut)
            bv = -(Cv @ qvt + Kv @ qt) + self.PTQ0
        d1, N1, g1 = self.path.dofs[n + 1], self.path.N[n + 1], self.path.g[n + 1]
        bdt2 = beta * dt * dt
        X0 = sc.factor.solve(b)  # S^-1 b
        sl = self.columns.slots(d1)  # S^-1 B from the stored columns S^-1 e_k of the contact DOFs
        BtX0 = np.einsum("ik,ik->i", N1, X0[d1])
        BtZ = np.einsum("ik,ikjl,jl->ij", N1, self.columns.store[d1[:, :, None, None], sl[None, None, :, :]], N1)
        Svi_bv = Svi @ bv
        w_free = np.einsum("ik,ik->i", N1, ut[d1]) + bdt2 * BtX0
        z_free = qt[:nw] + bdt2 * Svi_bv[:nw]
        d_free = z_free - w_free - self.path.r[n + 1]
        A = (ca * bdt2) * (BtZ + self.PSviPT)
        A[np.arange(nw), np.arange(nw)] += g1
        if run.contact == "linear":
            F = np.linalg.solve(self.eye + self.kH * A, self.kH * d_free)
        else:
            F = _hertz_newton(A, d_free, run.hertz, np.maximum(d_free - A @ s.F, 0.0), self.tol)
        self.wslot[:] = 0.0
        np.add.at(self.wslot, sl, (ca * F)[:, None] * N1)
        a = X0 + self.columns.store @ self.wslot
        qa = Svi_bv.copy()
        qa -= ca * (Svi[:, :nw] @ F)
        u = ut + bdt2 * a
        if alpha:
            self.f_prev = np.zeros(sc.mesh.n_dofs)
            np.add.at(self.f_prev, d1, N1 * F[:, None])
        return State(u=u, v=vt + gamma * dt * a, a=a, q=qt + bdt2 * qa, qv=qvt + gamma * dt * qa, qa=qa, F=F,
                      w=np.einsum("ik,ik->i", N1, u[d1]) + g1 * F)


def _record_energy(en: dict, n: int, sc: Scheme, path: ContactPath, old: State, new: State, PTQ0) -> None:
    """Newmark's discrete energy balance from level ``n`` to ``n + 1`` (track and vehicle)."""
    nw = old.F.size
    f_new = np.zeros(sc.mesh.n_dofs)
    np.add.at(f_new, path.dofs[n + 1], path.N[n + 1] * new.F[:, None])
    f_old = np.zeros(sc.mesh.n_dofs)
    np.add.at(f_old, path.dofs[n], path.N[n] * old.F[:, None])
    du = new.u - old.u
    en["track_stored"][n + 1] = 0.5 * new.v @ (sc.Mt @ new.v) + 0.5 * new.u @ (sc.Kt @ new.u)
    en["track_dissipated"][n + 1] = en["track_dissipated"][n] + du @ (sc.Ct @ (0.5 * (old.v + new.v)))
    en["track_work"][n + 1] = en["track_work"][n] + du @ (0.5 * (f_old + f_new))
    dq = new.q - old.q
    fv_old = PTQ0.copy()
    fv_old[:nw] -= old.F
    fv_new = PTQ0.copy()
    fv_new[:nw] -= new.F
    en["vehicle_stored"][n + 1] = 0.5 * new.qv @ (sc.Mv @ new.qv) + 0.5 * new.q @ (sc.Kv @ new.q)
    en["vehicle_dissipated"][n + 1] = en["vehicle_dissipated"][n] + dq @ (sc.Cv @ (0.5 * (old.qv + new.qv)))
    en["vehicle_work"][n + 1] = en["vehicle_work"][n] + dq @ (0.5 * (fv_old + fv_new))


def integrate(model: Model, run: Run, sc: Scheme, path: ContactPath, state: State, delta0) -> Histories:
    """The time-step loop: every step, its records, the progress callback; a response not finite is refused."""
    nw, n_steps = model.vehicle.n_wheels, run.n_steps
    out = _histories(run, sc, state, nw)
    stepper = _Stepper(model, run, sc, path, state, delta0)
    snap_set = set(run.snapshot_steps)
    rail_value = sc.mesh.rail_value_dofs
    every = max(n_steps // 100, 1)
    for n in range(n_steps):
        new = stepper.step(n, state)
        if out.energy is not None:
            _record_energy(out.energy, n, sc, path, state, new, stepper.PTQ0)
        state = new
        out.F[n + 1], out.z[n + 1], out.w[n + 1] = state.F, state.q[:nw], state.w
        if n + 1 in snap_set:
            out.snaps.append(state.u[rail_value].copy())
        if run.progress is not None and ((n + 1) % every == 0 or n + 1 == n_steps):
            run.progress(n + 1, n_steps)
    if not (np.all(np.isfinite(out.F)) and np.all(np.isfinite(out.z)) and np.all(np.isfinite(out.w))):
        raise ValueError("dt: the response is not finite; the irregularity is too rough for the time step or the "
                         "track is unstable (a rail compressed beyond buckling?)")
    if out.energy is not None:
        out.energy["track_stored"] -= out.energy["track_stored"][0]
        out.energy["vehicle_stored"] -= out.energy["vehicle_stored"][0]
    return out


class _Factor:
    """``S`` factored once: banded Cholesky (LAPACK ``dpbtrf``) when positive definite, else SuperLU."""

    def __init__(self, S):
        import scipy.sparse.linalg as spl
        from scipy.linalg import lapack

        coo = S.tocoo()
        n = S.shape[0]
        upper = coo.col >= coo.row
        bw = int(np.max(coo.col[upper] - coo.row[upper]))
        ab = np.zeros((bw + 1, n))
        np.add.at(ab, (bw + coo.row[upper] - coo.col[upper], coo.col[upper]), coo.data[upper])
        cb, info = lapack.dpbtrf(ab)
        self._lapack = lapack
        if info == 0:
            self.kind, self._cb, self._lu = "banded cholesky", cb, None
        else:  # not positive definite (e.g. a rail near buckling with a large dt): general sparse LU
            self.kind, self._cb = "superlu", None
            self._lu = spl.splu(S.tocsc(), permc_spec="MMD_AT_PLUS_A")

    def solve(self, rhs):
        if self._cb is not None:
            x, info = self._lapack.dpbtrs(self._cb, rhs)
            return x
        return self._lu.solve(rhs)


class _Columns:
    """Columns ``S^-1 e_k`` of the rail DOFs under the wheels, each solved once and kept while a wheel is near.

    A ring buffer of ``keep`` columns (an ``n x keep`` array): a wheel crosses an element in
    ``h / (V dt)`` steps, and only the two DOFs of each new node need a solve.
    """

    def __init__(self, factor, n, keep):
        self.factor = factor
        self.store = np.zeros((n, keep), order="F")
        self.slot: dict[int, int] = {}
        self.owner = [-1] * keep
        self.next = 0
        self.solves = 0

    def slots(self, dofs) -> np.ndarray:
        """Slots of the columns of ``dofs`` (shape kept), solving for the ones not stored yet."""
        flat = np.asarray(dofs).ravel().tolist()
        slot = self.slot
        try:
            return np.array([slot[d] for d in flat]).reshape(np.shape(dofs))
        except KeyError:
            pass
        missing = list(dict.fromkeys(d for d in flat if d not in slot))
        E = np.zeros((self.store.shape[0], len(missing)), order="F")
        E[missing, np.arange(len(missing))] = 1.0
        X = self.factor.solve(E)
        self.solves += len(missing)
        for j, d in enumerate(missing):  # overwrite the oldest slot
            k = self.next
            self.next = (self.next + 1) % self.store.shape[1]
            if self.owner[k] >= 0:
                del slot[self.owner[k]]
            self.owner[k] = d
            slot[d] = k
            self.store[:, k] = X[:, j]
        out = [slot.get(d, -1) for d in flat]
        if any(k < 0 or self.owner[k] != d for k, d in zip(out, flat)):  # pragma: no cover - holds 2 steps
            raise RuntimeError("internal: the column buffer is too small for the contact DOFs of one step")
        return np.array(out).reshape(np.shape(dofs))


def _hertz_newton(A, d_free, CH, delta, tol, max_iter=60):
    """Solve ``delta + A f(delta) = d_free``, ``f = C_H max(delta, 0)^(3/2)``; return ``F = f(delta)``."""
    nw = d_free.size
    eye = np.eye(nw)

    def resid(d):
        return d + A @ (CH * np.maximum(d, 0.0) ** 1.5) - d_free

    res = resid(delta)
    for _ in range(max_iter):
        J = eye + A * (1.5 * CH * np.sqrt(np.maximum(delta, 0.0)))[None, :]
        step = np.linalg.solve(J, -res)
        lam = 1.0
        norm0 = np.linalg.norm(res)
        while True:  # backtracking on the residual (the kink at delta = 0)
            trial = delta + lam * step
            rt = resid(trial)
            if np.linalg.norm(rt) < norm0 or lam < 1e-4:
                break
            lam *= 0.5
        delta, res = trial, rt
        if np.max(np.abs(lam * step)) <= tol and np.max(np.abs(res)) <= 10 * tol:
            return CH * np.maximum(delta, 0.0) ** 1.5
    raise ValueError(f"contact: the Hertz Newton iteration did not converge (residual {np.max(np.abs(res)):.3g} m); "
                     "try a smaller dt")
