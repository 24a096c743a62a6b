"""The public analyses that take both kinds of track: continuous, or on discrete supports (sleepers).

:func:`receptance`, :func:`dispersion`, :func:`frf` and :func:`resonances` are the package's
``symbogie.receptance`` and friends: on a continuously supported track they are the continuous
analyses, unchanged (the same numbers to the last bit); on a track with a ``spacing`` they are the
periodic analyses of :mod:`symbogie.periodic` (docs/periodic.md), or a refusal that says why.
Every other analysis of a continuous track (:func:`symbogie.deflection`,
:func:`symbogie.critical_speeds`, :func:`symbogie.speed_sweep`, :func:`symbogie.damping_study`, the
audit, the sweep studies) refuses a track on discrete supports with a ``ValueError`` naming
``track.spacing`` and pointing to ``track.smeared()``.
"""

from __future__ import annotations

from .analysis import periodic as _periodic
from .analysis.dispersion import dispersion as continuous_dispersion
from .analysis.frf import frf as continuous_frf
from .analysis.resonance import resonances as continuous_resonances
from .model.custom_track import CustomTrack
from .model.track import Track
from .model.validate import InputTypeError, check_real
from .model.vehicle import Model
from .numeric.receptance import as_positions
from .numeric.receptance import receptance as continuous_receptance
from .numeric.results import Receptance

__all__ = ["receptance", "dispersion", "frf", "resonances", "is_discrete", "track_of"]


def track_of(model):
    """The track of a Model, or the track itself.

    Parameters
    ----------
    model : Model or Track or CustomTrack
        What an analysis is asked for.

    Returns
    -------
    Track or CustomTrack

    Raises
    ------
    InputTypeError
        For anything else.
    """
    if isinstance(model, Model):
        return model.track
    if isinstance(model, (Track, CustomTrack)):
        return model
    raise InputTypeError(f"model: expected a Model or a Track, got {model!r}")


def is_discrete(model) -> bool:
    """True if the track (a Model's track) is held on discrete supports (``track.spacing`` set).

    Parameters
    ----------
    model : Model or Track or CustomTrack
        What an analysis is asked for.

    Returns
    -------
    bool
    """
    return getattr(track_of(model), "spacing", None) is not None


def receptance(model, frequency_hz, x, speed=None, load_position=0.0):
    """Rail receptance [m/N] of a continuous track (moving frame) or of a track on discrete supports (at rest).

    - Continuous track: :func:`symbogie.numeric.receptance.receptance`, the moving-frame receptance
      (docs/theory.md, :eq:`eq-residue`) at the speed ``speed`` (a Model's own speed by default). The
      track is the same at every ``x``, so a load at ``load_position`` only shifts the receivers:
      ``G(x, x0) = G(x - x0)``, and the result's ``x`` is ``x - x0`` (relative to the load, as
      :class:`symbogie.Receptance` defines it). ``load_position = 0`` (the default) gives the
      continuous receptance unchanged, bit for bit.
    - Track on discrete supports (``track.spacing`` set): :func:`symbogie.periodic.receptance`, the
      stationary receptance ``G(x, x0)`` (docs/periodic.md, :eq:`eq-stationary`) with ``x`` and ``x0``
      measured from support 0 (``x0 = 0`` over a support, ``d/2`` at midspan). It is at rest: a
      Model's own speed is not used, and ``speed`` may only be 0 (a load moving over the supports:
      :func:`symbogie.periodic.moving_receptance`).

    Parameters
    ----------
    model : Model or Track
        The track (and, for a continuous Model, its vehicle's speed).
    frequency_hz : array_like
        Frequencies [Hz], finite, >= 0 (> 0 on discrete supports), at most ``FREQUENCY_MAX_HZ``.
    x : array_like
        Receivers [m], finite: ahead of the load (continuous) or from support 0 (discrete).
    speed : float, optional
        ``V`` [m/s]; on a continuous track required for a Track and overriding a Model's speed; on
        discrete supports only 0 (or None).
    load_position : float, optional
        ``x0`` [m], finite: where the unit force acts (discrete: from support 0). Default 0.

    Returns
    -------
    Receptance or StationaryReceptance
        Complex, shape (n_freq, n_x), with its grid, ``to_dict()`` and ``plot()``.

    Raises
    ------
    ValueError
        For a bad frequency, position, speed, load position or model, naming it.
    """
    if is_discrete(model):
        return _periodic.receptance(model, frequency_hz, x, load_position=load_position, speed=speed)
    x0 = check_real("load_position", load_position)
    if x0 == 0.0:
        return continuous_receptance(model, frequency_hz, x, speed)
    shifted = as_positions(x) - x0
    G = continuous_receptance(model, frequency_hz, shifted, speed)
    return Receptance(G, frequency_hz=G.frequency_hz, x=shifted, speed=G.speed)


