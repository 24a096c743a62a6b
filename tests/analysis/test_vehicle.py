"""Vehicles with bogie frames and a car body (variants notes sec. 3) against independent routes.

Routes: the SymPy derivation by Lagrange's equations (symbogie.symbolic.vehicle) against the
NumPy assembly (symbogie.numeric.vehicle); closed forms (free wheels, a wheel on a spring to
ground, the bounce and pitch frequencies of a symmetric vehicle derived by hand below); mpmath
linear algebra at 30 digits on the same track receptances; energy balances (power into a damped
track, power dissipated by the suspension).
"""

import functools
import json
import re
import subprocess
import sys
import warnings
from dataclasses import replace

import mpmath as mp
import numpy as np
import pytest
from helpers import ROOT, rel

from symbogie import Model, Vehicle, presets
from symbogie.analysis.frf import frf, receptance_matrix, roughness_phase, system_matrix, vehicle_receptance
from symbogie.analysis.modes import mode_label, mode_participation
from symbogie.analysis.resonance import resonances
from symbogie.model import io
from symbogie.model.track import Rail, Spring, Track
from symbogie.model.vehicle import Body, Bogie
from symbogie.numeric.vehicle import matrices, rigid_track_frequencies, vehicle_response, wheel_receptance

PAPER = presets.mazilu_gheti()
F = np.array([3.0, 12.0, 47.0, 70.0, 160.0, 480.0])  # [Hz]


def _paper_with(bogies=(), body=None, **vehicle):
    return replace(PAPER, vehicle=replace(PAPER.vehicle, bogies=bogies, body=body, **vehicle))


def _random_vehicle(rng, n_wheels=5):
    """A vehicle with random parameters: two bogies (one wheel free) and a body."""
    spacing = tuple(rng.uniform(1.5, 9.0, n_wheels - 1))
    masses = tuple(rng.uniform(500, 2000, n_wheels))

    def bogie(wheels):
        return Bogie(wheels, *rng.uniform([1e3, 1e3, 3e5, 0.0], [6e3, 9e3, 4e6, 5e4]))

    body = Body(*rng.uniform([1e4, 5e5, 2e5, 0.0], [6e4, 3e6, 2e6, 8e4]))
    return Vehicle(50.0, masses, spacing, 0.0, 1.5e9, bogies=(bogie([0, 1]), bogie([3, 4])), body=body)


# ---------------------------------------------------------------- two routes to M, C, K and H_v
@pytest.mark.parametrize("seed", [1, 2])
def test_sympy_matrices_equal_numeric_assembly(seed):
    sv = pytest.importorskip("symbogie.symbolic.vehicle")
    v = _random_vehicle(np.random.default_rng(seed))
    d = sv.derive_vehicle(v)
    for sym, num in zip(d.numeric_matrices(), matrices(v)):
        # both routes add the same few products of doubles: equal to round-off of the largest entry
        np.testing.assert_allclose(np.array(sym), num, rtol=0, atol=1e-13 * np.max(np.abs(num)))
    # the receptance: SymPy's D solved by mpmath at 30 digits, against NumPy's batched solve
    w = 2 * np.pi * complex(37.0, 1.5)
    H_sym = np.array(d.wheel_receptance(w, numeric=True), dtype=complex)
    H_num = wheel_receptance(v, w)[0]
    assert rel(H_num, H_sym) < 1e-10  # double-precision solve of D (condition ~1e4)


def test_sympy_free_wheels_give_minus_one_over_w2_m_exactly():
    sp = pytest.importorskip("sympy")
    sv = pytest.importorskip("symbogie.symbolic.vehicle")
    d = sv.derive_vehicle(Vehicle(60.0, (1000.0, 1200.0, 900.0), (2.1, 2.25)))
    M = [s for s in d.parameters if s.name.startswith("M_")]
    expected = sp.diag(*[-1 / (sv.omega**2 * m) for m in M])
    assert sp.simplify(d.wheel_receptance() - expected) == sp.zeros(3, 3)
    # and the numeric route returns the same numbers bit for bit (today's G_w)
    w = 2 * np.pi * np.array([5.0, 70.0, 1000.0])
    H = wheel_receptance(d.vehicle, w)
    Mi = np.array(d.vehicle.masses)
    assert np.array_equal(np.diagonal(H, axis1=1, axis2=2), -1.0 / (w[:, None] ** 2 * Mi[None, :]))
    assert np.count_nonzero(H - np.diagonal(H, axis1=1, axis2=2)[:, :, None] * np.eye(3)) == 0


