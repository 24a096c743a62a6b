"""Results of the time domain: the time histories of a run and the steady-state estimates fitted to them.

:class:`SimulationResult` holds what :func:`~symbogie.timedomain.simulate.simulate` records;
:class:`FRFEstimate` what :func:`~symbogie.timedomain.steady_state.frf_estimate` fits to
such runs, with its :class:`Sidebands` on discrete supports; :class:`SleeperPassingEstimate`
the contact-force harmonics of a smooth rail on discrete supports
(:func:`~symbogie.timedomain.steady_state.sleeper_passing_estimate`). :func:`jsonable` is
symbogie's one JSON encoding of results, from the result family's base
(:mod:`symbogie.results`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..results.base import jsonable
from ..results.diagrams import QUANTITIES, axes, plot_frf
from ..results.sidebands import Sidebands

__all__ = ["SimulationResult", "FRFEstimate", "SleeperPassingEstimate", "jsonable"]


@dataclass(frozen=True)
class SimulationResult:
    """Time histories of a time-domain run (wheels leading first).

    Attributes
    ----------
    time : ndarray, shape (n_t,)
        ``t`` [s], from 0 in steps of ``dt``.
    contact_force : ndarray, shape (n_t, n_wheels)
        Total contact force ``F_i`` [N], positive in compression (``Q0_i`` at rest).
    wheel_displacement : ndarray, shape (n_t, n_wheels)
        ``z_i`` [m], positive downward.
    rail_displacement : ndarray, shape (n_t, n_wheels)
        Rail deflection under wheel ``i``, ``w(x'_i(t), t)`` [m].
    wheel_position : ndarray, shape (n_t, n_wheels)
        Fixed-frame contact positions ``x'_i(t)`` [m].
    irregularity : ndarray, shape (n_t, n_wheels)
        ``r_i(t)`` [m] met by each wheel (positive in a dip).
    static_load : ndarray, shape (n_wheels,)
        ``Q0_i`` [N].
    speed : float
        ``V`` [m/s].
    dt : float
        Time step [s].
    element_length : float
        Element size [m].
    contact : str
        ``'linear'`` or ``'hertz'``.
    track_length : float
        Meshed length [m] (absorbers included).
    snapshot_time : ndarray
        Times [s] of the rail-deflection snapshots.
    snapshot_x : ndarray
        Node positions [m] of the snapshots.
    snapshot_deflection : ndarray, shape (n_snapshots, n_nodes)
        Rail deflection [m] at the nodes at each snapshot time.
    energy : dict or None
        With ``energy=True``: per time step, the track's stored energy, its
        dissipated energy and the work of the contact forces on it [J], and
        the same for the vehicle (work of the static loads and contact forces).
    """

    time: np.ndarray
    contact_force: np.ndarray
    wheel_displacement: np.ndarray
    rail_displacement: np.ndarray
    wheel_position: np.ndarray
    irregularity: np.ndarray
    static_load: np.ndarray
    speed: float
    dt: float
    element_length: float
    contact: str
    track_length: float
    snapshot_time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    snapshot_x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    snapshot_deflection: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    energy: dict | None = None

    @property
    def n_wheels(self) -> int:
        """Number of wheels."""
        return self.contact_force.shape[1]

    def contact_loss(self) -> list[list[tuple[float, float]]]:
        """Intervals of loss of contact (``F_i = 0``) per wheel.

        Returns
        -------
        list of list of (float, float)
            For each wheel, ``(t_start, t_end)`` [s] of every run of steps with
            zero contact force (first and last step of the run).
        """
        out = []
        for i in range(self.n_wheels):
            lost = self.contact_force[:, i] <= 0.0
            runs = []
            k = 0
            n = lost.size
            while k < n:
                if lost[k]:
                    j = k
                    while j + 1 < n and lost[j + 1]:
                        j += 1
                    runs.append((float(self.time[k]), float(self.time[j])))
                    k = j + 1
                else:
                    k += 1
            out.append(runs)
        return out

    def to_dict(self) -> dict:
        """Everything as JSON-able lists (SI units in the key names).

        Returns
        -------
        dict
            ``time_s``, ``contact_force_n``, ``wheel_displacement_m``,
            ``rail_displacement_m``, ``wheel_position_m``, ``irregularity_m``
            (lists of per-wheel lists), the run parameters, and the loss-of-contact intervals.
        """
        return {
            "speed_m_per_s": self.speed,
            "dt_s": self.dt,
            "element_length_m": self.element_length,
            "contact": self.contact,
            "track_length_m": self.track_length,
            "n_wheels": self.n_wheels,
            "static_load_n": self.static_load.tolist(),
            "time_s": self.time.tolist(),
            "contact_force_n": self.contact_force.T.tolist(),
            "wheel_displacement_m": self.wheel_displacement.T.tolist(),
            "rail_displacement_m": self.rail_displacement.T.tolist(),
            "wheel_position_m": self.wheel_position.T.tolist(),
            "irregularity_m": self.irregularity.T.tolist(),
            "contact_loss_s": [[list(r) for r in runs] for runs in self.contact_loss()],
            "max_contact_force_n": self.contact_force.max(axis=0).tolist(),
            "min_contact_force_n": self.contact_force.min(axis=0).tolist(),
        }

    def to_csv(self) -> str:
        """The time histories as CSV text, one row per time step (full precision).

        Returns
        -------
        str
            Columns ``time_s``, then per wheel ``i`` (from 1) ``contact_force_i_n``,
            ``wheel_displacement_i_m``, ``rail_displacement_i_m``,
            ``wheel_position_i_m``, ``irregularity_i_m``.
        """
        names = ("contact_force", "wheel_displacement", "rail_displacement", "wheel_position", "irregularity")
        units = ("n", "m", "m", "m", "m")
        header = ["time_s"] + [f"{q}_{i + 1}_{u}" for i in range(self.n_wheels) for q, u in zip(names, units)]
        cols = [self.time] + [getattr(self, q)[:, i] for i in range(self.n_wheels) for q in names]
        data = np.column_stack(cols)
        lines = [",".join(header)]
        lines += [",".join(repr(float(v)) for v in row) for row in data]
        return "\n".join(lines) + "\n"

    def to_npz(self, path) -> None:
        """Save the time histories and snapshots to a NumPy ``.npz`` file (arrays named as the attributes).

        Parameters
        ----------
        path : str or os.PathLike
            The file to write.
        """
        arrays = {name: np.asarray(getattr(self, name)) for name in (
            "time", "contact_force", "wheel_displacement", "rail_displacement", "wheel_position", "irregularity",
            "static_load", "snapshot_time", "snapshot_x", "snapshot_deflection")}
        np.savez(path, speed=self.speed, dt=self.dt, element_length=self.element_length, contact=self.contact,
                 track_length=self.track_length, **arrays)

    def plot(self, ax=None, quantity: str = "contact_force"):
        """Draw a time history per wheel against time [s] (matplotlib, imported lazily).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure if None.
        quantity : str, optional
            ``'contact_force'`` [kN] (default), ``'wheel_displacement'``,
            ``'rail_displacement'`` or ``'irregularity'`` [mm].

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn on.

        Raises
        ------
        ValueError
            For an unknown ``quantity``.
        """
        labels = {"contact_force": ("contact force F [kN]", 1e-3), "wheel_displacement": ("wheel z [mm]", 1e3),
                  "rail_displacement": ("rail under the wheel w [mm]", 1e3), "irregularity": ("irregularity r [mm]",
                                                                                               1e3)}
        if quantity not in labels:
            raise ValueError(f"quantity: expected one of {', '.join(labels)}, got {quantity!r}")
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")  # room for every label
        label, scale = labels[quantity]
        data = getattr(self, quantity)
        for i in range(self.n_wheels):
            ax.plot(self.time, data[:, i] * scale, lw=1, label=f"wheel {i + 1}")
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(label)
        ax.set_title(f"{self.contact} contact, V = {self.speed:g} m/s")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")  # beside: covers no data
        return ax

    def animate(self, interval: float = 50.0, ax=None):
        """An animation of the rail deflection snapshots under the passing wheels (for notebooks).

        Needs ``snapshots=`` in :func:`simulate`. Display it in Jupyter with
        ``IPython.display.HTML(anim.to_jshtml())``.

        Parameters
        ----------
        interval : float, optional
            Delay between frames [ms] (default 50).
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure if None.

        Returns
        -------
        matplotlib.animation.FuncAnimation
            One frame per snapshot: the deflection [mm] along the track [m] and the wheels.

        Raises
        ------
        ValueError
            If the run stored no snapshots.
        """
        if self.snapshot_time.size == 0:
            raise ValueError("snapshots: this run stored none; pass snapshots=[t, ...] to simulate()")
        from matplotlib.animation import FuncAnimation

        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(8, 3), layout="constrained")  # room for the axis labels
        fig = ax.figure
        w = self.snapshot_deflection * 1e3
        (line,) = ax.plot(self.snapshot_x, w[0], lw=1.2)
        (dots,) = ax.plot([], [], "v", ms=8)
        ax.set_ylim(np.max(w) * 1.15 + 1e-9, np.min(w) - 0.15 * abs(np.max(w)) - 1e-9)  # downward positive: down
        ax.set_xlabel("track position x' [m]")
        ax.set_ylabel("rail deflection w [mm]")
        title = ax.set_title("")
        steps = np.rint(self.snapshot_time / self.dt).astype(int)

        def frame(k):
            line.set_ydata(w[k])
            n = min(steps[k], self.time.size - 1)
            dots.set_data(self.wheel_position[n], self.rail_displacement[n] * 1e3)
            title.set_text(f"t = {self.snapshot_time[k]:.4f} s")
            return line, dots, title

        return FuncAnimation(fig, frame, frames=len(steps), interval=interval, blit=False)


@dataclass(frozen=True)
class FRFEstimate:
    """Steady-state response to harmonic roughness estimated from a simulation (fields as ``symbogie.frf``).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n_freq,)
        Frequencies [Hz].
    contact_force : complex ndarray, shape (n_freq, n_wheels)
        ``dQ_i / r0`` [N/m], positive in compression, phase zero at the leading wheel's roughness.
    wheel : complex ndarray, shape (n_freq, n_wheels)
        ``z_i / r0`` [m/m].
    rail : complex ndarray, shape (n_freq, n_wheels)
        ``w(x_i) / r0`` [m/m].
    results : tuple
        The runs the estimates were fitted to, one per frequency: a :class:`SimulationResult`, or
        on discrete supports the pair of runs under the cosine and the sine roughness.
    speed : float or None
        ``V`` [m/s] of the vehicle.
    dt : float or None
        Time step of the runs [s].
    element_length : float or None
        Element size ``h`` of the runs [m].
    settle : float or None
        Time before the fit window [s].
    window : ndarray or None, shape (n_freq,)
        Length of the fit window of each run [s].
    amplitude : float or None
        Roughness amplitude ``r0`` of the runs [m] (the estimates are per unit ``r0``).
    sidebands : Sidebands or None
        On discrete supports: the responses at ``f + n V/d``, ``n = -H..H`` (the ``n = 0``
        column equals :attr:`contact_force`, :attr:`wheel`, :attr:`rail`); None on a continuous track.
    load_position : float or None
        ``x'_0`` [m]: the leading wheel's position at ``t = 0`` (the supports at ``x' = j d``).
    """

    frequency_hz: np.ndarray
    contact_force: np.ndarray
    wheel: np.ndarray
    rail: np.ndarray
    results: tuple
    speed: float | None = None
    dt: float | None = None
    element_length: float | None = None
    settle: float | None = None
    window: np.ndarray | None = None
    amplitude: float | None = None
    sidebands: Sidebands | None = None
    load_position: float | None = None

    #: Units of the response fields (the keys of :func:`symbogie.frf`'s ``to_dict()["units"]``).
    UNITS = {"frequency_hz": "Hz", "wheel": "m/m", "rail": "m/m", "contact_force": "N/m"}
    #: JSON keys of the run parameters, the unit in the name.
    RUN_KEYS = {"speed": "speed_m_per_s", "dt": "dt_s", "element_length": "element_length_m",
                "settle": "settle_s", "window": "window_s", "amplitude": "amplitude_m"}

    @property
    def n_wheels(self) -> int:
        """Number of wheels (columns of each response array)."""
        return self.contact_force.shape[1]

    def __iter__(self):
        """``f, contact_force, wheel, rail = frf_estimate(...)``, as :func:`symbogie.frf` unpacks."""
        return iter((self.frequency_hz, self.contact_force, self.wheel, self.rail))

    def to_dict(self) -> dict:
        """JSON-ready, the keys of :func:`symbogie.frf`'s ``to_dict()`` plus the run parameters.

        Complex numbers as ``[re, im]``, the frequency grid as an array (:func:`jsonable`); the
        time histories of :attr:`results` are left out (each has its own ``to_dict()``).

        Returns
        -------
        dict
            ``n_wheels``, ``units``, ``frequency_hz``, ``wheel``, ``rail``, ``contact_force``
            (each ``(n_freq, n_wheels, 2)``), and ``speed_m_per_s``, ``dt_s``,
            ``element_length_m``, ``settle_s``, ``window_s``, ``amplitude_m`` where known; on
            discrete supports ``load_position_m`` and ``sidebands`` (:meth:`Sidebands.to_dict`).
        """
        out = {"n_wheels": int(self.n_wheels), "units": dict(self.UNITS)}
        for name, key in self.RUN_KEYS.items():
            value = getattr(self, name)
            if value is not None:
                out[key] = jsonable(np.asarray(value, dtype=float) if name == "window" else float(value))
        for key in self.UNITS:
            out[key] = jsonable(np.asarray(getattr(self, key)))
        if self.sidebands is not None:
            out["load_position_m"] = float(self.load_position)
            out["sidebands"] = self.sidebands.to_dict()
        return out

    def plot(self, ax=None, quantity: str = "contact_force"):
        """Magnitude of one estimated response against frequency, one line per wheel (``results.plot_frf``).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default (matplotlib is imported only then).
        quantity : str, optional
            ``'contact_force'`` [N/m] (default), ``'wheel'`` or ``'rail'`` [m/m].

        Returns
        -------
        matplotlib.axes.Axes
            With labelled axes and units.

        Raises
        ------
        ValueError
            For an unknown ``quantity``.
        """
        if quantity not in QUANTITIES:
            raise ValueError(f"quantity: expected 'contact_force', 'wheel' or 'rail', got {quantity!r}")
        ax = plot_frf(axes(ax, figsize=(7, 3.5)), self.frequency_hz, getattr(self, quantity), quantity,
                      label="time domain", legend=False, marker="o", ms=4, lw=1)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")  # beside: covers no data
        return ax


@dataclass(frozen=True)
class SleeperPassingEstimate:
    """The contact-force harmonics of a smooth rail on discrete supports, fitted to a time-domain run.

    In the steady state under the static loads alone every quantity of wheel ``i`` is
    ``d/V``-periodic: ``P_i(t) = sum_n P_i,n exp(i 2 pi n V t / d)`` (two-sided,
    ``P_i,-n = conj(P_i,n)``, ``P_i,0 = Q0_i``), ``t = 0`` when the leading wheel is at
    ``x' = load_position`` (docs/timedomain.md, :ref:`td-sleeper-passing`).

    Attributes
    ----------
    harmonics : ndarray of int, shape (2H+1,)
        ``n = -H..H``, ascending.
    frequency_hz : ndarray, shape (2H+1,)
        ``n V/d`` [Hz].
    contact_force : complex ndarray, shape (n_wheels, 2H+1)
        ``P_i,n`` [N], positive in compression.
    wheel : complex ndarray, shape (n_wheels, 2H+1)
        Harmonics of the wheel displacement ``z_i`` [m].
    rail : complex ndarray, shape (n_wheels, 2H+1)
        Harmonics of the rail deflection under wheel ``i`` [m].
    static_load : ndarray, shape (n_wheels,)
        ``Q0_i`` [N].
    speed : float
        ``V`` [m/s].
    spacing : float
        ``d`` [m].
    load_position : float
        ``x'_0`` [m], the leading wheel at ``t = 0``.
    dt : float
        Time step [s].
    element_length : float
        ``h`` [m].
    settle : float
        Time before the fit window [s].
    window : float
        Fit window [s], whole periods ``d/V``.
    result : SimulationResult
        The run.
    """

    harmonics: np.ndarray
    frequency_hz: np.ndarray
    contact_force: np.ndarray
    wheel: np.ndarray
    rail: np.ndarray
    static_load: np.ndarray
    speed: float
    spacing: float
    load_position: float
    dt: float
    element_length: float
    settle: float
    window: float
    result: SimulationResult

    #: Units of the fields.
    UNITS = {"frequency_hz": "Hz", "contact_force": "N", "wheel": "m", "rail": "m"}

    @property
    def n_wheels(self) -> int:
        """Number of wheels."""
        return self.contact_force.shape[0]

    def force(self, time) -> np.ndarray:
        """The contact force ``P_i(t) = sum_n P_i,n exp(i 2 pi n V t / d)`` [N] from the harmonics.

        Parameters
        ----------
        time : array_like
            Times [s] (``t = 0`` as in the run).

        Returns
        -------
        ndarray, shape (n_t, n_wheels)
            Real (the harmonics are two-sided).
        """
        t = np.atleast_1d(np.asarray(time, dtype=float))
        phase = np.exp(2j * np.pi * np.outer(t, self.frequency_hz))
        return (phase @ self.contact_force.T).real

    def to_dict(self) -> dict:
        """JSON-ready: harmonics, units, the run parameters and the fields (complex as ``[re, im]``).

        Returns
        -------
        dict
            ``harmonics``, ``units``, ``frequency_hz`` ``(2H+1,)``, ``contact_force``, ``wheel``,
            ``rail`` ``(n_wheels, 2H+1, 2)``, ``static_load_n``, ``speed_m_per_s``, ``spacing_m``,
            ``load_position_m``, ``dt_s``, ``element_length_m``, ``settle_s``, ``window_s``.
        """
        out = {"n_wheels": int(self.n_wheels), "harmonics": self.harmonics.tolist(), "units": dict(self.UNITS),
               "static_load_n": self.static_load.tolist()}
        for name in ("speed", "spacing", "load_position", "dt", "element_length", "settle", "window"):
            unit = "m_per_s" if name == "speed" else "s" if name in ("dt", "settle", "window") else "m"
            out[f"{name}_{unit}"] = float(getattr(self, name))
        for key in self.UNITS:
            out[key] = jsonable(np.asarray(getattr(self, key)))
        return out

    def plot(self, ax=None):
        """The contact force of each wheel over one passing period ``d/V``: the run and its harmonics.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure's axes by default.

        Returns
        -------
        matplotlib.axes.Axes
            Contact force [kN] against time in the period [ms]; dots the simulated steps.
        """
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")  # room for every label
        period = self.spacing / self.speed
        res = self.result
        sel = (res.time >= self.settle + self.window - period - 1e-12) & (res.time <= self.settle + self.window)
        t = res.time[sel]
        fine = np.linspace(t[0], t[-1], 400)
        fit = self.force(fine)
        for i in range(self.n_wheels):
            (line,) = ax.plot((fine - t[0]) * 1e3, fit[:, i] / 1e3, lw=1.2, label=f"wheel {i + 1}, harmonics")
            ax.plot((t - t[0]) * 1e3, res.contact_force[sel, i] / 1e3, ".", ms=2, color=line.get_color())
        ax.set_xlabel(f"time in one passing period d/V = {period * 1e3:.4g} ms [ms]")
        ax.set_ylabel("contact force P [kN]")
        ax.set_title(f"sleeper passing, V = {self.speed:g} m/s, d = {self.spacing:g} m")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")  # beside: covers no data
        return ax
