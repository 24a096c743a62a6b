"""What a course needs (issue 22): one damping default, a missing extra as the user's setup, a simulate default
that covers every wheel, the comma form of list flags.

Where there is physics, the check is against independent evidence: the default duration against the
wheels' path over the dip in the simulated histories. The mode labels that tell the modes apart are
checked in tests/analysis/test_modes.py, the one peak count in tests/analysis/test_peaks.py.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from helpers import ROOT, run_cli

import symbogie
from symbogie import presets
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