def test_sympy_heavy_frame_limit_is_a_spring_to_ground():
    """M_b, J_b = 1/eps -> oo: H_v -> diag(1/(k_p + i w c_p - w^2 M_i)), by the Schur complement of SymPy's D.

    H_v = (D_ww - D_wr D_rr^-1 D_rw)^-1 with eps D_rr -> -w^2 I, so D_rr^-1 = O(eps) while D_wr stays
    finite: the limit is D_ww^-1, and D_ww from Lagrange's equations must be diagonal with the
    spring-to-ground stiffnesses.
    """
    sp = pytest.importorskip("sympy")
    sv = pytest.importorskip("symbogie.symbolic.vehicle")
    v = Vehicle(60.0, (1000.0, 1100.0), (2.5,), bogies=(Bogie([0, 1], 3000.0, 4000.0, 1.5e6, 2e4),))
    d = sv.derive_vehicle(v)
    byname = {s.name: s for s in d.parameters}
    eps = sp.Symbol("epsilon", positive=True)
    D = d.dynamic_stiffness().subs({byname["M_{b1}"]: 1 / eps, byname["J_{b1}"]: 1 / eps})
    Dww, Dwr, Drr = D[:2, :2], D[:2, 2:], D[2:, 2:]
    w, kp, cp = sv.omega, byname["k_{p1}"], byname["c_{p1}"]
    assert (eps * Drr).applyfunc(sp.expand).subs(eps, 0) == -(w**2) * sp.eye(2)
    assert eps not in Dwr.free_symbols and eps not in Dww.free_symbols
    H = Dww.inv()
    for i, m in enumerate(("M_1", "M_2")):
        assert sp.simplify(H[i, i] - 1 / (kp + sp.I * w * cp - w**2 * byname[m])) == 0
    assert H[0, 1] == 0 and H[1, 0] == 0
    # and without the limit, the exact symbolic H_v agrees with the numeric one at a test point
    Hs = d.wheel_receptance(sp.Float(2 * np.pi * 20.0), numeric=True)
    np.testing.assert_allclose(np.array(Hs, dtype=complex), wheel_receptance(v, 2 * np.pi * 20.0)[0], rtol=1e-12)


def test_latex_of_the_vehicle_equations():
    sv = pytest.importorskip("symbogie.symbolic.vehicle")
    d = sv.derive_vehicle(presets.mazilu_gheti_bogie_body().vehicle)
    tex = d.latex()
    assert len(d.equations) == 12 and d.M.shape == (12, 12)
    for piece in (r"\theta_{b1}", "z_{c}", "k_{p1}", "k_{s}", r"\Delta Q_{1}", "H_v"):
        assert piece in tex


# ---------------------------------------------------------------- limits of the coupled FRF
def test_soft_primary_gives_todays_free_wheels():
    """k_p -> 0: the FRF of free wheels to 1e-9 (the correction is O(k_p / (w^2 M)) ~ 1e-11 here)."""
    tiny = tuple(Bogie(w, 3000.0, 4000.0, 1e-6, 0.0) for w in ([0, 1], [2]))
    m = _paper_with(bogies=tiny, body=Body(4e4, 2e6, 1e-6, 0.0))
    a, b = frf(PAPER, F), frf(m, F)
    for name in ("contact_force", "wheel", "rail"):
        assert rel(getattr(b, name), getattr(a, name)) < 1e-9, name


