"""Benchmark of the time-domain simulation against a naive baseline measured in the same run.

Usage::

    .venv/bin/python benchmarks/timedomain.py            # the issue's case: 3 wheels, 100 m, h = 0.1 m, dt = 1e-4
    .venv/bin/python benchmarks/timedomain.py --quick    # shorter runs
    .venv/bin/python benchmarks/timedomain.py --json out.json --plot growth.png

symbogie (``symbogie.timedomain.simulate``) factors the constant track matrix
``S = M + gamma dt C + beta dt^2 K`` once and treats the moving contacts as a
low-rank update per step (one solve ``S^-1 b``, the stored columns ``S^-1 e_k`` of
the rail DOFs under the wheels, then an ``n_wheels x n_wheels`` contact problem). The baseline is the straightforward
monolithic scheme: track and wheel DOFs in one sparse system whose stiffness
carries the contact springs ``kH e_i e_i^T`` at the wheels' current positions,
reassembled and refactorised (``scipy.sparse.linalg.splu``) at every step. Both
integrate the same equations with the same Newmark rule (linear contact), so the
benchmark also prints the largest difference of their contact forces.

Figures: seconds per simulated second for each, their ratio, and the cost per
step and element for growing track lengths (cost linear in steps x elements).
On discrete supports (the ``ballasted-sleepers`` preset, sleepers every 0.6 m) the
same run against the continuous track with the same support per metre
(``track.smeared()``), measured in the same run: the point chains have fewer DOFs
than continuous layers, the stepper is the same.
Nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np


def naive(model, duration, dt, excitation, element_length, margin=10.0, absorber_length=10.0,
          absorber_damping=2.0e4, start=0.0):
    """Monolithic Newmark (average acceleration), refactorising the whole system at every step."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl

    from symbogie.timedomain.fem import assemble
    from symbogie.timedomain.simulate import layout

    veh = model.vehicle
    nw = veh.n_wheels
    Q0 = np.asarray(veh.loads, float)
    kH = veh.contact_stiffness
    x0, total = layout(model, duration, None, margin, absorber_length, start)
    mesh = assemble(model.track, x0, total, element_length, absorber_length, absorber_damping)
    nt = mesh.n_dofs
    n = nt + nw
    Mw = np.asarray(veh.masses, float)
    M = sp.block_diag([mesh.mass, sp.diags(Mw)]).tocsr()
    C = sp.block_diag([mesh.damping, sp.csr_matrix((nw, nw))]).tocsr()
    K0 = sp.block_diag([mesh.stiffness, sp.csr_matrix((nw, nw))]).tocsr()
    steps = int(round(duration / dt))
    t = dt * np.arange(steps + 1)
    X = start - np.asarray(veh.offsets)[None, :] + model.speed * t[:, None]
    r = np.column_stack([excitation.irregularity(i, X[:, i]) for i in range(nw)])
    beta, gamma = 0.25, 0.5

    def contact(k):
        dofs, N = mesh.rail_shape(X[k])
        # the contact spring in series with the loaded element's clamped compliance g (as symbogie)
        k_eff = 1.0 / (1.0 / kH + mesh.local_compliance(X[k]))
        E = np.zeros((n, nw))
        for i in range(nw):
            E[dofs[i], i] = -N[i]
            E[nt + i, i] = 1.0
        Es = sp.csr_matrix(E)
        Kc = Es @ sp.diags(k_eff) @ Es.T
        f = np.zeros(n)
        f[nt:] = Q0
        f += E @ (k_eff * r[k])
        return Kc, f, E, k_eff

    Kc, f, E, k_eff = contact(0)
    Kfull = (K0 + Kc).tocsc()
    q = spl.spsolve(Kfull, f)  # static state (linear contact)
    v = np.zeros(n)
    a = np.zeros(n)
    F = np.zeros((steps + 1, nw))
    F[0] = k_eff * (E.T @ q - r[0])
    for k in range(steps):
        Kc, f, E, k_eff = contact(k + 1)
        K = K0 + Kc
        S = (M + gamma * dt * C + beta * dt * dt * K).tocsc()
        ut = q + dt * v + dt * dt * (0.5 - beta) * a
        vt = v + dt * (1 - gamma) * a
        a = spl.splu(S).solve(f - C @ vt - K @ ut)
        q = ut + beta * dt * dt * a
        v = vt + gamma * dt * a
        F[k + 1] = k_eff * (E.T @ q - r[k + 1])
    return F


