"""The ``symbogie`` command line end to end.

Every number the CLI prints is compared with the public API that computes it
(the API itself is tested independently elsewhere); every bad input gives exit
status 2, exactly one line on stderr, no traceback and no files.
"""

import csv
import io as _io
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import ROOT, run_cli

from symbogie import deflection, frf, presets, receptance
from symbogie.app import output
from symbogie.model import io

EXAMPLE = ROOT / "examples" / "mazilu_gheti.toml"


def script():
    """The installed console script ``symbogie`` (next to the interpreter, or on PATH)."""
    here = Path(sys.executable).parent / "symbogie"
    found = str(here) if here.exists() else shutil.which("symbogie")
    if not found:
        pytest.fail("console script 'symbogie' is not installed (pip install -e .)")
    return found


def run_script(*args, cwd=None, timeout=120):
    return subprocess.run([script(), *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)





def ok(capsys, *args):
    rc, out, err = run_cli(capsys, *args)
    assert rc == 0, err
    assert err == ""
    return out


def read_csv(text):
    rows = list(csv.reader(_io.StringIO(text)))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def complex_of(d):
    """Complex array from the JSON encoding: ``[re, im]`` pairs in the last axis (docs/conventions.md)."""
    a = np.asarray(d, dtype=float)
    assert a.shape[-1] == 2
    return a[..., 0] + 1j * a[..., 1]


PAPER = presets.mazilu_gheti()


# -- help ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "command, units",
    [
        ("frf", ["[Hz]", "[m/m]", "[N/m]", "[m/s]"]),
        ("deflection", ["[m]", "[m/s]"]),
        ("resonances", ["[Hz]"]),
        ("receptance", ["[Hz]", "[m]", "[m/N]", "[m/s]"]),
        ("derive", ["[rad/s]", "[m/s]"]),
        ("audit", ["[Hz]"]),
        ("reproduce", ["V = 60 m/s"]),
    ],
)
def test_help_of_every_subcommand_gives_units(capsys, command, units):
    rc, out, err = run_cli(capsys, command, "--help")
    assert rc == 0 and err == ""
    assert out.startswith(f"usage: symbogie {command}")
    for u in units:
        assert u in " ".join(out.split()), u
    if command not in ("audit", "reproduce"):
        assert "mazilu-gheti" in out  # MODEL may be a preset, documented


def test_top_level_help(capsys):
    rc, out, _ = run_cli(capsys, "--help")
    assert rc == 0
    for command in ("reproduce", "frf", "deflection", "resonances", "receptance", "derive", "audit"):
        assert command in out


# -- frf ----------------------------------------------------------------------------------------
def test_console_script_frf_json_matches_the_api():
    p = run_script("frf", "mazilu-gheti", "--freq", "0,10,50,68.5,120", "--json")
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    d = json.loads(p.stdout)
    f = np.array([0.0, 10.0, 50.0, 68.5, 120.0])
    r = frf(PAPER, f)
    assert d["frequency_hz"] == f.tolist()
    assert d["n_wheels"] == 3 and d["speed_m_per_s"] == 60.0
    assert d["units"] == {"frequency_hz": "Hz", "wheel": "m/m", "rail": "m/m", "contact_force": "N/m"}
    for q in ("wheel", "rail", "contact_force"):
        np.testing.assert_allclose(complex_of(d[q]), getattr(r, q), rtol=1e-13, atol=0)


def test_frf_csv_of_a_file_matches_the_api(capsys):
    out = ok(capsys, "frf", str(EXAMPLE), "--fmin", "20", "--fmax", "100", "--n", "9", "--csv")
    header, data = read_csv(out)
    f = np.linspace(20, 100, 9)
    r = frf(io.load_model(EXAMPLE), f)
    np.testing.assert_array_equal(data[:, 0], f)
    assert header[:3] == ["frequency_hz", "wheel_1_re", "wheel_1_im"]
    col = {name: data[:, k] for k, name in enumerate(header)}
    for q in ("wheel", "rail", "contact_force"):
        for i in range(3):
            v = col[f"{q}_{i + 1}_re"] + 1j * col[f"{q}_{i + 1}_im"]
            np.testing.assert_allclose(v, getattr(r, q)[:, i], rtol=1e-13, atol=0)


