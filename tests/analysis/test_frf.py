"""The bogie on the track (symbogie.analysis.frf) against independent routes.

References used here never touch the generated kernels: ``symbogie.analysis.reference``
(mpmath roots of the characteristic polynomial assembled directly from the
chain, and the mpmath wavenumber integral), closed forms (Hetenyi), and
mpmath linear algebra.
"""

import numpy as np
import pytest
from helpers import frf_mpmath, hetenyi, one_wheel, rel

from symbogie import Model, Vehicle, presets
from symbogie.analysis.frf import deflection, frf, receptance_matrix, roughness_phase, system_matrix
from symbogie.analysis.reference import integral_green, residue_green

RTOL = 1e-9  # the brief's bound; the fast kernel agrees with mpmath to ~1e-12 here


# ---------------------------------------------------------------- one wheel: closed form
@pytest.mark.parametrize("damping", [1.0, 0.0])
@pytest.mark.parametrize("f", [10.0, 70.0, 450.0, 2500.0])
def test_one_wheel_closed_form(f, damping):
    """dQ = -r0 / (G(0) + 1/kH - 1/(w^2 M)) with G(0) from the mpmath residue reference."""
    track = presets.mazilu_gheti_track().with_damping_scaled(damping)
    model = one_wheel(track)
    w = 2 * np.pi * f
    G0 = complex(residue_green(track, w, 60.0, 0, dps=30))
    dQ = -1.0 / (G0 + 1 / 1.5e9 - 1 / (w**2 * 1000.0))
    r = frf(model, [f])
    assert abs(r.contact_force[0, 0] - dQ) <= RTOL * abs(dQ)
    assert abs(r.rail[0, 0] - G0 * dQ) <= RTOL * abs(G0 * dQ)
    assert abs(r.wheel[0, 0] - dQ / (w**2 * 1000.0)) <= RTOL * abs(dQ / (w**2 * 1000.0))
    # contact law z - w - r = dQ/kH holds exactly (r0 = 1, phase 0 at the leading wheel)
    assert abs(r.wheel[0, 0] - r.rail[0, 0] - 1.0 - dQ / 1.5e9) <= 1e-12 * max(1.0, abs(r.wheel[0, 0]))


# ---------------------------------------------------------------- N wheels: mpmath linear algebra
def _five_wheels():
    t = presets.mazilu_gheti_track()
    v = Vehicle(45.0, (900.0, 1200.0, 1000.0, 1500.0, 800.0), (1.8, 2.6, 7.0, 2.2), (8e4, 1e5, 1.2e5, 9e4, 1e5), 1.2e9)
    return Model(t, v)


@pytest.mark.parametrize(
    "model, f",
    [
        (presets.mazilu_gheti(), 20.0),
        (presets.mazilu_gheti(), 69.0),
        (presets.mazilu_gheti(), 800.0),
        (presets.mazilu_gheti().with_damping_scaled(0.0), 70.06),
        (_five_wheels(), 55.0),
        (_five_wheels(), 310.0),
    ],
    ids=["3w-20Hz", "3w-69Hz", "3w-800Hz", "3w-undamped-70Hz", "5w-55Hz", "5w-310Hz"],
)
def test_n_wheels_against_mpmath_solve(model, f):
    dQ, rail, wheel = frf_mpmath(model, f)
    r = frf(model, [f])
    assert rel(r.contact_force[0], dQ) <= RTOL
    assert rel(r.rail[0], rail) <= RTOL
    assert rel(r.wheel[0], wheel) <= RTOL


def test_48_wheels_against_mpmath_solve():
    t = presets.mazilu_gheti_track()
    spacing = tuple(2.0 + 0.37 * (i % 5) for i in range(47))
    model = Model(t, Vehicle(30.0, 1000.0, spacing, 1e5, 1.5e9))
    dQ, _, _ = frf_mpmath(model, 120.0, dps=25)
    r = frf(model, [0.0, 120.0, 3000.0])
    assert r.contact_force.shape == (3, 48)
    assert np.all(np.isfinite(r.contact_force))
    assert rel(r.contact_force[1], dQ) <= RTOL


@pytest.mark.parametrize("n", [1, 2, 7, 48])
def test_any_number_of_wheels_runs(n):
    model = Model(presets.mazilu_gheti_track(), Vehicle(60.0, 1000.0, (2.5,) * (n - 1), 1e5, 1.5e9))
    r = frf(model, np.linspace(0, 500, 11))
    for q in (r.contact_force, r.wheel, r.rail):
        assert q.shape == (11, n)
        assert np.all(np.isfinite(q))


