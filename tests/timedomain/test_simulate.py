"""The time-domain simulation (symbogie.timedomain) against closed forms and the frequency domain.

The time domain shares no formula with the moving-frame residue form: its
checks are the Hetenyi closed form (model notes sec. 7), wavenumber integrals of
the static track stiffness computed here by quadrature (variants), and the
public frequency-domain API (``symbogie.deflection``, ``symbogie.frf``), which is
itself checked elsewhere against mpmath. Tolerances follow from the
discretisation: Hermite cubics converge as ``h^4`` at the nodes; Newmark's
period error is ``(w dt)^2 / 12``; the moving contact between nodes adds a ripple
of relative size ~1e-4 at ``h = 0.1 m``.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest
from helpers import hetenyi, one_wheel, run_cli

pytest.importorskip("scipy")

import symbogie  # noqa: E402
from symbogie import timedomain as td  # noqa: E402
from symbogie.model import Mass, Rail, Spring, Track, Vehicle, presets  # noqa: E402
from symbogie.model.vehicle import Model  # noqa: E402

QUICK = {"margin": 5.0, "absorber_length": 5.0}  # the damped paper track: ends 10 m away do not matter


# -- static ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("track", [presets.one_layer(), presets.mazilu_gheti_track()], ids=["pad", "paper"])
def test_static_deflection_converges_to_hetenyi_as_h4(track):
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle))
    ref = 100e3 * hetenyi(track, 0.0)  # the one wheel's static load [N] times the static receptance [m/N]
    errors = [abs(td.static_deflection(model, [0.0], element_length=h)[0] / ref - 1) for h in (0.4, 0.2, 0.1)]
    # Hermite cubics on a Winkler foundation: nodal error O(h^4), i.e. a factor ~16 per halving
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12
    assert errors[2] < 1e-5
    assert abs(track.static_stiffness() - (400e6 if track.topology == "S" else 200e6)) < 1e-3


def test_static_state_of_a_run_at_rest_is_hetenyi_and_stays():
    track = presets.mazilu_gheti_track()
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle)).with_speed(0.0)
    res = td.simulate(model, 0.005, dt=1e-4, element_length=0.05, **QUICK)
    w = res.rail_displacement[:, 0]
    # the load sits inside an element here: O(h^2) pointwise, ~3e-6 at h = 0.05 m
    assert abs(w[0] / (100e3 * hetenyi(track, 0.0)) - 1) < 2e-5
    assert np.ptp(w) < 1e-9 * abs(w[0])  # static state: nothing moves (round-off only)
    assert np.allclose(res.contact_force, 100e3, rtol=1e-10)
    assert res.wheel_displacement[0, 0] == pytest.approx(w[0] + 100e3 / model.vehicle.contact_stiffness, rel=1e-12)


def _wavenumber_static(k_of_q):
    """w(0) per unit load = 1/pi int_0^inf dq / K(q): the static Green's function by quadrature."""
    from scipy.integrate import quad

    a = quad(lambda q: 1.0 / k_of_q(q), 0.0, 5.0, limit=200, epsabs=0, epsrel=1e-12)[0]
    b = quad(lambda q: 1.0 / k_of_q(q), 5.0, np.inf, limit=200, epsabs=0, epsrel=1e-12)[0]
    return (a + b) / np.pi


EI, M1 = 6.42e6, 60.0


def _timoshenko_rail(q, kGA, N=0.0):
    return EI * kGA * q**4 / (kGA + EI * q**2) + N * q**2


VARIANTS = {
    # name: (track, static wavenumber stiffness K(q) under the rail [N/m^2])
    "pasternak": (Track(Rail(EI, M1), [Spring(200e6, 0.0, shear_stiffness=3e6)]),
                  lambda q: EI * q**4 + 3e6 * q**2 + 200e6),
    "tension": (Track(Rail(EI, M1, axial_force=2e6), [Spring(200e6)]),
                lambda q: EI * q**4 + 2e6 * q**2 + 200e6),
    "compression": (Track(Rail(EI, M1, axial_force=-1.5e6), [Spring(200e6)]),
                    lambda q: EI * q**4 - 1.5e6 * q**2 + 200e6),
    "timoshenko": (Track(Rail(EI, M1, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.24),
                         [Spring(400e6)]),
                   lambda q: _timoshenko_rail(q, 2.5e8) + 400e6),
    "slab": (Track(Rail(EI, M1), [Spring(400e6), Mass(1300.0, bending_stiffness=2.2e8), Spring(100e6)]),
             lambda q: (EI * q**4 + 400e6) - 400e6**2 / (2.2e8 * q**4 + 400e6 + 100e6)),
}


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_static_deflection_of_the_variants_against_the_wavenumber_integral(name):
    track, K = VARIANTS[name]
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle))
    ref = 100e3 * _wavenumber_static(K)
    hs = (0.1, 0.05) if track.rail.kind == "timoshenko" else (0.2, 0.1)
    w1, w2 = (td.static_deflection(model, [0.0], element_length=h)[0] for h in hs)
    e1, e2 = abs(w1 / ref - 1), abs(w2 / ref - 1)
    if track.rail.kind == "timoshenko":
        # the interdependent element is exact for the bare beam; on a foundation its w-psi coupling converges
        # as h^2 (phi = 12 EI / (kGA h^2) is not small): check the order and the Richardson limit
        assert e1 / e2 == pytest.approx(4.0, rel=0.05), (e1, e2)
        assert e2 < 5e-4
        assert abs((4 * w2 - w1) / 3 / ref - 1) < 1e-5
    else:
        assert e2 < 2e-5, (e1, e2)
        assert e2 < e1 / 8 or e2 < 1e-8  # converging at high order (h^4 at the nodes)


def test_static_deflection_under_a_load_between_nodes_has_the_element_compliance():
    """Timoshenko: without the clamped-element solution a load between nodes would lose O(h) (~1 %)."""
    from symbogie.timedomain.fem import assemble

    track, K = VARIANTS["timoshenko"]
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle))
    ref = 100e3 * _wavenumber_static(K)
    errors = []
    for h in (0.1, 0.05):
        w = td.static_deflection(model, [0.0], element_length=h, margin=20.0 + h / 2)[0]  # load at mid-element
        errors.append(w / ref - 1)
    # measured 3.0e-3, 7.5e-4: O(h^2) as at a node
    assert abs(errors[0]) < 5e-3 and errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    g = assemble(track, -0.05, 0.2, 0.1).local_compliance([0.0])[0]  # mid-element of h = 0.1 m
    assert g * 100e3 / ref > 0.03  # without it the deflection would be 3 % short