def test_frf_table_prints_magnitudes_to_six_digits(capsys):
    out = ok(capsys, "frf", "mazilu-gheti", "--freq", "68.4,73.9")
    lines = out.splitlines()
    assert lines[0].split()[:2] == ["f", "[Hz]"]
    r = frf(PAPER, [68.4, 73.9])
    for k, line in enumerate(lines[2:]):
        values = np.array([float(v) for v in line.split()])
        expected = np.concatenate([[r.frequency_hz[k]], np.abs(r.wheel[k]), np.abs(r.contact_force[k])])
        np.testing.assert_allclose(values, expected, rtol=6e-6)


def test_frf_default_grid_and_speed_override(capsys):
    d = json.loads(ok(capsys, "frf", "mazilu-gheti", "--json", "--speed", "30"))
    np.testing.assert_array_equal(d["frequency_hz"], np.linspace(1, 200, 400))
    r = frf(PAPER.with_speed(30.0), np.linspace(1, 200, 400))
    np.testing.assert_allclose(complex_of(d["wheel"]), r.wheel, rtol=1e-13)


def test_frf_of_six_wheels_from_the_example(capsys):
    d = json.loads(ok(capsys, "frf", str(ROOT / "examples" / "two_bogies.toml"), "--freq", "70", "--json"))
    r = frf(io.resolve_model("two-bogies"), [70.0])
    assert d["n_wheels"] == 6
    np.testing.assert_allclose(complex_of(d["contact_force"]), r.contact_force, rtol=1e-13)


def test_output_file_is_written_atomically(capsys, tmp_path):
    target = tmp_path / "frf.json"
    rc, out, err = run_cli(capsys, "frf", "mazilu-gheti", "--freq", "50", "--json", "-o", str(target))
    assert rc == 0 and out == "" and err == ""
    assert os.listdir(tmp_path) == ["frf.json"]
    d = json.loads(target.read_text())
    np.testing.assert_allclose(complex_of(d["wheel"]), frf(PAPER, [50.0]).wheel, rtol=1e-13)


# -- deflection -----------------------------------------------------------------------------------
def test_deflection_json_matches_the_api(capsys):
    d = json.loads(ok(capsys, "deflection", "mazilu-gheti", "--x", "-6,-4.35,-2.1,0,1.5", "--json"))
    x = np.array([-6, -4.35, -2.1, 0, 1.5])
    assert d["x_m"] == x.tolist()
    np.testing.assert_allclose(d["deflection_m"], deflection(PAPER, x), rtol=1e-13, atol=0)


def test_deflection_negative_positions_without_equals_sign(capsys):
    d = json.loads(ok(capsys, "deflection", "mazilu-gheti", "--x", "-3", "--speed", "0", "--json"))
    assert d["speed_m_per_s"] == 0.0
    np.testing.assert_allclose(d["deflection_m"], deflection(PAPER.with_speed(0.0), [-3.0]), rtol=1e-13)