def test_heavy_frame_and_body_give_each_wheel_a_spring_to_ground():
    """M_b, J_b, M_c, J_c -> oo: H_v = diag(1/(k_p + i w c_p - w^2 M_i)) (derived in the symbolic test).

    With 1e15 kg the neglected terms are O(k_p / (w^2 M_b)) < 1e-11 at 3 Hz; the coupled FRF is
    then checked against the same system with the closed-form H_v written in directly.
    """
    kp, cp = 1.5e6, 2e4
    heavy = 1e15
    m = _paper_with(bogies=(Bogie([0, 1, 2], heavy, heavy, kp, cp),), body=Body(heavy, heavy, 5e5, 3e4))
    w = 2 * np.pi * F
    Mi = np.array(PAPER.vehicle.masses)
    closed = 1.0 / (kp + 1j * w[:, None] * cp - w[:, None] ** 2 * Mi[None, :])
    H = vehicle_receptance(m, w)
    assert rel(np.diagonal(H, axis1=1, axis2=2), closed) < 1e-9
    assert np.max(np.abs(H - np.diagonal(H, axis1=1, axis2=2)[:, :, None] * np.eye(3))) < 1e-9 * np.max(np.abs(closed))
    r = frf(m, F)
    G = receptance_matrix(m, w)
    A = G + np.eye(3) / m.vehicle.contact_stiffness + closed[:, :, None] * np.eye(3)
    dQ = np.linalg.solve(A, -roughness_phase(m, w)[:, :, None])[:, :, 0]
    assert rel(r.contact_force, dQ) < 1e-9
    assert rel(r.wheel, -closed * dQ) < 1e-9


# ---------------------------------------------------------------- mpmath linear algebra
@functools.cache
def _sympy_matrices(vehicle):
    sv = pytest.importorskip("symbogie.symbolic.vehicle")
    return sv.derive_vehicle(vehicle).numeric_matrices()


def _mp_coupled(model, f, dps=30):
    """dQ, rail and wheel per unit roughness: mpmath LU on SymPy's M, C, K and the package's G."""
    Ms, Cs, Ks = _sympy_matrices(model.vehicle)
    G = receptance_matrix(model, 2 * np.pi * f)[0]
    nw, nc = model.vehicle.n_wheels, len(Ms)
    with mp.workdps(dps):
        w = 2 * mp.pi * mp.mpf(f)
        D = mp.matrix(nc, nc)
        for i in range(nc):
            for j in range(nc):
                D[i, j] = mp.mpf(Ks[i][j]) + 1j * w * mp.mpf(Cs[i][j]) - w**2 * mp.mpf(Ms[i][j])
        H = mp.matrix(nw, nw)
        for j in range(nw):
            e = mp.matrix(nc, 1)
            e[j] = 1
            col = mp.lu_solve(D, e)
            for i in range(nw):
                H[i, j] = col[i]
        Gm = mp.matrix([[mp.mpc(complex(G[i, j])) for j in range(nw)] for i in range(nw)])
        A = Gm + H + mp.eye(nw) / mp.mpf(model.vehicle.contact_stiffness)
        a = model.vehicle.offsets
        r = mp.matrix([-mp.exp(-1j * w * mp.mpf(a[i]) / mp.mpf(model.speed)) for i in range(nw)])
        dQ = mp.lu_solve(A, r)
        rail, wheel = Gm * dQ, -(H * dQ)
        return [np.array([complex(v[i]) for i in range(nw)]) for v in (dQ, rail, wheel)]


@pytest.mark.parametrize("f", [2.0, 7.0, 68.0, 300.0])
def test_bogies_and_body_against_mpmath(f):
    m = presets.mazilu_gheti_bogie_body()
    m = replace(m, vehicle=replace(m.vehicle, wheel_mass=(1000.0, 1050.0, 980.0, 1010.0, 990.0, 1020.0)))
    dQ, rail, wheel = _mp_coupled(m, f)
    r = frf(m, [f])
    assert rel(r.contact_force[0], dQ) < 1e-9
    assert rel(r.rail[0], rail) < 1e-9
    assert rel(r.wheel[0], wheel) < 1e-9


def test_partly_sprung_vehicle_against_mpmath():
    """Wheel 2 in no bogie stays free while the others are sprung (five wheels, two bogies, a body)."""
    v = _random_vehicle(np.random.default_rng(7))
    m = Model(PAPER.track, replace(v, speed=60.0))
    dQ, rail, wheel = _mp_coupled(m, 55.0)
    r = frf(m, [55.0])
    assert rel(r.contact_force[0], dQ) < 1e-9 and rel(r.wheel[0], wheel) < 1e-9
    # the free wheel obeys today's z = dQ / (w^2 M)
    w = 2 * np.pi * 55.0
    assert r.wheel[0, 2] == pytest.approx(r.contact_force[0, 2] / (w**2 * m.vehicle.masses[2]), rel=1e-12)


