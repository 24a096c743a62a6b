"""Helpers shared by the test modules: the repository's paths, model builders, the mpmath FRF, CLI runs.

Import them as ``from helpers import ...`` (tests/conftest.py puts this folder on ``sys.path``
for every test module, in whatever subfolder). What is here is used by more than one test
module; a helper that only one module needs stays in that module.

The references here are independent of the code under test: :func:`frf_mpmath` solves the
coupled system in mpmath on receptances from :mod:`symbogie.analysis.reference` (roots of the
characteristic polynomial assembled in mpmath: no generated kernel, no fast path, no NumPy
solve), and :func:`hetenyi` is the closed form of the rail on a Winkler foundation.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import mpmath as mp
import numpy as np
from hypothesis import HealthCheck, settings

from symbogie import Mass, Model, Rail, Spring, Track, Vehicle, presets
from symbogie.analysis.reference import green_from_roots, reference_roots

#: The repository's root (the folder holding ``symbogie/``, ``tests/``, ``examples/``).
ROOT = Path(__file__).resolve().parent.parent
#: The example model and study files.
EXAMPLES = ROOT / "examples"
#: Hypothesis settings of the fuzz tests (tests/app/test_robustness.py, tests/numeric/test_limits.py).
FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


# -- model builders ------------------------------------------------------------------------------------------------
def one_wheel(base, **vehicle) -> Model:
    """One wheel of 1000 kg under a static load of 100 kN.

    ``base`` is a Track (the wheel runs at 60 m/s on a contact of 1.5e9 N/m) or a Model (the
    wheel replaces its vehicle's wheels, keeping its speed and contact). ``vehicle`` overrides
    any field of the Vehicle (``speed``, ``wheel_mass``, ``static_load``, ...).
    """
    fields = {"axle_spacing": (), "wheel_mass": 1000.0, "static_load": 100e3, **vehicle}
    if isinstance(base, Model):
        return replace(base, vehicle=replace(base.vehicle, **fields))
    return Model(base, Vehicle(**{"speed": 60.0, "contact_stiffness": 1.5e9, **fields}))


def train(n_wheels: int) -> Model:
    """Four-axle cars (as benchmarks/run.py): bogie wheelbase 2.5 m, bogie centres 17.5 m, cars 25 m, at 60 m/s."""
    pattern = [2.5, 15.0, 2.5, 5.0]
    p = presets.mazilu_gheti(60.0)
    v = p.vehicle
    spacing = tuple(pattern[i % 4] for i in range(n_wheels - 1))
    return Model(p.track, Vehicle(60.0, v.wheel_mass, spacing, v.static_load, v.contact_stiffness))


# -- the track kinds the dispersion and precision checks run over --------------------------------------------------
#: A rail [N m^2], [kg/m] and the layers [N/m^2], [kg/m] of the paper's two-layer track, undamped.
EI, M1 = 6.42e6, 60.0
K1, M2, K2 = 400e6, 129.0, 400e6


def one_layer_track(N=0.0, G=0.0, damping=0.0) -> Track:
    """The rail on one spring layer (Winkler; Pasternak with ``G``) with axial force ``N`` [N]."""
    return Track(Rail(EI, M1, axial_force=N), (Spring(K1, damping, shear_stiffness=G),))


#: One track of each kind: the presets' chains, axial force, Pasternak shear, a slab, Timoshenko rails.
VARIANTS = {
    "one": presets.one_layer(),
    "paper": presets.mazilu_gheti_track(),
    "three": presets.three_layer(),
    "axial": one_layer_track(N=-1.5e6),
    "pasternak": Track(Rail(EI, M1), (Spring(K1, 0.0, shear_stiffness=3e6), Mass(M2), Spring(K2))),
    "slab": Track(Rail(EI, M1), (Spring(300e6), Mass(1300.0, bending_stiffness=2.2e8), Spring(100e6))),
    "timoshenko": Track(
        Rail(EI, M1, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.24, axial_force=1e6),
        (Spring(K1, 0.0), Mass(M2), Spring(K2)),
    ),
    "timoshenko-no-inertia": Track(
        Rail(EI, M1, kind="timoshenko", shear_stiffness=2.5e8, rotary_inertia=0.0), (Spring(K1),)
    ),
}


# -- comparisons ---------------------------------------------------------------------------------------------------
def rel(a, b) -> float:
    """``max |a - b| / max |b|``: the error of ``a`` relative to the largest entry of the reference ``b``."""
    return np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b))


# -- independent references ----------------------------------------------------------------------------------------
def hetenyi(track, s):
    """Hetenyi's static receptance [m/N] of the rail on its support chain's series stiffness, at ``s`` [m].

    ``beta / (2 k) exp(-beta |s|) (cos(beta s) + sin(beta |s|))`` with ``k`` the track's static
    stiffness per length and ``beta = (k / 4 EI)^(1/4)`` (docs/theory.md, the limits of the
    residue form).
    """
    EI = track.rail.bending_stiffness
    k = track.static_stiffness()
    beta = (k / (4 * EI)) ** 0.25
    s = np.asarray(s)
    return beta / (2 * k) * np.exp(-beta * np.abs(s)) * (np.cos(beta * s) + np.sin(beta * np.abs(s)))


def frf_mpmath(model, f, dps=30):
    """Contact forces, rail and wheel displacements per unit roughness at one frequency ``f`` [Hz], in mpmath.

    The coupled system of free wheels, ``A dQ = -r`` with ``A = G + diag(1/kH - 1/(w^2 M_i))``
    and ``r_i = exp(-i w a_i / V)`` (docs/theory.md, the bogie on the track), assembled at
    ``dps`` digits from the residue receptances of :func:`symbogie.analysis.reference.reference_roots`
    and solved by ``mp.lu_solve``; the rail is ``G dQ``, the wheel ``dQ / (w^2 M)``.

    Returns
    -------
    dQ, rail, wheel : ndarray of complex, each (n_wheels,)
        [N/m], [m/m], [m/m].
    """
    veh = model.vehicle
    with mp.workdps(dps):
        w = 2 * mp.pi * mp.mpf(f)
        ref = reference_roots(model.track, w, model.speed, dps)
        x = [mp.mpf(v) for v in veh.positions]
        a = [mp.mpf(v) for v in veh.offsets]
        M = [mp.mpf(v) for v in veh.masses]
        kH = mp.mpf(veh.contact_stiffness)
        n = len(x)
        cache = {}
        G = mp.matrix(n, n)
        for i in range(n):
            for j in range(n):
                key = round(float(x[i] - x[j]), 12)
                if key not in cache:
                    cache[key] = green_from_roots(ref, x[i] - x[j])
                G[i, j] = cache[key]
        A = G.copy()
        for i in range(n):
            A[i, i] += 1 / kH - 1 / (w**2 * M[i])
        r = mp.matrix([-mp.exp(-1j * w * a[i] / model.speed) for i in range(n)])
        dQ = mp.lu_solve(A, r)
        rail = G * dQ
        to_np = lambda v: np.array([complex(v[i]) for i in range(n)])  # noqa: E731
        return to_np(dQ), to_np(rail), np.array([complex(dQ[i] / (w**2 * M[i])) for i in range(n)])


# -- the command line ----------------------------------------------------------------------------------------------
def run_cli(capsys, *args):
    """``symbogie ARGS`` in this process: the exit status, stdout and stderr (each argument passed as ``str``)."""
    from symbogie.app import cli

    rc = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return rc, out, err
