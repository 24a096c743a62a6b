"""What a course needs (issue 22): one damping default, a missing extra as the user's setup, mode labels that
tell the modes apart, one peak count, a simulate default that covers every wheel, the comma form of list flags.

Each check is against independent evidence where there is physics: the phase pattern of a label
against the null vector of ``A`` from a singular value decomposition (not the Newton
eigenvector the label is built from), the peak band against half-power points measured on a
fine FRF grid, the pole found by the search against the pole followed from the undamped
system through the damping scales, the default duration against the wheels' path over the
dip in the simulated histories.
"""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest
from helpers import ROOT, run_cli

import symbogie
from symbogie import presets
from symbogie.analysis.audit import candidate_model, damped_peak_counts
from symbogie.analysis.frf import frf
from symbogie.analysis.modes import mode_label, phase_pattern, wheel_groups
from symbogie.analysis.peaks import PEAK_BAND_WIDTHS, band_peaks, frf_peaks, peak_band, peak_counts
from symbogie.analysis.scan import system_matrix_hz
from symbogie.app import widgets
from symbogie.model.io import resolve_model
from symbogie.model.validate import MissingExtraError, missing_extra

PAPER = presets.mazilu_gheti()


# -- one damping default ---------------------------------------------------------------------------------------
def test_the_api_and_the_command_line_give_the_same_default_the_damped_model(capsys):
    res = symbogie.resonances(PAPER)
    assert res.undamped is False and res.damping_label == "damped"
    rc, out, err = run_cli(capsys, "resonances", "mazilu-gheti", "--json")
    assert rc == 0, err
    assert json.loads(out) == json.loads(json.dumps(res.to_dict()))
    assert json.loads(out)["undamped"] is False
    rc, out, _ = run_cli(capsys, "resonances", "mazilu-gheti")
    assert "Resonances of the damped coupled system" in out and "f [Hz], damped" in out
    # the printed damping widens each pole to a half-width of about 2.4 Hz (notebook 03)
    assert np.all((res.poles_hz.imag > 2.0) & (res.poles_hz.imag < 3.0))


def test_the_undamped_resonances_on_request_and_of_a_model_without_damping():
    und = symbogie.resonances(PAPER, undamped=True)
    bare = symbogie.resonances(PAPER.without_damping())  # no damping to keep: the same search
    assert und.damping_label == bare.damping_label == "undamped"
    np.testing.assert_array_equal(und.poles_hz, bare.poles_hz)
    # the notes' independent computation: 68.5, 70.1, 71.6 Hz; the damped ones lie 0.01-0.03 Hz higher
    np.testing.assert_allclose(und.frequency_hz, [68.5, 70.1, 71.6], atol=0.06)
    shift = symbogie.resonances(PAPER).frequency_hz - und.frequency_hz
    assert np.all((shift > 0.005) & (shift < 0.05)), shift


def test_the_command_line_says_which_system_it_prints(capsys):
    rc, out, _ = run_cli(capsys, "resonances", "mazilu-gheti", "--undamped", "--fmax", "100")
    assert rc == 0 and "Resonances of the undamped coupled system" in out and "f [Hz], undamped" in out


# -- a missing optional extra is the user's setup --------------------------------------------------------------
def _without(module: str, code: str) -> subprocess.CompletedProcess:
    """``code`` run in a fresh interpreter in which ``import module`` fails (``sys.modules[module] = None``)."""
    script = f"import sys\nsys.modules[{module!r}] = None\n" + code
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=300)


def test_simulate_without_scipy_names_the_extra_in_one_line_and_exits_2():
    p = _without("scipy", "from symbogie.app import cli\nsys.exit(cli.main(['simulate', 'mazilu-gheti', "
                          "'--duration', '0.002']))")
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and p.stdout == ""
    assert lines[0].startswith("symbogie: error: ") and "pip install 'symbogie[timedomain]'" in lines[0]
    assert "internal error" not in p.stderr and "missing: scipy" in lines[0]


def test_the_time_domain_api_without_scipy_raises_the_named_missing_extra():
    code = (
        "from symbogie import presets, timedomain as td\n"
        "from symbogie.model.validate import MissingExtraError\n"
        "for call in (lambda: td.simulate(presets.mazilu_gheti(), 0.002),\n"
        "             lambda: td.static_deflection(presets.mazilu_gheti(), [0.0])):\n"
        "    try:\n"
        "        call()\n"
        "    except MissingExtraError as exc:\n"
        "        assert isinstance(exc, ImportError) and isinstance(exc, ValueError) and exc.name == 'scipy'\n"
        "        print(exc)\n"
    )
    p = _without("scipy", code)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 2 and all("pip install 'symbogie[timedomain]'" in line for line in lines)
    assert "symbogie.timedomain.simulate needs" in lines[0] and "static_deflection needs" in lines[1]


