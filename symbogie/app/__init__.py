"""Floor 6, the application: the command line, ``reproduce``, plotting and the notebook widgets.

Imports everything below it; nothing below imports it (plots are drawn through
lazy imports).
"""
