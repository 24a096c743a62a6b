"""Robustness (issue 13): no input makes symbogie crash, hang or eat the machine.

- Hypothesis fuzz of model files (every key: wrong types, NaN/inf, zero, negative, 1e-300,
  1e300, huge and empty lists, unicode strings, duplicate tables) and of every flag of the
  computing subcommands: the outcome is a finite result or one clean line with exit status 2;
  no other exception escapes, no file is left behind.
- The five reported cases as regression tests.
- Memory: the streamed paths on grids 100x longer than their chunk stay within a bound set by
  one chunk (tracemalloc).

The documented ranges of the Python API (their edges against mpmath, the refusals, the fuzz of
the functions they guard) are checked in tests/numeric/test_limits.py.
"""

from __future__ import annotations

import json
import math
import os
import re
import tracemalloc

import numpy as np
import pytest
from helpers import FUZZ, ROOT, run_cli
from hypothesis import HealthCheck, assume, event, example, given, settings
from hypothesis import strategies as st

import symbogie
from symbogie.app import args as cli_args
from symbogie.app import cli, output
from symbogie.model import io, presets
from symbogie.numeric import limits

PAPER = presets.mazilu_gheti()


def assert_refusal(rc, out, err, *names):
    """Exit 2, nothing on stdout, exactly one line ``symbogie: error: ...`` naming every one of ``names``."""
    assert rc == 2, err
    assert out == ""
    assert err.startswith("symbogie: error: ") and err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err
    for name in names:
        assert name in err, (name, err)


def all_finite(obj) -> bool:
    if isinstance(obj, dict):
        return all(all_finite(x) for x in obj.values())
    if isinstance(obj, list):
        return all(all_finite(x) for x in obj)
    if isinstance(obj, float):
        return math.isfinite(obj)
    return True


# -- the five reported cases ---------------------------------------------------------------------------
def model_file(tmp_path, source, old, new):
    text = (ROOT / "examples" / source).read_text()
    assert old in text
    path = tmp_path / "m.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    "source, speed, limit", [("one_layer.toml", "1e300", "2599.37"), ("mazilu_gheti.toml", "1e6", "2755.64")]
)
def test_extreme_speed_in_a_model_file_is_refused_with_the_range(capsys, tmp_path, source, speed, limit):
    """Reported: 1e300 m/s gave an OverflowError traceback, 1e6 m/s 'cannot reshape array of size 0'."""
    path = model_file(tmp_path, source, "speed = 60.0", f"speed = {speed}")
    target = tmp_path / "out.json"
    rc, out, err = run_cli(capsys, "frf", path, "--json", "-o", target)
    # the limit is twice the track's critical speed: Kenney's 1299.69 m/s for one layer, 1377.82 m/s here
    assert_refusal(rc, out, err, "vehicle.speed", f"{float(speed)!r}", f"|V| <= {limit} m/s", "m.toml")
    assert sorted(os.listdir(tmp_path)) == ["m.toml"]


def test_the_speed_limit_is_where_the_method_still_holds():
    """Inside the limit the receptance still agrees with mpmath; the issue's 2e4 m/s is beyond it on this track."""
    from symbogie.analysis.reference import compare

    track = PAPER.track
    limit = limits.speed_limit(track)
    assert limits.kenney_critical_speed(track) == pytest.approx((4 * 400e6 * 6.42e6 / 60.0**2) ** 0.25, rel=1e-12)
    assert limit == pytest.approx(2 * symbogie.critical_speeds(track).speed[0], rel=1e-12)  # 2 V_cr, the true one
    for x in (-3.0, 0.0, 3.0):
        assert compare(track, 2000.0, x, speed=limit, dps=30, integral=False)["rel_residue"] < 1e-10
    with pytest.raises(ValueError, match=r"speed: 20000\.0 m/s is beyond the valid range"):
        symbogie.receptance(track, [100.0], [0.0], speed=2e4)