# ---------------------------------------------------------------- the vehicle on a rigid track
def _symmetric_vehicle(a=1.25, L=7.0, Mb=2500.0, Jb=1800.0, kp=1.2e6, Mc=30e3, Jc=1.5e6, ks=0.4e6):
    bog = [Bogie(w, Mb, Jb, kp, 1e4) for w in ([0, 1], [2, 3])]
    v = Vehicle(30.0, 900.0, (2 * a, 2 * L - 2 * a, 2 * a), 80e3, 1.5e12, bogies=tuple(bog), body=Body(Mc, Jc, ks, 2e4))
    return v, dict(a=a, L=L, Mb=Mb, Jb=Jb, kp=kp, Mc=Mc, Jc=Jc, ks=ks)


def _closed_forms(a, L, Mb, Jb, kp, Mc, Jc, ks):
    """Hand-derived: frames in phase with body bounce, in antiphase with body pitch, frame pitch.

    Frames in phase (z_b1 = z_b2 = y) with the body bounce z_c: M_b y'' + 2k_p y + k_s (y - z_c) = 0,
    M_c z_c'' + 2k_s (z_c - y) = 0, so lam = w^2 solves M_b M_c lam^2 - (2 k_s M_b + (2k_p + k_s) M_c) lam
    + 4 k_p k_s = 0. In antiphase with the body pitch the same holds with M_c -> J_c / L^2. Each frame
    pitches alone (the secondary acts at its centre): w^2 = 2 k_p a^2 / J_b.
    """
    out = []
    for m in (Mc, Jc / L**2):
        out += list(np.roots([Mb * m, -(2 * ks * Mb + (2 * kp + ks) * m), 4 * kp * ks]))
    out += [2 * kp * a**2 / Jb] * 2
    return np.sort(np.sqrt(np.array(out, dtype=float))) / (2 * np.pi)


def test_rigid_track_frequencies_against_closed_forms():
    v, p = _symmetric_vehicle()
    f, shapes = rigid_track_frequencies(v)
    np.testing.assert_allclose(f, _closed_forms(**p), rtol=1e-12)  # eigh of a 6x6: round-off only
    # a bogie alone (no body): bounce sqrt(2 k_p / M_b) / 2 pi and pitch sqrt(2 k_p a^2 / J_b) / 2 pi
    solo = Vehicle(30.0, 900.0, (2.5,), bogies=(Bogie([0, 1], 2500.0, 1800.0, 1.2e6),))
    np.testing.assert_allclose(
        rigid_track_frequencies(solo)[0],
        np.sort([np.sqrt(2 * 1.2e6 / 2500.0), np.sqrt(2 * 1.2e6 * 1.25**2 / 1800.0)]) / (2 * np.pi),
        rtol=1e-12,
    )


def test_resonances_on_a_stiff_track_find_the_vehicle_modes():
    """Poles of the coupled system on a very stiff track tend to the wheels-held frequencies.

    The wheel sits on the track and contact compliance ``g = G(0) + 1/kH``; a suspension mode is
    lowered by about ``k_p g / 2`` (relative), so the bound ``k_p g`` is asserted.
    """
    v, p = _symmetric_vehicle()
    m = Model(Track(Rail(6.42e6, 60.0), (Spring(400e9, 1e5),)), v)
    g = abs(receptance_matrix(m, [2 * np.pi * 1.0])[0, 0, 0]) + 1 / v.contact_stiffness
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the argument-principle count must agree
        r = resonances(m, fmin=0.3, fmax=15.0, undamped=True)
    exact = _closed_forms(**p)
    assert r.count == 6 and r.frequency_hz.size == 6
    rel = (r.frequency_hz - exact) / exact
    assert np.all(rel < 0) and np.all(-rel < p["kp"] * g), rel
    assert sorted(r.labels[:2]) == ["body bounce", "body pitch"]
    assert r.labels[2].startswith("frame 1 bounce") and "frame 2 bounce" in r.labels[2]
    assert {r.labels[4], r.labels[5]} == {"frame 1 pitch", "frame 2 pitch"}