def test_deflection_default_grid_csv(capsys):
    header, data = read_csv(ok(capsys, "deflection", "mazilu-gheti", "--csv"))
    assert header == ["x_m", "deflection_m"]
    x = np.linspace(-4.35 - 8, 8, 161)
    np.testing.assert_allclose(data[:, 0], x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(data[:, 1], deflection(PAPER, data[:, 0]), rtol=1e-13, atol=0)


# -- receptance ------------------------------------------------------------------------------------
def test_receptance_json_matches_the_api(capsys):
    d = json.loads(ok(capsys, "receptance", "mazilu-gheti", "--freq", "0,100,403.7", "--x", "-1,0,2", "--json"))
    G = receptance(PAPER, [0, 100, 403.7], [-1, 0, 2])
    assert d["units"] == {"receptance": "m/N"}
    np.testing.assert_allclose(complex_of(d["receptance"]), G, rtol=1e-13, atol=0)


def test_receptance_stationary_csv_is_long_format(capsys):
    header, data = read_csv(
        ok(capsys, "receptance", "mazilu-gheti", "--freq", "20,3000", "--x", "0,1", "--speed", "0", "--csv")
    )
    assert header == ["frequency_hz", "x_m", "receptance_re", "receptance_im"]
    G = receptance(PAPER.track, [20, 3000], [0, 1], speed=0.0)
    np.testing.assert_array_equal(data[:, :2], [[20, 0], [20, 1], [3000, 0], [3000, 1]])
    np.testing.assert_allclose(data[:, 2] + 1j * data[:, 3], G.ravel(), rtol=1e-13)


def test_receptance_table(capsys):
    out = ok(capsys, "receptance", "mazilu-gheti")
    f, x, mag, phase = (float(v) for v in out.splitlines()[2].split())
    G = receptance(PAPER, [100.0], [0.0])[0, 0]
    assert (f, x) == (100.0, 0.0)
    assert mag == pytest.approx(abs(G), rel=6e-6)
    assert phase == pytest.approx(np.degrees(np.angle(G)), rel=6e-6)


# -- derive ----------------------------------------------------------------------------------------
def test_derive_prints_the_symbolic_operator_and_polynomial(capsys):
    import sympy as sp

    from symbogie.symbolic import derive
    from symbogie.symbolic.derivation import D, lam

    out = ok(capsys, "derive", "mazilu-gheti")
    d = derive(PAPER.track)
    L = d.operator.subs(lam, D)
    for i in range(2):
        for j in range(2):
            line = next(ln for ln in out.splitlines() if ln.strip().startswith(f"L{i + 1}{j + 1} = "))
            assert sp.simplify(sp.sympify(line.split(" = ", 1)[1], locals={"D": D, **_syms(d)}) - L[i, j]) == 0
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("P(lambda) = "))
    import re

    text = re.sub(r"\blambda\b", "lam", line.split(" = ", 1)[1])  # 'lambda' is a Python keyword
    P = sp.sympify(text, locals={"lam": lam, **_syms(d)})
    assert sp.expand(P - d.P.as_expr()) == 0
    assert "degree 6 in lambda" in out


def _syms(d):
    return {s.name: s for s in d.P.as_expr().free_symbols | d.operator.free_symbols}


def test_derive_latex_is_the_derivation_latex(capsys):
    from symbogie.symbolic import derive

    out = ok(capsys, "derive", str(ROOT / "examples" / "one_layer.toml"), "--latex")
    assert out == derive(io.resolve_model("mazilu-gheti-one-layer").track).latex() + "\n"


# -- resonances ------------------------------------------------------------------------------------
def test_resonances_json_is_the_api_result(capsys):
    resonance = pytest.importorskip("symbogie.analysis.resonance")
    d = json.loads(ok(capsys, "resonances", "mazilu-gheti", "--undamped", "--json"))
    expected = resonance.resonances(PAPER, undamped=True, fmax=200.0, fmin=5.0).to_dict()
    assert d == json.loads(json.dumps(expected))
    assert len(d["frequency_hz"]) == 3


def test_resonances_table_damped(capsys):
    resonance = pytest.importorskip("symbogie.analysis.resonance")
    out = ok(capsys, "resonances", "mazilu-gheti", "--fmax", "120")
    r = resonance.resonances(PAPER, undamped=False, fmax=120.0, fmin=5.0)
    assert "damped coupled system, 5-120 Hz" in out
    printed = [float(ln) for ln in out.splitlines()[3 : 3 + len(r.frequency_hz)]]
    np.testing.assert_allclose(printed, r.frequency_hz, rtol=0, atol=5e-5)


# -- audit -------------------------------------------------------------------------------------------
STUB_AUDIT = {
    "printed": {
        "parameters": {"vehicle.wheel_mass": 1000.0},
        "resonances_hz": [68.5, 70.1, 71.6],
        "paper_resonances_hz": [43.1, 44.2, 44.9],
        "merged_damped_peak": False,
    },
    "candidates": [
        {"parameter": "vehicle.wheel_mass", "value": 2628.0561, "resonances_hz": [43.09, 44.06, 45.04],
         "merged_damped_peak": False},
        {"parameter": "support[2].stiffness", "value": 7.02e7, "resonances_hz": [43.18, 44.12, 44.96],
         "merged_damped_peak": True},
    ],
}  # fmt: skip