def test_timoshenko_rail_tends_to_euler_bernoulli():
    eb = one_wheel(Model(Track(Rail(EI, M1), [Spring(400e6)]), presets.mazilu_gheti().vehicle))
    w_eb = td.static_deflection(eb, [0.0])[0]
    diffs = []
    for kGA in (1e9, 1e10):
        t = Track(Rail(EI, M1, kind="timoshenko", shear_stiffness=kGA, rotary_inertia=0.0), [Spring(400e6)])
        diffs.append(td.static_deflection(replace(eb, track=t), [0.0])[0] / w_eb - 1)
    assert diffs[0] > 0 and diffs[1] > 0  # shear adds flexibility
    assert diffs[0] / diffs[1] == pytest.approx(10.0, rel=0.05)  # O(1/kGA)


# -- moving constant load ------------------------------------------------------------------------------
def test_moving_constant_loads_reach_the_frequency_domain_deflection():
    model = presets.mazilu_gheti()  # three wheels, V = 60 m/s, damped
    res = td.simulate(model, 0.2, dt=1e-4, snapshots=[0.2], **QUICK)
    ref = symbogie.deflection(model, np.asarray(model.vehicle.positions))
    late = res.time > 0.15
    w = res.rail_displacement[late].mean(axis=0)
    np.testing.assert_allclose(w, ref, rtol=4e-4)  # h = 0.1 m: ripple and between-node error ~1e-4
    # the whole deflection line, in the moving frame x = x' - x'_1(t)
    x_rel = res.snapshot_x - res.wheel_position[-1, 0]
    keep = (x_rel > -12) & (x_rel < 6)
    line = symbogie.deflection(model, x_rel[keep])
    assert np.max(np.abs(res.snapshot_deflection[0, keep] - line)) < 1e-3 * np.max(np.abs(line))
    # the wheels carry their static loads on average
    np.testing.assert_allclose(res.contact_force[late].mean(axis=0), 100e3, rtol=2e-4)


def test_moving_load_deflection_converges_with_the_element_size():
    model = one_wheel(presets.mazilu_gheti())
    ref = symbogie.deflection(model, [0.0])[0]
    errors = []
    for h in (0.4, 0.2, 0.1):
        res = td.simulate(model, 0.15, dt=1e-4, element_length=h, **QUICK)
        errors.append(abs(res.rail_displacement[res.time > 0.1, 0].mean() / ref - 1))
    # measured 1.3e-3, 7.8e-5, 1.5e-6 (with the clamped-element compliance under the load; 4.4e-3, 6.3e-4,
    # 9e-5 without it)
    assert errors[0] / errors[1] > 4 and errors[1] / errors[2] > 4
    assert errors[2] < 2e-5


DYNAMIC_VARIANTS = {
    # name: (track, tolerance of the moving-load deflection at h = 0.1 m)
    "timoshenko": (Track(Rail(EI, M1, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.24),
                         presets.mazilu_gheti_track().support), 2e-3),  # h^2 on a foundation: 8.6e-4 measured
    "pasternak+compression": (Track(Rail(EI, M1, axial_force=-1e6), [Spring(400e6, 92.95e3, shear_stiffness=2e6),
                                                                   Mass(129.0), Spring(400e6, 92.95e3)]), 5e-4),
    "slab": (Track(Rail(EI, M1), [Spring(400e6, 92.95e3), Mass(1300.0, bending_stiffness=2.2e8),
                                  Spring(100e6, 2e5)]), 5e-4),
}


@pytest.mark.slow  # the frequency domain generates a kernel per variant (SymPy, ~10 s each)
@pytest.mark.parametrize("name", sorted(DYNAMIC_VARIANTS))
def test_moving_load_on_the_variants_matches_the_frequency_domain(name):
    track, tol = DYNAMIC_VARIANTS[name]
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle))
    res = td.simulate(model, 0.15, **QUICK)
    w = res.rail_displacement[res.time > 0.1, 0].mean()
    assert w == pytest.approx(symbogie.deflection(model, [0.0])[0], rel=tol)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(DYNAMIC_VARIANTS))
def test_frf_estimate_on_the_variants_matches_the_frequency_domain(name):
    track, _ = DYNAMIC_VARIANTS[name]
    model = one_wheel(Model(track, presets.mazilu_gheti().vehicle))
    f = [50.0, 150.0]
    est = td.frf_estimate(model, f, settle=0.25, window=0.1, **QUICK)
    _compare(est, symbogie.frf(model, f), 0.01, 0.01, names=("contact_force", "rail"))  # measured <= 0.5 %


def test_doubling_the_track_length_changes_the_response_by_under_0_1_percent():
    model = one_wheel(presets.mazilu_gheti()).with_damping_scaled(0.3)
    exc = td.Harmonic(0.6, 1e-6)  # 100 Hz at 60 m/s
    # a lightly damped track (30 % of the paper's damping): waves reach the ends; the damped extensions absorb them
    short = td.simulate(model, 0.12, excitation=exc, margin=5.0, absorber_length=10.0)
    long = td.simulate(model, 0.12, excitation=exc, margin=10.0, absorber_length=20.0)
    path = 60.0 * 0.12  # the wheel's path; the track beyond it doubles
    assert long.track_length - path == pytest.approx(2 * (short.track_length - path), rel=0.01)
    d_s = short.contact_force[:, 0] - 100e3
    d_l = long.contact_force[:, 0] - 100e3
    assert np.max(np.abs(d_s - d_l)) < 1e-3 * np.max(np.abs(d_l))


# -- harmonic roughness: steady state against symbogie.frf ------------------------------------------------
def _compare(est, ref, mag_tol, phase_tol, names=("contact_force", "wheel", "rail")):
    for name in names:
        ratio = getattr(est, name) / getattr(ref, name)
        assert np.max(np.abs(np.abs(ratio) - 1)) < mag_tol, (name, np.abs(ratio) - 1)
        assert np.max(np.abs(np.angle(ratio))) < phase_tol, (name, np.angle(ratio))