def test_preset_resonances_label_body_frame_and_p2_modes():
    m = presets.mazilu_gheti_bogie_body()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = resonances(m, fmin=0.3, fmax=100.0, undamped=True)
    assert r.count == r.frequency_hz.size == 12
    labels = r.labels
    assert labels[:2] == ["body bounce", "body pitch"]
    assert all("P2-type" in lab for lab in labels[6:])
    assert all("P2-type" not in lab for lab in labels[:6])
    for d in r.participation:
        assert sum(d.values()) == pytest.approx(1.0, abs=1e-12)
    # the body bounce pole lies within the track-compliance shift of its wheels-held frequency
    f_held = rigid_track_frequencies(m.vehicle)[0]
    assert r.frequency_hz[0] == pytest.approx(f_held[0], rel=1e-3)
    # the P2-type poles of the sprung wheels lie near the free-wheel ones (k_p << track stiffness)
    free = resonances(presets.mazilu_gheti(), fmax=100.0, undamped=True).frequency_hz
    assert np.all(np.abs(r.frequency_hz[6::2] - free) / free < 0.01)
    json.dumps(r.to_dict())


def test_mode_participation_and_label():
    m = presets.mazilu_gheti_bogie_body()
    d = mode_participation(m, 1.0, np.ones(6))
    assert set(d) == set(m.vehicle.coordinate_names())
    assert mode_label({"wheel 2": 0.9, "wheel 3": 0.5, "frame 1 bounce": 0.1}) == "wheels 2, 3 on track (P2-type)"
    assert mode_label({"wheel 1": 0.2, "frame 1 pitch": 0.8}) == "frame 1 pitch"
    assert mode_label({"body bounce": 0.6, "wheel 1": 0.4}) == "body bounce + wheel 1 on track (P2-type)"


# ---------------------------------------------------------------- energy
def test_mean_power_into_a_damped_track_is_positive():
    """P = 1/2 Re sum_i conj(dQ_i) (i w w_i - V w_i') > 0: the rail's material velocity under a moving load.

    The track is passive and damped, so what the contact forces feed in is dissipated. The slope
    w_i' is a central difference of the receptance (G is C^2 in s; error O(h^2) ~ 1e-8 relative).
    """
    m = presets.mazilu_gheti_bogie_body()
    f = np.linspace(2.0, 400.0, 200)
    r = frf(m, f)
    w = 2 * np.pi * f
    h = 1e-4
    from symbogie.numeric.green import green, track_roots

    x = np.asarray(m.vehicle.positions)
    roots = track_roots(m.track, w, m.speed)
    s = x[:, None] - x[None, :]
    Gp = (green(roots, (s + h).ravel()) - green(roots, (s - h).ravel())).reshape(f.size, 6, 6) / (2 * h)
    slope = np.einsum("nij,nj->ni", Gp, r.contact_force)
    P = 0.5 * np.real(np.sum(np.conj(r.contact_force) * (1j * w[:, None] * r.rail - m.speed * slope), axis=1))
    assert np.all(P > 0), f[P <= 0]


def test_suspension_dissipates_what_the_contact_forces_feed_in():
    """Mean power into the vehicle, 1/2 Re sum conj(-dQ_i) (i w z_i), equals the dampers' dissipation."""
    m = presets.mazilu_gheti_bogie_body()
    f = np.array([1.0, 6.5, 9.4, 70.0, 250.0])
    w = 2 * np.pi * f
    r = frf(m, f)
    P_in = 0.5 * np.real(np.sum(np.conj(1j * w[:, None] * r.wheel) * -r.contact_force, axis=1))
    u = vehicle_response(m.vehicle, w, r.contact_force)
    _, C, _ = matrices(m.vehicle)
    vel = 1j * w[:, None] * u
    P_diss = 0.5 * np.real(np.einsum("ni,ij,nj->n", vel.conj(), C, vel))
    np.testing.assert_allclose(P_in, P_diss, rtol=1e-9)
    assert np.all(P_diss > 0)
    np.testing.assert_allclose(u[:, :6], r.wheel, rtol=1e-12, atol=0)


