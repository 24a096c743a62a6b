"""P2 at a dipped joint: the time-domain simulation against the formula of Jenkins et al. (1974).

The formula is evaluated here by hand; its track parameters come from the closed-form point receptance of
a rail on a Winkler foundation (Hetenyi, model notes sec. 7), expanded to first order in frequency, not
from the finite elements. What the formula neglects, and so the tolerance:

- it gives the track-spring force ``Kt x`` a quarter period after the kink; the wheel/rail force is
  ``Mu / (Mu + Mt) (Kt x + Ct x')`` (the rest accelerates the track mass): the exact peak of that lumped
  model is 0.969 of the formula for the paper's wheel on its rail (``Mu / (Mu + Mt) = 0.957``, the damper
  force +1.2 %), which the test computes as well;
- a rigid contact: with ``kH = 1e10 N/m`` the contact spring adds 4 % to the compliance of the track
  (``Kt / kH``), which lowers the peak by ~2 %;
- first order in the damping ratio (0.054 here: the bracket differs from ``exp(-zeta pi / 2)`` by 4e-3)
  and the lumped track (the next term of the receptance is 3e-4 at the P2 frequency).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("scipy")

from symbogie import timedomain as td  # noqa: E402
from symbogie.model import Model, presets  # noqa: E402
from symbogie.model.validate import InputTypeError  # noqa: E402

MU, Q = 1000.0, 100e3  # the paper's wheel [kg] and static load [N]


def lumped_by_hand(track):
    """Kt, Mt, Ct of Hetenyi's receptance 1/alpha = 8 EI beta_w^3 to first order in (i w c - m w^2)/k."""
    EI, m = track.rail.bending_stiffness, track.rail.mass
    k, c = track.support[0].stiffness, track.support[0].damping
    beta = (k / (4 * EI)) ** 0.25
    return 2 * k / beta, 1.5 * m / beta, 1.5 * c / beta


def jenkins_by_hand(Q, angle, V, Mu, Mt, Kt, Ct):
    return Q + angle * V * math.sqrt(Mu / (Mu + Mt)) * (1 - math.pi * Ct / (4 * math.sqrt(Kt * (Mu + Mt)))) \
        * math.sqrt(Kt * Mu)


def simulated_p2(V, depth, length, kH, dt=2e-5):
    """Peak of the contact force 1-10 ms after the kink of a dipped joint (one wheel, rail on its pad)."""
    vehicle = replace(presets.mazilu_gheti().vehicle, axle_spacing=(), wheel_mass=MU, static_load=Q,
                      contact_stiffness=kH, speed=V)
    joint = td.RailDip(depth=depth, length=length, position=1.0, shape="joint")
    kink = (1.0 + length / 2) / V  # the wheel reaches the bottom of the joint
    res = td.simulate(Model(presets.one_layer(), vehicle), kink + 0.012, dt=dt, excitation=joint,
                      margin=5.0, absorber_length=5.0)
    t = res.time - kink
    window = (t > 1e-3) & (t < 10e-3)
    F = res.contact_force[:, 0]
    k = np.argmax(F[window])
    return F[window][k], t[window][k], res


def test_lumped_track_is_the_low_frequency_expansion_of_the_winkler_receptance():
    track = presets.one_layer()
    lt = td.lumped_track(track)
    Kt, Mt, Ct = lumped_by_hand(track)
    assert (lt["track_stiffness"], lt["track_mass"], lt["track_damping"]) == pytest.approx((Kt, Mt, Ct), rel=1e-12)
    # and against the exact receptance at 20 Hz: 1/alpha = 8 EI beta_w^3 with the complex beta_w
    EI, m, k, c = 6.42e6, 60.0, 400e6, 92.95e3
    w = 2 * math.pi * 20.0
    exact = 8 * EI * ((k + 1j * w * c - m * w * w) / (4 * EI)) ** 0.75
    assert (Kt - w * w * Mt + 1j * w * Ct) == pytest.approx(exact, rel=2e-4)  # second order: (m w^2/k)^2, (wc/k)^2
    with pytest.raises(ValueError, match="one spring layer"):
        td.lumped_track(presets.mazilu_gheti_track())
    with pytest.raises(InputTypeError, match="track"):
        td.lumped_track("pad")


