"""Parameter studies (symbogie.sweep): the store holds exactly what direct calls give.

Every stored number is compared with a direct call of the public API on a model
built here independently of the sweep's parameter machinery (dataclasses
rebuilt by hand); the only tolerance is exact equality (the same function on
the same inputs is deterministic), NaN where a model failed. Resumption is
checked against an uninterrupted run of the same study, array by array, and
the number of chunks recomputed is counted. Latin-hypercube stratification is
checked with CDFs written here (``math.erf``), not the sampler's inverse CDF.
"""

from __future__ import annotations

import math
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from helpers import ROOT

xr = pytest.importorskip("xarray")
zarr = pytest.importorskip("zarr")

import symbogie  # noqa: E402
import symbogie.sweep as sweep  # noqa: E402
from symbogie import Model, Spring, Track, presets  # noqa: E402
from symbogie.app import cli  # noqa: E402
from symbogie.sweep import runner  # noqa: E402

BASE = presets.mazilu_gheti()


def grid_study(tmp_path, *, num_f=12, chunk=2, extra="", quantities='["contact_force", "wheel", "rail", '
               '"peak_deflection"]', speeds="[40.0, 60.0, 80.0]", name="study.toml"):
    text = f"""
model = "mazilu-gheti"
chunk_size = {chunk}
[outputs]
frequency_hz = {{ start = 10.0, stop = 150.0, num = {num_f} }}
quantities = {quantities}
{extra}
[[vary]]
parameter = "support[2].stiffness"
logspace = [100e6, 400e6, 3]
[[vary]]
parameter = "vehicle.speed"
values = {speeds}
"""
    p = tmp_path / name
    p.write_text(text)
    return p


def by_hand(ballast_stiffness=None, speed=None, wheel_mass=None):
    """The preset with the ballast stiffness / speed / wheel mass changed, built without symbogie.sweep."""
    t = BASE.track
    support = t.support
    if ballast_stiffness is not None:
        support = (support[0], support[1], Spring(ballast_stiffness, support[2].damping))
    v = BASE.vehicle
    if speed is not None:
        v = replace(v, speed=speed)
    if wheel_mass is not None:
        v = replace(v, wheel_mass=wheel_mass)
    return Model(Track(t.rail, support), v)


def open_store(path):
    return xr.open_zarr(str(path)).load()


def assert_same_store(a, b):
    for name in a.data_vars:
        if name == "chunk_record":
            continue
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    assert set(a.data_vars) == set(b.data_vars)
    np.testing.assert_array_equal(a["chunk_record"].values[:, 0], b["chunk_record"].values[:, 0])


# -- results equal direct calls ----------------------------------------------------------------------------
def test_grid_store_equals_direct_frf_and_deflection(tmp_path):
    study = grid_study(tmp_path)
    out = tmp_path / "r.zarr"
    s = sweep.run(study, out=out, workers=1)
    assert (s.n_models, s.n_chunks, s.computed, s.skipped, s.complete) == (9, 6, 6, 0, True)
    ds = open_store(out)
    assert ds["contact_force"].dims == ("support_2_stiffness", "vehicle_speed", "frequency", "wheel")
    assert ds["contact_force"].dtype == np.complex128  # complex stored as complex
    np.testing.assert_allclose(ds["support_2_stiffness"].values, [100e6, 200e6, 400e6], rtol=1e-15)
    assert ds["support_2_stiffness"].attrs["units"] == "N/m^2"
    assert ds["support_2_stiffness"].attrs["parameter"] == "support[2].stiffness"
    assert ds["vehicle_speed"].attrs["units"] == "m/s"
    assert ds["frequency"].attrs["units"] == "Hz"
    assert ds["contact_force"].attrs["units"] == "N/m"
    assert ds["wheel_displacement"].attrs["units"] == "m/m"
    assert list(ds["wheel"].values) == [1, 2, 3]
    f = np.linspace(10.0, 150.0, 12)
    x = np.linspace(-(2.10 + 2.25) - 8.0, 8.0, 161)
    for i in range(3):
        for j, v in enumerate([40.0, 60.0, 80.0]):
            m = by_hand(ballast_stiffness=ds["support_2_stiffness"].values[i], speed=v)
            r = symbogie.frf(m, f)
            np.testing.assert_array_equal(ds["contact_force"].values[i, j], r.contact_force)
            np.testing.assert_array_equal(ds["wheel_displacement"].values[i, j], r.wheel)
            np.testing.assert_array_equal(ds["rail_displacement"].values[i, j], r.rail)
            assert ds["peak_deflection"].values[i, j] == np.max(symbogie.deflection(m, x))
            assert ds["error"].values[i, j] == ""
    assert ds["chunk_record"].values[:, 0].tolist() == [1] * 6