@pytest.fixture
def stub_audit(monkeypatch):
    """The CLI's wiring of audit() is tested on a stand-in (the real one is run once, by reproduce)."""
    audit = pytest.importorskip("symbogie.analysis.audit")
    calls = []

    def fake():
        calls.append(1)
        return json.loads(json.dumps(STUB_AUDIT))

    monkeypatch.setattr(audit, "audit", fake)
    return calls


def test_audit_json_is_exactly_the_api_dict(capsys, stub_audit):
    out = ok(capsys, "audit", "--json")
    assert json.loads(out) == STUB_AUDIT
    assert out == json.dumps(STUB_AUDIT, indent=1) + "\n"
    assert stub_audit == [1]


def test_audit_table_lists_the_candidates(capsys, stub_audit):
    out = ok(capsys, "audit")
    assert "printed parameters give 68.50, 70.10, 71.60 Hz" in out
    # a person reads the layer's name and engineering units; the model-file field comes last, in SI
    line = next(ln for ln in out.splitlines() if "vehicle.wheel_mass" in ln)
    assert line.split() == ["wheel", "mass", "M", "=", "2628", "kg", "43.09,", "44.06,", "45.04", "no",
                            "vehicle.wheel_mass", "=", "2628.06"]
    line = next(ln for ln in out.splitlines() if "support[2].stiffness" in ln)
    assert line.split() == ["ballast", "stiffness", "k2", "=", "70.2", "MN/m^2", "43.18,", "44.12,", "44.96", "yes",
                            "support[2].stiffness", "=", "7.02e+07"]


# -- reproduce ---------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def reproduced(tmp_path_factory):
    pytest.importorskip("symbogie.analysis.resonance")
    pytest.importorskip("symbogie.analysis.audit")
    out = tmp_path_factory.mktemp("repro") / "out"  # does not exist yet: reproduce creates it
    p = run_script("reproduce", "--out", str(out), timeout=300)
    return out, p


EXPECTED_FILES = {
    "fig2_deflection.png", "fig2_deflection.csv",
    "fig3_undamped_frf.png", "fig3_undamped_frf.csv",
    "fig4_damped_frf.png", "fig4_damped_frf.csv",
    "root_locus.png", "damping_study.json",
    "audit.png", "audit.json", "summary.json",
}  # fmt: skip


def test_reproduce_writes_every_file_and_nothing_else(reproduced):
    out, p = reproduced
    assert p.returncode == 0, p.stderr
    # no progress bar when stderr is not a terminal; numerical notes only as one-line warnings
    assert all(line.startswith("symbogie: warning: ") for line in p.stderr.splitlines()), p.stderr
    assert set(os.listdir(out)) == EXPECTED_FILES
    for name in EXPECTED_FILES:
        if name.endswith(".png"):
            assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_reproduce_summary_numbers_are_the_api_numbers(reproduced):
    from symbogie.analysis.damping import damping_study
    from symbogie.analysis.peaks import frf_peaks
    from symbogie.analysis.resonance import resonances
    from symbogie.app.reproduce import FREQUENCIES_HZ

    out, p = reproduced
    s = json.loads((out / "summary.json").read_text())
    res = resonances(PAPER, undamped=True, fmax=200.0, fmin=5.0)
    assert s["undamped_resonances_hz"] == pytest.approx(res.frequency_hz.tolist(), rel=0, abs=1e-9)
    assert s["paper_resonances_hz"] == [43.1, 44.2, 44.9]
    peaks = frf_peaks(FREQUENCIES_HZ, frf(PAPER, FREQUENCIES_HZ).wheel)
    assert len(s["damped_peaks_hz"]) == 3
    for got, want in zip(s["damped_peaks_hz"], peaks):
        assert got == pytest.approx(list(want), rel=0, abs=1e-9)
    assert json.loads((out / "audit.json").read_text()) == s["audit"]
    study = json.loads((out / "damping_study.json").read_text())
    assert study == json.loads(json.dumps(damping_study(PAPER, fmax=200.0).to_dict()))
    # the printed table shows the same numbers
    for f in s["undamped_resonances_hz"]:
        assert f"{f:.4f}" in p.stdout
    for wheel in s["damped_peaks_hz"]:
        for f in wheel:
            assert f"{f:.2f}" in p.stdout
    assert "43.1" in p.stdout and "44.9" in p.stdout


