"""The result family's base: the one JSON encoding, ``to_dict()`` from declared units, one plotter per diagram.

Every analysis of symbogie returns a result of one family (after python-control's
``FrequencyResponseData``): named fields with units, ``to_dict()`` in the one JSON encoding
(:func:`jsonable`) with a ``units`` table, and ``plot(ax=None)``, which draws the result with
the one plotting function of its diagram (below) and returns the axes. This package holds what
they share and imports nothing but NumPy (matplotlib only inside the plotting functions), so
that every floor of the package, :mod:`symbogie.timedomain` included, can use it.

Two kinds of result, one protocol each:

* **array results** (:class:`ArrayResult`) *are* NumPy arrays (a subclass of
  :class:`numpy.ndarray`) of their main values, carrying their grid and metadata as
  attributes: the receptance, the dead-load deflection, the coupled poles, the resonances
  (``numpy.asarray(resonances)`` is the frequencies [Hz]) and the critical speeds (the
  speeds [m/s]). Indexing, arithmetic, ``len`` and iteration are NumPy's; ``numpy.asarray``
  gives the bare array. No result is array-like in any other way.
* **records** (:class:`Result` on a frozen dataclass): the FRF, the damping study, the
  dispersion, the speed sweep. They are not arrays; the FRF unpacks as the tuple of its
  fields, ``f, contact_force, wheel, rail = frf(...)``.

The JSON encoding (docs: conventions): arrays become nested lists, every complex number the
pair ``[re, im]`` (a complex array of shape ``S`` becomes nested lists of shape ``S + (2,)``),
grids are arrays (never ``[start, stop, n]``), and every key carries its unit, in its name
(``x_m``, ``speed_m_per_s``) or in the ``units`` table of the document.

Where it lives: :mod:`symbogie.results.base` (the encoding, :class:`Result`,
:class:`ArrayResult`) and :mod:`symbogie.results.diagrams` (the diagrams, one function each,
with one set of axis labels and units: :func:`plot_frf` (FRF magnitude), :func:`plot_poles`
(pole map), :func:`plot_root_locus` (poles as the damping grows), :func:`plot_peak_tracks`,
:func:`plot_deflection`, :func:`plot_receptance`, :func:`plot_dispersion`,
:func:`plot_phase_speeds`, :func:`plot_amplification` and :func:`plot_speed_resonances`); this
package exports both. The result types themselves live with the analyses that make them
(:mod:`symbogie.numeric.results`, :mod:`symbogie.analysis.frf`, ...) and are all exported from
:mod:`symbogie`.
"""

from .base import ArrayResult, Result, jsonable
from .diagrams import (
    FREQUENCY_LABEL,
    LEGEND_DROP_IN,
    POLE_LABELS,
    QUANTITIES,
    axes,
    cluster_band,
    frf_legend_outside,
    mark_frequencies,
    place_legend,
    plot_amplification,
    plot_deflection,
    plot_dispersion,
    plot_frf,
    plot_peak_tracks,
    plot_phase_speeds,
    plot_poles,
    plot_receptance,
    plot_root_locus,
    plot_speed_resonances,
    pole_axes,
)
from .sidebands import Sidebands

__all__ = [
    "jsonable",
    "Result",
    "ArrayResult",
    "axes",
    "place_legend",
    "LEGEND_DROP_IN",
    "FREQUENCY_LABEL",
    "QUANTITIES",
    "POLE_LABELS",
    "frf_legend_outside",
    "plot_frf",
    "cluster_band",
    "mark_frequencies",
    "pole_axes",
    "plot_poles",
    "plot_root_locus",
    "plot_peak_tracks",
    "plot_deflection",
    "plot_receptance",
    "plot_dispersion",
    "plot_phase_speeds",
    "plot_amplification",
    "plot_speed_resonances",
    "Sidebands",
]