def test_resonance_search_over_1e9_hz_is_refused_with_the_estimate(capsys):
    """Reported: traceback, 'Unable to allocate 149. GiB'."""
    from symbogie.analysis.tolerance import check_resonance_search, resonance_search_bytes

    rc, out, err = run_cli(capsys, "resonances", "mazilu-gheti", "--fmax", "1e9")
    assert_refusal(rc, out, err, "--fmax", "5-1e+09 Hz", "GB of memory", "budget of 256 MiB", "at most")
    estimate = float(re.search(r"needs about ([0-9.e+]+) GB", err).group(1)) * 1e9
    assert estimate == pytest.approx(resonance_search_bytes(PAPER, 5.0, 1e9), rel=1e-2)
    widest = float(re.search(r"at most ([0-9.e+]+) Hz", err).group(1))
    assert resonance_search_bytes(PAPER, 5.0, 5.0 + 0.99 * widest) <= limits.MEMORY_BUDGET_BYTES
    with pytest.raises(ValueError, match=r"fmax: a resonance search over 5-1e\+09 Hz \(3 wheels\) needs about"):
        check_resonance_search(PAPER, 5.0, 1e9)


@pytest.mark.parametrize("name, fmax", [("mazilu-gheti", 200.0), ("two-bogies", 120.0)])
def test_the_resonance_memory_estimate_is_an_upper_bound(name, fmax):
    """The estimate behind the refusal, against the measured peak of a real search (tracemalloc)."""
    from symbogie.analysis.resonance import resonances
    from symbogie.analysis.tolerance import resonance_search_bytes

    model = io.resolve_model(name)
    resonances(model, undamped=True, fmax=20.0, fmin=5.0)  # kernels and caches outside the measurement
    tracemalloc.start()
    try:
        resonances(model, undamped=True, fmax=fmax, fmin=5.0)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    estimate = resonance_search_bytes(model, 5.0, fmax)
    assert peak < estimate < 4 * peak, (peak, estimate)


def test_frf_of_1e8_frequencies_is_refused(capsys, tmp_path):
    """Reported: traceback, 'Unable to allocate 4.47 GiB'."""
    rc, out, err = run_cli(capsys, "frf", "mazilu-gheti", "--n", "100000000", "-o", tmp_path / "f.csv", "--csv")
    assert_refusal(rc, out, err, "--n", "100000000", f"{cli_args.N_MAX}")
    assert os.listdir(tmp_path) == []


def test_undamped_two_bogie_pole_below_the_axis_is_real_not_round_off(capsys):
    """Reported as noise: Im f = -1.8e-8 Hz on two bogies, undamped. It is 60 times its error bound, and
    the mpmath receptance (40 digits, no fast kernel) puts the pole at the same place, so the CLI says so."""
    import mpmath as mp

    from symbogie.analysis.reference import green_from_roots, reference_roots
    from symbogie.analysis.resonance import resonances
    from symbogie.analysis.tolerance import pole_error_hz

    model = io.resolve_model("two-bogies")
    m0 = model.with_damping_scaled(0.0)
    poles = resonances(model, undamped=True).poles_hz
    p = poles[np.argmin(poles.imag)]
    assert p.imag == pytest.approx(-1.838e-8, rel=1e-3)
    assert pole_error_hz(m0, [p])[0] < abs(p.imag) / 30
    # independent: A(f) from the mpmath residue sum on the real axis, one Newton step off the axis
    x, masses, kH = m0.vehicle.positions, m0.vehicle.masses, m0.vehicle.contact_stiffness
    with mp.workdps(30):

        def A(f):
            w = 2 * mp.pi * f
            ref = reference_roots(m0.track, w, m0.speed, 30)
            g = {}
            out = mp.matrix(len(x), len(x))
            for i in range(len(x)):
                for j in range(len(x)):
                    s = round(x[i] - x[j], 9)
                    g.setdefault(s, green_from_roots(ref, mp.mpf(s)))
                    out[i, j] = g[s] + ((1 / mp.mpf(kH) - 1 / (w**2 * masses[i])) if i == j else 0)
            return out

        f, h = mp.mpf(p.real), mp.mpf(p.real) * mp.mpf("1e-9")
        e0, ep, em = mp.eig(A(f))[0], mp.eig(A(f + h))[0], mp.eig(A(f - h))[0]
        steps = []
        for mu in e0:
            d = (min(ep, key=lambda e, mu=mu: abs(e - mu)) - min(em, key=lambda e, mu=mu: abs(e - mu))) / (2 * h)
            steps.append(complex(f - mu / d))
    best = min(steps, key=lambda q: abs(q - p))
    assert abs(best - p) < 1e-3 * abs(p.imag)
    rc, out, err = run_cli(capsys, "resonances", ROOT / "examples" / "two_bogies.toml", "--undamped")
    assert rc == 0
    assert re.search(r"note: pole 68\.51845\d*-1\.84e-08i Hz grows .* error bound \d\.\de-10 Hz", out), out


