"""The time domain on discrete supports (symbogie.timedomain.discrete, the sidebands, sleeper passing).

Independent references: the finite lattice of point supports on a free rail solved with the rail's
static Green's function (closed form, written here), the Timoshenko dispersion of the free rail at
``k = pi/d`` (the pinned-pinned wave), the rigid translation of the mesh (its mass and ballast
stiffness), Newmark's discrete energy identity, the static deflection under a load at rest (for a
slowly moving load), the continuous track with the same support per metre (``Track.smeared()``, for
``d -> 0``), and the time-shift identity of a ``d/V``-periodic steady state. Convergence in the
element size and the time step is shown by differences of successive estimates (the start transient
cancels in them). Runs are short and one-wheeled: a discrete run costs about as much as a continuous one.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("scipy")

from symbogie import timedomain as td  # noqa: E402
from symbogie.model import Mass, Rail, Spring, Track, presets  # noqa: E402
from symbogie.timedomain.discrete import (  # noqa: E402
    assemble_discrete,
    element_size,
    pinned_pinned_frequency,
)
from symbogie.timedomain.fem import rail_element_matrices  # noqa: E402

QUICK = {"margin": 5.0, "absorber_length": 5.0}  # pads and ballast damp the track: ends 5 m away do not matter
EB = Rail(6.38043e6, 60.2)  # the UIC60 rail of the preset as Euler-Bernoulli
F_TEST = 150.0  # [Hz]: sidebands at 150 + n 100 Hz for V/d = 60/0.6, clear of 0 Hz


def one_wheel(model):
    return replace(model, vehicle=replace(model.vehicle, axle_spacing=(), wheel_mass=1000.0, static_load=100e3))


PRESET = one_wheel(presets.ballasted_sleepers())  # Timoshenko UIC60, eta = 0.02, d = 0.6 m, V = 60 m/s


def lattice_deflection(track, x0, x, load, supports):
    """Rail deflection at ``x`` under ``load`` at ``x0`` on point supports at ``supports`` (a free rail).

    The free rail's static fundamental solution, ``EI g'''' = delta`` with shear for Timoshenko:
    ``g = |s|^3 / (12 EI) - |s| / (2 kGA)``; the rail is ``w = P g(x - x0) - sum R_j g(x - x_j) + a + b x``
    with the reactions ``R_j = k_s w(x_j)`` (``k_s`` the chain's static stiffness in series) and the
    equilibrium of forces and moments (free ends: no growth of shear and moment at infinity).
    """
    rail = track.rail
    ks = 1.0 / sum(1.0 / s.stiffness for s in track.support if isinstance(s, Spring))

    def g(s):
        s = np.abs(s)
        out = s**3 / (12.0 * rail.bending_stiffness)
        return out - s / (2.0 * rail.shear_stiffness) if rail.kind == "timoshenko" else out

    xj = np.asarray(supports, dtype=float)
    n = xj.size
    A = np.zeros((n + 2, n + 2))
    rhs = np.zeros(n + 2)
    A[:n, :n] = -g(xj[:, None] - xj[None, :]) - np.eye(n) / ks
    A[:n, n], A[:n, n + 1] = 1.0, xj
    rhs[:n] = -load * g(xj - x0)
    A[n, :n], rhs[n] = 1.0, load
    A[n + 1, :n], rhs[n + 1] = xj, load * x0
    sol = np.linalg.solve(A, rhs)
    X = np.asarray(x, dtype=float)
    return load * g(X - x0) - g(X[:, None] - xj[None, :]) @ sol[:n] + sol[n] + sol[n + 1] * X


# -- the mesh ----------------------------------------------------------------------------------------------
def test_the_element_length_divides_the_spacing_and_a_node_sits_on_every_support():
    assert element_size(0.6, 0.1) == pytest.approx(0.1, rel=1e-15)
    assert element_size(0.65, 0.1) == pytest.approx(0.65 / 7, rel=1e-15)  # 0.0929 m: the largest d/n <= 0.1 m
    assert element_size(0.6, 1.0) == pytest.approx(0.6, rel=1e-15)
    track = Track(EB, (Spring(180e6, 18e3), Mass(150.0), Spring(60e6, 48e3)), spacing=0.65)
    mesh = assemble_discrete(track, -2.0, 5.0, 0.1)
    assert mesh.element_length == pytest.approx(0.65 / 7, rel=1e-14)
    nodes = mesh.nodes
    assert nodes[0] <= -2.0 and nodes[-1] >= 3.0
    np.testing.assert_array_equal(mesh.support_index, np.arange(-3, 5))  # x' = j d inside [-2, 3] m
    assert np.max(np.abs(nodes[mesh.support_node] - mesh.support_positions)) < 1e-12
    assert mesh.n_dofs == 2 * nodes.size + mesh.support_index.size  # the rail's two per node, one sleeper per support


def test_a_rigid_translation_carries_the_whole_mass_and_stretches_only_the_ballast():
    """``u = 1`` on every deflection: ``u^T M u`` is the rail and sleeper mass; ``u^T K u`` the ballast springs."""
    track = presets.ballasted_sleepers_track()  # Timoshenko: the rotation DOFs stay 0 in a translation
    mesh = assemble_discrete(track, -1.3, 4.0, 0.1, loss_factor_frequency_hz=500.0)
    u = np.zeros(mesh.n_dofs)
    u[mesh.rail_value_dofs] = 1.0
    u[mesh.support_dofs.ravel()] = 1.0
    n_sup = mesh.support_index.size
    length = mesh.n_elements * mesh.element_length
    assert u @ (mesh.mass @ u) == pytest.approx(60.2 * length + 150.0 * n_sup, rel=1e-12)
    assert u @ (mesh.stiffness @ u) == pytest.approx(60e6 * n_sup, rel=1e-12)  # pads not stretched
    assert u @ (mesh.damping @ u) == pytest.approx(48e3 * n_sup, rel=1e-12)  # the rail's bending is not damped
    for matrix in (mesh.mass, mesh.damping, mesh.stiffness):
        assert abs(matrix - matrix.T).max() <= 1e-15 * abs(matrix).max()  # symmetric to rounding


@pytest.mark.parametrize("rail", [EB, presets.ballasted_sleepers_track().rail], ids=["euler-bernoulli", "timoshenko"])
def test_the_pinned_pinned_frequency_is_the_lowest_mode_of_a_simply_supported_bay(rail):
    """The free rail at ``k = pi/d`` (closed form) against the finite elements of one bay, pinned at both ends."""
    d = 0.6
    f_pp = pinned_pinned_frequency(rail, d)
    if rail.kind == "euler-bernoulli":
        assert f_pp == pytest.approx(math.pi / (2 * d * d) * math.sqrt(rail.bending_stiffness / rail.mass), rel=1e-14)
    errors = []
    for n in (4, 8, 16):
        Me, Ke, _, _ = rail_element_matrices(rail, d / n)
        M = np.zeros((2 * n + 2, 2 * n + 2))
        K = np.zeros_like(M)
        for e in range(n):
            M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += Me
            K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += Ke
        free = [i for i in range(2 * n + 2) if i not in (0, 2 * n)]  # w = 0 at the supports, slopes free
        w2 = np.linalg.eigvals(np.linalg.solve(M[np.ix_(free, free)], K[np.ix_(free, free)])).real.min()
        errors.append(math.sqrt(w2) / (2 * math.pi) / f_pp - 1)
    order = 16 if rail.kind == "euler-bernoulli" else 4  # Hermite: h^4 (measured 15.8); Timoshenko: h^2 (4.02)
    for coarse, fine in zip(errors, errors[1:]):
        assert 0.85 * order < coarse / fine < 1.15 * order, errors
    assert 0 < errors[-1] < (2e-6 if order == 16 else 7e-4)
    assert 900 < pinned_pinned_frequency(presets.ballasted_sleepers_track().rail, d) < 1100  # Thompson: ~1 kHz


def test_the_loss_factor_stand_in_damps_the_pinned_pinned_mode_by_eta_over_2_at_the_matching_frequency():
    """``C = (eta / w_m) K_EI``: an Euler-Bernoulli bay has the modal damping ratio ``eta w / (2 w_m)``."""
    from symbogie.timedomain.fem import rail_damping_rate

    rail = replace(EB, loss_factor=0.02)
    d, n = 0.6, 12
    f_pp = pinned_pinned_frequency(rail, d)
    for f_m in (f_pp, 2 * f_pp):
        Me, Ke, Kb, _ = rail_element_matrices(rail, d / n)
        rate = rail_damping_rate(rail, f_m)
        M, C, K = (np.zeros((2 * n + 2, 2 * n + 2)) for _ in range(3))
        for e in range(n):
            s = slice(2 * e, 2 * e + 4)
            M[s, s] += Me
            C[s, s] += rate * Kb
            K[s, s] += Ke
        free = [i for i in range(2 * n + 2) if i not in (0, 2 * n)]
        M, C, K = (A[np.ix_(free, free)] for A in (M, C, K))
        m = M.shape[0]
        state = np.block([[np.zeros((m, m)), np.eye(m)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        lam = np.linalg.eigvals(state)
        lam = lam[lam.imag > 0]
        p = lam[np.argmin(np.abs(lam))]
        zeta = -p.real / abs(p)
        assert zeta == pytest.approx(0.01 * abs(p) / (2 * math.pi * f_m), rel=1e-6)
    assert rail_damping_rate(rail, math.inf) == 0.0 and rail_damping_rate(EB, None) == 0.0
    with pytest.raises(ValueError, match=r"^rail\.loss_factor: 0\.02 has no exact time-domain form"):
        rail_damping_rate(rail, None)


# -- statics -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("rail", [EB, presets.ballasted_sleepers_track().rail], ids=["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("x0", [0.0, 0.3, 0.14], ids=["over-a-support", "midspan", "inside-an-element"])
def test_static_deflection_equals_the_finite_lattice_with_the_rails_greens_function(rail, x0):
    """At rest the elements are exact (point supports at nodes, the clamped-element compliance under the load).

    The same supports in both (the mesh reaches ``margin`` beyond the load); measured ~1e-12.
    """
    model = replace(PRESET, track=replace(PRESET.track, rail=rail)).with_speed(0.0)
    x = np.array([0.0, 0.3 - x0, -x0, 3.0, -1.7])  # under the load, the next midspan, support 0, 3 m ahead, behind

    def clear(lo, hi):  # the mesh's ends move out onto the element grid (by < h = 0.1 m): no support there
        return lo - 0.6 * math.floor(lo / 0.6) > 0.11 and 0.6 * math.ceil(hi / 0.6) - hi > 0.11

    margin = next(m for m in np.arange(5.0, 5.6, 0.05) if clear(x0 + x.min() - m, x0 + x.max() + m))
    w = td.static_deflection(model, x, margin=margin, load_position=x0)
    lo, hi = x0 + x.min() - margin, x0 + x.max() + margin
    supports = 0.6 * np.arange(math.ceil(lo / 0.6), math.floor(hi / 0.6) + 1)  # those inside the stretch
    ref = lattice_deflection(model.track, x0, x0 + x, 100e3, supports)
    np.testing.assert_allclose(w, ref, rtol=1e-9, atol=0)
    assert 8e-4 < w[0] < 1.0e-3  # ~0.9 mm under 100 kN


# -- dynamics: energy, sleeper passing ---------------------------------------------------------------------
def test_energy_balance_on_discrete_supports_with_the_rail_loss_factor():
    """Newmark's discrete identity: contact work = stored + dissipated (pads, ballast, rail, absorbers)."""
    dip = td.RailDip(depth=0.5e-3, length=0.4, position=0.5)
    res = td.simulate(PRESET, 0.02, excitation=dip, energy=True, contact="hertz", **QUICK)
    e = res.energy
    scale = np.max(np.abs(e["track_work"]))
    assert scale > 1.0  # [J]: the dip does work on the track
    np.testing.assert_allclose(e["track_stored"] + e["track_dissipated"], e["track_work"], rtol=0, atol=1e-6 * scale)
    vscale = np.max(np.abs(e["vehicle_work"]))
    np.testing.assert_allclose(e["vehicle_stored"] + e["vehicle_dissipated"], e["vehicle_work"], rtol=0,
                               atol=1e-6 * vscale)
    assert np.all(np.diff(e["track_dissipated"]) >= -1e-12 * scale)  # C is positive semi-definite


def test_sleeper_passing_mean_force_is_the_static_load_and_a_shift_of_the_start_is_a_phase():
    """``P_0 = Q0`` (the wheel in mean equilibrium); starting ``Delta`` later: ``P_n`` times ``e^(i n 2 pi Delta/d)``.

    Two runs that start above a support and 0.24 m past it (40 time steps at 60 m/s, so that both runs sample the
    same wheel positions): different meshes and transients, the same steady state (measured to 1e-4 of the first
    harmonic after 0.3 s; a shift by a fraction of a step adds the time step's error, ~0.3 % of P_2 and P_3).
    """
    a = td.sleeper_passing_estimate(PRESET, settle=0.3, window=0.05, **QUICK)
    b = td.sleeper_passing_estimate(PRESET, settle=0.3, window=0.05, load_position=0.24, **QUICK)
    np.testing.assert_array_equal(a.harmonics, np.arange(-3, 4))
    np.testing.assert_allclose(a.frequency_hz, 100.0 * np.arange(-3, 4), rtol=1e-12)
    P = a.contact_force[0]
    assert abs(P[3] - 100e3) < 2e-5 * 100e3  # what is left of the start's transient (measured 5e-6 over 3 periods)
    np.testing.assert_allclose(P[:3], np.conj(P[:3:-1]), rtol=1e-9)  # two-sided: a real force
    assert 200.0 < abs(P[4]) < 2000.0  # [N]: the parametric excitation, ~1 % of the static load
    shifted = P * np.exp(2j * np.pi * a.harmonics * 0.24 / 0.6)
    np.testing.assert_allclose(b.contact_force[0], shifted, rtol=0, atol=1e-3 * abs(P[4]))
    rail = a.rail[0] * np.exp(2j * np.pi * a.harmonics * 0.24 / 0.6)
    np.testing.assert_allclose(b.rail[0, 3], rail[3], rtol=1e-5)  # the mean deflection, ~0.94 mm
    np.testing.assert_allclose(np.delete(b.rail[0], 3), np.delete(rail, 3), rtol=0, atol=1e-3 * abs(rail[4]))
    t = a.result.time[-int(round(a.window / a.dt)):]
    assert np.mean(a.force(t)) == pytest.approx(P[3].real, rel=1e-9)  # the two-sided sum: real, its mean P_0
    d = a.to_dict()
    assert d["units"]["contact_force"] == "N" and np.shape(d["contact_force"]) == (1, 7, 2)
    assert d["spacing_m"] == 0.6 and d["load_position_m"] == 0.0
    ax = a.plot()
    assert "[kN]" in ax.get_ylabel() and "[ms]" in ax.get_xlabel()


def _static_bay_harmonics(model, harmonics=2, points=20):
    """Fourier coefficients over a bay of the static deflection under the load, by Gauss-Legendre in ``(0, d)``.

    The deflection under a load at rest, ``w_s(x0)``, is smooth inside a bay and has a kink at the supports,
    so the quadrature is over the open bay (spectral), not a periodic trapezoid (second order at the kinks).
    """
    d = model.track.spacing
    xg, wg = np.polynomial.legendre.leggauss(points)
    s = d * (xg + 1) / 2
    w = np.array([td.static_deflection(model.with_speed(0.0), [0.0], margin=6.0, load_position=x)[0] for x in s])
    n = np.arange(-harmonics, harmonics + 1)
    return (wg / 2 * w) @ np.exp(-2j * np.pi * np.outer(s, n) / d)


def test_a_slow_wheel_sees_the_static_deflection_of_the_bay_with_an_error_linear_in_v():
    """As ``V -> 0`` the rail under the wheel follows the static deflection ``w_s(x0 + V t)``.

    Its harmonics tend to the bay Fourier coefficients of ``w_s`` (20 static solves); the error is linear in
    ``V``, the phase lag of the viscous pads and ballast (measured 0.48 % and 0.95 % of the first harmonic at
    1.5 and 3 m/s: a ratio of 2.0; the mean falls faster, 2.9e-6 and 1.0e-5).
    """
    c = _static_bay_harmonics(PRESET)
    errs = []
    for V in (1.5, 3.0):
        est = td.sleeper_passing_estimate(PRESET.with_speed(V), harmonics=2, settle=0.1, window=0.01, **QUICK)
        assert est.window == pytest.approx(0.6 / V, rel=1e-12)  # one whole period
        errs.append(np.abs(est.rail[0] - c) / np.abs(c))
    assert np.all(errs[0] < [0.02, 0.01, 1e-5, 0.01, 0.02]), errs[0]
    ratio = errs[1][3] / errs[0][3]
    assert 1.7 < ratio < 2.4, ratio  # linear in V
    assert 0.002 < abs(c[3] / c[2]) < 0.02  # the deflection varies by ~1 % over a bay


# -- the FRF and its sidebands -------------------------------------------------------------------------------
def _sidebands(est):
    sb = est.sidebands
    return np.stack([sb.contact_force[0, 0], sb.wheel[0, 0], sb.rail[0, 0]])  # (3 quantities, 2H+1)


def test_frf_sidebands_converge_as_h2_on_a_timoshenko_rail_and_as_dt2():
    """Differences of successive estimates (same settle and window): Timoshenko ``O(h^2)``, Newmark ``O(dt^2)``.

    Measured for the excited harmonic and the first upper sideband: 4.3, 4.1 per halving of ``h`` (0.3, 0.15,
    0.075 m) and 4.2, 4.0 per halving of ``dt`` (4e-4, 2e-4, 1e-4 s); at the defaults (0.1 m, 1e-4 s) the time
    step dominates, ~3e-3 of the contact force.
    """
    runs = {"element_length": (0.3, 0.15, 0.075), "dt": (4e-4, 2e-4, 1e-4)}
    for name, values in runs.items():
        H = [_sidebands(td.frf_estimate(PRESET, [F_TEST], settle=0.1, window=0.03, **{name: v}, **QUICK))
             for v in values]
        diff = [np.abs(a - b)[:, [3, 4]] / np.abs(H[-1][:, [3]]) for a, b in zip(H, H[1:])]
        ratio = diff[0] / diff[1]
        assert np.all((ratio > 3.0) & (ratio < 6.0)), (name, ratio)  # order 2: 4 (order 1: 2, order 3: 8)
        assert np.all(diff[1] < (1.2e-2 if name == "dt" else 1e-3)), (name, diff[1])


def test_frf_estimate_on_sleepers_has_sidebands_and_a_start_shift_is_their_phase():
    """``n = 0`` of the sidebands is the FRF; a start ``Delta`` later multiplies ``X_n`` by ``e^(i n 2 pi Delta/d)``.

    The contact force at 150 Hz on the preset's track: the first sidebands 2.6 and 5.3 % of it. The shift is
    0.24 m, 40 time steps (both runs sample the same wheel positions).
    """
    a = td.frf_estimate(PRESET, [F_TEST], settle=0.3, window=0.03, **QUICK)
    b = td.frf_estimate(PRESET, [F_TEST], settle=0.3, window=0.03, load_position=0.24, **QUICK)
    sb = a.sidebands
    np.testing.assert_array_equal(sb.harmonics, np.arange(-3, 4))
    assert sb.contact_force.shape == (1, 1, 7)
    np.testing.assert_array_equal(sb.contact_force[..., 3], a.contact_force)
    np.testing.assert_allclose(sb.sideband_frequency_hz, [[-150.0, -50.0, 50.0, 150.0, 250.0, 350.0, 450.0]],
                               rtol=1e-12)
    X0 = abs(a.contact_force[0, 0])
    assert 1e8 < X0 < 1e9  # [N/m]
    assert 0.01 < abs(sb.contact_force[0, 0, 2]) / X0 < 0.1 and 0.01 < abs(sb.contact_force[0, 0, 4]) / X0 < 0.1
    phase = np.exp(2j * np.pi * sb.harmonics * 0.24 / 0.6)
    for name, tol in (("contact_force", 5e-4), ("rail", 2e-3)):  # the transient near the 50 Hz sideband
        ref = getattr(sb, name)[0, 0]
        np.testing.assert_allclose(getattr(b.sidebands, name)[0, 0], ref * phase, rtol=0, atol=tol * abs(ref[3]))
    d = a.to_dict()
    assert np.shape(d["sidebands"]["contact_force"]) == (1, 1, 7, 2) and d["sidebands"]["harmonics"][0] == -3
    assert d["load_position_m"] == 0.0 and d["sidebands"]["units"]["contact_force"] == "N/m"
    assert len(a.results) == 1 and len(a.results[0]) == 2  # the cosine and the sine run
    ax = sb.plot()
    assert "[N/m]" in ax.get_ylabel()


@pytest.mark.slow
def test_as_the_spacing_shrinks_the_frf_tends_to_the_continuous_track_and_the_sidebands_vanish():
    """``d = 0.6, 0.3, 0.15`` m with the support per metre fixed, against the continuous time domain (``smeared()``).

    Measured at 150 Hz: the contact force differs by 2.4 %, 0.44 %, 0.067 % (a factor 5.4 and 6.6 per halving,
    between ``d^2`` and ``d^4``); the first upper sideband is 5.3 %, 0.55 %, 0.11 % of it.
    """
    per_metre = PRESET.track.smeared()
    opts = {"element_length": 0.075, "settle": 0.25, "window": 0.05, **QUICK}
    ref = td.frf_estimate(replace(PRESET, track=per_metre), [F_TEST], **opts)
    R = np.array([ref.contact_force[0, 0], ref.wheel[0, 0], ref.rail[0, 0]])
    errs, sides = [], []
    for d in (0.6, 0.3, 0.15):
        est = td.frf_estimate(replace(PRESET, track=per_metre.discrete(d)), [F_TEST], **opts)
        errs.append(np.abs(_sidebands(est)[:, 3] / R - 1))
        sides.append(np.abs(est.sidebands.contact_force[0, 0, 4]) / abs(R[0]))
    assert 0.015 < errs[0][0] < 0.04 and errs[2][0] < 1.5e-3, errs
    for coarse, fine in zip(errs, errs[1:]):
        assert np.all(coarse / fine > 3.0), errs  # at least d^1.6 for contact force, wheel and rail
    assert sides[0] > 0.03 and sides[0] / sides[1] > 4 and sides[2] < 3e-3, sides


# -- bad input -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: td.sleeper_passing_estimate(one_wheel(presets.mazilu_gheti())), r"^spacing: sleeper passing needs"),
        (lambda: td.sleeper_passing_estimate(PRESET, harmonics=-1), r"^harmonics: expected 0 \.\. 20, got -1"),
        (lambda: td.sleeper_passing_estimate(PRESET, harmonics=21), r"^harmonics: expected 0 \.\. 20, got 21"),
        (lambda: td.sleeper_passing_estimate(PRESET, harmonics=3, dt=1e-3), r"^harmonics: 3 .* beyond what dt"),
        (lambda: td.sleeper_passing_estimate(PRESET.with_speed(0.0)), r"^vehicle\.speed: sleeper passing needs V > 0"),
        (lambda: td.frf_estimate(PRESET, [100.0], load_position=math.nan), r"^load_position: must be finite"),
        (lambda: td.frf_estimate(PRESET, [100.0], load_position=0.3, start=0.1), r"^start: give the leading"),
        (lambda: td.simulate(replace(PRESET, track=PRESET.track.smeared()), 0.01),
         r"^rail\.loss_factor: 0\.02 has no exact time-domain form; on a continuous track give"),
        (lambda: td.simulate(PRESET, 0.01, loss_factor_frequency_hz=-5.0),
         r"^loss_factor_frequency_hz: must be finite and > 0"),
        (lambda: td.fem.assemble(PRESET.track, 0.0, 5.0, 0.1), r"^spacing: a track on discrete supports"),
        (lambda: assemble_discrete(presets.mazilu_gheti_track(), 0.0, 5.0, 0.1), r"^spacing: assemble_discrete needs"),
        (lambda: pinned_pinned_frequency(replace(EB, axial_force=-1e9), 0.6), r"^rail\.axial_force: -1000000000\.0"),
    ],
)
def test_bad_input_names_the_field(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_harmonics_of_the_wrong_type_are_a_type_error():
    with pytest.raises(TypeError, match=r"^harmonics: expected an integer"):
        td.sleeper_passing_estimate(PRESET, harmonics=2.0)


def test_a_heavy_wheel_on_a_soft_contact_is_a_moving_harmonic_force():
    """The emulation of a moving force that ``test_discrete_against_periodic.py`` uses, on a continuous track.

    A 1e7 kg wheel on a 1 kN/m contact over a roughness ``r0``: the contact force is ``-kH r0`` and the rail
    under it per unit force is the moving-frame receptance of :func:`symbogie.receptance` (the residue form),
    within 1 % and 0.01 rad (measured 0.25 %, 5e-4 rad: the time step).
    """
    import symbogie
    from symbogie.model import Vehicle
    from symbogie.model.vehicle import Model

    track = replace(presets.ballasted_sleepers_track(), rail=EB).smeared()  # per metre; the kernel of 'SMS'
    force = Model(track, Vehicle(speed=60.0, wheel_mass=1e7, contact_stiffness=1e3))
    est = td.frf_estimate(force, [F_TEST], amplitude=1e-3, settle=0.3, window=0.05, **QUICK)
    assert est.contact_force[0, 0] == pytest.approx(-1e3, rel=1e-5)
    ratio = est.rail[0, 0] / est.contact_force[0, 0] / symbogie.receptance(track, [F_TEST], [0.0], speed=60.0)[0, 0]
    assert abs(abs(ratio) - 1) < 0.01 and abs(np.angle(ratio)) < 0.01, ratio
