"""The moving-load integrals with the Floquet zeros subtracted against the plain adaptive quadrature.

``method='poles'`` (symbogie.numeric.moving_poles) and ``method='quadrature'`` integrate the same
integrand over the same range ``|beta| <= B`` by the same adaptive Gauss-Kronrod rule, one with the
zeros of ``Z = 1/K_s + S`` near the axis subtracted and added back in closed form, the other
bisecting down to them: each reports an estimated absolute error, and they must agree within the sum
of the two (the truncation beyond ``B``, common to both, cancels). Random tracks (Euler-Bernoulli and
Timoshenko rails, loss factors 0 to 0.03, spacing, chain values), frequencies, speeds and load
positions, with pinned cases: the pinned-pinned frequency, the stop-band edge, ``W`` at a multiple
of the sleeper-passing frequency ``V/d`` (the break ``beta = -W/V`` on a zone edge), low and high speed.
The zeros themselves are checked against the fixed-frequency Floquet waves of
symbogie.numeric.lattice.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from symbogie import Mass, Rail, Spring, Track
from symbogie.numeric import lattice, moving, moving_poles

UIC60 = dict(bending_stiffness=6.38043e6, mass=60.2)
TIMO = dict(shear_stiffness=2.485e8, rotary_inertia=0.2385)


def _track(kind="timoshenko", eta=0.02, d=0.6, pad=180e6, pad_damping=18e3):
    extra = TIMO if kind == "timoshenko" else {}
    rail = Rail(**UIC60, kind=kind, loss_factor=eta, **extra)
    chain = (Spring(pad, pad_damping, name="pad"), Mass(150.0, name="sleeper"), Spring(60e6, 48e3, name="ballast"))
    return Track(rail, chain, spacing=d)


def _agree(track, f, V, x0, H=2, rtol=1e-7):
    W = 2 * math.pi * np.atleast_1d(np.asarray(f, dtype=float))
    new, e_new = moving.moving_harmonics(track, W, V, x0, H, rtol, method="poles")
    old, e_old = moving.moving_harmonics(track, W, V, x0, H, rtol, method="quadrature")
    dev = np.abs(new - old).max(axis=1)
    assert np.all(dev <= e_new + e_old), (dev, e_new, e_old)
    return dev, np.abs(old).max(axis=1)


kinds = st.sampled_from(["euler-bernoulli", "timoshenko"])
etas = st.sampled_from([0.0, 1e-3, 0.02, 0.03])


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=kinds, eta=etas, d=st.floats(0.5, 0.7), f=st.floats(10.0, 2000.0), V=st.floats(2.0, 120.0),
       x0=st.floats(0.0, 0.7), pad=st.floats(60e6, 600e6))
@example(kind="timoshenko", eta=0.02, d=0.6, f=1067.93, V=60.0, x0=0.3, pad=180e6)  # pinned-pinned
@example(kind="euler-bernoulli", eta=0.0, d=0.6, f=1069.0, V=60.0, x0=0.0, pad=180e6)  # undamped rail
@example(kind="timoshenko", eta=0.02, d=0.6, f=89.74, V=60.0, x0=0.0, pad=180e6)  # stop-band edge
@example(kind="timoshenko", eta=0.02, d=0.6, f=300.0, V=60.0, x0=0.1, pad=180e6)  # W = 3 V/d: break on a zone edge
@example(kind="euler-bernoulli", eta=1e-3, d=0.6, f=400.0 + 1e-9, V=60.0, x0=0.3, pad=180e6)  # W at 4 V/d
@example(kind="timoshenko", eta=0.02, d=0.6, f=500.0, V=1.0, x0=0.2, pad=180e6)  # slow
@example(kind="timoshenko", eta=0.0, d=0.65, f=700.0, V=150.0, x0=0.5, pad=180e6)  # fast, no rail loss
def test_the_amplitudes_agree_with_the_plain_quadrature_within_their_errors(kind, eta, d, f, V, x0, pad):
    _agree(_track(kind, eta, d, pad), f, V, x0)


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=kinds, eta=etas, f=st.floats(10.0, 2000.0), V=st.floats(5.0, 100.0))
@example(kind="timoshenko", eta=0.02, f=450.0, V=60.0)
@example(kind="euler-bernoulli", eta=0.0, f=1069.0, V=40.0)
def test_the_transfer_matrices_and_slopes_agree_with_the_plain_quadrature(kind, eta, f, V):
    """D_k(s), Gamma_km(s) and their slopes for three offsets, H = 2: within the sum of the reported errors."""
    track = _track(kind, eta)
    W, s = np.array([2 * math.pi * f]), np.array([-2.1, 0.0, 1.5])
    new = moving.transfer_harmonics(track, W, V, 2, s, 1e-7, slopes=True, method="poles")
    old = moving.transfer_harmonics(track, W, V, 2, s, 1e-7, slopes=True, method="quadrature")
    bound = new["error"] + old["error"]
    for key in ("D", "Gamma"):
        assert np.abs(new[key] - old[key]).max() <= bound[0], key
    # the slopes' integrands carry the factor -i beta_k, |beta_k| <= B + 2 pi H/d on the range integrated
    G00 = np.abs(lattice.stationary_receptance(track, W, np.array([0.0]), 0.0)[:, 0])
    B = moving.truncation(track, W, V, 2, 0.25 * 1e-7 * G00 * 2 * math.pi * track.spacing) + 4 * math.pi / 0.6
    for key in ("dD", "dGamma"):
        assert np.abs(new[key] - old[key]).max() <= bound[0] * B[0], key


def test_the_zeros_on_the_line_are_floquet_waves_at_their_own_frequency():
    """Each zero p of Z on the line solves the fixed-frequency Floquet problem at omega = W + V Re p.

    At real omega near W + V p, cos(p d) must be a root c_f of the Floquet polynomial (lattice.floquet)
    up to the first-order change from the imaginary part of omega: |cos(p d) - c_f| <= |dc/dw| V |Im p| (2x).
    """
    track, V, d = _track(), 60.0, 0.6
    W = np.array([2 * math.pi * 450.0])
    B = np.array([30 * 2 * math.pi / d])
    cell = np.array([2 * 2 * math.pi / d])
    row, p, side, dZ, N, D = moving_poles.line_zeros(track, W, V, B, cell)
    assert p.size > 20
    Z = moving_poles.line_denominator(track, W[row], V, p, side)[0]
    assert np.all(np.abs(Z) <= 1e-9 * np.abs(dZ * p.imag))
    om = W[row] + V * p.real
    c, _, _ = lattice.floquet(track, om)
    c2, _, _ = lattice.floquet(track, om * (1 + 1e-6))
    slope = np.abs(c2 - c).max(axis=0) / (1e-6 * np.abs(om))
    miss = np.abs(np.cos(p * d)[None] - c).min(axis=0)
    assert np.all(miss <= 2.0 * slope * V * np.abs(p.imag) + 1e-9), (miss, slope * V * np.abs(p.imag))


def test_a_missing_or_wrong_zero_costs_nodes_not_accuracy():
    """With the zeros moved off their places (and residues kept), the result stays within its error."""
    track, V = _track(), 60.0
    W = np.array([2 * math.pi * 700.0])
    good, err = moving.moving_harmonics(track, W, V, 0.0, 1, 1e-7, method="quadrature")
    real = moving_poles.amplitude_poles

    def shifted(*args, **kwargs):
        table = real(*args, **kwargs)
        table.p = table.p + 0.3 * np.abs(table.p.imag) + 0.01
        table.log = np.log(table.hi - table.p) - np.log(table.lo - table.p)
        return table

    moving_poles.amplitude_poles = shifted
    try:
        bad, err_bad = moving.moving_harmonics(track, W, V, 0.0, 1, 1e-7, method="poles")
    finally:
        moving_poles.amplitude_poles = real
    assert np.abs(bad - good).max() <= err[0] + err_bad[0]