def test_poles_on_the_axis_within_their_error_are_zero():
    """V = 0, undamped: the poles are real; round-off imaginary parts (1e-16 Hz, either sign) become exactly 0."""
    from symbogie.analysis.resonance import resonances
    from symbogie.analysis.tolerance import pole_error_hz, zero_within_error

    m = PAPER.with_speed(0.0).with_damping_scaled(0.0)
    res = resonances(m, undamped=True)
    np.testing.assert_array_equal(res.poles_hz.imag, 0.0)  # resonances() reports them through zero_within_error
    np.testing.assert_array_equal(res.damping_ratio, 0.0)
    err = pole_error_hz(m, res.poles_hz)
    assert np.all(err > 1e-12) and np.all(err < 1e-8)  # between round-off and the Newton tolerance
    noisy = res.poles_hz.real + 1j * np.array([-1.3e-16, 2.9e-18, -7.2e-16])  # as the search gave them before
    clean = zero_within_error(m, noisy)
    np.testing.assert_array_equal(clean, res.poles_hz.real)
    above = res.poles_hz.real + 1j * 10 * err  # ten times the bound: kept as they are
    np.testing.assert_array_equal(zero_within_error(m, above), above)
    two = io.resolve_model("two-bogies")  # the growing pole, 60x beyond its bound, stays
    r2 = resonances(two, undamped=True)
    assert np.count_nonzero(r2.poles_hz.imag < 0) == 1 and np.count_nonzero(r2.damping_ratio < 0) == 1


# -- fuzz: model files ----------------------------------------------------------------------------------------
BASE = [
    ("[rail]", {"bending_stiffness": "6.42e6", "mass": "60.0"}),
    ("[[support]]", {"kind": '"spring"', "stiffness": "400e6", "damping": "92.95e3"}),
    ("[[support]]", {"kind": '"mass"', "mass": "129.0"}),
    ("[[support]]", {"kind": '"spring"', "stiffness": "400e6", "damping": "92.95e3"}),
    (
        "[vehicle]",
        {
            "speed": "60.0",
            "wheel_mass": "1000.0",
            "axle_spacing": "[2.10, 2.25]",
            "static_load": "100e3",
            "contact_stiffness": "1.5e9",
        },
    ),
]
BOGIE = (
    "[[vehicle.bogie]]",
    {
        "wheels": "[0, 1, 2]",
        "frame_mass": "3000.0",
        "frame_pitch_inertia": "4000.0",
        "primary_stiffness": "1.5e6",
        "primary_damping": "2.0e4",
    },
)


def extra_keys(header: str, keys: dict) -> list:
    """The optional keys of a section that the base file leaves out (every key gets fuzzed)."""
    if header == "[rail]":
        return ["kind", "shear_stiffness", "rotary_inertia", "axial_force"]
    if header == "[[support]]":
        return ["name", "shear_stiffness"] if keys.get("kind") == '"spring"' else ["name", "bending_stiffness"]
    if header == "[vehicle]":
        return ["bogie", "body"]
    return []


WEIRD = [
    "nan", "inf", "-inf", "+nan", "0", "0.0", "-0.0", "-1.0", "-400e6", "1e-300", "1e300", "-1e300",
    "5e-324", "1.7976931348623157e308", "[]", "[1.0, 2.0]", "[[1.0]]", "[" + ", ".join(["1.0"] * 5000) + "]",
    '""', '"60"', '"ünïcødé ✓ 🚆"', '"\\u0000"', "true", "{ a = 1 }", "1979-05-27T07:32:00Z", "0x10",
    "1_000.5", '"timoshenko"', '"spring"', '"mass"', "[0, 0, 1]", "[0, 1, 2, 3]", "12", "2.5e3",
]  # fmt: skip


def render(sections) -> str:
    lines = []
    for header, keys in sections:
        lines.append(header)
        lines += [f"{k} = {val}" for k, val in keys.items()]
        lines.append("")
    return "\n".join(lines)