def test_frf_estimate_matches_the_frequency_domain_one_wheel():
    model = one_wheel(presets.mazilu_gheti())
    f = [50.0, 100.0]
    est = td.frf_estimate(model, f, settle=0.2, window=0.1, **QUICK)
    _compare(est, symbogie.frf(model, f), 0.01, 0.01)


@pytest.mark.slow
def test_frf_estimate_matches_the_frequency_domain_paper_preset():
    model = presets.mazilu_gheti()
    f = [20.0, 50.0, 68.5, 100.0, 200.0]
    est = td.frf_estimate(model, f, settle=0.35, **QUICK)  # 68.5 Hz: the coupled mode decays slowly (0.6 % at 0.3 s)
    _compare(est, symbogie.frf(model, f), 0.01, 0.01)


@pytest.mark.slow
def test_frf_estimate_two_wheels_at_120_m_per_s():
    model = replace(presets.mazilu_gheti(120.0), vehicle=replace(presets.mazilu_gheti(120.0).vehicle,
                                                                  axle_spacing=(2.5,)))
    f = [40.0, 100.0]
    est = td.frf_estimate(model, f, settle=0.25, window=0.1, **QUICK)
    _compare(est, symbogie.frf(model, f), 0.01, 0.01)


@pytest.mark.slow
def test_frf_estimate_converges_in_time_step_at_second_order():
    model = one_wheel(presets.mazilu_gheti())
    ref = symbogie.frf(model, [200.0]).contact_force[0, 0]
    errs = []
    for dt in (2e-4, 1e-4):
        est = td.frf_estimate(model, [200.0], dt=dt, settle=0.2, window=0.05, **QUICK).contact_force[0, 0]
        errs.append(abs(est / ref - 1))
    assert errs[1] < 0.01
    assert errs[0] / errs[1] > 2.5  # Newmark: O(dt^2), i.e. ~4 per halving


# -- the convergence study of frf_estimate (issue 11) --------------------------------------------------------
# An estimate carries three errors: the element size h, the time step dt, and the fit window (the free vibration
# started at t = 0 has not died out by `settle` and leaks into the fit). Against symbogie.frf they add up and the
# window error hides the others (~5e-3 at settle = 0.15 s). So each is isolated: differences of estimates with
# the same settle and window cancel the window error (the start transient is the same to O(h^4), O(dt^2)) and
# show the order of h and dt; the Richardson limit in dt, refitted over later windows of the same runs, shows the
# window error decaying as the slowest coupled mode, whose decay rate the frequency domain gives independently.
CONVERGENCE_F = 100.0  # [Hz], away from the coupled wheel-on-track mode at 70 Hz


def _estimates(est):
    return np.array([est.contact_force[0, 0], est.wheel[0, 0], est.rail[0, 0]])


def _refit(res, f, settle, window):
    """Least squares c + p cos wt + s sin wt over [settle, settle + window] of one run: (p - i s) / r0 per quantity."""
    sel = (res.time >= settle - 1e-9) & (res.time <= settle + window + 1e-9)
    wt = 2 * np.pi * f * res.time[sel]
    basis = np.column_stack([np.ones_like(wt), np.cos(wt), np.sin(wt)])
    out = []
    for series in (res.contact_force, res.wheel_displacement, res.rail_displacement):
        c = np.linalg.lstsq(basis, series[sel, 0], rcond=None)[0]
        out.append(c[1] - 1j * c[2])
    return np.array(out) / 1e-6  # frf_estimate's default amplitude r0 = 1e-6 m


def test_frf_estimate_converges_as_h4_in_the_element_size():
    """Hermite cubics with consistent mass: O(h^4) for the displacements and the FRF (measured ratios 15.3, 15.9)."""
    model = one_wheel(presets.mazilu_gheti())
    H = [_estimates(td.frf_estimate(model, [CONVERGENCE_F], element_length=h, settle=0.15, window=0.1, **QUICK))
         for h in (0.4, 0.2, 0.1, 0.05)]
    d = [np.abs(a - b) / np.abs(H[-1]) for a, b in zip(H, H[1:])]  # contact force, wheel, rail
    for coarse, fine in zip(d, d[1:]):
        assert np.all((coarse / fine > 12) & (coarse / fine < 20)), coarse / fine  # 2^4 = 16
    assert np.all(d[-1] < 2e-5)  # measured 7e-6 between h = 0.1 and 0.05 m


def test_frf_estimate_converges_as_dt2_and_its_limit_is_the_frequency_domain():
    """Newmark: O(dt^2); the limit in dt equals symbogie.frf to 5e-5 once the start transient has decayed.

    The transient decays as exp(-sigma t), sigma = 2 pi Im(f_pole) of the coupled pole near 70 Hz
    (``coupled_poles``: 2.44 Hz, sigma = 15.4 1/s): its leak into the fit falls by exp(0.15 sigma) = 10 per
    0.15 s of settle (the two transient components e^(+-i w_p t) beat in the fit: +-40 % allowed).
    """
    model = one_wheel(presets.mazilu_gheti())
    ref = symbogie.frf(model, [CONVERGENCE_F])
    R = np.array([ref.contact_force[0, 0], ref.wheel[0, 0], ref.rail[0, 0]])
    runs = {dt: td.frf_estimate(model, [CONVERGENCE_F], dt=dt, settle=0.6, window=0.1, **QUICK).results[0]
            for dt in (4e-4, 2e-4, 1e-4, 5e-5)}
    late = [_refit(runs[dt], CONVERGENCE_F, 0.45, 0.1) for dt in sorted(runs, reverse=True)]
    d = [np.abs(a - b) / np.abs(R) for a, b in zip(late, late[1:])]
    for coarse, fine in zip(d, d[1:]):
        assert np.all((coarse / fine > 3.6) & (coarse / fine < 4.4)), coarse / fine  # measured 3.96, 3.99
    settles = (0.15, 0.3, 0.45, 0.6)
    limit = [(4 * _refit(runs[5e-5], CONVERGENCE_F, s, 0.1) - _refit(runs[1e-4], CONVERGENCE_F, s, 0.1)) / 3
             for s in settles]  # Richardson with the order 2 just shown
    err = [np.abs(h / R - 1) for h in limit]
    pole = np.asarray(symbogie.analysis.pole_search.coupled_poles(model, 40.0, 110.0))
    pole = pole[np.argmin(np.abs(pole.real - 70.0))]
    decay = math.exp(2 * np.pi * pole.imag * 0.15)
    assert 8.0 < decay < 12.0  # the frequency domain's statement (2.44 Hz), not fitted here
    for early, later in zip(err[:2], err[1:3]):
        assert np.all((early / later > 0.6 * decay) & (early / later < 1.4 * decay)), (early / later, decay)
    assert np.all(err[-1] < 5e-5), err[-1]  # measured <= 1.2e-5: the element error at h = 0.1 m (7e-6 above)

