"""Floor 6, the application: the command line, ``reproduce``, plotting and the notebook widgets.

Imports everything below it (and the packages apart, :mod:`symbogie.timedomain` and
:mod:`symbogie.sweep`, for their subcommands); nothing below imports it. Its modules:

* :mod:`~symbogie.app.cli` -- ``main``, the parser assembled from the subcommands, the error policy;
* :mod:`~symbogie.app.commands` -- one module per subcommand (``NAME``, ``add_parser``, ``run``);
* :mod:`~symbogie.app.args` -- the flags read into checked values, the requested grids in chunks;
* :mod:`~symbogie.app.output` -- progress bar, all-or-nothing files, JSON, CSV and tables, streaming;
* :mod:`~symbogie.app.reproduce` -- the paper's figures, resonances and audit into one directory;
* :mod:`~symbogie.app.plotting` -- the matplotlib figures of ``reproduce`` and the notebooks;
* :mod:`~symbogie.app.widgets` -- the logic and the ipywidgets app of notebook 03.
"""