@pytest.mark.parametrize(("module", "extra"), [("scipy.sparse", "timedomain"), ("dask", "sweep"), ("xarray", "sweep"),
                                               ("zarr", "sweep"), ("ipywidgets", "notebooks"), ("bqplot", "notebooks")])
def test_every_optional_module_maps_to_its_extra(module, extra):
    err = missing_extra(ModuleNotFoundError(f"No module named {module!r}", name=module), "this")
    assert isinstance(err, MissingExtraError) and f"pip install 'symbogie[{extra}]'" in str(err)
    assert ("symbogie[course]" in str(err)) == (extra in ("timedomain", "notebooks"))


def test_a_command_hit_by_a_missing_module_refuses_for_an_extra_and_reports_a_bug_otherwise(capsys, monkeypatch):
    from symbogie.app.commands import derive

    def needs(name):
        def run(args):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return run

    monkeypatch.setattr(derive, "run", needs("xarray"))
    rc, out, err = run_cli(capsys, "derive", "mazilu-gheti")
    assert rc == 2 and err.count("\n") == 1 and "symbogie derive needs the optional extra 'sweep'" in err
    monkeypatch.setattr(derive, "run", needs("no_such_module_of_any_extra"))
    rc, out, err = run_cli(capsys, "derive", "mazilu-gheti")
    assert rc == 1 and "internal error" in err  # not an extra: a bug


def test_the_course_extra_brings_every_extra_a_notebook_needs():
    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]
    course = " ".join(extras["course"])
    assert "notebooks" in course and "timedomain" in course
    assert "symbogie[notebooks,timedomain]" in course
    assert all("sweep" not in e and "sphinx" not in e for e in extras["course"])  # the core stays light


# -- mode labels -----------------------------------------------------------------------------------------------
def _null_vector(model, pole) -> np.ndarray:
    """The contact forces of the mode at ``pole`` by a singular value decomposition of ``A`` (not Newton's)."""
    A = system_matrix_hz(model, np.array([pole]))[0]
    return np.linalg.svd(A)[2][-1].conj()


def test_the_three_modes_of_the_paper_have_three_phase_patterns_checked_by_an_svd():
    res = symbogie.resonances(PAPER, undamped=True)
    patterns = [lab.split(" (")[0].removeprefix("wheels ") for lab in res.labels]
    assert patterns == ["+ - +", "+ 0 -", "+ + +"]  # three labels, three different modes
    for p, pat in zip(res.poles_hz, patterns):
        assert " ".join(phase_pattern(_null_vector(PAPER.without_damping(), p))) == pat
    for lab, d in zip(res.labels, res.participation):
        shares = [int(s) for s in lab.split("kinetic energy ")[1].split(" %")[0].split("/")]
        assert abs(sum(shares) - 100) <= 2  # rounded percentages of shares that add up to 1
        assert shares == [round(100 * d[f"wheel {i}"]) for i in (1, 2, 3)]
        assert lab.endswith("on track (P2-type)")


def test_two_bogies_give_in_phase_and_anti_phase_pairs_said_to_be_near_degenerate():
    model = resolve_model("two-bogies")
    res = symbogie.resonances(model, undamped=True, fmax=100.0)
    assert wheel_groups(model.vehicle) == [[0, 1, 2], [3, 4, 5]]
    assert len(res.labels) == 6 and len(set(res.labels)) == 6  # every mode told apart
    for k in range(3):
        pair = res.labels[2 * k : 2 * k + 2]
        assert {lab.split(", bogies in ")[1].split(";")[0] for lab in pair} == {"phase", "anti-phase"}
        for lab, other in zip(pair, res.poles_hz[2 * k : 2 * k + 2][::-1]):
            assert f"near-degenerate pair with {other.real:.4f} Hz" in lab
        # the pair splits by less than 1e-3 Hz (test_resonance: two bogies 8 m apart split by < 1e-3 Hz)
        assert abs(res.poles_hz[2 * k] - res.poles_hz[2 * k + 1]) < 1e-3
    for lab, p in zip(res.labels, res.poles_hz):  # the pattern of each bogie, by the SVD
        signs = phase_pattern(_null_vector(model.without_damping(), p))
        assert lab.startswith("wheels " + " ".join(signs[:3]) + " | " + " ".join(signs[3:]))