# -- contact: Hertz, loss of contact, energy ----------------------------------------------------------------
def test_hertz_with_small_roughness_equals_the_linearised_contact():
    model = one_wheel(presets.mazilu_gheti())
    kH = model.vehicle.contact_stiffness
    CH = td.hertz_constant(kH, 100e3)
    assert 1.5 * CH ** (2 / 3) * 100e3 ** (1 / 3) == pytest.approx(kH, rel=1e-12)
    exc = td.Harmonic(0.6, 1e-7)
    lin = td.simulate(model, 0.08, excitation=exc, contact="linear", **QUICK)
    hz = td.simulate(model, 0.08, excitation=exc, contact="hertz", **QUICK)
    d_lin = lin.contact_force[:, 0] - 100e3
    d_hz = hz.contact_force[:, 0] - 100e3
    # second-order term of the Hertz law: relative size ~ (dynamic delta) / (4 delta_0) ~ 1e-3 here
    assert np.max(np.abs(d_hz - d_lin)) < 0.01 * np.max(np.abs(d_lin))
    delta0 = hz.wheel_displacement[0, 0] - hz.rail_displacement[0, 0] - hz.irregularity[0, 0]
    assert delta0 == pytest.approx(1.5 * 100e3 / kH, rel=1e-9)  # (Q0 / C_H)^(2/3) = 3/2 Q0 / kH


def test_a_large_dip_gives_loss_of_contact_and_never_a_pulling_force():
    model = one_wheel(presets.mazilu_gheti())
    dip = td.RailDip(depth=2e-3, length=0.5, position=1.0)
    hz = td.simulate(model, 0.04, excitation=dip, contact="hertz", **QUICK)
    F = hz.contact_force[:, 0]
    assert F.min() == 0.0
    runs = hz.contact_loss()[0]
    assert runs and runs[0][1] - runs[0][0] > 1e-3  # contact lost for more than a millisecond
    t0, t1 = runs[0]
    inside = (hz.time >= t0) & (hz.time <= t1)
    assert np.all(F[inside] == 0.0)
    # the wheel is really above the rail there: negative compression
    gap = hz.wheel_displacement[inside, 0] - hz.rail_displacement[inside, 0] - hz.irregularity[inside, 0]
    assert np.all(gap <= 0.0)
    assert t0 > 1.0 / 60.0  # only after the wheel meets the dip
    lin = td.simulate(model, 0.04, excitation=dip, contact="linear", **QUICK)
    assert lin.contact_force[:, 0].min() < -1e3  # the linear contact pulls instead


def test_energy_balance_of_track_and_vehicle():
    model = presets.mazilu_gheti()
    res = td.simulate(model, 0.03, excitation=td.Harmonic(0.9, 1e-5), energy=True, **QUICK)
    E = res.energy
    for part in ("track", "vehicle"):
        work = E[f"{part}_work"]
        balance = work - E[f"{part}_stored"] - E[f"{part}_dissipated"]
        assert np.max(np.abs(work)) > 0
        assert np.max(np.abs(balance)) < 1e-6 * np.max(np.abs(work))
    assert E["track_dissipated"][-1] > 0 and np.all(np.diff(E["track_dissipated"]) >= -1e-12)


def test_hht_alpha_agrees_with_newmark_at_low_frequency():
    model = one_wheel(presets.mazilu_gheti())
    exc = td.Harmonic(1.2, 1e-6)  # 50 Hz
    a = td.simulate(model, 0.06, excitation=exc, **QUICK)
    b = td.simulate(model, 0.06, excitation=exc, alpha=0.05, **QUICK)
    d_a = a.contact_force[:, 0] - 100e3
    d_b = b.contact_force[:, 0] - 100e3
    assert np.max(np.abs(d_a - d_b)) < 0.01 * np.max(np.abs(d_a))


def test_a_dipped_joint_gives_p1_then_p2_at_the_wheel_on_track_frequency():
    model = one_wheel(presets.mazilu_gheti())
    V = model.speed
    joint = td.RailDip(depth=0.2e-3, length=1.0, position=1.0, shape="joint")
    res = td.simulate(model, 0.07, dt=2.5e-5, excitation=joint, contact="hertz", **QUICK)
    t = res.time - 1.5 / V  # time after the kink at the bottom of the joint
    F = res.contact_force[:, 0]
    assert F.min() > 0  # small joint: contact kept
    after_kink = np.flatnonzero(t > 0)
    peaks = [k for k in after_kink[1:-1] if F[k] > F[k - 1] and F[k] >= F[k + 1]]
    k1 = peaks[0]  # P1: the first peak, a fraction of a millisecond after the kink (contact on the rail mass)
    assert 0 < t[k1] < 0.6e-3 and F[k1] > F[after_kink[0]] + 5e3
    p2 = (t > 1e-3) & (t < 8e-3)
    k2 = np.flatnonzero(p2)[np.argmax(F[p2])]
    assert 2e-3 < t[k2] < 5e-3 and F[k2] > F[k1]  # P2: the broad peak of the wheel on the track, later
    # P2 frequency: the damped free oscillation after the joint, against the unsprung mass on the track's
    # static stiffness in series with kH (Hetenyi: k_t = 2 k_eq / beta); the track's moving mass lowers it
    track = model.track
    keq = track.static_stiffness()
    beta = (keq / (4 * track.rail.bending_stiffness)) ** 0.25
    k_s = 1.0 / (beta / (2 * keq) + 1.0 / model.vehicle.contact_stiffness)
    f_closed = math.sqrt(k_s / 1000.0) / (2 * math.pi)
    after = t > 0.5 / V + 5e-3  # the wheel has left the joint
    dF = F[after] - 100e3
    up = np.flatnonzero((dF[:-1] < 0) & (dF[1:] >= 0))
    period = np.mean(np.diff(t[after][up]))
    assert len(up) >= 2
    assert 1.0 / period == pytest.approx(f_closed, rel=0.1)


