"""Reproduce the paper in one call: figures, data, corrected resonances and the audit.

:func:`run` computes, with the paper's printed parameter set
(:func:`symbogie.presets.mazilu_gheti`, V = 60 m/s):

- ``fig2_deflection``: dead-load rail deflection [m] at V = 60 m/s, at V = 0, and
  under a single wheel at V = 60 m/s (paper Fig. 2);
- ``fig3_undamped_frf``: wheel FRFs ``|z_i / r0|`` [m/m] of the undamped track with the
  computed resonances and the paper's printed ones marked (paper Fig. 3), and a zoom on the
  three coupled resonances;
- ``fig4_damped_frf``: damped FRFs of wheels, rail [m/m] and contact forces [N/m]
  (paper Fig. 4), with the damped wheel peaks, and a zoom on the coupled resonances with the
  damped poles (the damping study's at the nominal scale);
- ``root_locus``: coupled poles as all dampings are scaled 0 -> 2, and the damped FRF
  peaks against the scale (:func:`symbogie.analysis.damping.damping_study`);
- ``audit``: :func:`symbogie.analysis.audit.audit` and the FRFs of its candidates;

and writes each as PNG plus CSV or JSON data into ``out_dir``, together with
``resonances.json`` and ``summary.json``. Files are written under temporary names
and renamed only when everything has succeeded.

Nothing here is tuned to the paper's printed resonances: they are shown for
comparison only.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from .output import AtomicFiles, Progress, result_dict

__all__ = ["run", "format_summary", "format_audit", "make_figures", "nominal_poles", "single_wheel", "FREQUENCIES_HZ",
           "POSITIONS_M"]

#: Frequency grid of the FRF figures [Hz].
FREQUENCIES_HZ = np.linspace(1.0, 150.0, 2981)
#: Positions of the deflection figure [m], relative to the leading wheel.
POSITIONS_M = np.linspace(-12.0, 8.0, 801)
#: Resonance search band [Hz].
FMIN_HZ, FMAX_HZ = 5.0, 200.0

STEPS = ("deflection", "undamped FRF", "damped FRF", "damping study", "audit", "figures", "writing")


def _csv_text(header, columns) -> str:
    lines = [",".join(header)]
    for row in zip(*columns):
        lines.append(",".join(repr(float(v)) for v in row))
    return "\n".join(lines) + "\n"


def _frf_columns(r, quantities=("wheel", "rail", "contact_force")):
    header, cols = ["frequency_hz"], [r.frequency_hz]
    for q in quantities:
        a = getattr(r, q)
        for i in range(a.shape[1]):
            header += [f"{q}_{i + 1}_re", f"{q}_{i + 1}_im"]
            cols += [a[:, i].real, a[:, i].imag]
    return header, cols


def single_wheel(model):
    """The model's leading wheel alone (same mass, load, contact stiffness and speed).

    Parameters
    ----------
    model : Model
        Track and vehicle.

    Returns
    -------
    Model
        One wheel, ``axle_spacing = ()``.
    """
    from dataclasses import replace

    v = model.vehicle
    return replace(
        model,
        vehicle=replace(v, wheel_mass=v.masses[0], axle_spacing=(), static_load=v.loads[0]),
    )


def run(out_dir="symbogie-output", progress=True) -> dict:
    """Compute the paper's figures and the audit and write them into ``out_dir``.

    Parameters
    ----------
    out_dir : str or path
        Output directory, created if missing. Existing files of the same names
        are replaced; others are left alone.
    progress : bool or None
        Progress bar on stderr (``None``: only if stderr is a terminal).

    Returns
    -------
    dict
        JSON-ready summary: ``undamped_resonances_hz`` (computed, V = 60 m/s),
        ``paper_resonances_hz`` (printed), ``suppressed``, ``damped_peaks_hz``
        (list over wheels), ``audit`` (the :func:`symbogie.analysis.audit.audit` dict),
        ``files`` (names written) and ``out_dir``.

    Raises
    ------
    ValueError
        If ``out_dir`` is not a writable directory (nothing is written then).
    """
    import matplotlib

    if "matplotlib.pyplot" not in sys.modules:
        matplotlib.use("Agg")  # headless; an interactive session keeps its backend
    import matplotlib.pyplot as plt

    from ..model import presets

    model = presets.mazilu_gheti()
    figures = []
    with AtomicFiles(out_dir) as files, Progress(len(STEPS), progress) as bar:
        try:
            bar.step("deflection")
            curves = _deflection_step(files, model)
            bar.step("undamped FRF")
            res, r0 = _undamped_step(files, model)
            bar.step("damped FRF")
            r1, peaks = _damped_step(files, model)
            bar.step("damping study")
            study = _damping_step(files, model)
            bar.step("audit")
            result, audit_frfs = _audit_step(files, r1)
            bar.step("figures")
            paper = result["printed"]["paper_resonances_hz"]
            figures = make_figures(model, curves, r0, res, paper, r1, peaks, study, result, audit_frfs)
            for name, fig in figures.items():
                fig.savefig(files.path(name), dpi=110, format="png")
            bar.step("writing")
            summary = _summary(model, res, paper, peaks, result, files, out_dir)
            files.write_text("summary.json", json.dumps(summary, indent=1) + "\n")
        finally:
            for fig in dict(figures).values():
                plt.close(fig)
    return summary


def _deflection_step(files, model) -> dict:
    """Fig. 2 data: deflection [m] at V = 60 m/s, V = 0 and under a single wheel; written as CSV."""
    from ..analysis.frf import deflection

    x = POSITIONS_M
    curves = {
        f"3 wheels, V = {model.speed:g} m/s": deflection(model, x),
        "3 wheels, V = 0": deflection(model.with_speed(0.0), x),
        f"single wheel, V = {model.speed:g} m/s": deflection(single_wheel(model), x),
    }
    header = ["x_m", "deflection_V60_m", "deflection_V0_m", "deflection_single_wheel_V60_m"]
    files.write_text("fig2_deflection.csv", _csv_text(header, [x, *curves.values()]))
    return curves


def _undamped_step(files, model):
    """Fig. 3 data: the undamped resonances and wheel FRFs."""
    from ..analysis.frf import frf
    from ..analysis.resonance import resonances

    res = resonances(model, undamped=True, fmax=FMAX_HZ, fmin=FMIN_HZ)
    r0 = frf(model.with_damping_scaled(0.0), FREQUENCIES_HZ)
    files.write_text("fig3_undamped_frf.csv", _csv_text(*_frf_columns(r0, ("wheel",))))
    return res, r0


def _damped_step(files, model):
    """Fig. 4 data: the damped FRFs and the wheel peaks [Hz]."""
    from ..analysis.frf import frf
    from ..analysis.peaks import frf_peaks

    r1 = frf(model, FREQUENCIES_HZ)
    peaks = frf_peaks(FREQUENCIES_HZ, r1.wheel)
    files.write_text("fig4_damped_frf.csv", _csv_text(*_frf_columns(r1)))
    return r1, peaks


def _damping_step(files, model):
    """The damping study, written through the one JSON encoding (:func:`symbogie.app.output.result_dict`)."""
    from ..analysis import damping

    study = damping.damping_study(model, fmax=FMAX_HZ)
    files.write_text("damping_study.json", json.dumps(result_dict(study), indent=1) + "\n")
    return study


def _audit_step(files, r1):
    """The audit and the damped FRFs of its candidates."""
    from ..analysis.audit import audit, candidate_model
    from ..analysis.frf import frf

    result = audit()
    files.write_text("audit.json", json.dumps(result, indent=1) + "\n")
    audit_frfs = {"printed": r1}
    for c in result["candidates"]:
        audit_frfs[f"{c['parameter']} = {c['value']:.6g}"] = frf(
            candidate_model(c["parameter"], c["value"]), FREQUENCIES_HZ
        )
    return result, audit_frfs


def make_figures(model, curves, r0, res, paper, r1, peaks, study, result, audit_frfs, positions_m=None) -> dict:
    """The five figures of :func:`run` by file name, from its computations.

    Parameters
    ----------
    model : Model
        The printed parameter set.
    curves : dict
        Label -> dead-load deflection [m] on :data:`POSITIONS_M`.
    r0, r1 : FRF
        Undamped and damped FRFs.
    res : Resonances
        The undamped resonances.
    paper : sequence of float
        The resonances printed in the paper [Hz].
    peaks : list
        Damped wheel peaks [Hz] per wheel.
    study : DampingStudy
        The damping study (its nominal-scale poles are marked in Fig. 4).
    result : dict
        The audit.
    audit_frfs : dict
        Label -> damped FRF of the audit's candidates.
    positions_m : array_like, optional
        The positions [m] of ``curves``; default :data:`POSITIONS_M`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    from . import plotting

    return {
        "fig2_deflection.png": plotting.deflection_figure(
            POSITIONS_M if positions_m is None else positions_m,
            curves,
            model.vehicle.positions,
            title="Rail deflection under the static loads (paper Fig. 2, printed parameters)",
        ),
        "fig3_undamped_frf.png": plotting.undamped_frf_figure(
            r0,
            res.frequency_hz,
            paper,
            title="Undamped track, V = 60 m/s (paper Fig. 3): computed vs printed resonances",
        ),
        "fig4_damped_frf.png": plotting.damped_frf_figure(
            r1, peaks, title="Damped track, V = 60 m/s (paper Fig. 4)", poles_hz=nominal_poles(study)
        ),
        "root_locus.png": plotting.root_locus_figure(study),
        "audit.png": plotting.audit_figure(result, audit_frfs),
    }