# ---------------------------------------------------------------- dead-load deflection
@pytest.mark.parametrize("V, rtol", [(0.0, 1e-9), (1e-3, 1e-6)])
def test_deflection_is_hetenyi_superposition_at_rest(V, rtol):
    """V = 0 exactly: 1e-9. V = 1e-3 m/s with damping: the lag term is O(c V beta / k) ~ 1e-9 relative,
    and the inertia term O((V / v_cr)^2) ~ 1e-11, so 1e-6 bounds both with margin."""
    model = _five_wheels().with_speed(V)
    x = np.linspace(-20, 6, 261)
    got = deflection(model, x)
    s = np.asarray(x)[:, None] - np.asarray(model.vehicle.positions)[None, :]
    exact = hetenyi(model.track, s) @ np.asarray(model.vehicle.loads)
    assert np.max(np.abs(got - exact)) <= rtol * np.max(np.abs(exact))


def test_deflection_of_preset_matches_mpmath_residues():
    model = presets.mazilu_gheti()
    xs = [-6.0, -4.35, -3.0, -2.1, -0.7, 0.0, 0.8, 3.0]
    got = deflection(model, xs)
    xw = model.vehicle.positions
    for x, g in zip(xs, got):
        ref = sum(1e5 * complex(residue_green(model.track, 0, 60.0, x - xj, dps=30)).real for xj in xw)
        assert abs(g - ref) <= 1e-8 * abs(ref)


def test_deflection_lags_behind_a_moving_damped_load():
    """A single damped load at V > 0: the maximum lies behind the load (x < 0).

    Fine grid (1 mm) for the argmax; the mpmath wavenumber integral confirms that
    the deflection there exceeds the one under the load and the one the same
    distance ahead (the asymmetry is far above the reference's error).
    """
    track = presets.mazilu_gheti_track()
    model = one_wheel(track)
    x = np.linspace(-0.5, 0.5, 1001)
    w = deflection(model, x)
    xm = x[np.argmax(w)]
    assert xm < 0
    w_m, e_m = integral_green(track, 0, 60.0, xm, dps=20, error=True)
    w_0, e_0 = integral_green(track, 0, 60.0, 0.0, dps=20, error=True)
    w_p, e_p = integral_green(track, 0, 60.0, -xm, dps=20, error=True)
    err = float(e_m + e_0 + e_p) + 1e-30
    assert float(w_m.real - w_0.real) > 10 * err
    assert float(w_m.real - w_p.real) > 10 * err
    # no damping: no lag, the deflection is symmetric about the load
    und = Model(track.with_damping_scaled(0.0), model.vehicle)
    wu = deflection(und, [-0.3, 0.3])
    assert abs(wu[0] - wu[1]) <= 1e-9 * abs(wu[0])
    assert abs(x[np.argmax(deflection(und, x))]) <= 1e-3


# ---------------------------------------------------------------- travel reversal
def test_travel_reversal_mirrors_the_frfs():
    """Mirror the vehicle (spacings and per-wheel data reversed) and negate V.

    Wheel i of the original (at x_i = -a_i, moving in +x) becomes wheel n+1-i
    of the mirrored vehicle (at -(L - a_i), moving in -x); with
    G(s; V) = G(-s; -V) the system matrix is the original one with rows and
    columns reversed. The roughness phase of the mirrored model is
    exp(-i w a'_k / V') = exp(i w L / V) exp(-i w a_i / V): the same up to the
    constant factor exp(i w L / V), because the phase reference (zero phase)
    sits at the listed-first wheel, which is now the original rear wheel. So
    FRF'_k = exp(i w L / V) FRF_{n+1-k}: magnitudes mirrored exactly.
    The FRF API needs V > 0, so the mirrored response is solved from
    system_matrix and roughness_phase, which accept V < 0.
    """
    model = _five_wheels()
    v = model.vehicle
    mirror = Model(
        model.track,
        Vehicle(
            -v.speed,
            tuple(reversed(v.masses)),
            tuple(reversed(v.axle_spacing)),
            tuple(reversed(v.loads)),
            v.contact_stiffness,
        ),
    )
    f = np.array([12.0, 68.0, 140.0, 900.0])
    w = 2 * np.pi * f
    L = v.offsets[-1]
    A = system_matrix(model, w)
    Am = system_matrix(mirror, w)
    assert np.max(np.abs(Am - A[:, ::-1, ::-1])) <= 1e-9 * np.max(np.abs(A))
    r = frf(model, f)
    rm = roughness_phase(mirror, w)
    dQm = np.linalg.solve(Am, -rm[:, :, None])[:, :, 0]
    expected = np.exp(1j * w * L / v.speed)[:, None] * r.contact_force[:, ::-1]
    assert np.max(np.abs(dQm - expected) / np.abs(expected)) <= 1e-9
    Gm = receptance_matrix(mirror, w)
    rail_m = np.einsum("nij,nj->ni", Gm, dQm)
    assert np.allclose(np.abs(rail_m), np.abs(r.rail[:, ::-1]), rtol=1e-9, atol=0)
    # reversing the vehicle without negating V is a different physical system
    reversed_only = Model(
        model.track, Vehicle(v.speed, mirror.vehicle.wheel_mass, mirror.vehicle.axle_spacing, 1e5, v.contact_stiffness)
    )
    assert np.max(
        np.abs(np.abs(frf(reversed_only, f).contact_force) - np.abs(r.contact_force[:, ::-1]))
    ) > 1e-3 * np.max(np.abs(r.contact_force))


