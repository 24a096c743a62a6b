"""Generated kernels: up to date, cached for new chains, and free of SymPy on the numeric path."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from symbogie.numeric import kernels
from symbogie.numeric._kernels import BUILTIN, GENERATOR_VERSION
from symbogie.numeric.kernels import builtin_path
from symbogie.symbolic.codegen import kernel_source


@pytest.mark.parametrize("topology", sorted(BUILTIN))
def test_committed_kernel_is_up_to_date(topology):
    assert builtin_path(topology).read_text(encoding="utf-8") == kernel_source(topology, GENERATOR_VERSION), (
        f"regenerate with: python -m symbogie.numeric.kernels ({topology})"
    )


def test_kernel_docstring_lists_arguments_in_order():
    k = kernels.get_kernel("SMS")
    assert k.ARGUMENTS == ("omega", "V", "EI", "m1", "k1", "c1", "m2", "k2", "c2")
    doc = k.coefficients.__doc__
    positions = [doc.index(f"    {a} :") for a in k.ARGUMENTS]
    assert positions == sorted(positions)


def _run(code, env):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, capture_output=True, text=True)


def test_numeric_path_never_imports_sympy(tmp_path):
    env = dict(os.environ, SYMBOGIE_CACHE_DIR=str(tmp_path))
    out = _run(
        """
        import sys
        import symbogie
        from symbogie import presets
        for t in (presets.one_layer(), presets.mazilu_gheti_track(), presets.three_layer()):
            g = symbogie.receptance(t, [0.0, 50.0, 1000.0], [-1.0, 0.0, 2.0], speed=60.0)
        assert not any(m == 'sympy' or m.startswith('sympy.') for m in sys.modules), 'sympy imported'
        print('ok')
        """,
        env,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_new_chain_is_generated_once_and_cached(tmp_path):
    env = dict(os.environ, SYMBOGIE_CACHE_DIR=str(tmp_path))
    code = """
        import sys
        from symbogie import Track, Rail, Spring, Mass, receptance
        t = Track(Rail(6.42e6, 60.0), [Spring(4e8, 9e4), Mass(129.0), Spring(4e8, 9e4), Mass(300.0),
                                        Spring(2e8, 5e4), Mass(500.0), Spring(1e8, 5e4)])
        g = receptance(t, [10.0, 100.0], [0.0], speed=30.0)
        print('sympy' in sys.modules, repr(complex(g[1, 0])))
        """
    first = _run(code, env)
    assert first.returncode == 0, first.stderr
    files = list(tmp_path.glob("chain_SMSMSMS_*.py"))
    assert len(files) == 1 and kernels.cache_key("SMSMSMS") in files[0].name
    second = _run(code, env)
    assert second.returncode == 0, second.stderr
    used_sympy_first, value_first = first.stdout.split()
    used_sympy_second, value_second = second.stdout.split()
    assert used_sympy_first == "True" and used_sympy_second == "False"
    assert value_first == value_second


def test_cache_key_depends_on_topology_and_generator_version(monkeypatch):
    a = kernels.cache_key("SMSMSMS")
    assert a != kernels.cache_key("SMSMSMSMS")
    monkeypatch.setattr(kernels, "GENERATOR_VERSION", "999")
    assert kernels.cache_key("SMSMSMS") != a


def test_kernel_coefficients_match_sympy_numerically():
    """Evaluate the SymPy polynomial at random points and compare with the generated code."""
    import sympy as sp

    from symbogie.symbolic import derivation as dv

    rng = np.random.default_rng(1)
    for topo in ("S", "SMS", "SMSMS"):
        k = kernels.get_kernel(topo)
        P = dv.characteristic_polynomial(topo)
        syms = dv.symbols_for(topo)
        for _ in range(3):
            vals = {name: float(rng.uniform(0.5, 2.0)) for name in k.ARGUMENTS}
            subs = {dv.omega: vals["omega"], dv.V: vals["V"], **{syms[n]: vals[n] for n in syms}}
            expected = [complex(sp.N(c.subs(subs))) for c in P.all_coeffs()]
            got, _, _ = k.coefficients(*(vals[n] for n in k.ARGUMENTS))
            np.testing.assert_allclose(got[-len(expected):], expected, rtol=1e-13)