def test_system_matrix_uses_h_v():
    m = presets.mazilu_gheti_bogie_body()
    w = 2 * np.pi * np.array([4.0, 60.0 + 2.0j])
    A = system_matrix(m, w)
    expected = receptance_matrix(m, w) + wheel_receptance(m.vehicle, w) + np.eye(6) / m.vehicle.contact_stiffness
    assert rel(A, expected) < 1e-15


# ---------------------------------------------------------------- model files
def test_model_file_round_trip(tmp_path):
    m = presets.mazilu_gheti_bogie_body()
    assert io.loads(io.dumps(m)) == m
    io.save_model(m, tmp_path / "m.toml")
    assert io.load_model(tmp_path / "m.toml") == m
    assert io.load_model(ROOT / "examples" / "bogie_body.toml") == m
    assert "mazilu-gheti-bogie-body" in io.PRESETS and io.resolve_model("mazilu-gheti-bogie-body") == m
    d = io.model_to_dict(PAPER)
    assert "bogie" not in d["vehicle"] and "body" not in d["vehicle"]  # free wheels: today's file


GOOD = (ROOT / "examples" / "bogie_body.toml").read_text(encoding="utf-8")

BAD_FILE = {
    "unknown bogie key": ("frame_mass = 3000.0", "frame_mas = 3000.0", r"vehicle\.bogie\[0\]\.frame_mas: unknown key; did you mean 'frame_mass'\?"),  # noqa: E501
    "unknown body key": ("pitch_inertia = 1.9e6", "pitch_inertai = 1.9e6", r"vehicle\.body\.pitch_inertai: unknown key; did you mean 'pitch_inertia'\?"),  # noqa: E501
    "wrong type": ("frame_mass = 3000.0", 'frame_mass = "heavy"', r"vehicle\.bogie\[0\]\.frame_mass: expected a number, got 'heavy'"),  # noqa: E501
    "zero frame mass": ("frame_mass = 3000.0", "frame_mass = 0.0", r"vehicle\.bogie\[0\]\.frame_mass: must be > 0, got 0\.0"),  # noqa: E501
    "negative pitch inertia": ("frame_pitch_inertia = 4000.0", "frame_pitch_inertia = -4.0", r"vehicle\.bogie\[0\]\.frame_pitch_inertia: must be > 0"),  # noqa: E501
    "zero primary stiffness": ("primary_stiffness = 1.5e6", "primary_stiffness = 0", r"vehicle\.bogie\[0\]\.primary_stiffness: must be > 0"),  # noqa: E501
    "negative primary damping": ("primary_damping = 2.0e4", "primary_damping = -1.0", r"vehicle\.bogie\[0\]\.primary_damping: must be >= 0, got -1\.0"),  # noqa: E501
    "zero body mass": ("mass = 38e3", "mass = 0.0", r"vehicle\.body\.mass: must be > 0, got 0\.0"),
    "negative secondary stiffness": ("secondary_stiffness = 0.55e6", "secondary_stiffness = -1.0", r"vehicle\.body\.secondary_stiffness: must be > 0"),  # noqa: E501
    "negative secondary damping": ("secondary_damping = 3.0e4", "secondary_damping = -3.0", r"vehicle\.body\.secondary_damping: must be >= 0"),  # noqa: E501
    "wheel out of range": ("wheels = [3, 4, 5]", "wheels = [3, 4, 6]", r"vehicle\.bogie\[1\]\.wheels\[2\]: wheel index 6 out of range"),  # noqa: E501
    "wheel in two bogies": ("wheels = [3, 4, 5]", "wheels = [2, 3, 4]", r"vehicle\.bogie\[1\]\.wheels\[0\]: wheel 2 is already in vehicle\.bogie\[0\]"),  # noqa: E501
    "not an index": ("wheels = [3, 4, 5]", "wheels = [3, 4.5, 5]", r"vehicle\.bogie\[1\]\.wheels\[1\]: expected a wheel index"),  # noqa: E501
    "negative index": ("wheels = [3, 4, 5]", "wheels = [3, -4, 5]", r"vehicle\.bogie\[1\]\.wheels\[1\]: wheel index must be >= 0"),  # noqa: E501
    "empty wheels": ("wheels = [3, 4, 5]", "wheels = []", r"vehicle\.bogie\[1\]\.wheels: a bogie needs at least one wheel"),  # noqa: E501
    "wheels not a list": ("wheels = [3, 4, 5]", "wheels = 3", r"vehicle\.bogie\[1\]\.wheels: expected a list of wheel indices"),  # noqa: E501
    "missing bogie key": ("primary_stiffness = 1.5e6  # k_p [N/m] per wheel (bogie 1)\n", "", r"vehicle\.bogie\[0\]\.primary_stiffness: missing key"),  # noqa: E501
    "bogie as a table": ("[[vehicle.bogie]]", "[vehicle.bogie]", None),
    "body as an array": ("[vehicle.body]", "[[vehicle.body]]", r"vehicle\.body: expected a table"),
}  # fmt: skip