def test_sample_store_equals_direct_resonances_padded(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep.store, "_capacity", lambda study: 1)  # room for 1: the mode axes must grow, then trim
    data = {
        "model": "mazilu-gheti",
        "outputs": {"quantities": ["undamped_resonances", "resonances"], "resonance_band_hz": [40.0, 120.0]},
        "sample": {"n": 3, "seed": 7, "method": "random",
                   "parameter": [{"name": "vehicle.wheel_mass", "distribution": "uniform", "low": 900.0,
                                  "high": 1100.0}]},
    }
    study = sweep.parse_study(data)
    out = tmp_path / "s.zarr"
    sweep.run(study, out=out, workers=1)
    ds = open_store(out)
    masses = ds["vehicle_wheel_mass"].values
    assert ds["vehicle_wheel_mass"].dims == ("sample",)
    assert ds["vehicle_wheel_mass"].attrs["units"] == "kg"
    assert "vehicle_wheel_mass" in ds.coords  # a coordinate, not a data variable
    np.testing.assert_array_equal(masses, np.random.default_rng(7).uniform(900.0, 1100.0, 3))
    for q, undamped, dim in (("undamped_resonances", True, "mode"), ("resonances", False, "damped_mode")):
        direct = [symbogie.resonances(by_hand(wheel_mass=M), undamped=undamped, fmin=40.0, fmax=120.0).frequency_hz
                  for M in masses]
        top = max(len(d) for d in direct)
        assert ds.sizes[dim] == top  # padded to the largest count, no wider
        for i, d in enumerate(direct):
            expect = np.full(top, np.nan)
            expect[: len(d)] = d
            np.testing.assert_array_equal(ds[q].values[i], expect)
            assert ds[q].attrs["units"] == "Hz"


def test_named_layer_key_and_api_model(tmp_path):
    t = BASE.track
    named = Model(Track(t.rail, (replace(t.support[0], name="pad"), t.support[1],
                                 replace(t.support[2], name="ballast"))), BASE.vehicle)
    study = sweep.parse_study({
        "model": named,
        "outputs": {"quantities": ["contact_force"], "frequency_hz": [50.0, 100.0]},
        "vary": [{"parameter": "ballast.stiffness", "values": [100e6, 300e6]},
                 {"parameter": "pad.damping", "values": [0.0, 5e4]}],
    })
    assert [p.path for p in study.parameters] == ["support[2].stiffness", "support[0].damping"]
    out = tmp_path / "n.zarr"
    sweep.run(study, out=out, workers=1)
    ds = open_store(out)
    assert ds["ballast_stiffness"].attrs["long_name"] == "ballast stiffness"
    assert ds["pad_damping"].attrs["units"] == "N s/m^2"
    m = Model(Track(t.rail, (Spring(t.support[0].stiffness, 5e4), t.support[1], Spring(300e6, t.support[2].damping))),
              BASE.vehicle)
    np.testing.assert_array_equal(ds["contact_force"].values[1, 1], symbogie.frf(m, [50.0, 100.0]).contact_force)


# -- failures are data --------------------------------------------------------------------------------------
def test_failing_models_recorded_not_fatal(tmp_path):
    data = {
        "model": "mazilu-gheti",
        "chunk_size": 4,
        "outputs": {"quantities": ["contact_force"], "frequency_hz": [30.0, 90.0]},
        "sample": {"n": 12, "seed": 3, "method": "random",
                   "parameter": [{"name": "vehicle.speed", "distribution": "normal", "mean": 10.0, "std": 30.0}]},
    }
    out = tmp_path / "f.zarr"
    s = sweep.run(sweep.parse_study(data), out=out, workers=1)
    ds = open_store(out)
    v = ds["vehicle_speed"].values
    bad = v <= 0
    assert 0 < bad.sum() < v.size  # the seed gives both kinds
    assert s.failed_models == bad.sum() and s.complete
    for i, speed in enumerate(v):
        if bad[i]:
            assert ds["error"].values[i].startswith("ValueError: vehicle.speed")
            assert np.all(np.isnan(ds["contact_force"].values[i].real))
        else:
            assert ds["error"].values[i] == ""
            direct = symbogie.frf(by_hand(speed=float(speed)), [30.0, 90.0]).contact_force
            np.testing.assert_array_equal(ds["contact_force"].values[i], direct)


