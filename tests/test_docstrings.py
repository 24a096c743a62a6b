"""Every public function and class of the public modules has a numpydoc docstring.

In the style of python-control's ``docstrings_test.py``: for each public item
(``symbogie.__all__`` and the public names of the modules below) the
docstring parses with :mod:`numpydoc.docscrape`, every parameter of the
signature is documented in its Parameters section (for classes: Parameters or
Attributes), no documented parameter is missing from the signature, and the
parameters that carry a physical quantity state their unit in brackets
(``[m/s]``, ``[Hz]``, ...). Functions that implement an equation of the theory
page cite it (paper eq, notes section, or a math block).

Modules that do not exist yet are skipped (parts are written in parallel);
their items are checked as soon as the file exists. One test per item, so a
failure names the item.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import re
import warnings

import pytest

numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

MODULES = [
    "symbogie",
    "symbogie.model.track",
    "symbogie.model.vehicle",
    "symbogie.model.validate",
    "symbogie.app.output",
    "symbogie.numeric.receptance",
    "symbogie.numeric.green",
    "symbogie.numeric.results",
    "symbogie.numeric.roots",
    "symbogie.analysis.bogie",
    "symbogie.analysis.reference",
    "symbogie.numeric.kernels",
    "symbogie.model.presets",
    "symbogie.symbolic.derivation",
    "symbogie.symbolic.codegen",
    "symbogie.symbolic.custom",
    "symbogie.analysis.resonance",
    "symbogie.numeric.vehicle",
    "symbogie.symbolic.vehicle",
    "symbogie.analysis.audit",
    "symbogie.analysis.tolerance",
    "symbogie.analysis.poles",
    "symbogie.model.io",
    "symbogie.app.cli",
    "symbogie.app.reproduce",
    "symbogie.app.widgets",
    "symbogie.app.plotting",
    "symbogie.timedomain",
    "symbogie.timedomain.fem",
    "symbogie.timedomain.excitation",
    "symbogie.timedomain.simulate",
    "symbogie.timedomain.vehicle",
    "symbogie.app.commands.simulate",
    "symbogie.numeric.wavenumber",
    "symbogie.numeric.precision",
    "symbogie.analysis.dispersion",
    "symbogie.app.commands.critical",
    "symbogie.app.commands.sweep_speed",
    "symbogie.sweep",
    "symbogie.sweep.parameters",
    "symbogie.sweep.study",
    "symbogie.sweep.compute",
    "symbogie.sweep.store",
    "symbogie.sweep.runner",
    "symbogie.sweep.plotting",
    "symbogie.app.commands.sweep",
    "symbogie.app.args",
    "symbogie.app.commands",
    "symbogie.app.commands.audit",
    "symbogie.app.commands.deflection",
    "symbogie.app.commands.derive",
    "symbogie.app.commands.frf",
    "symbogie.app.commands.receptance",
    "symbogie.app.commands.reproduce",
    "symbogie.app.commands.resonances",
    "symbogie.app.widgets.sets",
    "symbogie.app.widgets.state",
    "symbogie.app.widgets.static",
    "symbogie.app.widgets.live",
    "symbogie.app.widgets.marks",
    "symbogie.app.widgets.speed",
]

#: Parameter names that carry a physical quantity: the documentation must give
#: the unit in brackets. (Names ending in ``_hz`` are added by rule.)
PHYSICAL = {
    "bending_stiffness",
    "mass",
    "rail_mass",
    "stiffness",
    "damping",
    "speed",
    "wheel_mass",
    "axle_spacing",
    "static_load",
    "contact_stiffness",
    "frequency_hz",
    "omega",
    "x",
    "s",
    "fmin",
    "fmax",
    "V",
}

#: Functions that implement an equation of the theory page must cite it.
IMPLEMENTS_EQUATION = [
    "symbogie.numeric.receptance.receptance",
    "symbogie.numeric.green.track_roots",
    "symbogie.numeric.green.green",
    "symbogie.analysis.bogie.frf",
    "symbogie.analysis.bogie.deflection",
    "symbogie.analysis.bogie.system_matrix",
    "symbogie.symbolic.derivation.fixed_frame_equations",
    "symbogie.symbolic.derivation.moving_frame_equations",
    "symbogie.symbolic.derivation.operator_matrix",
    "symbogie.symbolic.derivation.characteristic_polynomial",
    "symbogie.symbolic.derivation.rail_cofactor",
    "symbogie.symbolic.derivation.greens_function",
    "symbogie.analysis.reference.polynomials",
    "symbogie.analysis.reference.integral_green",
    "symbogie.analysis.reference.residue_green",
    "symbogie.numeric.wavenumber.matrices",
    "symbogie.numeric.wavenumber.branches",
    "symbogie.numeric.wavenumber.phase_speed_minima",
    "symbogie.numeric.precision.refine_roots",
    "symbogie.analysis.dispersion.dispersion",
    "symbogie.analysis.dispersion.critical_speeds",
    "symbogie.analysis.dispersion.speed_sweep",
]
CITATION = re.compile(r"\beqs?\b\.?\s*\(?\d|notes sec|\bsec\.\s*\d|\.\. math::|:math:")

#: Items known to be incomplete while their owners are still writing them, with
#: the reason. Each is an expected failure (strict: once fixed, the entry must go).
ALLOWLIST: dict[str, str] = {}


def _exists(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:
        return False


def _public_items(modname: str):
    """``(qualified name, object)`` of the public functions and classes of a module."""
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None)
    out = []
    if names is None:
        names = [n for n in vars(mod) if not n.startswith("_")]
        own = True
    else:
        own = False
    for n in names:
        obj = getattr(mod, n)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        if own and getattr(obj, "__module__", None) != modname:
            continue  # imported helpers are checked where they are defined
        kind = "class" if inspect.isclass(obj) else "function"
        if modname == "symbogie":
            out.append((f"symbogie.{n}", obj, kind))
            continue
        out.append((f"{modname}.{n}", obj, kind))
        if inspect.isclass(obj):
            for m, member in vars(obj).items():
                if m.startswith("_"):
                    continue
                if isinstance(member, property):
                    out.append((f"{modname}.{n}.{m}", member, "property"))
                elif isinstance(member, staticmethod):
                    out.append((f"{modname}.{n}.{m}", member.__func__, "function"))
                elif isinstance(member, classmethod) or inspect.isfunction(member):
                    out.append((f"{modname}.{n}.{m}", getattr(member, "__func__", member), "method"))
    return out


def _collect():
    params = []
    for modname in MODULES:
        if not _exists(modname):
            params.append(
                pytest.param(
                    modname, None, None, id=modname, marks=pytest.mark.skip(reason=f"{modname} not written yet")
                )
            )
            continue
        for qual, obj, kind in _public_items(modname):
            marks = []
            if qual in ALLOWLIST:
                marks.append(pytest.mark.xfail(reason=ALLOWLIST[qual], strict=True))
            params.append(pytest.param(qual, obj, kind, marks=marks, id=qual))
    return params


ITEMS = _collect()


def _parse(obj, qualname):
    doc = inspect.getdoc(obj)
    assert doc and doc.strip(), f"{qualname}: no docstring"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpydoc warns on unknown sections and malformed headers
        return numpydoc_docscrape.NumpyDocString(doc), doc


def _documented(entries):
    out = {}
    for p in entries:
        for name in p.name.split(","):
            name = name.strip().lstrip("*")
            if name:
                out[name] = (p.type + " " + " ".join(p.desc)).strip()
    return out


def _signature_params(obj, is_method):
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    names = [p.name for p in sig.parameters.values()]
    if is_method and names and names[0] in ("self", "cls"):
        names = names[1:]
    return names


def _needs_unit(name):
    return name in PHYSICAL or name.endswith("_hz")


@pytest.mark.parametrize(("qualname", "obj", "kind"), ITEMS)
def test_public_item_has_numpydoc_docstring(qualname, obj, kind):
    target = obj.fget if kind == "property" else obj
    parsed, doc = _parse(target, qualname)
    assert parsed["Summary"] and parsed["Summary"][0].strip(), f"{qualname}: no one-line summary"
    if kind == "property":
        return
    is_class = kind == "class"
    params = _signature_params(obj, kind == "method")
    if is_class:
        params = [p for p in params if p not in ("args", "kwargs")]
        documented = _documented(parsed["Parameters"]) | _documented(parsed["Attributes"])
        where = "Parameters or Attributes"
    else:
        documented = _documented(parsed["Parameters"]) | _documented(parsed["Other Parameters"])
        where = "Parameters"
    missing = [p for p in params if p not in documented]
    assert not missing, f"{qualname}: parameters {missing} not documented in its {where} section"
    if not is_class:
        extra = [p for p in _documented(parsed["Parameters"]) if p not in params]
        assert not extra, f"{qualname}: documents {extra}, which are not in its signature {params}"
    no_unit = [p for p in params if _needs_unit(p) and not re.search(r"\[[^\]]+\]", documented[p])]
    assert not no_unit, f"{qualname}: physical parameters {no_unit} have no unit in brackets"


@pytest.mark.parametrize("qualname", IMPLEMENTS_EQUATION)
def test_equation_is_cited(qualname):
    modname, name = qualname.rsplit(".", 1)
    if not _exists(modname):
        pytest.skip(f"{modname} not written yet")
    obj = getattr(importlib.import_module(modname), name)
    doc = inspect.getdoc(obj) or ""
    assert CITATION.search(doc), f"{qualname}: the docstring does not name the equation it implements"


def test_checker_catches_an_undocumented_parameter():
    """The checker itself: a function with an undocumented parameter and a unitless speed fails."""

    def bad(model, speed, extra):
        """Do something.

        Parameters
        ----------
        model : Model
            The model.
        speed : float
            The speed.
        """

    with pytest.raises(AssertionError, match=r"\['extra'\] not documented"):
        test_public_item_has_numpydoc_docstring("symbogie.fake.bad", bad, "function")

    def unitless(speed):
        """Do something.

        Parameters
        ----------
        speed : float
            The speed.
        """

    with pytest.raises(AssertionError, match=r"\['speed'\] have no unit"):
        test_public_item_has_numpydoc_docstring("symbogie.fake.unitless", unitless, "function")


def test_citation_pattern_needs_a_reference():
    assert CITATION.search("The rail cofactor (paper eq 10).")
    assert CITATION.search("Residue form, model notes sec. 5.")
    assert not CITATION.search("Compute the rail cofactor of the equations.")


def test_every_module_of_symbogie_all_is_covered():
    """Every module behind ``symbogie.__all__`` is in MODULES (so nothing public escapes the check)."""
    import symbogie

    homes = set()
    for n in symbogie.__all__:
        obj = getattr(symbogie, n)
        homes.add(obj.__name__ if inspect.ismodule(obj) else obj.__module__)
    assert homes <= set(MODULES), sorted(homes - set(MODULES))