# ---------------------------------------------------------------- finiteness, power, bad input
@pytest.mark.parametrize("model", [presets.mazilu_gheti(), _five_wheels(), one_wheel(presets.thompson_track())])
def test_damped_frfs_stay_finite(model):
    f = np.concatenate([[0.0, 1e-6, 1e-3], np.linspace(0.0, 3000.0, 3001)])
    r = frf(model, f)
    for q in (r.contact_force, r.wheel, r.rail):
        assert np.all(np.isfinite(q))
    # f = 0: the wheels follow the roughness, no dynamic force
    assert np.all(r.contact_force[0] == 0)
    assert np.allclose(r.wheel[0], 1.0)
    # continuity towards f = 0
    assert np.max(np.abs(r.contact_force[1])) < 1e-3 * np.max(np.abs(r.contact_force))


@pytest.mark.parametrize("model", [presets.mazilu_gheti(), _five_wheels()])
def test_power_into_damped_track_at_rest_is_positive(model):
    """P = 0.5 Re(conj(dQ) . i w w_rail) > 0 at V = 0 for any roughness pattern (dissipation)."""
    m0 = model.with_speed(0.0)
    f = np.linspace(1.0, 3000.0, 400)
    w = 2 * np.pi * f
    G = receptance_matrix(m0, w)
    A = system_matrix(m0, w)
    rng = np.random.default_rng(1)
    n = model.vehicle.n_wheels
    for _ in range(4):
        r = rng.normal(size=(f.size, n)) + 1j * rng.normal(size=(f.size, n))
        dQ = np.linalg.solve(A, -r[:, :, None])[:, :, 0]
        rail = np.einsum("nij,nj->ni", G, dQ)
        P = 0.5 * np.real(np.sum(np.conj(dQ) * 1j * w[:, None] * rail, axis=1))
        scale = 0.5 * w * np.sum(np.abs(dQ) * np.abs(rail), axis=1)
        assert np.all(P > 1e-6 * scale)
    # the undamped track at rest below its first cut-on absorbs nothing: P ~ 0 (sanity: the test can fail)
    und = m0.with_damping_scaled(0.0)
    f_low = np.linspace(5.0, 60.0, 20)
    w_low = 2 * np.pi * f_low
    G = receptance_matrix(und, w_low)
    dQ = np.linalg.solve(system_matrix(und, w_low), -np.ones((f_low.size, n, 1)))[:, :, 0]
    rail = np.einsum("nij,nj->ni", G, dQ)
    P = 0.5 * np.real(np.sum(np.conj(dQ) * 1j * w_low[:, None] * rail, axis=1))
    assert np.all(np.abs(P) <= 1e-9 * 0.5 * w_low * np.sum(np.abs(dQ) * np.abs(rail), axis=1))


@pytest.mark.parametrize("V", [0.0, -60.0])
def test_frf_needs_positive_speed(V):
    with pytest.raises(ValueError, match=r"vehicle\.speed"):
        frf(presets.mazilu_gheti(V), [50.0])


@pytest.mark.parametrize("bad", [[-1.0], [np.nan], [np.inf], [10.0, -1e-9], "abc"])
def test_frf_rejects_bad_frequencies(bad):
    with pytest.raises(ValueError, match="frequenc"):
        frf(presets.mazilu_gheti(), bad)


def test_frf_rejects_non_models():
    with pytest.raises(ValueError, match="model"):
        frf("preset", [1.0])
    with pytest.raises(ValueError, match="model"):
        deflection(None, [0.0])


def test_system_matrix_rejects_zero_frequency():
    with pytest.raises(ValueError, match="^omega:"):
        system_matrix(presets.mazilu_gheti(), [0.0, 10.0])