def test_jenkins_formula_by_hand_and_its_input_checks():
    p = td.JENKINS_TYPICAL_TRACK
    got = td.jenkins_p2(100e3, 0.02, 45.0, 1000.0, **p)
    assert got == pytest.approx(jenkins_by_hand(100e3, 0.02, 45.0, 1000.0, p["track_mass"], p["track_stiffness"],
                                                p["track_damping"]), rel=1e-14)
    assert 3.5e5 < got < 4.0e5  # 2 alpha V sqrt(Kt Mu) ~ 0.02 * 45 * 3.9e5 = 3.5e5 N, times 0.9 and 0.9, plus Q
    assert td.jenkins_p2(100e3, 0.0, 45.0, 1000.0, **p) == 100e3
    with pytest.raises(ValueError, match="unsprung_mass"):
        td.jenkins_p2(1e5, 0.02, 45.0, 0.0, **p)
    with pytest.raises(InputTypeError, match="speed"):
        td.jenkins_p2(1e5, 0.02, "45", 1000.0, **p)


def lumped_p2_exact(angle, V, Mu, Mt, Kt, Ct):
    """Exact peak [N] and time [s] of the dynamic contact force of the lumped model behind the formula.

    After the kink the wheel and the track mass move together: ``(Mu + Mt) x'' + Ct x' + Kt x = 0`` from
    ``x' = 2 alpha V Mu / (Mu + Mt)`` (momentum shared), and the contact force is
    ``Mu / (Mu + Mt) (Kt x + Ct x')`` (the wheel's share of the track's reaction).
    """
    M = Mu + Mt
    w, zeta = math.sqrt(Kt / M), Ct / (2 * math.sqrt(Kt * M))
    wd = w * math.sqrt(1 - zeta**2)
    v0 = angle * V * Mu / M
    t = np.linspace(0.0, math.pi / wd, 200_001)
    e = np.exp(-zeta * w * t)
    x = v0 / wd * e * np.sin(wd * t)
    xd = v0 * e * (np.cos(wd * t) - zeta * w / wd * np.sin(wd * t))
    f = Mu / M * (Kt * x + Ct * xd)
    k = int(np.argmax(f))
    return f[k], t[k]


def test_simulated_p2_at_a_dipped_joint_agrees_with_jenkins():
    Kt, Mt, Ct = lumped_by_hand(presets.one_layer())
    # ramps of 10 m: the response to the kink at the top of the dip has died out at the bottom (zeta = 0.054:
    # exp(-zeta w t) < 1e-2 after 10 m at 60 m/s); the P2 peak changes by < 1e-3 from dt = 5e-5 to 2e-5 s
    depth, length = 5e-3, 20.0
    angle = 4 * depth / length  # total angle of the two ramps at the bottom: 1 mrad
    ratios = []
    for V in (30.0, 60.0):
        P2, t2, _ = simulated_p2(V, depth, length, kH=1e10, dt=5e-5)
        P2_formula = jenkins_by_hand(Q, angle, V, MU, Mt, Kt, Ct)
        lumped, t_lumped = lumped_p2_exact(angle, V, MU, Mt, Kt, Ct)
        ratios.append((P2 - Q) / (P2_formula - Q))
        # the continuous track behaves as the lumped one: peak within 2 % (the contact compliance Kt/kH = 4 %
        # lowers it by ~1 %; the lumping error is 3e-4), at the same time within 5 % (dt = 5e-5 s is 2 % of it)
        assert P2 - Q == pytest.approx(lumped, rel=0.02)
        assert t2 == pytest.approx(t_lumped, rel=0.05)
    # the dynamic increment scales with 2 alpha V (the formula's impulse picture), to 1 %
    assert ratios[0] == pytest.approx(ratios[1], rel=0.01)
    # against the formula itself: it gives the track-spring force Kt x (factor Mu/(Mu+Mt) = 0.957 on the
    # contact force) and ignores the damper force Ct x' at the peak (+1.2 %): expected ratio 0.96-0.97, measured
    # 0.958; asserted within 0.93-0.99
    for r in ratios:
        assert 0.93 < r < 0.99


def test_the_papers_contact_spring_lowers_p2_by_a_few_per_cent():
    # kH = 1.5 GN/m is 3.7 Kt. Bounds: the rigid contact (0.958 of the formula, above) and the formula with
    # Kt replaced by the series stiffness (Kt^-1 + kH^-1)^-1 (sqrt of the ratio: 0.888, times 0.969 for the
    # lumped model's contact share: 0.86), which puts the whole contact spring under the wheel and the track mass
    Kt, Mt, Ct = lumped_by_hand(presets.one_layer())
    kH = 1.5e9
    P2, _, res = simulated_p2(60.0, 5e-3, 20.0, kH=kH, dt=5e-5)
    ratio = (P2 - Q) / (jenkins_by_hand(Q, 1e-3, 60.0, MU, Mt, Kt, Ct) - Q)
    series = math.sqrt(1.0 / (Kt * (1.0 / Kt + 1.0 / kH))) * 0.969
    assert series < ratio < 0.958  # measured 0.903
    assert res.contact_force.min() > 0
