"""The module paths of symbogie 0.1 (``symbogie.bogie``, ``symbogie.green``, ...), kept working.

symbogie 0.2 put its modules in folders that show its layers (``model``,
``symbolic``, ``numeric``, ``analysis``, ``app``). ``import symbogie.bogie``
and ``from symbogie import bogie`` still work: a meta-path finder loads the
module from its new home under the old name's alias, with a
``DeprecationWarning`` naming the new path. Nothing else in the package
uses the old paths.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import types
import warnings

__all__ = ["MOVED", "install"]

#: Old module path -> new module path.
MOVED = {
    "symbogie.track": "symbogie.model.track",
    "symbogie.io": "symbogie.model.io",
    "symbogie.presets": "symbogie.model.presets",
    "symbogie._validate": "symbogie.model.validate",
    "symbogie.kernels": "symbogie.numeric.kernels",
    "symbogie.roots": "symbogie.numeric.roots",
    "symbogie.green": "symbogie.numeric.green",
    "symbogie.receptance": "symbogie.numeric.receptance",
    "symbogie._kernels": "symbogie.numeric._kernels",
    "symbogie.bogie": "symbogie.analysis.bogie",
    "symbogie.resonance": "symbogie.analysis.resonance",
    "symbogie.audit": "symbogie.analysis.audit",
    "symbogie.reference": "symbogie.analysis.reference",
    "symbogie.cli": "symbogie.app.cli",
    "symbogie.reproduce": "symbogie.app.reproduce",
    "symbogie.widgets": "symbogie.app.widgets",
    "symbogie.plotting": "symbogie.app.plotting",
}


class _CallableModule(types.ModuleType):
    """The old module ``symbogie.receptance`` whose name is also the function ``symbogie.receptance``.

    Importing a submodule sets it as an attribute of its package, which would replace the
    function; this stand-in forwards attribute access to the module and calls to the function,
    so both keep working.
    """

    def __init__(self, name: str, target) -> None:
        super().__init__(name, target.__doc__)
        self.__dict__["_target"] = target
        self.__dict__["__spec__"] = importlib.machinery.ModuleSpec(name, None)

    def __getattr__(self, name):
        return getattr(self.__dict__["_target"], name)

    def __call__(self, *args, **kwargs):
        target = self.__dict__["_target"]
        return getattr(target, self.__name__.rsplit(".", 1)[1])(*args, **kwargs)


#: Old module paths whose last part is also a function of the package's face.
_ALSO_FUNCTIONS = {"symbogie.receptance"}


class _Loader(importlib.abc.Loader):
    def __init__(self, new: str) -> None:
        self.new = new
        self.spec = None

    def create_module(self, spec):
        module = importlib.import_module(self.new)
        if spec.name in _ALSO_FUNCTIONS:
            return _CallableModule(spec.name, module)
        self.spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        # already executed by import_module; the import system has just set the alias's spec on the
        # real module: give it back its own (its lazy relative imports resolve through it)
        if self.spec is not None:
            module.__spec__ = self.spec


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        new = MOVED.get(fullname)
        if new is None:
            for old, dest in MOVED.items():  # symbogie.numeric._kernels.chain_SMS and the like
                if fullname.startswith(old + "."):
                    new = dest + fullname[len(old) :]
                    break
        if new is None:
            return None
        warnings.warn(
            f"{fullname} moved to {new} in symbogie 0.2; the old path is deprecated",
            DeprecationWarning,
            stacklevel=3,
        )
        return importlib.util.spec_from_loader(fullname, _Loader(new))


def install() -> None:
    """Put the finder on ``sys.meta_path`` (once), and the stand-in of ``symbogie.receptance`` in ``sys.modules``.

    The stand-in is registered up front: importing it through the finder would make the package
    attribute ``symbogie.receptance`` (the function) the module.
    """
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
    for old in _ALSO_FUNCTIONS:
        if old not in sys.modules:
            sys.modules[old] = _CallableModule(old, importlib.import_module(MOVED[old]))


def module_getattr(name: str):
    """``symbogie.<old module>`` as an attribute (``from symbogie import bogie``)."""
    full = f"symbogie.{name}"
    if full in MOVED:
        return importlib.import_module(full)
    raise AttributeError(f"module 'symbogie' has no attribute {name!r}")