# -- excitations --------------------------------------------------------------------------------------------
def test_random_profile_has_the_variance_of_its_psd():
    A, n0 = 1e-7, 0.05  # S(n) = A / (n0 + n)^2 [m^2/(cycle/m)]
    prof = td.RandomProfile(lambda n: A / (n0 + n) ** 2, 0.1, 5.0, n_components=250, seed=3)
    exact = A * (1 / (n0 + 0.1) - 1 / (n0 + 5.0))
    assert prof.variance == pytest.approx(exact, rel=3e-3)  # midpoint rule of int S dn, error ~ dn^2 S''/24
    x = np.linspace(0.0, 1000.0, 20_001)  # 4 points per shortest wavelength
    r = prof.irregularity(0, x)
    assert np.mean(r**2) == pytest.approx(prof.variance, rel=0.1)  # sample estimate over 100 longest waves
    again = td.RandomProfile(lambda n: A / (n0 + n) ** 2, 0.1, 5.0, n_components=250, seed=3)
    np.testing.assert_array_equal(again.irregularity(1, x[:100]), r[:100])


def test_profile_from_file_interpolates_and_rejects_bad_files(tmp_path):
    p = tmp_path / "profile.csv"
    p.write_text("distance_m,height_m\n0,0\n1,1e-4\n3,-1e-4\n", encoding="utf-8")
    prof = td.Profile.from_file(p)
    np.testing.assert_allclose(prof.irregularity(0, [0.5, 2.0, 5.0, -1.0]), [5e-5, 0.0, -1e-4, 0.0])
    bad = tmp_path / "bad.csv"
    bad.write_text("x y\n0 0\n1 x\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 3"):
        td.Profile.from_file(bad)
    with pytest.raises(ValueError, match="profile: cannot read"):
        td.Profile.from_file(tmp_path / "missing.csv")
    with pytest.raises(ValueError, match="increase"):
        td.Profile([0, 1, 1], [0, 0, 0])


def test_wheel_flat_repeats_every_circumference_on_its_wheel_only():
    flat = td.WheelFlat(depth=1e-3, length=0.1, wheel=1, wheel_radius=0.5, position=2.0)
    c = 2 * math.pi * 0.5
    x = np.array([2.05, 2.05 + c, 2.05 + 2 * c, 2.2])
    np.testing.assert_allclose(flat.irregularity(1, x), [1e-3, 1e-3, 1e-3, 0.0], atol=1e-15)
    assert np.all(flat.irregularity(0, x) == 0)
    dip = td.RailDip(depth=1e-3, length=0.4, position=1.0, shape="joint")
    np.testing.assert_allclose(dip.irregularity(0, [0.9, 1.1, 1.2, 1.3, 1.5]), [0, 5e-4, 1e-3, 5e-4, 0], atol=1e-15)
    both = dip + flat
    np.testing.assert_allclose(both.irregularity(1, [1.2, 2.05]), [1e-3, 1e-3], atol=1e-15)


def test_a_wheel_flat_hits_once_per_revolution():
    model = one_wheel(presets.mazilu_gheti(30.0))
    R = 0.3  # a small wheel: three revolutions in 0.15 s
    flat = td.WheelFlat(depth=0.5e-3, length=0.08, wheel=0, wheel_radius=R, position=0.5)
    res = td.simulate(model, 0.15, dt=1e-4, excitation=flat, contact="hertz", **QUICK)
    F = res.contact_force[:, 0]
    hits = 0.5 + 2 * math.pi * R * np.arange(3)  # positions where the flat meets the rail
    peaks = []
    for xh in hits:
        tk = xh / 30.0
        win = (res.time > tk) & (res.time < tk + 0.012)
        assert F[win].max() > 1.3e5  # an impact at each revolution
        peaks.append(res.time[win][np.argmax(F[win])])
    # one impact per revolution: peaks 2 pi R / V apart (to a few time steps)
    np.testing.assert_allclose(np.diff(peaks), 2 * math.pi * R / 30.0, atol=5e-4)
    quiet = res.time < hits[0] / 30
    assert np.all(F[quiet] == pytest.approx(1e5, rel=3e-3))  # before the first impact: static load (+ start-up)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: td.simulate(m, -1.0), "duration"),
        (lambda m: td.simulate(m, 0.01, dt=0.0), "dt"),
        (lambda m: td.simulate(m, 0.01, contact="rigid"), "contact"),
        (lambda m: td.simulate(m, 0.01, element_length=float("nan")), "element_length"),
        (lambda m: td.simulate(m, 0.01, length=5.0), "length"),
        (lambda m: td.simulate(m.with_speed(-3.0), 0.01), "vehicle.speed"),
        (lambda m: td.simulate(m, 0.01, alpha=0.5), "alpha"),
        (lambda m: td.simulate(m, 0.01, excitation="dip"), "excitation"),
        (lambda m: td.simulate(m, 0.01, excitation=td.Harmonic(1e-3, 1e-6)), "excitation: .* 2 steps per period"),
        (lambda m: td.frf_estimate(m, [0.0]), "frequency_hz"),
        (lambda m: td.frf_estimate(m, [50.0], settle=-0.1), "settle"),
        (lambda m: td.frf_estimate(m, [50.0], window=0.0), "window"),
        (lambda m: td.frf_estimate(m, [50.0], amplitude=0.0), "amplitude"),
        (lambda m: td.Harmonic(-1.0, 1e-6), "wavelength"),
        (lambda m: td.RailDip(1e-3, 0.0), "length"),
        (lambda m: td.WheelFlat(1e-3, 5.0), "length"),
        (lambda m: td.RandomProfile(lambda n: n, 2.0, 1.0), "wavenumber_max"),
        (lambda m: td.simulate(m, 0.01, contact="hertz", hertz=[1e11, 1e11]), "hertz"),
        (lambda m: td.simulate(m, 0.01, contact="hertz", hertz=-1.0), "hertz"),
    ],
)
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call(one_wheel(presets.mazilu_gheti()))