# -- sampling ---------------------------------------------------------------------------------------------
def _phi(z):
    return 0.5 * (1.0 + math.erf(z / math.sqrt(2.0)))


def test_latin_hypercube_stratified_and_reproducible():
    n = 40
    data = {
        "model": "mazilu-gheti",
        "outputs": {"quantities": ["peak_deflection"]},
        "sample": {"n": n, "seed": 11, "parameter": [
            {"name": "support[2].stiffness", "distribution": "uniform", "low": 100e6, "high": 500e6},
            {"name": "vehicle.speed", "distribution": "normal", "mean": 60.0, "std": 5.0},
            {"name": "support[0].stiffness", "distribution": "lognormal", "mu": math.log(400e6), "sigma": 0.2},
        ]},
    }
    a = sweep.parse_study(data)
    assert a.method == "latin-hypercube"
    cdfs = [
        lambda x: (x - 100e6) / 400e6,
        lambda x: _phi((x - 60.0) / 5.0),
        lambda x: _phi((math.log(x) - math.log(400e6)) / 0.2),
    ]
    for j, cdf in enumerate(cdfs):
        strata = sorted(int(math.floor(cdf(x) * n)) for x in a.samples[:, j])
        assert strata == list(range(n)), j  # each of the n strata exactly once
    b = sweep.parse_study(data)
    np.testing.assert_array_equal(a.samples, b.samples)
    assert a.hash == b.hash
    data["sample"]["seed"] = 12
    c = sweep.parse_study(data)
    assert not np.array_equal(a.samples, c.samples) and c.hash != a.hash


# -- resumable -----------------------------------------------------------------------------------------------
class Stop(Exception):
    pass


def test_resume_after_interrupt_same_store_and_counted(tmp_path, monkeypatch):
    study = grid_study(tmp_path, chunk=1)  # 9 chunks
    ref = tmp_path / "ref.zarr"
    sweep.run(study, out=ref, workers=1)

    calls = []
    real = runner.evaluate
    monkeypatch.setattr(runner, "evaluate", lambda st, values: (calls.append(len(values)), real(st, values))[1])

    def stop_after_four(done, total, rate, eta):
        if done == 4:
            raise Stop

    out = tmp_path / "part.zarr"
    with pytest.raises(Stop):
        sweep.run(study, out=out, workers=1, progress=stop_after_four)
    assert len(calls) == 4
    part = open_store(out)
    assert part["chunk_record"].values[:, 0].tolist() == [1] * 4 + [0] * 5
    assert np.all(np.isnan(part["peak_deflection"].values.ravel()[4:]))
    s = sweep.run(study, out=out, workers=1)
    assert (s.computed, s.skipped, s.complete) == (5, 4, True)
    assert len(calls) == 9  # finished chunks were not recomputed
    assert_same_store(open_store(out), open_store(ref))
    s = sweep.run(study, out=out, workers=1)
    assert (s.computed, s.skipped) == (0, 9) and len(calls) == 9


def test_changed_study_refused(tmp_path):
    study = grid_study(tmp_path)
    out = tmp_path / "r.zarr"
    sweep.run(study, out=out, workers=1)
    before = open_store(out)
    changed = grid_study(tmp_path, speeds="[40.0, 60.0, 81.0]", name="changed.toml")
    with pytest.raises(ValueError, match="refusing to resume"):
        sweep.run(changed, out=out, workers=1)
    assert_same_store(open_store(out), before)
    (tmp_path / "plain").mkdir()
    with pytest.raises(ValueError, match="not a symbogie sweep store"):
        sweep.run(study, out=tmp_path / "plain", workers=1)