def test_phase_patterns_and_labels_of_single_bodies():
    assert phase_pattern([1.0, -0.9, 0.8]) == ["+", "-", "+"]
    assert phase_pattern([0.0, 2j, 0.05j, -1j]) == ["0", "+", "0", "-"]  # below 0.1 of the largest: at rest
    assert phase_pattern([1.0, 1j]) == ["+", "~"]  # a quarter period apart
    assert phase_pattern([0.0, 0.0]) == ["0", "0"]
    d = {"frame 1 bounce": 0.5, "frame 2 bounce": 0.5}
    anti = mode_label(d, {"frame 1 bounce": 1.0, "frame 2 bounce": -1.0})
    assert anti == "frame 1 bounce + frame 2 bounce in anti-phase"
    assert mode_label({"wheel 1": 1.0}, {"wheel 1": 1.0}) == "wheel 1 on track (P2-type)"
    body = resolve_model("mazilu-gheti-bogie-body")
    assert wheel_groups(body.vehicle) == [[0, 1, 2], [3, 4, 5]]


# -- one peak count --------------------------------------------------------------------------------------------
def test_the_peak_band_holds_the_half_power_points_measured_on_the_frf():
    """One wheel: its pole's half-power points (measured on a fine grid of the contact-force FRF) lie in the band."""
    from dataclasses import replace

    one = replace(PAPER, vehicle=replace(PAPER.vehicle, axle_spacing=(), wheel_mass=1000.0, static_load=1e5))
    (pole,) = symbogie.resonances(one).poles_hz
    lo, hi = peak_band([pole])
    assert (lo, hi) == pytest.approx((pole.real - 3 * pole.imag, pole.real + 3 * pole.imag), abs=1e-12)
    f = np.linspace(lo, hi, 6001)
    a = np.abs(frf(one, f).contact_force[:, 0])
    above = f[a >= a.max() / np.sqrt(2.0)]
    assert lo < above[0] and above[-1] < hi  # the whole half-power band is inside
    assert peak_counts(f, a, [pole]) == [1]
    # an undamped pole still gets a band: 3 x 0.5 % of its frequency on each side
    u = 70.0 + 0j
    assert peak_band([u]) == pytest.approx((70.0 * (1 - 0.015), 70.0 * (1 + 0.015)))


def test_one_peak_count_for_the_printed_set_and_the_audit_candidates():
    f = np.linspace(20.0, 110.0, 2001)
    printed = symbogie.resonances(PAPER)
    assert peak_counts(f, frf(PAPER, f).wheel, printed.poles_hz) == [1, 2, 1]  # wheel 2 keeps its second peak
    assert damped_peak_counts(PAPER) == [1, 2, 1]
    for c in widgets.AUDIT_CANDIDATES:  # the audit's verdict, shipped with the widgets
        counts = damped_peak_counts(candidate_model(c["parameter"], c["value"]))
        assert all(n == 1 for n in counts) == c["merged_damped_peak"], (c["parameter"], counts)


def test_the_soft_ballast_ripples_far_from_the_poles_are_not_counted_and_all_three_poles_are_found():
    c = next(c for c in widgets.AUDIT_CANDIDATES if c["parameter"] == "support[2].stiffness")
    m = candidate_model(c["parameter"], c["value"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the search's count now agrees with the argument principle
        r = symbogie.resonances(m, fmin=20.0, fmax=110.0)
    poles = np.sort_complex(np.concatenate([r.poles_hz, [s["pole_hz"] for s in r.suppressed]]))
    assert poles.size == 3
    # independent: the three undamped poles followed through the damping scales to the nominal damping
    followed = np.sort_complex(symbogie.damping_study(m, scales=np.linspace(0, 1, 11), fmin=20.0, fmax=110.0,
                                                      n_freq=50).poles_hz[-1])
    np.testing.assert_allclose(poles, followed, atol=1e-6)
    f = np.linspace(20.0, 110.0, 1000)
    wheel = frf(m, f).wheel
    assert any(np.any(pk > 80.0) for pk in frf_peaks(f, wheel))  # the ripples of notebook 03's old count
    lo, hi = peak_band(poles)
    assert hi < 65.0 and lo > 20.0
    assert peak_counts(f, wheel, poles) == [1, 1, 1]
    assert all(np.all((pk >= lo) & (pk <= hi)) for pk in band_peaks(f, wheel, poles))
    assert PEAK_BAND_WIDTHS == 3.0


def test_the_peak_band_refuses_no_poles_and_a_bad_width():
    with pytest.raises(ValueError, match="poles_hz"):
        peak_band([])
    with pytest.raises(ValueError, match="widths"):
        peak_band([70.0 + 1j], widths=0.0)


# -- list flags ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "hint"),
    [
        (["receptance", "mazilu-gheti", "--freq", "10", "20", "30"], "--freq 10,20,30"),
        (["receptance", "mazilu-gheti", "--x", "-3", "1", "2"], "--x -3,1,2"),
        (["deflection", "mazilu-gheti", "--x=0", "1"], "--x 0,1"),
    ],
)
def test_a_list_flag_given_separate_values_is_refused_with_the_comma_form(capsys, args, hint):
    rc, out, err = run_cli(capsys, *args)
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f"symbogie: error: {hint.split()[0]}: takes one comma-separated list") and hint in err