def test_hertz_without_static_load_needs_a_constant():
    model = replace(one_wheel(presets.mazilu_gheti()), vehicle=Vehicle(60.0, 1000.0, (), 0.0, 1.5e9))
    with pytest.raises(ValueError, match="static_load"):
        td.simulate(model, 0.01, contact="hertz")


# -- vehicle with bogies -------------------------------------------------------------------------------------
def _bogie_model(body=False):
    from symbogie.model.vehicle import Body, Bogie

    base = presets.mazilu_gheti()
    bogie = Bogie(wheels=(0, 1, 2), frame_mass=3000.0, frame_pitch_inertia=4000.0, primary_stiffness=1.5e6,
                  primary_damping=2.0e4)
    car = Body(mass=38e3, pitch_inertia=1.9e6, secondary_stiffness=0.55e6, secondary_damping=3.0e4) if body else None
    return replace(base, vehicle=replace(base.vehicle, bogies=(bogie,), body=car))


@pytest.mark.slow
def test_a_bogie_and_body_vehicle_matches_the_frequency_domain():
    pytest.importorskip("symbogie.model.vehicle").__dict__.get("Bogie") or pytest.skip("no Bogie in the model")
    model = _bogie_model(body=True)
    f = [20.0, 50.0]
    est = td.frf_estimate(model, f, settle=0.2, window=0.1, **QUICK)
    _compare(est, symbogie.frf(model, f), 0.01, 0.01)


def test_vehicle_matrices_of_a_bogie_are_symmetric_and_conserve_rigid_motion():
    pytest.importorskip("symbogie.model.vehicle").__dict__.get("Bogie") or pytest.skip("no Bogie in the model")
    from symbogie.timedomain.vehicle import vehicle_matrices

    model = _bogie_model()
    M, C, K = vehicle_matrices(model.vehicle)
    assert M.shape == (5, 5)
    np.testing.assert_allclose(K, K.T)
    rigid = np.array([1.0, 1.0, 1.0, 1.0, 0.0])  # everything moves down together: no spring stretched
    np.testing.assert_allclose(K @ rigid, 0.0, atol=1e-6)
    x = np.array(model.vehicle.positions)
    xb = x.mean()
    pitch = np.concatenate([x - xb, [0.0, 1.0]])  # a rigid pitch about the bogie centre
    np.testing.assert_allclose(K @ pitch, 0.0, atol=1e-6)


# -- results -------------------------------------------------------------------------------------------------
def test_result_to_dict_csv_npz_and_plot(tmp_path):
    model = presets.mazilu_gheti()
    res = td.simulate(model, 0.002, dt=2e-4, **QUICK)
    d = json.loads(json.dumps(res.to_dict()))
    assert d["n_wheels"] == 3 and len(d["time_s"]) == 11
    assert d["contact_force_n"][1][0] == pytest.approx(100e3)
    lines = res.to_csv().splitlines()
    assert lines[0].split(",")[:3] == ["time_s", "contact_force_1_n", "wheel_displacement_1_m"]
    assert len(lines) == 12 and float(lines[1].split(",")[1]) == pytest.approx(100e3)
    res.to_npz(tmp_path / "run.npz")
    with np.load(tmp_path / "run.npz") as z:
        np.testing.assert_array_equal(z["contact_force"], res.contact_force)
        assert float(z["speed"]) == 60.0 and str(z["contact"]) == "linear"
    ax = res.plot()
    assert len(ax.lines) == 3
    np.testing.assert_allclose(ax.lines[0].get_ydata(), res.contact_force[:, 0] / 1e3)


def test_the_time_domain_encodes_json_with_the_result_family_base():
    """One encoder: the time domain's results are written by the base's jsonable, complex as [re, im]."""
    from symbogie.results import jsonable as base_jsonable
    from symbogie.timedomain.results import jsonable

    assert jsonable is base_jsonable
    data = {"z": np.array([[1 + 2j, -3.5j]]), "n": np.int64(7), "nc": np.complex64(3 - 4j), 3: True,
            "empty": np.zeros((0, 2), dtype=complex)}
    assert jsonable(data) == {"z": [[[1.0, 2.0], [0.0, -3.5]]], "n": 7, "nc": [3.0, -4.0], "3": True, "empty": []}
    json.dumps(jsonable(data), allow_nan=False)


def test_frf_estimate_to_dict_has_the_frf_document_and_plots_labelled():
    model = one_wheel(presets.mazilu_gheti())
    est = td.frf_estimate(model, [100.0, 150.0], settle=0.02, window=0.02, **QUICK)
    d = json.loads(json.dumps(est.to_dict(), allow_nan=False))
    ref = symbogie.frf(model, [100.0, 150.0]).to_dict()
    assert set(ref) <= set(d) and d["units"] == ref["units"] and d["n_wheels"] == ref["n_wheels"] == 1
    for key in ("frequency_hz", "contact_force", "wheel", "rail"):
        assert np.shape(d[key]) == np.shape(ref[key]), key
    z = np.asarray(d["contact_force"])
    np.testing.assert_array_equal(z[..., 0] + 1j * z[..., 1], est.contact_force)  # [re, im], full precision
    assert d["speed_m_per_s"] == 60.0 and d["dt_s"] == 1e-4 and d["window_s"] == [0.02, 0.02]
    f, cf, wheel, rail = est
    assert cf is est.contact_force and rail is est.rail
    ax = est.plot(quantity="rail")
    assert ax.get_xlabel() == "frequency f [Hz]" and ax.get_ylabel().endswith("[m/m]")
    np.testing.assert_allclose(ax.lines[0].get_ydata(), np.abs(est.rail[:, 0]))
    with pytest.raises(ValueError, match="quantity"):
        est.plot(quantity="speed")