def _without_bogies(text):
    head, _, rest = text.partition("[[vehicle.bogie]]")
    return head + "[vehicle.body]" + rest.partition("[vehicle.body]")[2]


@pytest.mark.parametrize("case", sorted(BAD_FILE))
def test_bad_model_file(case, tmp_path):
    old, new, pattern = BAD_FILE[case]
    assert old in GOOD, old
    text = GOOD.replace(old, new, 1)
    if pattern is None:  # TOML itself refuses a table after the array of the same name, or we name the field
        with pytest.raises(ValueError, match=r"vehicle\.bogie|malformed TOML"):
            io.loads(text)
        return
    with pytest.raises(ValueError, match="^" + pattern):
        io.loads(text)


def test_body_without_bogies_in_a_model_file():
    with pytest.raises(ValueError, match=r"^vehicle\.body: a car body needs at least one bogie"):
        io.loads(_without_bogies(GOOD))


def test_bad_api_input():
    with pytest.raises(ValueError, match=r"^bogie\.frame_mass: must be > 0, got -1\.0"):
        Bogie([0], -1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"^bogie\.wheels\[1\]: wheel 0 is listed twice"):
        Bogie([0, 0], 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"^bogie\.wheels\[0\]: expected a wheel index"):
        Bogie([True], 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"^body\.pitch_inertia: expected a number"):
        Body(1.0, "x", 1.0)
    b = Bogie([0, 1], 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"^vehicle\.bogie\[1\]\.wheels\[0\]: wheel 1 is already in vehicle\.bogie\[0\]"):  # noqa: E501
        Vehicle(1.0, 1.0, (1.0, 1.0), bogies=(b, Bogie([1, 2], 1.0, 1.0, 1.0)))
    with pytest.raises(ValueError, match=r"^vehicle\.bogie\[0\]\.wheels\[1\]: wheel index 1 out of range"):
        Vehicle(1.0, 1.0, (), bogies=(b,))
    with pytest.raises(ValueError, match=r"^vehicle\.body: a car body needs at least one bogie"):
        Vehicle(1.0, 1.0, (), body=Body(1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match=r"^vehicle\.bogie\[0\]: expected a Bogie"):
        Vehicle(1.0, 1.0, (), bogies=({"wheels": [0]},))
    with pytest.raises(ValueError, match=r"^vehicle\.body: expected a Body"):
        Vehicle(1.0, 1.0, (1.0,), bogies=(b,), body="heavy")
    with pytest.raises(ValueError, match=r"^omega: must be finite and nonzero"):
        wheel_receptance(presets.mazilu_gheti_bogie_body().vehicle, [0.0])


def test_cli_bad_bogie_file_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace("wheels = [3, 4, 5]", "wheels = [2, 3, 4]", 1), encoding="utf-8")
    out = tmp_path / "out"
    p = subprocess.run(
        [sys.executable, "-m", "symbogie.app.cli", "frf", str(path), "--n", "5", "--csv"],
        capture_output=True, text=True, timeout=120, cwd=tmp_path,
    )  # fmt: skip
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("symbogie: error: vehicle.bogie[1].wheels[0]: wheel 2"), p.stderr
    assert "Traceback" not in p.stderr and p.stdout == "" and not out.exists()