def test_reproduce_audit_is_consistent_with_the_api(reproduced):
    import symbogie.analysis.audit
    from symbogie.analysis.audit import candidate_model
    from symbogie.analysis.resonance import resonances

    fmax = getattr(symbogie.analysis.audit, "VERIFY_FMAX_HZ", 200.0)  # the band the audit verifies in

    out, _ = reproduced
    a = json.loads((out / "audit.json").read_text())
    assert set(a) == {"printed", "candidates"}
    assert set(a["printed"]) == {"parameters", "resonances_hz", "paper_resonances_hz", "merged_damped_peak"}
    assert a["printed"]["paper_resonances_hz"] == [43.1, 44.2, 44.9]
    res = resonances(PAPER, undamped=True, fmax=fmax, fmin=5.0).frequency_hz
    assert a["printed"]["resonances_hz"] == pytest.approx(res.tolist(), rel=0, abs=1e-6)
    for c in a["candidates"]:
        assert set(c) == {"parameter", "value", "resonances_hz", "merged_damped_peak"}
        got = resonances(candidate_model(c["parameter"], c["value"]), undamped=True, fmax=fmax, fmin=5.0)
        assert c["resonances_hz"] == pytest.approx(got.frequency_hz.tolist(), rel=0, abs=1e-6)
    s = json.loads((out / "summary.json").read_text())
    assert s["audit"] == a


def test_reproduce_data_files_are_the_api_curves(reproduced):
    from symbogie.app.reproduce import FREQUENCIES_HZ, POSITIONS_M, single_wheel

    out, _ = reproduced
    header, d = read_csv((out / "fig2_deflection.csv").read_text())
    assert header == ["x_m", "deflection_V60_m", "deflection_V0_m", "deflection_single_wheel_V60_m"]
    np.testing.assert_array_equal(d[:, 0], POSITIONS_M)
    np.testing.assert_allclose(d[:, 1], deflection(PAPER, POSITIONS_M), rtol=1e-13, atol=0)
    np.testing.assert_allclose(d[:, 2], deflection(PAPER.with_speed(0.0), POSITIONS_M), rtol=1e-13, atol=0)
    np.testing.assert_allclose(d[:, 3], deflection(single_wheel(PAPER), POSITIONS_M), rtol=1e-13, atol=0)
    assert single_wheel(PAPER).vehicle.n_wheels == 1
    header, d = read_csv((out / "fig4_damped_frf.csv").read_text())
    r = frf(PAPER, FREQUENCIES_HZ)
    k = header.index("contact_force_2_re")
    np.testing.assert_allclose(d[:, k] + 1j * d[:, k + 1], r.contact_force[:, 1], rtol=1e-13)
    header, d = read_csv((out / "fig3_undamped_frf.csv").read_text())
    r0 = frf(PAPER.with_damping_scaled(0.0), FREQUENCIES_HZ)
    assert len(header) == 7
    np.testing.assert_allclose(d[:, 5] + 1j * d[:, 6], r0.wheel[:, 2], rtol=1e-13)


def test_reproduce_failure_midway_leaves_no_files(capsys, tmp_path, monkeypatch):
    pytest.importorskip("symbogie.analysis.audit")
    import symbogie.analysis.damping

    def boom(*a, **k):
        raise ValueError("damping_study: injected failure")

    monkeypatch.setattr(symbogie.analysis.damping, "damping_study", boom)
    existing = tmp_path / "keep"
    existing.mkdir()
    (existing / "mine.txt").write_text("x")
    for target in (tmp_path / "new", existing):
        rc, out, err = run_cli(capsys, "reproduce", "--out", str(target))
        assert rc == 2 and out == ""
        assert err == "symbogie: error: damping_study: injected failure\n"
    assert not (tmp_path / "new").exists()
    assert os.listdir(existing) == ["mine.txt"]