def test_plots_of_the_other_quantities_and_the_animation():
    model = presets.mazilu_gheti()
    res = td.simulate(model, 0.004, dt=2e-4, excitation=td.Harmonic(0.6, 1e-5), snapshots=[0.0, 0.002, 0.004],
                      **QUICK)
    ax = res.plot(quantity="wheel_displacement")
    np.testing.assert_allclose(ax.lines[1].get_ydata(), res.wheel_displacement[:, 1] * 1e3)
    with pytest.raises(ValueError, match="quantity"):
        res.plot(quantity="speed")
    assert res.snapshot_deflection.shape == (3, res.snapshot_x.size)
    # the snapshot at t = 0 is the static line under the three wheels: the frequency domain at V = 0
    x_rel = res.snapshot_x - res.wheel_position[0, 0]
    keep = np.abs(x_rel + 2.0) < 8.0
    static = symbogie.deflection(model.with_speed(0.0), x_rel[keep])
    assert np.max(np.abs(res.snapshot_deflection[0, keep] - static)) < 1e-4 * np.max(static)
    anim = res.animate()
    anim._fig.canvas.draw()  # starts the animation (its first frame)
    anim._func(2)  # draw the last frame
    line = anim._fig.axes[0].lines[0]
    np.testing.assert_allclose(line.get_ydata(), res.snapshot_deflection[2] * 1e3)
    del anim
    with pytest.raises(ValueError, match="snapshots"):
        td.simulate(model, 0.001, dt=2e-4, **QUICK).animate()


def test_progress_callback_is_called_up_to_the_total():
    calls = []
    td.simulate(one_wheel(presets.mazilu_gheti()), 0.01, dt=1e-4, progress=lambda d, n: calls.append((d, n)),
                **QUICK)
    assert calls[-1] == (100, 100) and 10 <= len(calls) <= 101
    assert all(b[0] > a[0] for a, b in zip(calls, calls[1:]))


# -- command line ----------------------------------------------------------------------------------------------
def test_cli_simulate_csv_matches_the_api(capsys):
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.004", "--dt", "2e-4",
                           "--excitation", "harmonic:wavelength=0.6,amplitude=1e-5", "--csv", "--length", "45")
    assert rc == 0, err
    rows = [r.split(",") for r in out.strip().splitlines()]
    assert rows[0][0] == "time_s" and len(rows) == 22
    model = presets.mazilu_gheti()
    api = td.simulate(model, 0.004, dt=2e-4, excitation=td.Harmonic(0.6, 1e-5), length=45.0)
    np.testing.assert_allclose([float(r[1]) for r in rows[1:]], api.contact_force[:, 0], rtol=1e-12)


def test_cli_simulate_plot_png(capsys, tmp_path):
    png = tmp_path / "forces.png"
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.002", "--plot", str(png))
    assert rc == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "max F [kN]" in out
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.002", "--plot", str(tmp_path / "f.pdf"))
    assert rc == 2 and "--plot" in err
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.002", "--plot", str(tmp_path / "g.png"),
                           "--output", str(tmp_path / "missing" / "out.txt"))
    assert rc == 2 and "--output" in err  # refused before anything is drawn
    assert sorted(p.name for p in tmp_path.iterdir()) == ["forces.png"]


def test_cli_simulate_json_dip_hertz(capsys):
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.03", "--excitation",
                           "dip:depth=2e-3,length=0.5,position=0.5", "--contact", "hertz", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["contact"] == "hertz" and min(d["min_contact_force_n"]) == 0.0
    assert d["contact_loss_s"][0]


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["--duration", "-1"], "--duration"),
        (["--dt", "abc"], "--dt"),
        (["--excitation", "bump:depth=1"], "--excitation"),
        (["--excitation", "dip:depth=1e-3"], "--excitation"),
        (["--excitation", "harmonic:wavelength=0.5,amplitude=x"], "--excitation"),
        (["--excitation", "profile:/no/such/file.csv"], "--excitation"),
        (["--contact", "rigid"], "--contact"),
        (["--length", "3"], "--length"),
        (["--duration", "1e3", "--dt", "1e-5"], "--duration"),
        (["--excitation", "harmonic:wavelength=0.5,amplitude=1e300"], "--excitation"),
        (["--excitation", "psd:a=1e-7,n0=0.05,nmin=0.1,nmax=10,components=1e9"], "--excitation"),
        (["--duration", "0.01", "--element", "1e-5"], "--length"),
    ],
)
def test_cli_simulate_bad_input_is_one_line_naming_the_flag(capsys, args, field):
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.002", *args)
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("symbogie: error: ") and field in err
    assert out == ""


@pytest.mark.parametrize(
    ("args", "field", "numbers"),
    [
        (["--dt", "1e-300"], "--duration", ["dt = 1e-300 s", "5e+297 steps", "1.5e+298 wheel-steps", "5,000,000"]),
        (["--dt", "5e-324", "--duration", "1e300"], "--duration", ["more than 1e308 steps"]),  # duration/dt = inf
        (["--length", "1e300"], "--length", ["1e+301 elements of 0.1 m", "200,000"]),
        (["--speed", "1e300"], "--duration", ["1e+300 m/s", "5e+298 elements"]),
        (["--length", "1"], "--length", ["1.0 m is too short", "need at least 34.65 m"]),
        (["--speed", "-3"], "--speed", ["V >= 0", "'-3'"]),
        (["--excitation", "harmonic:wavelength=1e-3,amplitude=1e-6"], "--excitation", ["6e+04 Hz", "dt < 8.33e-06 s"]),
    ],
)
def test_cli_simulate_refusals_give_the_value_and_the_limit_readably(capsys, args, field, numbers):
    """Huge counts are written as 5e+297, never as a 300-digit integer; each refusal names flag, value, limit."""
    rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.005", *args)
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f"symbogie: error: {field}: "), err
    assert not re.search(r"\d{13,}", err), err
    for text in numbers:
        assert text in err, (text, err)


