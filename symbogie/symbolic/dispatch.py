"""One entry to the derivations: :func:`derive` picks the continuous or the periodic one by the track.

The continuous derivation (:mod:`symbogie.symbolic.derivation`) and the periodic one
(:mod:`symbogie.symbolic.periodic`, which builds on the first) stay apart; this module sits
above both, so neither imports the other back.
"""

from __future__ import annotations

from ..model.custom_track import CustomTrack
from ..model.track import Track
from .derivation import Derivation
from .derivation import derive as derive_continuous
from .periodic import derive_periodic

__all__ = ["derive"]


def derive(chain):
    """Run every derivation step for ``chain``: a continuous track, a discrete one or a topology.

    Parameters
    ----------
    chain : Track or CustomTrack or str or VariantSpec
        A track with a ``spacing`` (supports every ``d`` [m]; a built-in rail or a rail of the
        user's own, docs/periodic.md section "A rail of your own") goes to
        :func:`symbogie.symbolic.periodic.derive_periodic` (docs/periodic.md, :eq:`eq-ghat`);
        anything else to :func:`symbogie.symbolic.derivation.derive` (docs/theory.md,
        :eq:`eq-residue`).

    Returns
    -------
    Derivation or PeriodicDerivation
        The steps, each printable as LaTeX.

    Raises
    ------
    ValueError
        As the derivation chosen (the message names the field).
    """
    if isinstance(chain, (Track, CustomTrack)) and chain.is_discrete:
        return derive_periodic(chain)
    result = derive_continuous(chain)
    assert isinstance(result, Derivation)
    return result
