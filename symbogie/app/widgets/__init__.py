"""The logic behind notebook ``03_resonances_merge``: plain functions, then a thin ipywidgets app.

A student moves sliders (damping scale, speed, number of wheels, axle
spacings), picks a quantity (wheel, rail or contact force) and a parameter set
(the paper's printed set or one of the audit's candidate sets), and sees the
FRF of every wheel and the poles of the coupled wheel-track system in the
complex frequency plane.

Everything a callback does is a plain function with a unit test, in four modules
(every name below is importable from ``symbogie.app.widgets`` itself):

* :mod:`~symbogie.app.widgets.sets` -- what the widgets offer:
  :func:`damping_slider_to_scale` / :func:`scale_to_damping_slider` (slider position
  ``p`` in [0, 1] to damping scale in [0, 2], logarithmic near 0), :func:`parameter_sets`
  (the printed set and the audit's candidates, shipped as data in :data:`AUDIT_CANDIDATES`;
  a test checks them against a fresh audit), :data:`INITIAL_POLES_HZ` and
  :data:`SHIPPED_POLES_HZ` (the first poles of every set, refined instead of searched) and
  :func:`build_model` (a :class:`~symbogie.model.Model` from the widget values);
* :mod:`~symbogie.app.widgets.state` -- :class:`State` (the widget values),
  :func:`update` (FRFs at ``n_freq`` frequencies and the poles, as :class:`PlotData`),
  :func:`fresh_poles` and :func:`track_poles`;
* :mod:`~symbogie.app.widgets.static` -- :func:`make_axes` and :func:`draw`: the two plots
  from that data with matplotlib (static pictures);
* :mod:`~symbogie.app.widgets.live` -- :class:`Throttle` (at most one update at a time,
  always for the newest values) and :func:`make_app`, the ipywidgets UI (imports
  ipywidgets and bqplot only when called);
* :mod:`~symbogie.app.widgets.marks` -- what the live apps share to keep a move cheap in the
  browser: float32 arrays, unchanged data not sent again, axis limits that stay put;
* :mod:`~symbogie.app.widgets.speed` -- notebook 05's live app, :func:`speed_app` (the
  kinematic line, the deflection and the amplification against speed);
* :mod:`~symbogie.app.widgets.sleepers` -- notebook 08's live app, :func:`sleepers_app` (a rail
  on sleepers: receptance, a moving load's sidebands, the sleeper-passing force against speed).

The poles are the resonance analysis' own (:func:`symbogie.analysis.pole_search.coupled_poles`,
followed by :func:`symbogie.analysis.poles.follow_poles`); the peaks are
:func:`symbogie.analysis.peaks.frf_peaks`. The live figure is drawn in the browser by
bqplot; the measurement of its speed is ``benchmarks/browser.py`` (``docs/performance.md``).
"""

from __future__ import annotations

from ...analysis.peaks import frf_peaks
from .live import Throttle, make_app
from .sets import (
    AUDIT_CANDIDATES,
    INITIAL_POLES_HZ,
    MAX_SCALE,
    QUANTITIES,
    SHIPPED_BANDS_HZ,
    SHIPPED_POLES_HZ,
    base_model,
    build_model,
    candidate_label,
    damping_slider_to_scale,
    parameter_sets,
    scale_to_damping_slider,
)
from .sleepers import sleepers_app
from .speed import speed_app
from .state import PlotData, State, fresh_poles, jump_poles, track_poles, update
from .static import draw, make_axes

__all__ = [
    "MAX_SCALE",
    "QUANTITIES",
    "AUDIT_CANDIDATES",
    "INITIAL_POLES_HZ",
    "SHIPPED_BANDS_HZ",
    "SHIPPED_POLES_HZ",
    "State",
    "PlotData",
    "Throttle",
    "damping_slider_to_scale",
    "scale_to_damping_slider",
    "parameter_sets",
    "candidate_label",
    "base_model",
    "build_model",
    "track_poles",
    "jump_poles",
    "fresh_poles",
    "update",
    "frf_peaks",
    "make_axes",
    "draw",
    "make_app",
    "speed_app",
    "sleepers_app",
]