# -- progress and atomic files -------------------------------------------------------------------------
def test_progress_bar_draws_steps_and_erases_itself():
    buf = _io.StringIO()
    with output.Progress(2, enabled=True, stream=buf, delay=0.0) as bar:
        bar.step("first")
        time.sleep(0.25)
        bar.step("second")
        time.sleep(0.25)
    text = buf.getvalue()
    assert "] 0/2 first" in text and "] 1/2 second" in text and "[############------------]" in text
    assert text.endswith("\r" + " " * 120 + "\r")


def test_progress_is_off_for_non_terminals_and_fast_tasks():
    buf = _io.StringIO()
    with output.Progress(1, stream=buf) as bar:  # StringIO is not a terminal
        bar.step("x")
        time.sleep(0.05)
    assert buf.getvalue() == ""
    with output.Progress(1, enabled=True, stream=buf, delay=5.0) as bar:
        bar.step("quick")
    assert buf.getvalue() == ""


def test_progress_flag_reaches_stderr(capsys, monkeypatch):
    import symbogie.symbolic

    real = symbogie.symbolic.derive

    def slow(chain):  # longer than the bar's 0.5 s delay, whatever SymPy's caches hold
        time.sleep(0.8)
        return real(chain)

    monkeypatch.setattr(symbogie.symbolic, "derive", slow)
    rc, out, err = run_cli(capsys, "derive", "mazilu-gheti-three-layer", "--progress")
    assert rc == 0
    assert "deriving chain SMSMS" in err
    assert err.endswith("\r" + " " * 120 + "\r")  # erased at the end
    rc, out, err = run_cli(capsys, "derive", "mazilu-gheti-three-layer", "--no-progress")
    assert rc == 0 and err == ""


def test_atomic_files_all_or_nothing(tmp_path):
    with output.AtomicFiles(tmp_path / "a") as files:
        files.write_text("one.txt", "1")
        files.write_text("two.txt", "2")
        assert sorted(os.listdir(tmp_path / "a"))[0].startswith(".one.txt.")  # hidden temporaries
    assert sorted(os.listdir(tmp_path / "a")) == ["one.txt", "two.txt"]
    with pytest.raises(RuntimeError):
        with output.AtomicFiles(tmp_path / "b") as files:
            files.write_text("one.txt", "1")
            raise RuntimeError
    assert not (tmp_path / "b").exists()


# -- bad input ----------------------------------------------------------------------------------------
GOOD = EXAMPLE.read_text()


def bad_file(tmp_path, old, new):
    assert old in GOOD
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(old, new, 1))
    return path


BAD_FILES = {
    # name: (old text, new text, regex of the message after "symbogie: error: ")
    "unknown key": (
        "stiffness = 400e6 ",
        "stifness = 400e6 ",
        r"support\[0\]\.stifness: unknown key; did you mean 'stiffness'\?",
    ),
    "wrong type": ("mass = 60.0 ", 'mass = "60" ', r"rail\.mass: expected a number, got '60'"),
    "non-positive": ("stiffness = 400e6 ", "stiffness = -400e6 ", r"support\[0\]\.stiffness: must be > 0, got -4"),
    "non-finite": ("damping = 92.95e3 ", "damping = nan ", r"support\[0\]\.damping: must be finite, got nan"),
    "spacing mismatch": (
        "wheel_mass = 1000.0 ",
        "wheel_mass = [1000.0, 1000.0] ",
        r"vehicle\.wheel_mass: 2 values given but vehicle\.axle_spacing \[2\.1, 2\.25\] describes 3 wheel",
    ),
    "malformed": (
        "[vehicle]",
        "[vehicle",
        r".*bad\.toml: malformed TOML: Expected '\]' at the end of a table declaration \(at line \d+, column 9\)",
    ),
}

MODEL_COMMANDS = ["frf", "deflection", "resonances", "receptance", "derive"]


def assert_one_line_error(rc, out, err, pattern):
    import re

    assert rc == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err
    assert err.startswith("symbogie: error: ")
    assert re.fullmatch(pattern, err[len("symbogie: error: ") : -1]), err