@st.composite
def mutated_model(draw):
    sections = [(h, dict(k)) for h, k in BASE]
    if draw(st.booleans()):
        sections.append((BOGIE[0], dict(BOGIE[1])))
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "value", "delete", "unknown", "duplicate", "layers"]))
        i = draw(st.integers(0, len(sections) - 1))
        keys = sections[i][1]
        if kind == "value":
            key = draw(st.sampled_from(sorted(keys) + extra_keys(sections[i][0], keys)))
            keys[key] = draw(st.sampled_from(WEIRD))
        elif kind == "delete" and keys:
            del keys[draw(st.sampled_from(sorted(keys)))]
        elif kind == "unknown":
            keys[draw(st.sampled_from(["stifness", "Speed", "ü", "mass2"]))] = "1.0"
        elif kind == "duplicate":
            sections.insert(i + 1, (sections[i][0] if sections[i][0] != "[[support]]" else "[rail]", dict(keys)))
        else:  # empty or huge support chain
            n = draw(st.sampled_from([0, 2, 40, 400]))
            springs = [("[[support]]", {"kind": '"spring"', "stiffness": "400e6"})]
            chain = (springs + [("[[support]]", {"kind": '"mass"', "mass": "129.0"})]) * (n // 2) + springs
            sections = [sections[0]] + (chain if n else []) + [s for s in sections if s[0] != "[[support]]"][1:]
    return render(sections)


GOOD_TEXT = render(BASE)


@FUZZ
@given(text=mutated_model())
@example(text=GOOD_TEXT)
@example(text=GOOD_TEXT.replace("speed = 60.0", "speed = 1e300"))
@example(text=GOOD_TEXT.replace("speed = 60.0", "speed = 1e-300"))
@example(text=GOOD_TEXT.replace("mass = 60.0", "mass = 1e-300"))
@example(text=GOOD_TEXT.replace("stiffness = 400e6", "stiffness = 1e300", 1))
@example(text=GOOD_TEXT.replace("[vehicle]", "[rail]\nmass = 1.0\n[vehicle]"))
@example(text=GOOD_TEXT.replace("axle_spacing = [2.10, 2.25]", "axle_spacing = [" + ", ".join(["2.0"] * 40) + "]"))
@example(text=GOOD_TEXT.replace("wheel_mass = 1000.0", 'wheel_mass = "ünïcødé"'))
def test_fuzzed_model_files_give_a_result_or_one_clean_line(capsys, tmp_path_factory, text):
    d = tmp_path_factory.mktemp("fuzz")
    path = d / "m.toml"
    path.write_text(text, encoding="utf-8")
    try:  # the loader refuses with ValueError (TypeError for a wrong type), nothing else
        io.load_model(path)
    except (ValueError, TypeError) as exc:
        assert str(exc)
    target = d / "out.json"
    rc, out, err = run_cli(capsys, "frf", path, "--freq", "50,70", "--json", "-o", target)
    if rc == 0:
        result = json.loads(target.read_text())
        assert all_finite(result) and len(result["frequency_hz"]) == 2
        assert sorted(os.listdir(d)) == ["m.toml", "out.json"]
        model = io.load_model(path)  # accepted: the model is inside every documented range
        assert limits.check_model_ranges(model) is model
        a = np.asarray(result["contact_force"])
        api = symbogie.frf(model, [50.0, 70.0]).contact_force
        np.testing.assert_allclose(a[..., 0] + 1j * a[..., 1], api, rtol=1e-12, atol=0)
    else:
        assert_refusal(rc, out, err)
        assert re.match(r"symbogie: error: \S+", err)
        assert sorted(os.listdir(d)) == ["m.toml"]


# -- fuzz: flags ---------------------------------------------------------------------------------------------------
NUMBERS = ["0", "-0", "1", "-1", "2.5", "1e-300", "-1e-300", "1e300", "nan", "inf", "-inf", "abc", "", "ü", "1e4"]
LISTS = NUMBERS + ["1,2", "1,,2", ",", "-5,10", "0,100,403.7", "1e300,1", "1," * 300 + "1", "1;2", "1 2"]
FLAGS = {
    "frf": {"--fmin": NUMBERS, "--fmax": NUMBERS + ["200", "1e9"], "--n": ["1", "2", "0", "-3", "2.5", "x", "400",
            "100000000", "1e3"], "--freq": LISTS, "--speed": NUMBERS + ["60", "2599", "2600"]},
    "deflection": {"--x": LISTS + ["1e4", "-1e4", "10001"], "--speed": NUMBERS + ["60", "-60", "1299.685"]},
    "receptance": {"--freq": LISTS, "--x": LISTS, "--speed": NUMBERS + ["60", "2599"]},
}  # fmt: skip
MODELS = ["mazilu-gheti", "mazilu-gheti-one-layer", "two-bogies", "nonexistent", "examples/one_layer.toml"]


@st.composite
def command_line(draw):
    cmd = draw(st.sampled_from(sorted(FLAGS)))
    args = [cmd, draw(st.sampled_from(MODELS))]
    for flag, values in FLAGS[cmd].items():
        if draw(st.booleans()):
            args += [flag, draw(st.sampled_from(values))]
    args += draw(st.sampled_from([[], ["--json"], ["--csv"], ["--json", "--csv"], ["--bogus"]]))
    return args


@FUZZ
@given(args=command_line())
@example(args=["frf", "mazilu-gheti", "--fmax", "1e4", "--n", "3"])
@example(args=["frf", "mazilu-gheti", "--speed", "1e-300", "--freq", "50"])
@example(args=["deflection", "mazilu-gheti-one-layer", "--speed", "1299.685"])
@example(args=["deflection", "mazilu-gheti", "--x", "1e4,-1e4", "--json"])
@example(args=["receptance", "two-bogies", "--freq", "0", "--x", "-1e-300", "--speed", "-0"])
@example(args=["receptance", "mazilu-gheti", "--speed", "1e-300", "--freq", "1e4", "--csv"])
def test_fuzzed_flags_give_a_result_or_one_clean_line(capsys, tmp_path_factory, args):
    d = tmp_path_factory.mktemp("flags")
    target = d / "out"
    rc, out, err = run_cli(capsys, *[str(ROOT / a) if a.startswith("examples/") else a for a in args], "-o", target)
    if rc == 0:
        text = target.read_text()
        if "--json" in args:
            assert all_finite(json.loads(text))
        else:
            assert not re.search(r"\b(nan|inf)\b", text, re.I), text[:300]
        assert os.listdir(d) == ["out"]
    else:
        assert_refusal(rc, out, err)
        assert os.listdir(d) == []


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    fmin=st.sampled_from(["5", "0", "-1", "1e-300", "60", "abc", "nan"]),
    fmax=st.sampled_from(["80", "4", "1e9", "1e300", "inf", "2e4"]),
    speed=st.sampled_from([None, "0", "-60", "1e300", "1e-300"]),
    undamped=st.booleans(),
)
@example(fmin="5", fmax="1e9", speed=None, undamped=True)
def test_fuzzed_resonance_flags(capsys, fmin, fmax, speed, undamped):
    args = ["resonances", "mazilu-gheti", "--fmin", fmin, "--fmax", fmax, "--json"]
    args += (["--speed", speed] if speed else []) + (["--undamped"] if undamped else [])
    rc, out, err = run_cli(capsys, *args)
    if rc == 0:
        assert all_finite(json.loads(out))
    else:
        assert_refusal(rc, out, err)