def discrete_case(duration, dt, h, kw):
    """Seconds for the ballasted-sleepers preset (3 wheels) and for its smeared continuous track, and the DOFs."""
    from dataclasses import replace

    from symbogie.model import presets
    from symbogie.timedomain import Harmonic, simulate
    from symbogie.timedomain.discrete import pinned_pinned_frequency

    model = presets.ballasted_sleepers()
    f_m = pinned_pinned_frequency(model.track.rail, model.track.spacing)  # the same rail damping in both
    out = {}
    for name, m in (("discrete", model), ("continuous", replace(model, track=model.track.smeared()))):
        t0 = time.perf_counter()
        r = simulate(m, duration, dt=dt, excitation=Harmonic(0.6, 1e-5), element_length=h,
                     loss_factor_frequency_hz=f_m, **kw)
        out[name] = {"seconds": time.perf_counter() - t0, "steps": r.time.size - 1}
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="shorter runs")
    p.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    p.add_argument("--plot", metavar="FILE", help="draw the cost per step against the number of elements (PNG)")
    args = p.parse_args(argv)

    from symbogie.model import presets
    from symbogie.timedomain import Harmonic, simulate

    model = presets.mazilu_gheti()  # three wheels, V = 60 m/s
    dt, h = 1e-4, 0.1
    exc = Harmonic(0.6, 1e-5)
    duration = 0.2 if args.quick else 1.0
    # the case: 100 m of track; the path is V x duration, the rest margin and absorbers
    path = model.speed * duration + model.vehicle.offsets[-1]
    side = max((100.0 - path) / 2, 4.0)
    kw = {"margin": side / 2, "absorber_length": side / 2}
    t0 = time.perf_counter()
    res = simulate(model, duration, dt=dt, excitation=exc, element_length=h, **kw)
    fast = time.perf_counter() - t0
    steps = res.time.size - 1
    short = 0.01 if args.quick else 0.03
    t0 = time.perf_counter()
    F_naive = naive(model, short, dt, exc, h, **kw)
    slow = time.perf_counter() - t0
    ref = simulate(model, short, dt=dt, excitation=exc, element_length=h, **kw)
    diff = float(np.max(np.abs(F_naive - ref.contact_force)) / np.max(np.abs(ref.contact_force - 1e5)))
    n_short = F_naive.shape[0] - 1
    per_fast = fast / steps
    per_slow = slow / n_short
    print(f"time-domain run: 3 wheels, {res.track_length:.1f} m of track, h = {h} m, dt = {dt} s, "
          f"{duration} s simulated ({steps} steps)")
    print(f"  symbogie (factor once, Schur complement per step): {fast:8.2f} s   {per_fast * 1e6:8.1f} us/step")
    print(f"  naive baseline (refactorise every step)          : {per_slow * steps:8.2f} s   "
          f"{per_slow * 1e6:8.1f} us/step  (measured on {n_short} steps, scaled)")
    print(f"  ratio baseline / symbogie: {per_slow / per_fast:.1f}x    "
          f"contact-force difference: {diff:.2e} of the dynamic amplitude")
    sleepers = discrete_case(duration, dt, h, kw)
    d, c = sleepers["discrete"], sleepers["continuous"]
    print(f"  discrete supports (ballasted-sleepers, 3 wheels): {d['seconds']:8.2f} s; its smeared continuous "
          f"track {c['seconds']:8.2f} s; ratio {d['seconds'] / c['seconds']:.2f}")
    growth = []
    for length in ((25.0, 50.0, 100.0) if args.quick else (25.0, 50.0, 100.0, 200.0)):
        dur = 0.02
        side = max((length - model.speed * dur - model.vehicle.offsets[-1]) / 2, 2.0)
        t0 = time.perf_counter()
        r = simulate(model, dur, dt=dt, excitation=exc, element_length=h, margin=side / 2,
                     absorber_length=side / 2)
        el = time.perf_counter() - t0
        n_el = round(r.track_length / h)
        growth.append({"track_length_m": r.track_length, "elements": n_el, "seconds_per_step": el / 200,
                       "microseconds_per_step_element": el / 200 / n_el * 1e6})
        print(f"  growth: {r.track_length:6.1f} m, {n_el:5d} elements: {el / 200 * 1e6:8.1f} us/step, "
              f"{el / 200 / n_el * 1e6:6.3f} us/(step element)")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 3.5))
        n_el = [g["elements"] for g in growth]
        ax.loglog(n_el, [g["seconds_per_step"] * 1e6 for g in growth], "o-", label="symbogie")
        ref = growth[0]["seconds_per_step"] * 1e6 / n_el[0]
        ax.loglog(n_el, [ref * n for n in n_el], "k--", lw=0.8, label="linear in elements")
        ax.set_xlabel("elements")
        ax.set_ylabel("time per step [us]")
        ax.set_title("time-domain cost per step (3 wheels)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            figures = {"duration_s": duration, "steps": steps, "symbogie_s": fast,
                       "baseline_s_scaled": per_slow * steps,
                       "ratio": per_slow / per_fast, "difference": diff, "growth": growth,
                       "discrete_supports": sleepers}
            json.dump(figures, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