@pytest.mark.parametrize("command", MODEL_COMMANDS)
@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_model_files_for_every_subcommand(capsys, tmp_path, command, case):
    old, new, pattern = BAD_FILES[case]
    if case != "malformed":
        pattern += r".* \(in .*bad\.toml\)"  # the field first, then the file
    path = bad_file(tmp_path, old, new)
    extra = ["-o", str(tmp_path / "out.txt")] if command != "derive" else []
    rc, out, err = run_cli(capsys, command, str(path), *extra)
    assert_one_line_error(rc, out, err, pattern)
    assert os.listdir(tmp_path) == ["bad.toml"]  # no output, no temporary


@pytest.mark.parametrize("command", MODEL_COMMANDS)
def test_missing_model_file_and_unknown_preset(capsys, tmp_path, command):
    rc, out, err = run_cli(capsys, command, str(tmp_path / "missing.toml"))
    assert_one_line_error(rc, out, err, r".*missing\.toml: no such model file")
    rc, out, err = run_cli(capsys, command, "mazilu-geti")
    assert_one_line_error(
        rc, out, err, r"MODEL: no model file or preset named 'mazilu-geti'; did you mean 'mazilu-gheti'\?.*"
    )


BAD_FLAGS = [
    (["frf", "mazilu-gheti", "--speed", "0"], r"vehicle\.speed: an FRF to moving roughness needs V > 0.*got 0\.0"),
    (["frf", "mazilu-gheti", "--speed", "-60"], r"vehicle\.speed: an FRF to moving roughness needs V > 0.*got -60\.0"),
    (["frf", "mazilu-gheti", "--freq", "-5,10"], r"--freq: must be >= 0 \[Hz\], got -5\.0"),
    (["frf", "mazilu-gheti", "--freq=10,-5"], r"--freq: must be >= 0 \[Hz\], got -5\.0"),
    (["frf", "mazilu-gheti", "--fmin", "-1"], r"--fmin: must be >= 0 \[Hz\], got -1\.0"),
    (["frf", "mazilu-gheti", "--fmin", "10", "--fmax", "5"], r"--fmax: must be > --fmin \(10\.0 Hz\), got 5\.0"),
    (["frf", "mazilu-gheti", "--n", "0"], r"--n: must be >= 1, got 0"),
    (["frf", "mazilu-gheti", "--n", "2.5"], r"--n: expected a whole number, got '2\.5'"),
    (["frf", "mazilu-gheti", "--fmax", "inf"], r"--fmax: must be finite, got 'inf'"),
    (
        ["frf", "mazilu-gheti", "--freq", "1,abc"],
        r"--freq: expected comma-separated numbers \[Hz\], got 'abc' in '1,abc'",
    ),
    (["frf", "mazilu-gheti", "--freq", "1,nan"], r"--freq: values must be finite, got 'nan'"),
    (["frf", "mazilu-gheti", "--freq", "1", "--n", "3"], r"--freq: give either --freq or --fmin/--fmax/--n, not both"),
    (["frf", "mazilu-gheti", "--json", "--csv"], r"argument --csv: not allowed with argument --json"),
    (["frf", "mazilu-gheti", "--bogus"], r"unrecognized arguments: --bogus"),
    (["frf"], r"the following arguments are required: MODEL"),
    (["deflection", "mazilu-gheti", "--x", "1,,2"], r"--x: expected comma-separated numbers \[m\], got '1,,2'"),
    (["deflection", "mazilu-gheti", "--speed", "fast"], r"--speed: expected a number, got 'fast'"),
    (["receptance", "mazilu-gheti", "--freq", "-1"], r"--freq: must be >= 0 \[Hz\], got -1\.0"),
    (["receptance", "mazilu-gheti", "--x", "inf"], r"--x: values must be finite, got 'inf'"),
    (["receptance", "mazilu-gheti", "--speed", "inf"], r"--speed: must be finite, got 'inf'"),
    (["resonances", "mazilu-gheti", "--fmin", "0"], r"--fmin: must be > 0 \[Hz\], got 0\.0"),
    (["resonances", "mazilu-gheti", "--fmax", "4"], r"--fmax: must be > --fmin \(5\.0 Hz\), got 4\.0"),
    (["audit", "--csv"], r"unrecognized arguments: --csv"),
    (["frob"], r"argument SUBCOMMAND: invalid choice: 'frob'.*"),
    ([], r"the following arguments are required: SUBCOMMAND"),
]


