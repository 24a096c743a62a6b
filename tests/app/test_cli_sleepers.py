"""The command line on discrete supports: receptance --load-at, frf with sidebands, symbogie sleepers, refusals.

Every number the CLI prints is compared with the public API that computes it (the API is checked
independently in tests/analysis); every bad input gives exit status 2, one line on stderr and no file.
"""

import csv
import io as _io
import json
import os

import numpy as np
import pytest

import symbogie
from symbogie import periodic, presets
from symbogie.app import cli

MODEL = presets.ballasted_sleepers()
PAPER = presets.mazilu_gheti()


def run_main(capsys, *args):
    rc = cli.main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def ok(capsys, *args):
    rc, out, err = run_main(capsys, *args)
    assert rc == 0, err
    assert err == ""
    return out


def refused(capsys, tmp_path, *args):
    """Exit 2, one line on stderr naming the problem, and nothing written to ``--output``."""
    target = tmp_path / "out.txt"
    rc, out, err = run_main(capsys, *args, "--output", str(target))
    assert rc == 2, err
    assert out == "" and err.startswith("symbogie: error: ") and err.count("\n") == 1, err
    assert os.listdir(tmp_path) == []
    return err


def complex_of(d):
    a = np.asarray(d, dtype=float)
    return a[..., 0] + 1j * a[..., 1]


def read_csv(text):
    rows = list(csv.reader(_io.StringIO(text)))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


# -- help -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["sleepers", "receptance", "frf"])
def test_help_says_the_values_are_per_support_with_a_spacing(capsys, command):
    out = " ".join(ok(capsys, command, "--help").split())
    assert "per support" in out and "ballasted-sleepers" in out and "--load-at" in out
    for unit in ("[m]", "[m/s]", "[Hz]"):
        assert unit in out


def test_sleepers_is_listed_after_critical(capsys):
    out = ok(capsys, "--help")
    assert out.index("critical") < out.index("sleepers") < out.index("simulate")


# -- receptance ------------------------------------------------------------------------------------
def test_receptance_of_a_discrete_track_with_load_at_matches_the_api(capsys):
    d = json.loads(ok(capsys, "receptance", "ballasted-sleepers", "--freq", "100,950", "--x", "0,0.3,2",
                      "--load-at", "0.3", "--json"))
    G = symbogie.receptance(MODEL.track, [100.0, 950.0], [0.0, 0.3, 2.0], load_position=0.3)
    assert d["spacing_m"] == 0.6 and d["load_position_m"] == 0.3 and d["speed_m_per_s"] == 0.0
    np.testing.assert_array_equal(complex_of(d["receptance"]), np.asarray(G))


def test_receptance_of_a_continuous_track_with_load_at_shifts_the_receivers(capsys):
    header, data = read_csv(ok(capsys, "receptance", "mazilu-gheti", "--freq", "30", "--x", "-1,2.5",
                               "--load-at", "1.5", "--csv"))
    np.testing.assert_array_equal(data[:, 1], [-1.0, 2.5])  # the receivers as given
    G = np.asarray(symbogie.receptance(PAPER, [30.0], [-1.0, 2.5], load_position=1.5))[0]
    np.testing.assert_array_equal(data[:, 2] + 1j * data[:, 3], G)
    plain = ok(capsys, "receptance", "mazilu-gheti", "--freq", "30", "--x", "-2.5", "--csv")
    assert plain.splitlines()[1].split(",")[2:] == ok(capsys, "receptance", "mazilu-gheti", "--freq", "30", "--x",
                                                      "-1", "--load-at", "1.5", "--csv").splitlines()[1].split(",")[2:]


# -- frf -------------------------------------------------------------------------------------------
def test_frf_of_a_discrete_model_writes_the_sidebands(capsys):
    d = json.loads(ok(capsys, "frf", "ballasted-sleepers", "--freq", "40,130", "--harmonics", "2", "--load-at",
                      "0.1", "--json"))
    r = symbogie.frf(MODEL, [40.0, 130.0], load_position=0.1, harmonics=2)
    assert d["sleeper_passing_frequency_hz"] == 100.0 and d["harmonics_used"] == 2
    assert d["sidebands"]["harmonics"] == [-2, -1, 0, 1, 2]
    np.testing.assert_array_equal(complex_of(d["contact_force"]), r.contact_force)
    np.testing.assert_array_equal(complex_of(d["sidebands"]["contact_force"]), r.sidebands.contact_force)
    header, data = read_csv(ok(capsys, "frf", "ballasted-sleepers", "--freq", "40,130", "--harmonics", "2",
                               "--load-at", "0.1", "--csv"))
    j = header.index("contact_force_2_n-1_re")
    np.testing.assert_array_equal(data[:, j] + 1j * data[:, j + 1], r.sidebands.contact_force[:, 1, 1])
    text = ok(capsys, "frf", "ballasted-sleepers", "--freq", "40", "--harmonics", "2")
    assert text.startswith("# discrete supports every 0.6 m, V = 60 m/s: sleeper passing at V/d = 100 Hz")