def nominal_poles(study) -> np.ndarray:
    """The poles [Hz] of a damping study at the scale nearest 1 (the nominal damping), lost ones left out.

    Parameters
    ----------
    study : symbogie.analysis.damping.DampingStudy

    Returns
    -------
    complex ndarray
    """
    row = np.asarray(study.poles_hz)[int(np.argmin(np.abs(np.asarray(study.scales) - 1.0)))]
    return row[np.isfinite(row)]


def _summary(model, res, paper, peaks, result, files, out_dir) -> dict:
    return {
        "model": "mazilu-gheti (the paper's printed parameter set)",
        "speed_m_per_s": model.speed,
        "undamped_resonances_hz": [float(v) for v in res.frequency_hz],
        "paper_resonances_hz": list(paper),
        "suppressed": result_dict(res)["suppressed"],
        "damped_peaks_hz": [[float(v) for v in np.atleast_1d(p)] for p in peaks],
        "audit": result,
        "files": sorted([final.name for _, final in files.pending] + ["summary.json"]),
        "out_dir": str(Path(out_dir)),
    }


def format_audit(result: dict) -> str:
    """The audit as a short text table.

    Parameters
    ----------
    result : dict
        The dict of :func:`symbogie.analysis.audit.audit`; frequencies [Hz].

    Returns
    -------
    str
    """
    p = result["printed"]
    lines = [
        "Paper audit (undamped resonances): printed resonances "
        + ", ".join(f"{v:g}" for v in p["paper_resonances_hz"])
        + " Hz; the printed parameters give "
        + ", ".join(f"{v:.2f}" for v in p["resonances_hz"])
        + " Hz"
        + (" (one merged damped peak)" if p["merged_damped_peak"] else " (no single merged damped peak)"),
    ]
    if not result["candidates"]:
        lines.append("  no single printed parameter change gives the printed resonances within 0.2 Hz")
    else:
        lines.append("Single-parameter changes giving the printed resonances within 0.2 Hz:")
        rows = [
            (
                _candidate_label(c),
                ", ".join(f"{v:.2f}" for v in c["resonances_hz"]),
                "yes" if c["merged_damped_peak"] else "no",
                f"{c['parameter']} = {c['value']:.6g}",
            )
            for c in result["candidates"]
        ]
        header = ("change", "undamped resonances [Hz]", "one merged damped peak", "model-file field [SI]")
        widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(4)]
        for r in [header, *rows]:
            lines.append(("  " + "  ".join(str(c).ljust(w) for c, w in zip(r, widths))).rstrip())
    return "\n".join(lines) + "\n"


