"""Plot one quantity of a study over one or two of its varied parameters.

The quantity is reduced to one number per model:

- an FRF (``contact_force``, ``wheel``, ``rail``): its peak magnitude over the
  frequencies, ``max_f |H(f)|``, at one wheel;
- ``undamped_resonances`` / ``resonances``: resonance number ``mode`` (0 the lowest) [Hz];
- ``peak_deflection``: as stored [m].

A grid study gives a line over one parameter, or a colour map over two; the
other grid axes must have one value or be chosen with ``select``. A sampled
study gives a scatter plot (coloured by the quantity over two parameters).
matplotlib and xarray are imported when called.
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot", "reduce_quantity"]

_FRF = ("contact_force", "wheel_displacement", "rail_displacement")
_ALIAS = {"wheel": "wheel_displacement", "rail": "rail_displacement"}
_MODE = {"undamped_resonances": "mode", "resonances": "damped_mode"}


def _open(results):
    import xarray as xr

    if isinstance(results, xr.Dataset):
        return results
    return xr.open_zarr(str(results))


def _dim_of(ds, name: str, field: str) -> str:
    if name in ds.variables:
        return name
    for v in ds.variables:
        attrs = ds[v].attrs
        if name in (attrs.get("parameter"), attrs.get("key")):
            return v
    params = [v for v in ds.variables if "parameter" in ds[v].attrs]
    raise ValueError(f"{field}: {name!r} is not a varied parameter of this study; varied: {', '.join(params)}")


def reduce_quantity(results, quantity: str, wheel: int = 1, mode: int = 0):
    """One number per model: the quantity as it is plotted.

    Parameters
    ----------
    results : xarray.Dataset or str or os.PathLike
        The store (or its path).
    quantity : str
        A stored quantity (``contact_force``, ``wheel`` or ``wheel_displacement``,
        ``undamped_resonances``, ...).
    wheel : int
        Wheel number, 1 = leading (FRF quantities).
    mode : int
        Resonance number, 0 = lowest (resonance quantities).

    Returns
    -------
    xarray.DataArray
        Over the study's model dimensions, with ``units`` and ``long_name``.

    Raises
    ------
    ValueError
        If the quantity is not in the store, or the wheel or mode does not exist.
    """
    ds = _open(results)
    quantity = _ALIAS.get(quantity, quantity)
    if quantity not in ds.data_vars or quantity in ("error", "warning", "chunk_record"):
        stored = [v for v in ds.data_vars if v not in ("error", "warning", "chunk_record")]
        raise ValueError(f"quantity: {quantity!r} is not in this store; stored: {', '.join(stored)}")
    da = ds[quantity]
    units = da.attrs.get("units", "")
    if quantity in _FRF:
        if wheel not in ds["wheel"].values:
            raise ValueError(f"wheel: expected 1..{ds.sizes['wheel']}, got {wheel!r}")
        out = np.abs(da.sel(wheel=wheel)).max("frequency")
        out.attrs = {"units": units, "long_name": f"peak |{quantity}| of wheel {wheel}"}
    elif quantity in _MODE:
        dim = _MODE[quantity]
        if not 0 <= mode < ds.sizes[dim]:
            raise ValueError(f"mode: expected 0..{ds.sizes[dim] - 1}, got {mode!r}")
        out = da.isel({dim: mode})
        out.attrs = {"units": units, "long_name": f"{quantity.replace('_', ' ')} no. {mode}"}
    else:
        out = da
    return out


def _label(da) -> str:
    name = da.attrs.get("long_name", da.name)
    units = da.attrs.get("units")
    return f"{name} [{units}]" if units else str(name)


def plot(results, quantity: str, x: str, y: str | None = None, *, wheel: int = 1, mode: int = 0,
         select: dict | None = None, ax=None):
    """Draw one quantity over one or two varied parameters.

    Parameters
    ----------
    results : xarray.Dataset or str or os.PathLike
        The store written by :func:`symbogie.sweep.run` (or its path).
    quantity : str
        A stored quantity; reduced as in :func:`reduce_quantity`.
    x : str
        The parameter on the horizontal axis: its dimension name, its key
        (``'ballast.stiffness'``) or its path (``'support[2].stiffness'``).
    y : str, optional
        A second parameter: a colour map (grid) or the vertical axis of a
        scatter plot coloured by the quantity (sample).
    wheel : int
        Wheel number for FRF quantities, 1 = leading.
    mode : int
        Resonance number for resonance quantities, 0 = lowest.
    select : dict, optional
        ``{dimension: value}`` for the other grid axes (nearest value).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes

    Raises
    ------
    ValueError
        For an unknown quantity or parameter, or other grid axes with more
        than one value that ``select`` does not fix.
    """
    import matplotlib.pyplot as plt

    ds = _open(results)
    z = reduce_quantity(ds, quantity, wheel=wheel, mode=mode)
    xd = _dim_of(ds, x, "x")
    yd = None if y is None else _dim_of(ds, y, "y")
    if ax is None:
        _, ax = plt.subplots()
    if "sample" in z.dims:
        zv = z.values
        if yd is None:
            ax.plot(ds[xd].values, zv, ".", ms=3)
            ax.set_ylabel(_label(z))
        else:
            sc = ax.scatter(ds[xd].values, ds[yd].values, c=zv, s=8)
            ax.figure.colorbar(sc, ax=ax, label=_label(z))
            ax.set_ylabel(_label(ds[yd]))
        ax.set_xlabel(_label(ds[xd]))
        return ax
    select = dict(select or {})
    for d in list(select):
        if d not in z.dims:
            raise ValueError(f"select: {d!r} is not a grid axis; axes: {', '.join(map(str, z.dims))}")
    if select:
        z = z.sel(select, method="nearest")
    keep = {xd} | ({yd} if yd else set())
    rest = [d for d in z.dims if d not in keep and z.sizes[d] > 1]
    if rest:
        raise ValueError(f"select: fix the other grid axes {', '.join(rest)} (e.g. select={{{rest[0]!r}: value}})")
    z = z.squeeze([d for d in z.dims if d not in keep])
    if yd is None:
        ax.plot(z[xd].values, z.values, "o-")
        ax.set_ylabel(_label(z))
    else:
        zz = z.transpose(yd, xd)
        mesh = ax.pcolormesh(zz[xd].values, zz[yd].values, zz.values, shading="nearest")
        ax.figure.colorbar(mesh, ax=ax, label=_label(z))
        ax.set_ylabel(_label(ds[yd]))
    ax.set_xlabel(_label(ds[xd]))
    return ax