def test_cli_simulate_profile_and_psd_and_output_file(capsys, tmp_path):
    prof = tmp_path / "measured.csv"
    x = np.linspace(-10.0, 40.0, 5001).tolist()
    prof.write_text("\n".join(f"{a!r},{1e-5 * math.cos(2 * math.pi * a / 0.6)!r}" for a in x), encoding="utf-8")
    out = tmp_path / "run.json"
    rc, stdout, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.01", "--excitation",
                              f"profile:{prof}", "--json", "--output", str(out))
    assert rc == 0, err
    assert stdout == ""
    d = json.loads(out.read_text(encoding="utf-8"))
    # the measured cosine is the harmonic roughness of 0.6 m sampled every 0.01 m, interpolated linearly:
    # chords of a cosine, an error of at most (pi dx / lambda)^2 / 2 = 0.14 % of its amplitude
    api = td.simulate(presets.mazilu_gheti(), 0.01, excitation=td.Harmonic(0.6, 1e-5))
    F = np.array(d["contact_force_n"][0])
    assert np.max(np.abs(F - api.contact_force[:, 0])) < 0.005 * np.max(np.abs(api.contact_force[:, 0] - 1e5))
    rc, stdout, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.005", "--excitation",
                              "psd:a=1e-7,n0=0.05,nmin=0.5,nmax=5,components=50,seed=2")
    assert rc == 0, err
    assert "loss of contact" in stdout and len(stdout.strip().splitlines()) == 5


def test_a_matrix_that_is_not_positive_definite_falls_back_to_sparse_lu():
    import scipy.sparse as sp

    from symbogie.timedomain.integrator import _Factor

    S = sp.csr_matrix(np.array([[2.0, 1.0, 0.0], [1.0, -3.0, 1.0], [0.0, 1.0, 4.0]]))
    f = _Factor(S)
    assert f.kind == "superlu"
    b = np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(S @ f.solve(b), b, rtol=1e-14)
    g = _Factor(sp.csr_matrix(np.array([[4.0, 1.0], [1.0, 3.0]])))
    assert g.kind == "banded cholesky"
    np.testing.assert_allclose(g.solve(np.array([1.0, 2.0])), np.linalg.solve([[4, 1], [1, 3]], [1, 2]), rtol=1e-14)


def test_cli_simulate_excitation_fuzz_gives_a_result_or_one_clean_line(capsys):
    from hypothesis import example, given, settings
    from hypothesis import strategies as st

    keys = ["wavelength", "amplitude", "phase", "depth", "length", "position", "shape", "wheel", "radius", "a",
            "n0", "nmin", "nmax", "components", "seed", "bogus"]
    values = st.one_of(st.sampled_from(["0", "-1", "nan", "inf", "1e300", "1e-300", "x", "", "joint", "2.5", "0.5",
                                        "1e-4", "3"]), st.floats(allow_nan=True, allow_infinity=True).map(repr))
    pair = st.tuples(st.sampled_from(keys), values).map(lambda kv: f"{kv[0]}={kv[1]}")
    spec = st.tuples(st.sampled_from(["harmonic", "dip", "joint", "flat", "psd", "profile", "HARMONIC", "nope", ""]),
                     st.lists(pair, max_size=5)).map(lambda t: t[0] + ":" + ",".join(t[1]))

    @settings(max_examples=40, deadline=None)
    @given(spec)
    @example("harmonic:wavelength=0.5,amplitude=1e-5")
    @example("dip:depth=1e-3,length=0.5,position=0.0,shape=joint")
    @example("psd:a=1e300,n0=0,nmin=1e-300,nmax=1e300")
    @example("harmonic:wavelength=1e-300,amplitude=1e-4")
    def run(text):
        rc, out, err = run_cli(capsys, "simulate", "mazilu-gheti", "--duration", "0.0005", "--dt", "1e-4",
                               "--excitation", text, "--length", "45", "--json")
        if rc == 0:
            d = json.loads(out)
            assert np.all(np.isfinite(d["contact_force_n"])) and err == ""
        else:
            assert rc == 2 and out == "" and err.count("\n") == 1 and err.startswith("symbogie: error: --excitation")

    run()


def test_cli_simulate_roughness_and_out_dir_as_the_issue_names_them(tmp_path):
    """``symbogie simulate MODEL --roughness ... --duration ... --out DIR``: CSV, JSON and PNG, all or nothing."""
    import json

    from symbogie.app import cli

    out = tmp_path / "run"
    assert cli.main(["simulate", "mazilu-gheti-one-layer", "--duration", "0.02", "--roughness",
                     "dip:depth=0.0005,length=0.3", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["contact_force.png", "simulation.csv", "simulation.json"]
    data = json.loads((out / "simulation.json").read_text())
    assert data["excitation"] and len((out / "simulation.csv").read_text().splitlines()) > 10
    bad = tmp_path / "bad"
    assert cli.main(["simulate", "mazilu-gheti-one-layer", "--duration", "-1", "--out", str(bad)]) == 2
    assert not bad.exists()


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: td.simulate("mazilu-gheti", 0.01), "model"),
        (lambda m: td.simulate(m, "0.01"), "duration"),
        (lambda m: td.simulate(m, 0.01, contact=1), "contact"),
        (lambda m: td.simulate(m, 0.01, excitation="dip"), "excitation"),
        (lambda m: td.simulate(m, 0.01, snapshots="end"), "snapshots"),
        (lambda m: td.simulate(m, 0.01, progress=5), "progress"),
        (lambda m: td.frf_estimate(None, [50.0]), "model"),
        (lambda m: td.frf_estimate(m, "fifty"), "frequency_hz"),
        (lambda m: td.frf_estimate(m, [50.0], settle="0.3"), "settle"),
        (lambda m: td.frf_estimate(m, [50.0], dt="1e-4"), "dt"),
        (lambda m: td.static_deflection("m", [0.0]), "model"),
        (lambda m: td.hertz_constant("1.5e9", 1e5), "contact_stiffness"),
        (lambda m: td.RailDip("1e-3", 0.5), "depth"),
        (lambda m: td.RailDip(1e-3, 0.5, shape=None), "shape"),
        (lambda m: td.WheelFlat(1e-3, 0.05, wheel=1.0), "wheel"),
        (lambda m: td.RandomProfile("S", 0.1, 1.0), "psd"),
        (lambda m: td.RandomProfile(lambda n: n, 0.1, 1.0, n_components=10.0), "n_components"),
    ],
)
def test_wrong_types_raise_input_type_error_naming_the_parameter(call, match):
    from symbogie.model.validate import InputTypeError

    with pytest.raises(InputTypeError, match=match) as info:
        call(one_wheel(presets.mazilu_gheti()))
    assert isinstance(info.value, TypeError) and isinstance(info.value, ValueError)