def _candidate_label(c: dict) -> str:
    """``'ballast stiffness k2 = 70.2 MN/m^2'`` for an audit candidate (layer names, engineering units)."""
    from ..analysis.audit import PARAMETERS
    from ..model import presets
    from .plotting import parameter_label

    return parameter_label(c["parameter"], c["value"], presets.mazilu_gheti_track(), PARAMETERS.get(c["parameter"]))


def format_summary(summary: dict) -> str:
    """The summary table printed by ``symbogie reproduce``.

    Parameters
    ----------
    summary : dict
        The dict returned by :func:`run`; frequencies [Hz].

    Returns
    -------
    str
        Computed vs printed undamped resonances, damped peaks per wheel, the
        audit candidates and the files written.
    """
    lines = [f"symbogie reproduce: {summary['model']}, V = {summary['speed_m_per_s']:g} m/s", ""]
    comp, paper = summary["undamped_resonances_hz"], summary["paper_resonances_hz"]
    lines.append("Undamped wheel resonances [Hz]   computed    printed in the paper")
    for k in range(max(len(comp), len(paper))):
        c = f"{comp[k]:.4f}" if k < len(comp) else "-"
        p = f"{paper[k]:g}" if k < len(paper) else "-"
        lines.append(f"  {k + 1:<30d} {c:>9}    {p:>6}")
    for s in summary["suppressed"]:
        re_, im_ = s["pole_hz"]
        lines.append(f"  not a resonance: pole {re_:.4f}{im_:+.4f}i Hz ({s['reason']})")
    lines.append("")
    lines.append("Damped FRF peaks |z_i/r0| [Hz] (nominal damping)")
    for i, peaks in enumerate(summary["damped_peaks_hz"]):
        lines.append(f"  wheel {i + 1}: " + (", ".join(f"{v:.2f}" for v in peaks) or "none"))
    lines.append("")
    lines.append(format_audit(summary["audit"]).rstrip())
    lines.append("")
    lines.append(f"Wrote {len(summary['files'])} files to {summary['out_dir']}/: " + ", ".join(summary["files"]))
    return "\n".join(lines) + "\n"