@pytest.mark.parametrize("args, pattern", BAD_FLAGS, ids=[" ".join(a) or "(none)" for a, _ in BAD_FLAGS])
def test_bad_flags(capsys, tmp_path, args, pattern):
    target = tmp_path / "out.txt"
    extra = ["-o", str(target)] if args and args[0] in ("frf", "deflection", "receptance", "resonances") else []
    rc, out, err = run_cli(capsys, *args, *extra)
    assert_one_line_error(rc, out, err, pattern)
    assert os.listdir(tmp_path) == []


def test_bad_output_targets(capsys, tmp_path):
    (tmp_path / "file").write_text("x")
    rc, out, err = run_cli(capsys, "reproduce", "--out", str(tmp_path / "file"))
    assert_one_line_error(rc, out, err, r"--out: not a directory: '.*file'")
    rc, out, err = run_cli(capsys, "frf", "mazilu-gheti", "-o", str(tmp_path / "nodir" / "x.json"))
    assert_one_line_error(rc, out, err, r"--output: directory '.*nodir' does not exist")
    rc, out, err = run_cli(capsys, "frf", "mazilu-gheti", "-o", str(tmp_path))
    assert_one_line_error(rc, out, err, r"--output: is a directory: '.*'")
    assert os.listdir(tmp_path) == ["file"]


@pytest.mark.parametrize(
    "args, pattern",
    [
        (
            ["frf", "BAD", "--freq", "50"],
            r"symbogie: error: support\[0\]\.stifness: unknown key; did you mean 'stiffness'\?.*",
        ),
        (["frf", "mazilu-gheti", "--speed", "0"], r"symbogie: error: vehicle\.speed: .*"),
        (["reproduce", "--out", "BAD"], r"symbogie: error: --out: not a directory: .*"),
        (["frf", "mazilu-gheti", "--n", "x"], r"symbogie: error: --n: expected a whole number, got 'x'"),
    ],
)
def test_console_script_bad_input_end_to_end(tmp_path, args, pattern):
    import re

    path = bad_file(tmp_path, "stiffness = 400e6 ", "stifness = 400e6 ")
    p = run_script(*[str(path) if a == "BAD" else a for a in args], cwd=tmp_path)
    assert p.returncode == 2
    assert p.stdout == ""
    assert re.fullmatch(pattern + "\n", p.stderr), p.stderr
    assert os.listdir(tmp_path) == ["bad.toml"]


def test_version(capsys):
    import symbogie

    rc, out, err = run_cli(capsys, "--version")
    assert rc == 0 and out == f"symbogie {symbogie.__version__}\n"


def test_format_summary_shows_every_number_it_is_given():
    from symbogie.app.reproduce import format_summary

    summary = {
        "model": "m",
        "speed_m_per_s": 60.0,
        "undamped_resonances_hz": [68.51844, 70.06519],
        "paper_resonances_hz": [43.1, 44.2, 44.9],
        "suppressed": [{"pole_hz": [80.25, 12.5], "reason": "radiation"}],
        "damped_peaks_hz": [[68.4016], [], [69.7748, 73.8671]],
        "audit": STUB_AUDIT,
        "files": ["a.png", "b.csv"],
        "out_dir": "out",
    }
    text = format_summary(summary)
    assert "  1                                68.5184      43.1" in text
    assert "  3                                      -      44.9" in text
    assert "not a resonance: pole 80.2500+12.5000i Hz (radiation)" in text
    assert "wheel 1: 68.40" in text and "wheel 2: none" in text and "wheel 3: 69.77, 73.87" in text
    assert "support[2].stiffness" in text
    assert text.rstrip().endswith("Wrote 2 files to out/: a.png, b.csv")
