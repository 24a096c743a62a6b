"""Evaluation of the models of one chunk (runs on a worker).

For each point of the chunk the model is built from the base model
(:meth:`symbogie.sweep.study.Study.model_at`) and the requested quantities are
taken from the public functions, unchanged:

- ``contact_force``, ``wheel``, ``rail``: :func:`symbogie.frf` at the study's
  frequencies (complex, per unit roughness amplitude; docs/theory.md, :eq:`eq-frf`);
- ``undamped_resonances``, ``resonances``: ``symbogie.resonances(model,
  undamped=True / False, fmin=..., fmax=...).frequency_hz`` [Hz];
- ``peak_deflection``: ``max(symbogie.deflection(model, x))`` [m] over the
  study's positions (``w(x) = sum_j Q0_j G(x - x_j; w = 0)``, docs/theory.md, :eq:`eq-deflection`).

A model that raises is recorded, not fatal: its values stay NaN and its
``error`` holds ``"<ExceptionType>: <message>"``; warnings of a model that did
succeed go to its ``warning`` text.
"""

from __future__ import annotations

import warnings

import numpy as np

from .. import deflection, frf, resonances
from .study import FRF_QUANTITIES, Study

__all__ = ["evaluate", "evaluate_model"]


def evaluate_model(study: Study, values) -> dict:
    """The quantities of one model of the study.

    Parameters
    ----------
    study : Study
        The study (its base model, outputs and parameters).
    values : sequence of float
        One value per varied parameter, in its unit.

    Returns
    -------
    dict
        ``contact_force``/``wheel``/``rail``: complex (n_freq, n_wheels);
        ``undamped_resonances``/``resonances``: float arrays [Hz] of any length;
        ``peak_deflection``: float [m]; only the requested quantities.

    Raises
    ------
    Exception
        Whatever the model or the evaluation raises (``ValueError`` for a
        value the model refuses).
    """
    model = study.model_at(values)
    out = {}
    q = study.quantities
    if any(k in q for k in FRF_QUANTITIES):
        r = frf(model, study.frequency_hz)
        for k in FRF_QUANTITIES:
            if k in q:
                out[k] = getattr(r, k)
    fmin, fmax = study.resonance_band_hz
    if "undamped_resonances" in q:
        out["undamped_resonances"] = np.asarray(resonances(model, undamped=True, fmin=fmin, fmax=fmax).frequency_hz)
    if "resonances" in q:
        out["resonances"] = np.asarray(resonances(model, undamped=False, fmin=fmin, fmax=fmax).frequency_hz)
    if "peak_deflection" in q:
        out["peak_deflection"] = float(np.max(deflection(model, study.deflection_x_m)))
    return out


def evaluate(study: Study, values) -> dict:
    """Evaluate every model of a chunk; a failing model is recorded, not raised.

    Parameters
    ----------
    study : Study
        The study (``samples`` may be dropped: the values come in ``values``).
    values : array_like, shape (n_models, n_parameters)
        The parameter values of the chunk's models, in C order of its region.

    Returns
    -------
    dict
        ``"n"``: number of models; per FRF quantity a complex array
        (n, n_freq, n_wheels) (NaN for failed models); per resonance quantity a
        list of 1-D arrays [Hz]; ``peak_deflection`` (n,) [m]; ``error`` and
        ``warning``: lists of str (``""`` when none).
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    n = values.shape[0]
    nf = 0 if study.frequency_hz is None else study.frequency_hz.size
    shape = (n, nf, study.n_wheels)
    out: dict = {"n": n, "error": [""] * n, "warning": [""] * n}
    for k in study.quantities:
        if k in FRF_QUANTITIES:
            out[k] = np.full(shape, complex(np.nan, np.nan))
        elif k == "peak_deflection":
            out[k] = np.full(n, np.nan)
        else:
            out[k] = [np.zeros(0)] * n
    for i in range(n):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                result = evaluate_model(study, values[i])
            except Exception as exc:  # noqa: BLE001 - a failing model is data, not a crash
                out["error"][i] = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
                continue
        for k, v in result.items():
            out[k][i] = v
        if caught:
            seen = []
            for w in caught:
                text = " ".join(str(w.message).split())
                if text not in seen:
                    seen.append(text)
            out["warning"][i] = "; ".join(seen)
    return out