def test_cli_resonances_prints_the_mode_labels(capsys):
    from symbogie.app import cli

    rc = cli.main(["resonances", "mazilu-gheti-bogie-body", "--fmin", "0.3", "--fmax", "12", "--undamped"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert "mode" in out and "body bounce" in out and "frame 1 pitch" in out


def test_argument_principle_counts_coupled_poles_not_the_vehicle_in_the_air():
    """det A alone winds by (coupled poles) - (modes of the vehicle in the air, poles of H_v); pole_count corrects.

    Undamped preset, rectangle 0.3-20 Hz x -0.5..2 Hz: the coupled poles are body bounce and pitch and
    four frame modes (6, found by resonances); the vehicle in the air (every wheel free) has 8 modes
    there, the eigenvalues of M^-1 K above the rigid-body ones, computed here independently.
    """
    from symbogie.analysis.counting import pole_count
    from symbogie.analysis.scan import system_matrix_hz

    m = presets.mazilu_gheti_bogie_body().without_damping()
    M, _, K = matrices(m.vehicle)
    f_air = np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(M, K)))) / (2 * np.pi)
    n_air = int(np.sum((f_air > 0.3) & (f_air < 20.0)))
    r = resonances(m, fmin=0.3, fmax=20.0, im_max=2.0, undamped=True)
    assert n_air == 8 and r.frequency_hz.size == 6
    assert pole_count(m, 0.3, 20.0, 2.0) == 6
    corners = [0.3 - 0.5j, 20.0 - 0.5j, 20.0 + 2.0j, 0.3 + 2.0j, 0.3 - 0.5j]
    z = np.concatenate([a + (b - a) * np.linspace(0, 1, 3000, endpoint=False) for a, b in zip(corners, corners[1:])])
    sign = np.linalg.slogdet(system_matrix_hz(m, np.append(z, z[0])))[0]
    steps = np.angle(sign[1:] / sign[:-1])
    assert np.max(np.abs(steps)) < np.pi / 4  # the phase is resolved: no step can alias
    assert round(np.sum(steps) / (2 * np.pi)) == 6 - n_air


def test_result_fields_stay_backward_compatible_and_free_wheels_are_p2_type():
    from symbogie.analysis.resonance import Resonances

    old = Resonances(np.zeros(0), np.zeros(0, complex), np.zeros(0), [], 0, True, (5.0, 200.0, 20.0))
    assert old.labels == [] and old.participation == []
    r = resonances(PAPER, fmax=120.0, undamped=True)
    assert len(r.labels) == len(r.participation) == r.frequency_hz.size == 3
    assert all(lab.endswith("on track (P2-type)") for lab in r.labels)
    assert all(set(d) == {"wheel 1", "wheel 2", "wheel 3"} for d in r.participation)


def test_masses_and_loads_are_properties():
    v = Vehicle(speed=30.0, wheel_mass=(900.0, 1100.0), axle_spacing=(2.0,), static_load=5e4)
    assert v.masses == (900.0, 1100.0) and v.loads == (5e4, 5e4)
    assert isinstance(Vehicle.masses, property) and isinstance(Vehicle.loads, property)


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: Vehicle(speed=30.0, wheel_mass=1e3, axle_spacing=2.0), "vehicle.axle_spacing"),
        (lambda: Vehicle(speed=30.0, wheel_mass=1e3, bogies=("frame",)), "vehicle.bogie[0]"),
        (lambda: Vehicle(speed=30.0, wheel_mass=1e3, body="body"), "vehicle.body"),
        (lambda: Vehicle(speed="fast", wheel_mass=1e3), "vehicle.speed"),
        (lambda: Model("track", Vehicle(speed=30.0, wheel_mass=1e3)), "track"),
    ],
)
def test_a_wrong_type_is_a_type_error_and_still_a_value_error(make, field):
    with pytest.raises(TypeError, match=re.escape(field)) as info:
        make()
    assert isinstance(info.value, ValueError)  # the API's documented refusal, which the CLI catches
