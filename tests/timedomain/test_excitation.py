"""Published track spectra (symbogie.timedomain.standard_psd) and the random profiles built on them.

Independent references: the published formulas evaluated here by hand from their tabulated constants;
the "ORE B176 high level" vertical PSD as tabulated (4-5 digits, m^2/(1/m)) in the GENSYS manual of
program TRC_IPSD; the band integral of the PSD by adaptive quadrature (scipy.integrate.quad) and a
sample estimate of the mean square over many realisations.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("scipy")

from scipy.integrate import quad  # noqa: E402

from symbogie import timedomain as td  # noqa: E402
from symbogie.model.validate import InputTypeError  # noqa: E402

#: FRA track classes 1-6: A_v [cm^2 rad/m]; k = 0.25, Omega_c = 0.8245 rad/m (published table)
FRA_AV_CM2 = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}


def fra_by_hand(cls, omega):
    """S(Omega) [m^2/(rad/m)] = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)), A_v in m^2 rad/m."""
    A = FRA_AV_CM2[cls] * 1e-4
    return 0.25 * A * 0.8245**2 / (omega**2 * (omega**2 + 0.8245**2))


def ore_by_hand(A, omega):
    """S(Omega) [m^2/(rad/m)] = A Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))."""
    return A * 0.8246**2 / ((omega**2 + 0.0206**2) * (omega**2 + 0.8246**2))


@pytest.mark.parametrize("cls", sorted(FRA_AV_CM2))
def test_fra_spectra_equal_the_published_formula(cls):
    psd = td.standard_psd(f"fra-{cls}")
    omega = np.array([0.05, 0.3, 0.8245, 1.0, 3.0])  # [rad/m]
    np.testing.assert_allclose(psd.angular(omega), fra_by_hand(cls, omega), rtol=1e-12)
    # per cycle/m: the same variance per band, S(n) = 2 pi S(Omega = 2 pi n)
    n = omega / (2 * math.pi)
    np.testing.assert_allclose(psd(n), 2 * math.pi * fra_by_hand(cls, omega), rtol=1e-12)
    lo, hi = psd.wavenumber_range
    assert 1 / hi == pytest.approx(1.524) and 1 / lo == pytest.approx(304.8)  # 5 ft to 1000 ft


def test_fra_class_6_at_one_radian_per_metre_by_hand():
    # 0.25 * 0.0339e-4 * 0.8245^2 / (1 * (1 + 0.8245^2)) = 3.4298e-7 m^2/(rad/m), worked out on paper
    assert td.standard_psd("fra-6").angular(1.0) == pytest.approx(3.4298e-7, rel=1e-4)
    # better track, smaller spectrum: class 1 (worst) ... class 6 (best)
    levels = [td.standard_psd(f"fra-{c}").angular(0.5) for c in range(1, 7)]
    assert all(a > b for a, b in zip(levels, levels[1:]))


def test_ore_b176_spectra_equal_the_formula_and_the_gensys_table():
    low, high = td.standard_psd("ore-b176-low"), td.standard_psd("ORE-B176-High")
    omega = np.array([0.01, 0.0206, 0.2, 0.8246, 5.0])
    np.testing.assert_allclose(low.angular(omega), ore_by_hand(4.032e-7, omega), rtol=1e-12)
    np.testing.assert_allclose(high.angular(omega), ore_by_hand(1.080e-6, omega), rtol=1e-12)
    # GENSYS TRC_IPSD manual, "ORE B176 high level", PSD_VERT [m^2/(1/m)] at n [1/m] (printed to 5 digits)
    table = {0.0200: 4.0897e-04, 0.1000: 1.0863e-05, 0.2000: 1.2931e-06, 100.00: 2.9605e-17}
    n = np.array(sorted(table))
    np.testing.assert_allclose(high(n), [table[k] for k in n], rtol=1e-4)
    assert high.wavenumber_range is None


def test_unknown_spectrum_and_wrong_types_are_refused():
    with pytest.raises(ValueError, match="name: unknown track spectrum 'fra-7'.*fra-1"):
        td.standard_psd("fra-7")
    with pytest.raises(InputTypeError, match="name"):
        td.standard_psd(6)
    with pytest.raises(ValueError, match="wavenumber_min"):
        td.RandomProfile.standard("ore-b176-low")  # no published band here: the user must give one
    with pytest.raises(ValueError, match="spacing"):
        td.RandomProfile(td.standard_psd("fra-6"), 0.01, 0.5, spacing="octave")


@pytest.mark.parametrize("name", ["fra-4", "ore-b176-high"])
def test_random_profile_variance_equals_the_band_integral_of_the_psd(name):
    psd = td.standard_psd(name)
    lo, hi = psd.wavenumber_range or (1 / 100.0, 1 / 1.0)
    prof = td.RandomProfile.standard(name, lo, hi, n_components=200, seed=1)
    exact, err = quad(psd, lo, hi, limit=400, epsabs=0.0, epsrel=1e-12)
    # each component carries the Gauss-Legendre integral of S over its bin: quadrature error only
    assert prof.variance == pytest.approx(exact, rel=1e-9)
    assert prof.describe()["spectrum"] == name and prof.spacing == "log"
    # a steep spectrum on 50 equal bins in n: the first bin spans a factor 5 in n, where S ~ n^-2 changes 25-fold;
    # the midpoint rule S(n_k) dn is off by more than 10 %, 8-point Gauss-Legendre in the bin by ~4e-6
    lin = td.RandomProfile(psd, lo, hi, n_components=50, seed=1)
    assert lin.variance == pytest.approx(exact, rel=2e-5)
    midpoint = float(np.sum(psd(lin.wavenumber)) * (hi - lo) / 50)
    assert abs(midpoint / exact - 1) > 0.1


def test_sample_mean_square_of_a_fra_profile_matches_the_psd_integral():
    psd = td.standard_psd("fra-6")
    lo, hi = 1 / 50.0, 1 / 1.524  # wavelengths 1.5-50 m: 32 realisations x 1 km average out
    exact = quad(psd, lo, hi, limit=400)[0]
    x = np.arange(0.0, 1000.0, 0.3)  # 5 points per shortest wavelength
    ms = [np.mean(td.RandomProfile(psd, lo, hi, n_components=150, seed=s, spacing="log").irregularity(0, x) ** 2)
          for s in range(32)]
    # the ensemble mean of r^2 is exactly the variance; the spread of the 32 sample means gives the error bar
    mean, sem = np.mean(ms), np.std(ms, ddof=1) / math.sqrt(len(ms))
    assert abs(mean - exact) < 4 * sem + 1e-3 * exact
    assert sem < 0.05 * exact  # and the estimate is tight enough to mean something


def test_cli_spectrum_roughness(capsys):
    from symbogie.app.cli import main

    assert main(["simulate", "mazilu-gheti", "--duration", "0.01", "--roughness", "spectrum:fra-6,seed=2",
                 "--json"]) == 0
    import json

    d = json.loads(capsys.readouterr().out)
    exc = d["excitation"]
    assert exc["spectrum"] == "fra-6" and exc["spacing"] == "log"
    assert exc["wavenumber_band_cycle_per_m"] == pytest.approx([1 / 304.8, 1 / 1.524])
    api = td.RandomProfile.standard("fra-6", seed=2)
    assert exc["rms_m"] == pytest.approx(math.sqrt(api.variance), rel=1e-12)
    for bad, field in (("spectrum:", "needs a name"), ("spectrum:fra-9", "unknown track spectrum"),
                       ("spectrum:ore-b176-low", "wavenumber_min"), ("spectrum:fra-6,nmax=x", "nmax")):
        assert main(["simulate", "mazilu-gheti", "--duration", "0.01", "--roughness", bad]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and field in err, err