# -- sleepers --------------------------------------------------------------------------------------
def test_sleepers_json_csv_and_table_match_the_api(capsys):
    d = json.loads(ok(capsys, "sleepers", "ballasted-sleepers", "--speed", "40", "--harmonics", "2", "--json"))
    m = MODEL.with_speed(40.0)
    r = periodic.sleeper_passing(m, harmonics=2)
    disp = periodic.dispersion(m.track, [2.0 * d["pinned_pinned_hz"]])
    assert d["sleeper_passing_frequency_hz"] == pytest.approx(40.0 / 0.6, rel=1e-15)
    assert d["pinned_pinned_hz"] == disp.pinned_pinned_hz
    assert [tuple(b) for b in d["stop_bands_hz"]] == [tuple(b) for b in disp.stop_bands_hz]
    np.testing.assert_array_equal(complex_of(d["contact_force"]), r.contact_force)
    header, data = read_csv(ok(capsys, "sleepers", "ballasted-sleepers", "--speed", "40", "--harmonics", "2",
                               "--csv"))
    np.testing.assert_array_equal(data[:, 0], [-2, -1, 0, 1, 2])
    np.testing.assert_array_equal(data[:, 2] + 1j * data[:, 3], r.contact_force[0])
    lines = ok(capsys, "sleepers", "ballasted-sleepers", "--speed", "40", "--harmonics", "2").splitlines()
    assert "sleeper-passing frequency V/d = 66.6667 Hz" in lines[1]
    row = [ln for ln in lines if ln.startswith("1 ")][0].split()
    assert float(row[2]) == pytest.approx(2.0 * abs(r.contact_force[0, 3]), rel=1e-5)  # 6 digits printed


def test_sleepers_plot_is_a_png(capsys, tmp_path):
    target = tmp_path / "sp.png"
    ok(capsys, "sleepers", "ballasted-sleepers", "--harmonics", "1", "--plot", str(target))
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, field", [
    (("sleepers", "mazilu-gheti"), "MODEL: sleeper passing needs a track on discrete supports"),
    (("sleepers", "ballasted-sleepers", "--harmonics", "0"), "--harmonics: expected 1 <= H <= 16"),
    (("sleepers", "ballasted-sleepers", "--harmonics", "17"), "--harmonics: expected 1 <= H <= 16"),
    (("sleepers", "ballasted-sleepers", "--harmonics", "two"), "--harmonics: expected a whole number"),
    (("sleepers", "ballasted-sleepers", "--speed", "0"), "--speed: sleeper passing needs a moving vehicle"),
    (("sleepers", "ballasted-sleepers", "--speed", "1e5"), "--speed: 100000.0 m/s is beyond the valid range"),
    (("sleepers", "ballasted-sleepers", "--load-at", "nan"), "--load-at: must be finite"),
    (("sleepers", "ballasted-sleepers", "--plot", "f.txt"), "--plot: expected a .png file name"),
    (("receptance", "ballasted-sleepers", "--speed", "30"), "--speed: the receptance of a track on discrete"),
    (("receptance", "ballasted-sleepers", "--freq", "0,10"), "--freq: the receptance of a track on discrete"),
    (("receptance", "ballasted-sleepers", "--load-at", "inf"), "--load-at: must be finite"),
    (("frf", "mazilu-gheti", "--harmonics", "3"), "--harmonics: only a track on discrete supports"),
    (("frf", "ballasted-sleepers", "--harmonics", "-1"), "--harmonics: expected 1 <= H <= 16"),
    (("frf", "ballasted-sleepers", "--speed", "0"), "vehicle.speed: an FRF to moving roughness needs V > 0"),
    (("resonances", "ballasted-sleepers"), "model.track.spacing: resonances are not defined"),
    (("critical", "ballasted-sleepers"), "track.spacing: critical speeds"),
    (("deflection", "ballasted-sleepers"), "track.spacing: this analysis of a continuously supported track"),
    (("sweep-speed", "ballasted-sleepers", "--vmax", "50"), "track.spacing: a speed sweep"),
])
def test_bad_input_on_discrete_supports_is_one_line_and_exit_2(capsys, tmp_path, args, field):
    err = refused(capsys, tmp_path, *args)
    assert err.startswith(f"symbogie: error: {field}"), err