def test_other_unrecognized_arguments_keep_the_parser_message(capsys):
    rc, out, err = run_cli(capsys, "receptance", "mazilu-gheti", "--bogus", "3")
    assert rc == 2 and err == "symbogie: error: unrecognized arguments: --bogus 3\n"


# -- simulate: a default duration that covers every wheel passing the defect ------------------------------------
def test_the_default_duration_covers_every_wheel_over_the_dip_and_the_decay():
    td = pytest.importorskip("symbogie.timedomain")
    from symbogie.timedomain.simulate import SETTLE_TIME_S, default_duration

    dip = td.RailDip(2e-3, 0.3, position=5.0)
    # the paper's bogie: wheelbase 2.10 + 2.25 m, 60 m/s; the last wheel leaves the dip at (5.3 + 4.35) / 60 s
    assert default_duration(PAPER, dip) == pytest.approx((5.3 + 4.35) / 60.0 + SETTLE_TIME_S, rel=1e-12)
    assert default_duration(PAPER, td.Harmonic(0.6, 1e-5)) == 0.1
    assert default_duration(PAPER.with_speed(0.0), dip) == 0.1
    flat = td.WheelFlat(5e-4, 0.05, wheel=1, position=1.0)  # two strikes of the second wheel (a_2 = 2.1 m)
    assert default_duration(PAPER, flat) == pytest.approx((1.0 + 2 * np.pi * 0.46 + 0.05 + 2.1) / 60.0 + 0.05)
    near = td.RailDip(2e-3, 0.3, position=0.5)
    res = td.simulate(PAPER, dt=2e-4, excitation=near, element_length=0.2, margin=5.0, absorber_length=5.0)
    assert res.time[-1] == pytest.approx(default_duration(PAPER, near), abs=2e-4)
    # in the simulated histories every wheel has been over the dip, and is past it before the end
    assert np.all(res.irregularity.max(axis=0) > 1.9e-3)
    tail = res.time > res.time[-1] - SETTLE_TIME_S
    assert np.all(res.irregularity[tail] == 0.0)


def test_simulate_without_duration_runs_the_default_and_an_explicit_short_run_says_so(capsys):
    pytest.importorskip("scipy")
    args = ["simulate", "mazilu-gheti", "--excitation", "dip:depth=1e-3,length=0.3,position=0.5", "--dt", "2e-4",
            "--element", "0.2", "--length", "45"]
    rc, out, err = run_cli(capsys, *args)
    assert rc == 0 and err == "", err
    assert "0.1358 s (the default: every wheel over the defect, plus 0.05 s)" in out and "note:" not in out
    rc, out, err = run_cli(capsys, *args, "--duration", "0.05")
    assert rc == 0 and err == ""
    assert "note: the run stops at 0.05 s, before every wheel has passed the defect (0.08583 s" in out


def test_simulation_figures_keep_their_labels_and_legends_off_the_data():
    td = pytest.importorskip("symbogie.timedomain")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from test_figures import legend_problems, text_overflows

    res = td.simulate(PAPER, 0.1, dt=5e-4, excitation=td.RailDip(2e-3, 0.3, position=0.5), element_length=0.2,
                      margin=5.0, absorber_length=5.0, snapshots=[0.0, 0.05])
    try:
        for quantity in ("contact_force", "wheel_displacement"):
            fig = res.plot(quantity=quantity).figure
            assert text_overflows(fig) == [] and legend_problems(fig) == []
        anim = res.animate()
        anim._func(1)  # the last frame, as the notebook shows it
        assert text_overflows(anim._fig) == []
    finally:
        plt.close("all")