def _chunks_done(path):
    try:
        rec = zarr.open_group(str(path), mode="r", use_consolidated=False)["chunk_record"][:, 0]
    except Exception:  # noqa: BLE001 - not created yet
        return 0
    return int(rec.sum())


def test_killed_process_resumes(tmp_path):
    """SIGKILL the CLI mid-run; the rerun computes only the missing chunks and gives the same store."""
    study = grid_study(tmp_path, chunk=1, num_f=400, extra="", speeds="[" + ", ".join(
        str(v) for v in np.linspace(30.0, 90.0, 12)) + "]")  # 36 chunks
    ref = tmp_path / "ref.zarr"
    sweep.run(study, out=ref, workers=1)
    out = tmp_path / "killed.zarr"
    exe = Path(sys.executable).parent / "symbogie"
    proc = subprocess.Popen([str(exe), "sweep", str(study), "--out", str(out), "--workers", "1"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.monotonic()
    while _chunks_done(out) < 3 and proc.poll() is None and time.monotonic() - t0 < 60:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_done = _chunks_done(out)
    assert 3 <= n_done < 36, n_done
    s = sweep.run(study, out=out, workers=1)
    assert s.skipped == n_done and s.computed == 36 - n_done and s.complete
    assert_same_store(open_store(out), open_store(ref))


# -- a Dask cluster ---------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_local_cluster_with_a_killed_worker_equals_serial(tmp_path):
    """2 workers, one SIGKILLed after the first chunk: every chunk present and equal to a serial run.

    Once with the results sent back and written here, once with the workers writing the FRFs.
    """
    distributed = pytest.importorskip("distributed")
    study = grid_study(tmp_path, chunk=1, num_f=200, speeds="[" + ", ".join(
        str(v) for v in np.linspace(30.0, 90.0, 6)) + "]")  # 18 chunks
    serial = tmp_path / "serial.zarr"
    sweep.run(study, out=serial, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cl, \
            distributed.Client(cl) as client:
        for write in ("driver", "workers"):
            client.wait_for_workers(2, timeout=60)
            pids = client.run(os.getpid)
            killed = []

            def kill_one(done, total, rate, eta, pids=pids, killed=killed):
                if not killed:
                    pid = next(iter(pids.values()))
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)

            out = tmp_path / f"cluster-{write}.zarr"
            s = sweep.run(study, out=out, scheduler=client, progress=kill_one, write=write)
            assert killed
            assert s.complete and s.failed_chunks == () and s.computed == 18, write
            assert_same_store(open_store(out), open_store(serial))


# -- command line ---------------------------------------------------------------------------------------------
def test_cli_runs_and_resumes(tmp_path, capsys):
    study = grid_study(tmp_path)
    out = tmp_path / "cli.zarr"
    rc = cli.main(["sweep", str(study), "--out", str(out), "--workers", "2"])  # a process pool, workers write
    text, err = capsys.readouterr()
    assert rc == 0, err
    assert "9 models in 6 chunks" in text and "computed 6 chunks on ProcessPool(2)" in text
    assert "failed models: 0" in text
    rc = cli.main(["sweep", str(study), "--out", str(out), "--workers", "1"])
    text, err = capsys.readouterr()
    assert rc == 0 and "skipped 6" in text
    ref = tmp_path / "api.zarr"
    sweep.run(study, out=ref, workers=1)
    assert_same_store(open_store(out), open_store(ref))


BAD = [
    ('[[vary]]\nparameter = "support[2].stifness"\nvalues = [1e8]', "vary[0].parameter",
     "did you mean 'support[2].stiffness'"),
    ('[[vary]]\nparameter = "support[2].stiffness"\nvalues = []', "vary[0].values", "empty axis"),
    ('[[vary]]\nparameter = "support[2].stiffness"\nvalues = [1e8, -2e8]', "vary[0].values[1]", "must be > 0"),
    ('[[vary]]\nparameter = "vehicle.speed"\nlinspace = [10.0, 20.0, 0]', "vary[0].linspace[2]", "must be > 0"),
    ('[[vary]]\nparameter = "support[5].stiffness"\nvalues = [1e8]', "vary[0].parameter", "out of range"),
    ('[[vary]]\nparameter = "rail.shear_stiffness"\nvalues = [1e8]', "vary[0].parameter", "Timoshenko"),
    ('[[vary]]\nparameter = "vehicle.speed"\nvalues = [0.0, 10.0]', "vary[0].values[0]", "vehicle.speed > 0"),
    ('[[vary]]\nparamter = "vehicle.speed"\nvalues = [10.0]', "vary[0]", "did you mean 'parameter'"),
    ('[sample]\nn = 10\n[[sample.parameter]]\nname = "vehicle.speed"\ndistribution = "lognorm"\nmu = 1.0\n'
     'sigma = 0.1', "sample.parameter[0].distribution", "did you mean 'lognormal'"),
    ('[sample]\nn = 0\n[[sample.parameter]]\nname = "vehicle.speed"\ndistribution = "uniform"\nlow = 1.0\nhigh = 2.0',
     "sample.n", "must be > 0"),
    ('[sample]\nn = 5\n[[sample.parameter]]\nname = "vehicle.speed"\ndistribution = "normal"\nmean = 1.0\nstd = -2.0',
     "sample.parameter[0].std", "must be > 0"),
    ('[sample]\nn = 5\nmethod = "latin"\n[[sample.parameter]]\nname = "vehicle.speed"\ndistribution = "uniform"\n'
     'low = 1.0\nhigh = 2.0', "sample.method", "did you mean 'latin-hypercube'"),
    ("", "study", "got neither"),
    ('outptus = 1\n[[vary]]\nparameter = "vehicle.speed"\nvalues = [10.0]', "study", "did you mean 'outputs'"),
]


@pytest.mark.parametrize(("body", "field", "message"), BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_study_one_line_exit_2_nothing_written(tmp_path, capsys, body, field, message):
    head = 'model = "mazilu-gheti"\n'
    outputs = '[outputs]\nfrequency_hz = [50.0]\nquantities = ["contact_force"]\n'
    if body.startswith("outptus"):
        text = head + body.split("\n", 1)[0] + "\n" + outputs + body.split("\n", 1)[1]
    else:
        text = head + outputs + body
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=re.escape(field)):
        sweep.load_study(p)
    out = tmp_path / "bad.zarr"
    rc = cli.main(["sweep", str(p), "--out", str(out)])
    _, err = capsys.readouterr()
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("symbogie: error: ") and "Traceback" not in err
    assert field in err and message in err, err
    assert sorted(os.listdir(tmp_path)) == ["bad.toml"]  # nothing written


def test_cli_bad_options(tmp_path, capsys):
    study = grid_study(tmp_path)
    for args, part in ((["--workers", "0"], "--workers"), (["--workers", "x"], "--workers")):
        rc = cli.main(["sweep", str(study), "--out", str(tmp_path / "o.zarr"), *args])
        _, err = capsys.readouterr()
        assert rc == 2 and part in err and err.count("\n") == 1
    rc = cli.main(["sweep", str(study), "--out", str(tmp_path / "missing" / "o.zarr")])
    _, err = capsys.readouterr()
    assert rc == 2 and "does not exist" in err
    assert sorted(os.listdir(tmp_path)) == ["study.toml"]


# -- plot, example, light core --------------------------------------------------------------------------------------
def test_plot_one_and_two_parameters(tmp_path):
    import matplotlib

    matplotlib.use("Agg")

    study = grid_study(tmp_path)
    out = tmp_path / "p.zarr"
    sweep.run(study, out=out, workers=1)
    ds = open_store(out)
    peak = np.abs(ds["contact_force"].values[:, :, :, 1]).max(axis=2)  # wheel 2, max over frequency
    ax = sweep.plot(out, "contact_force", x="vehicle.speed", wheel=2, select={"support_2_stiffness": 200e6})
    xs, ys = ax.lines[0].get_data()
    np.testing.assert_array_equal(xs, [40.0, 60.0, 80.0])
    np.testing.assert_array_equal(ys, peak[1])
    ax = sweep.plot(ds, "peak_deflection", x="support[2].stiffness", y="vehicle_speed")
    np.testing.assert_array_equal(np.asarray(ax.collections[0].get_array()).ravel(),
                                  ds["peak_deflection"].values.T.ravel())
    with pytest.raises(ValueError, match="select: fix the other grid axes support_2_stiffness"):
        sweep.plot(ds, "contact_force", x="vehicle_speed")
    with pytest.raises(ValueError, match="not a varied parameter"):
        sweep.plot(ds, "contact_force", x="rail.mass")


def test_example_study_parses():
    study = sweep.load_study(ROOT / "examples" / "study_pad_ballast.toml")
    assert study.n_models == 12 and [p.path for p in study.parameters] == ["support[0].stiffness",
                                                                           "support[2].stiffness"]
    assert study.dims == ("pad_stiffness", "ballast_stiffness")
    np.testing.assert_allclose(study.axes[1].values, [50e6, 100e6, 200e6, 400e6], rtol=1e-14)


def test_core_import_stays_light():
    code = ("import sys, symbogie, symbogie.sweep; "
            "print(sorted(m for m in ('dask', 'distributed', 'xarray', 'zarr') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"



def test_process_pool_without_distributed_equals_serial(tmp_path, monkeypatch):
    study = grid_study(tmp_path)
    serial = tmp_path / "serial.zarr"
    sweep.run(study, out=serial, workers=1)
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    out = tmp_path / "pool.zarr"
    s = sweep.run(study, out=out, workers=2)
    assert s.executor == "ProcessPool(2)" and s.complete
    assert_same_store(open_store(out), open_store(serial))
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=2) as pool:  # an executor of the caller's, left open
        s = sweep.run(study, out=tmp_path / "own.zarr", scheduler=pool, write="workers")
        assert s.executor == "ProcessPoolExecutor(2)" and pool.submit(int, "7").result() == 7
    assert_same_store(open_store(tmp_path / "own.zarr"), open_store(serial))


def test_cli_without_the_extra_names_it(tmp_path, capsys, monkeypatch):
    study = grid_study(tmp_path)
    monkeypatch.setitem(sys.modules, "zarr", None)
    rc = cli.main(["sweep", str(study), "--out", str(tmp_path / "o.zarr")])
    _, err = capsys.readouterr()
    assert rc == 2 and err.count("\n") == 1 and "pip install 'symbogie[sweep]'" in err
    assert sorted(os.listdir(tmp_path)) == ["study.toml"]


def test_model_file_relative_to_the_study_with_named_layers(tmp_path):
    three = presets.three_layer()
    layers = list(three.support)
    layers[4] = replace(layers[4], name="subgrade")
    base = Model(Track(three.rail, tuple(layers)), BASE.vehicle)
    (tmp_path / "models").mkdir()
    symbogie.save_model(base, tmp_path / "models" / "track.toml")
    (tmp_path / "study.toml").write_text(
        'model = "models/track.toml"\n[outputs]\nfrequency_hz = [40.0, 80.0]\nquantities = ["rail"]\n'
        '[[vary]]\nparameter = "subgrade.stiffness"\nvalues = [40e6, 160e6]\n'
        '[[vary]]\nparameter = "support[3].mass"\nvalues = [300.0]\n'
    )
    study = sweep.load_study(tmp_path / "study.toml")
    assert [p.path for p in study.parameters] == ["support[4].stiffness", "support[3].mass"]
    assert study.parameters[1].units == "kg/m"
    out = tmp_path / "r.zarr"
    sweep.run(study, out=out, workers=1)
    ds = open_store(out)
    t = base.track
    s = list(t.support)
    s[3] = replace(s[3], mass=300.0)
    s[4] = Spring(160e6, s[4].damping)
    direct = symbogie.frf(Model(Track(t.rail, tuple(s)), base.vehicle), [40.0, 80.0]).rail
    np.testing.assert_array_equal(ds["rail_displacement"].values[1, 0], direct)
    assert ds["subgrade_stiffness"].attrs["long_name"] == "subgrade stiffness"


def test_failed_chunk_left_out_then_retried(tmp_path, monkeypatch, capsys):
    study = grid_study(tmp_path, chunk=1)
    ref = tmp_path / "ref.zarr"
    sweep.run(study, out=ref, workers=1)
    real = runner.evaluate

    def crash_on_second(st, values):
        if values[0][1] == 60.0 and values[0][0] < 150e6:  # the chunk of (100e6, 60 m/s)
            raise MemoryError("simulated loss of a worker")
        return real(st, values)

    monkeypatch.setattr(runner, "evaluate", crash_on_second)
    out = tmp_path / "r.zarr"
    s = sweep.run(study, out=out, workers=1)
    assert s.failed_chunks == (1,) and not s.complete and s.computed == 8
    rc = cli.main(["sweep", str(study), "--out", str(out), "--workers", "1"])
    _, err = capsys.readouterr()
    assert rc == 2 and "1 chunk(s) failed" in err and "rerun" in err
    monkeypatch.setattr(runner, "evaluate", real)
    s = sweep.run(study, out=out, workers=1)
    assert (s.computed, s.skipped, s.complete) == (1, 8, True)
    assert_same_store(open_store(out), open_store(ref))


def test_progress_bar_counts_chunks_with_rate_and_eta(tmp_path):
    from symbogie.app.output import Progress

    study = grid_study(tmp_path)  # 6 chunks
    out = tmp_path / "p.zarr"
    with Progress(100, enabled=False) as bar:
        s = sweep.run(study, out=out, workers=1, progress=bar)
        assert bar.total == 6 and bar.done == 6 and s.computed == 6
        assert re.fullmatch(r"9/9 models, [0-9.e+]+ models/s, ETA 0:00", bar.label), bar.label
    seen = []
    sweep.run(study, out=tmp_path / "r.zarr", workers=1, progress=lambda *a: seen.append(a))
    assert [a[:2] for a in seen] == [(2, 9), (3, 9), (5, 9), (6, 9), (8, 9), (9, 9)]
    assert all(a[2] > 0 and a[3] >= 0 for a in seen) and seen[-1][3] == 0


def test_the_docs_study_snippets_parse():
    import tomllib

    text = (ROOT / "docs" / "sweep.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    grid = sweep.parse_study(tomllib.loads(blocks[0]))
    assert grid.shape == (3, 4) and grid.chunk_size == 4 and grid.dims == ("pad_stiffness", "ballast_stiffness")
    head = blocks[0].split("[[vary]]")[0]
    sample = sweep.parse_study(tomllib.loads(head + blocks[1]))
    assert sample.shape == (10000,) and sample.method == "latin-hypercube"
    assert np.all(sample.samples[:, 1] >= 20.0) and np.all(sample.samples[:, 1] < 120.0)


def test_plot_of_a_sampled_study(tmp_path):
    import matplotlib

    matplotlib.use("Agg")

    data = {
        "model": "mazilu-gheti",
        "outputs": {"quantities": ["peak_deflection"]},
        "sample": {"n": 6, "seed": 5, "parameter": [
            {"name": "ballast.stiffness", "distribution": "uniform", "low": 100e6, "high": 400e6},
            {"name": "rail.mass", "distribution": "normal", "mean": 60.0, "std": 2.0}]},
    }
    out = tmp_path / "s.zarr"
    sweep.run(sweep.parse_study(data), out=out, workers=1)
    ds = open_store(out)
    ax = sweep.plot(out, "peak_deflection", x="ballast.stiffness")
    xs, ys = ax.lines[0].get_data()
    np.testing.assert_array_equal(xs, ds["ballast_stiffness"].values)
    np.testing.assert_array_equal(ys, ds["peak_deflection"].values)
    ax = sweep.plot(ds, "peak_deflection", x="ballast_stiffness", y="rail.mass")
    sc = ax.collections[0]
    np.testing.assert_array_equal(sc.get_offsets()[:, 1], ds["rail_mass"].values)
    np.testing.assert_array_equal(np.asarray(sc.get_array()), ds["peak_deflection"].values)
    assert ds["rail_mass"].attrs["distribution"] == "normal"


@pytest.mark.slow
def test_local_cluster_on_request_equals_the_process_pool(tmp_path):
    pytest.importorskip("distributed")
    study = grid_study(tmp_path)
    a, b = tmp_path / "pool.zarr", tmp_path / "cluster.zarr"
    sa = sweep.run(study, out=a, workers=2)
    sb = sweep.run(study, out=b, workers=2, scheduler="local-cluster")
    assert sa.complete and sb.complete
    assert_same_store(open_store(a), open_store(b))