# -- the last resort -----------------------------------------------------------------------------------------
def test_an_unexpected_exception_is_one_line_saying_it_is_a_bug(capsys, monkeypatch, tmp_path):
    import symbogie.analysis.frf as frf_module

    def boom(*a, **k):
        raise ZeroDivisionError("injected")

    monkeypatch.setattr(frf_module, "deflection", boom)
    rc, out, err = run_cli(capsys, "deflection", "mazilu-gheti", "-o", tmp_path / "w.csv", "--csv")
    assert rc == 1 and out == "" and err.count("\n") == 1
    assert err.startswith(f"symbogie: internal error (a bug in symbogie {symbogie.__version__}")
    assert "ZeroDivisionError: injected" in err and "report it to the symbogie issue tracker" in err
    assert "--debug" in err and "Traceback" not in err
    assert os.listdir(tmp_path) == []
    rc, out, err = run_cli(capsys, "--debug", "deflection", "mazilu-gheti")
    assert rc == 1 and "Traceback (most recent call last)" in err and "ZeroDivisionError: injected" in err
    assert err.splitlines()[-1].startswith("symbogie: internal error")


# -- memory: the chunked paths ------------------------------------------------------------------------------------
def peak_bytes(capsys, *args) -> int:
    tracemalloc.start()
    try:
        rc = cli.main([str(a) for a in args])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    out, err = capsys.readouterr()
    assert rc == 0, err
    return peak