def dispersion(track, wavenumber=None, *, frequency_hz=None):
    """Free waves of the track: branch frequencies per wavenumber (continuous) or Floquet waves per frequency.

    - Continuous track: :func:`symbogie.analysis.dispersion.dispersion` at the wavenumbers
      ``wavenumber`` (docs/speed.md, :eq:`eq-dispersion`).
    - Track on discrete supports: :func:`symbogie.periodic.dispersion` at the frequencies
      ``frequency_hz`` (docs/periodic.md, :eq:`eq-floquet`): each Floquet wave's wavenumber and decay,
      ``stop_bands_hz`` and ``pinned_pinned_hz``. A periodic track's free waves are found per
      frequency (the propagation constants are the unknowns), so it takes frequencies, not wavenumbers.

    Parameters
    ----------
    track : Track or Model
        The track (a Model's track).
    wavenumber : array_like, optional
        ``q`` [1/m], finite: required for a continuous track, refused on discrete supports.
    frequency_hz : array_like, optional
        Frequencies [Hz], finite, > 0: required on discrete supports, refused for a continuous track.

    Returns
    -------
    Dispersion or FloquetDispersion

    Raises
    ------
    ValueError
        For the grid the track does not take (or none), or a bad track, wavenumber or frequency.
    """
    if isinstance(track, (Model, Track, CustomTrack)) and is_discrete(track):
        if wavenumber is not None:
            raise ValueError(
                f"wavenumber: a track on discrete supports (track.spacing = {track_of(track).spacing:g} m) has its "
                "free (Floquet) waves computed per frequency: give frequency_hz=..., not wavenumbers")
        if frequency_hz is None:
            raise ValueError("frequency_hz: required for the free waves of a track on discrete supports, got None")
        return _periodic.dispersion(track, frequency_hz)
    if frequency_hz is not None:
        raise ValueError("frequency_hz: a continuous track's branches are computed per wavenumber: give "
                         "wavenumber=... (frequencies are for a track on discrete supports, track.spacing set)")
    if wavenumber is None:
        raise ValueError("wavenumber: required for the dispersion of a continuous track, got None")
    return continuous_dispersion(track, wavenumber)


def frf(model, frequency_hz, load_position=0.0, *, harmonics=None):
    """Wheel, rail and contact-force response to harmonic roughness, on a continuous or a discrete track.

    - Continuous track: :func:`symbogie.analysis.frf.frf` (docs/theory.md, :eq:`eq-frf`). The track is
      the same at every ``x``, so where the leading wheel is at ``t = 0`` does not matter:
      ``load_position`` (checked finite) does not change the result, and ``harmonics`` must be None.
    - Track on discrete supports: :func:`symbogie.periodic.frf`, harmonic balance over the
      sleeper-passing harmonics (docs/periodic.md, :eq:`eq-harmonic-balance`): the fields keep their
      meaning at the excited frequency, ``.sidebands`` holds every ``f + n V/d``, with the leading
      wheel at ``x' = load_position`` (from support 0) at ``t = 0``.

    Parameters
    ----------
    model : Model
        Track and vehicle; ``vehicle.speed`` must be > 0.
    frequency_hz : array_like
        Frequencies [Hz], finite, >= 0, at most ``FREQUENCY_MAX_HZ``.
    load_position : float, optional
        The leading wheel's position [m] at ``t = 0`` (discrete: from support 0), finite. Default 0.
    harmonics : int, optional
        Discrete supports only: a fixed truncation ``H`` (1 to ``symbogie.periodic.MAX_HARMONICS``);
        default None, chosen to converge.

    Returns
    -------
    FRF or PeriodicFRF
        ``contact_force`` [N/m], ``wheel`` and ``rail`` [m/m], (n_freq, n_wheels); a PeriodicFRF also
        ``sidebands``, ``harmonics_used`` and ``truncation_change``.

    Raises
    ------
    ValueError
        For ``V <= 0``, a bad frequency, load position or number of harmonics, naming the field.
    """
    if is_discrete(model):
        return _periodic.frf(model, frequency_hz, load_position, harmonics=harmonics)
    check_real("load_position", load_position)
    if harmonics is not None:
        raise ValueError(f"harmonics: only a track on discrete supports (track.spacing set) has sleeper-passing "
                         f"harmonics; this track is continuous, got {harmonics!r}")
    return continuous_frf(model, frequency_hz)


def resonances(model, undamped: bool = False, *, fmin: float = 5.0, fmax: float = 200.0, im_max=None, df=None,
               check: bool = True):
    """Resonances of the coupled system (continuous track); refused on discrete supports, with the reason.

    - Continuous track: :func:`symbogie.analysis.resonance.resonances` (the poles of the coupled
      system, docs/theory.md, :eq:`eq-coupled-vehicle`), with the same arguments.
    - Track on discrete supports: a ``ValueError`` naming ``model.track.spacing``: the track a
      moving vehicle sees is periodic in time, so the coupled system has no modes ``exp(i w t)``
      (docs/periodic.md, the vehicle on sleepers); use :func:`symbogie.periodic.frf` or
      :func:`symbogie.periodic.sleeper_passing`, or ``model.track.smeared()``.

    Parameters
    ----------
    model : Model
        Track and vehicle.
    undamped : bool, optional
        Set every damping to zero first. Default False (the model as given).
    fmin, fmax : float, optional
        Band [Hz] of the real parts of the poles searched, ``0 < fmin < fmax``. Default 5-200 Hz.
    im_max : float, optional
        Upper edge [Hz] of the complex search rectangle (see the continuous function).
    df : float, optional
        Spacing [Hz] of the real-axis scan (see the continuous function).
    check : bool, optional
        Count the poles by the argument principle and warn on a mismatch. Default True.

    Returns
    -------
    Resonances

    Raises
    ------
    ValueError
        On discrete supports, or for a bad model or option.
    """
    if isinstance(model, (Model, Track, CustomTrack)) and is_discrete(model):
        _periodic.resonances(model)
    return continuous_resonances(model, undamped, fmin=fmin, fmax=fmax, im_max=im_max, df=df, check=check)