@pytest.mark.parametrize(
    "command",
    [
        ["frf", "mazilu-gheti", "--fmin", "1", "--fmax", "300", "--csv"],
        ["frf", "mazilu-gheti", "--fmin", "1", "--fmax", "300", "--json"],
        ["frf", "mazilu-gheti", "--fmin", "1", "--fmax", "300"],
    ],
    ids=["csv", "json", "table"],
)
def test_frf_on_a_grid_100x_the_chunk_stays_within_one_chunk_budget(capsys, monkeypatch, tmp_path, command):
    chunk = 40
    monkeypatch.setattr(cli_args, "CHUNK_ROWS", chunk)
    monkeypatch.setattr(output, "SPOOL_BYTES", 64 * 1024)  # the JSON buffers spill to disk early
    cli.main([*command, "--n", "4", "-o", tmp_path / "warm"])  # imports and kernels outside the measurement
    capsys.readouterr()
    small = peak_bytes(capsys, *command, "--n", str(chunk), "-o", tmp_path / "small")
    large = peak_bytes(capsys, *command, "--n", str(100 * chunk), "-o", tmp_path / "large")
    size = (tmp_path / "large").stat().st_size
    assert size > 50 * (tmp_path / "small").stat().st_size
    spools = 4 * output.SPOOL_BYTES if "--json" in command else 0  # one buffer per JSON grid key, then disk
    # 100x the rows, not 100x the memory: what grows is bookkeeping of 2 kB per chunk at most (caches of the
    # kernels' parameter tuples) and the JSON buffers, never the rows
    assert large - small < 2_000 * 100 + 1.3 * spools, (small, large)
    assert large - small < 0.25 * size, (small, large, size)


def test_deflection_and_receptance_stream_too(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr(cli_args, "CHUNK_ROWS", 20)
    monkeypatch.setattr(cli_args, "CHUNK_ELEMENTS", 40)
    xs = ",".join(repr(float(x)) for x in np.linspace(-20, 20, 2000))
    d = json.loads(_out(capsys, tmp_path, "deflection", "mazilu-gheti", "--x", xs, "--json"))
    np.testing.assert_allclose(d["deflection_m"], symbogie.deflection(PAPER, d["x_m"]), rtol=1e-13, atol=0)
    fs = ",".join(str(f) for f in range(1, 201))
    d = json.loads(_out(capsys, tmp_path, "receptance", "mazilu-gheti", "--freq", fs, "--x", "-2,0,2", "--json"))
    G = symbogie.receptance(PAPER, np.arange(1, 201), [-2, 0, 2])
    a = np.asarray(d["receptance"])
    np.testing.assert_allclose(a[..., 0] + 1j * a[..., 1], G, rtol=1e-13, atol=0)
    peak = peak_bytes(capsys, "deflection", "mazilu-gheti", "--x", xs, "--csv", "-o", tmp_path / "w.csv")
    assert peak < 2_000_000


def _out(capsys, tmp_path, *args):
    target = tmp_path / "o.json"
    rc = cli.main([*args, "-o", str(target)])
    assert rc == 0, capsys.readouterr().err
    return target.read_text()


def test_chunked_grid_is_numpy_linspace():
    for fmin, fmax, n, rows in [(1.0, 200.0, 400, 7), (20.0, 100.0, 9, 4), (0.0, 1e4, 100001, 8192), (3.0, 4.0, 1, 5)]:
        got = np.concatenate(list(cli_args.grid_chunks(fmin, fmax, n, rows)))
        np.testing.assert_array_equal(got, np.linspace(fmin, fmax, n))


def test_streamed_json_is_the_result_dict(capsys, monkeypatch, tmp_path):
    """Issue 14 round trip: the chunked ``--json`` equals the single encoding of the whole result."""
    monkeypatch.setattr(cli_args, "CHUNK_ROWS", 7)
    d = json.loads(_out(capsys, tmp_path, "frf", "two-bogies", "--fmin", "10", "--fmax", "120", "--n", "50", "--json"))
    whole = json.loads(
        json.dumps(output.result_dict(symbogie.frf(io.resolve_model("two-bogies"), np.linspace(10, 120, 50))))
    )
    assert d.keys() == {"speed_m_per_s", *whole} and d["speed_m_per_s"] == 60.0
    for key, value in whole.items():
        if key in ("wheel", "rail", "contact_force"):  # chunks continue the roots from other anchors: round-off
            np.testing.assert_allclose(d[key], value, rtol=1e-12, atol=1e-12 * np.max(np.abs(value)))
        else:
            assert d[key] == value, key
    assert np.asarray(d["wheel"]).shape == (50, 6, 2)  # [re, im] pairs, grid as an array


def test_one_complex_encoding():
    assert output.jsonable(1 + 2j) == [1.0, 2.0]
    assert output.jsonable(np.complex128(3 - 1j)) == [3.0, -1.0]
    assert output.jsonable(np.array([[1 + 1j, 2]])) == [[[1.0, 1.0], [2.0, 0.0]]]
    assert output.jsonable({"p": [np.complex64(0.5j)]}) == {"p": [[0.0, 0.5]]}
    assert output.jsonable(np.arange(3.0)) == [0.0, 1.0, 2.0]
    from symbogie.numeric import results

    sample = {"g": symbogie.receptance(PAPER, [10.0, 20.0], [0.0]), "p": [1j, np.float32(2)], "n": None}
    assert output.jsonable(sample) == results.jsonable(sample)  # one encoder, below the app floor
    assert output.result_dict(symbogie.frf(PAPER, [50.0])) == symbogie.frf(PAPER, [50.0]).to_dict()


# -- fuzz: the flags of simulate, critical, sweep-speed and sweep ------------------------------------------------
SMALL = ["0", "-1", "1e-300", "1e300", "nan", "inf", "abc", "", "ü"]
OTHER_FLAGS = {
    "simulate": {
        "--duration": SMALL + ["0.002", "1e4"], "--dt": SMALL + ["1e-4", "5e-4", "1e-9"],
        "--element": SMALL + ["0.1", "0.2", "1e-5"], "--length": SMALL + ["30", "1e7"],
        "--speed": SMALL + ["30", "-30", "0"], "--contact": ["linear", "hertz", "bogus", ""],
        "--excitation": ["harmonic:wavelength=0.5,amplitude=1e-5", "harmonic:wavelength=0,amplitude=1",
                         "dip:depth=1e-3,length=0.5", "dip:depth=nan,length=1", "flat:depth=1e-4,length=0.05",
                         "flat:depth=1,length=1e9", "psd:a=1e-9,n0=0.1,nmin=0.1,nmax=10,components=20,seed=1",
                         "spectrum:nonexistent", "profile:/nonexistent.csv", "bogus:x=1", "harmonic:", "ü"],
    },
    "critical": {"--plot": ["c.png", "c.txt", "", "sub/none/c.png"]},
    "sweep-speed": {
        "--vmin": SMALL + ["0", "100", "-300"], "--vmax": SMALL + ["300", "2755", "1e4"],
        "--n": ["1", "2", "5", "0", "-3", "2.5", "x", "100000000"], "--fmax": SMALL + ["200", "1e9"],
        "--resonances": None, "--plot": ["s.png", "s.txt"],
    },
}  # fmt: skip
CHEAP = {"simulate": ["--duration", "0.002"], "sweep-speed": ["--n", "3"], "critical": []}


@st.composite
def other_command_line(draw):
    cmd = draw(st.sampled_from(sorted(OTHER_FLAGS)))
    args = [cmd, draw(st.sampled_from(MODELS))]
    if cmd in ("simulate", "sweep-speed") and draw(st.booleans()):
        args += CHEAP[cmd]  # most runs stay short; the flags below may still override them
    for flag, values in OTHER_FLAGS[cmd].items():
        if draw(st.booleans()):
            args += [flag] if values is None else [flag, draw(st.sampled_from(values))]
    if cmd == "simulate" and draw(st.booleans()):
        args += ["--out", "dir"]
    args += draw(st.sampled_from([[], ["--json"], ["--csv"], ["--bogus"]] if cmd != "critical" else [[], ["--json"]]))
    return args


def _within(d, args):
    """The command line with its file names placed inside ``d``."""
    out = []
    for i, a in enumerate(args):
        prev = args[i - 1] if i else ""
        if a.startswith("examples/"):
            a = str(ROOT / a)
        elif prev in ("--plot", "--out") and a:
            a = str(d / a)
        out.append(a)
    return out


def _cost(args) -> float:
    """Simulated steps x elements of a simulate command line (defaults as the CLI's): skip the long valid runs."""
    def num(flag, default):
        try:
            v = float(args[args.index(flag) + 1]) if flag in args else default
        except (ValueError, IndexError):
            return default
        return v if math.isfinite(v) and v > 0 else default

    steps = num("--duration", _default_duration(args)) / num("--dt", 1e-4)
    return steps * num("--length", 50.0) / num("--element", 0.1)


def _default_duration(args) -> float:
    """The CLI's default --duration of a simulate command line (every wheel over the defect), 0.1 s if unknown."""
    from symbogie.app.commands.simulate import parse_excitation
    from symbogie.model.io import resolve_model
    from symbogie.timedomain.simulate import default_duration

    try:
        model = resolve_model(str(ROOT / args[1]) if args[1].startswith("examples/") else args[1])
        if "--speed" in args:
            model = model.with_speed(abs(float(args[args.index("--speed") + 1])))
        spec = args[args.index("--excitation") + 1] if "--excitation" in args else None
        return default_duration(model, parse_excitation(spec, model.vehicle.n_wheels))
    except (ValueError, IndexError, OSError):
        return 0.1


@FUZZ
@given(args=other_command_line())
@example(args=["simulate", "mazilu-gheti", "--duration", "0.002", "--dt", "1e-300"])
@example(args=["simulate", "mazilu-gheti", "--duration", "0.002", "--contact", "hertz", "--out", "dir", "--json"])
@example(args=["simulate", "mazilu-gheti-one-layer", "--duration", "0.002", "--excitation", "dip:depth=1e-3,length=1"])
@example(args=["simulate", "two-bogies", "--duration", "0.002", "--speed", "1e300", "--out", "dir"])
@example(args=["simulate", "mazilu-gheti", "--duration", "0.002", "--excitation", "flat:depth=1,length=1e9"])
@example(args=["sweep-speed", "mazilu-gheti", "--vmax", "1e4", "--n", "3"])
@example(args=["sweep-speed", "mazilu-gheti-one-layer", "--vmin", "300", "--vmax", "100", "--json"])
@example(args=["sweep-speed", "mazilu-gheti", "--n", "100000000", "--vmax", "300"])
@example(args=["critical", "nonexistent", "--plot", "c.png"])
@example(args=["critical", "examples/one_layer.toml", "--plot", "sub/none/c.png", "--json"])
def test_fuzzed_flags_of_the_other_commands_give_a_result_or_one_clean_line(capsys, tmp_path_factory, args):
    assume(not (args[0] == "simulate" and _cost(args) > 2e6))  # a valid but long run (long refusals are pinned)
    d = tmp_path_factory.mktemp("other")
    rc, out, err = run_cli(capsys, *_within(d, args), "-o", d / "out")
    event(f"{args[0]}: {'result' if rc == 0 else 'refusal'}")  # --hypothesis-show-statistics shows the mix
    if rc == 0:
        text = (d / "out").read_text()
        if "--json" in args:
            assert all_finite(json.loads(text))
        else:
            assert not re.search(r"\b(nan|inf)\b", text, re.I), text[:300]
    else:
        assert_refusal(rc, out, err)
        assert os.listdir(d) == [], os.listdir(d)  # nothing written, not even the --out directory


SWEEP_FLAGS = {
    "--workers": ["1", "2", "0", "-1", "abc", "1e3", "1000000", ""],
    "--write": ["driver", "workers", "bogus"],
    "--scheduler": ["abc", "", "local-cluster-not"],
    "--out": ["r.zarr", "", "sub/none/r.zarr", "exists.txt"],
}


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(flags=st.fixed_dictionaries({}, optional={k: st.sampled_from(v) for k, v in SWEEP_FLAGS.items()}))
@example(flags={"--workers": "1000000", "--out": "r.zarr"})
@example(flags={"--out": "exists.txt"})
def test_fuzzed_sweep_flags_give_a_store_or_one_clean_line(capsys, tmp_path_factory, flags):
    pytest.importorskip("zarr")
    d = tmp_path_factory.mktemp("sweep")
    study = d / "study.toml"
    study.write_text(
        'model = "mazilu-gheti"\nchunk_size = 2\n[outputs]\nfrequency_hz = { start = 10.0, stop = 200.0, num = 20 }\n'
        'quantities = ["peak_deflection"]\n[[vary]]\nparameter = "pad.stiffness"\nvalues = [200e6, 400e6]\n'
    )
    (d / "exists.txt").write_text("not a store\n")
    before = sorted(os.listdir(d))
    args = ["sweep", study]
    for flag, value in flags.items():
        args += [flag, str(d / value) if flag == "--out" and value else value]
    if "--out" not in flags:
        args += ["--out", d / "r.zarr"]
    rc, out, err = run_cli(capsys, *args)
    if rc == 0:
        store = flags.get("--out") or "r.zarr"
        assert (d / store).is_dir() and "complete" in out, out
    else:
        assert_refusal(rc, out, err)
        assert sorted(os.listdir(d)) == before, os.listdir(d)
        assert (d / "exists.txt").read_text() == "not a store\n"
