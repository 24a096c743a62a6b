"""Model files (TOML): round trip, examples, and every bad input naming its field."""

import copy
import math
import os
from importlib import resources

import pytest
from helpers import EXAMPLES
from hypothesis import given
from hypothesis import strategies as st

from symbogie import Mass, Model, Rail, Spring, Track, Vehicle, presets
from symbogie.model import io


def paper_dict():
    return io.model_to_dict(presets.mazilu_gheti())


# -- round trips ------------------------------------------------------------------------------------
def test_paper_preset_round_trips_through_a_file(tmp_path):
    m = presets.mazilu_gheti()
    path = tmp_path / "m.toml"
    io.save_model(m, path)
    assert io.load_model(path) == m
    assert [p.name for p in tmp_path.iterdir()] == ["m.toml"]  # no temporary left behind


def test_model_to_dict_has_exactly_the_issue_keys():
    d = paper_dict()
    assert set(d) == {"rail", "support", "vehicle"}
    assert d["rail"] == {"bending_stiffness": 6.42e6, "mass": 60.0}
    assert d["support"] == [
        {"kind": "spring", "name": "pad", "stiffness": 400e6, "damping": 92.95e3},
        {"kind": "mass", "name": "sleepers", "mass": 129.0},
        {"kind": "spring", "name": "ballast", "stiffness": 400e6, "damping": 92.95e3},
    ]
    assert d["vehicle"] == {
        "speed": 60.0,
        "wheel_mass": 1000.0,
        "axle_spacing": [2.10, 2.25],
        "static_load": 100e3,
        "contact_stiffness": 1.5e9,
    }


positive = st.floats(min_value=1e-6, max_value=1e12, allow_nan=False, allow_infinity=False)


@given(
    n_layers=st.integers(0, 2),
    values=st.lists(positive, min_size=12, max_size=12),
    spacing=st.lists(st.floats(0.1, 50.0), min_size=0, max_size=5),
    per_wheel=st.booleans(),
    speed=st.floats(-300.0, 300.0),
)
def test_round_trip_is_exact_for_any_model(tmp_path_factory, n_layers, values, spacing, per_wheel, speed):
    support = [Spring(values[0], values[1] * 1e-6)]
    for j in range(n_layers):
        support += [Mass(values[2 + 2 * j]), Spring(values[3 + 2 * j], 0.0 if j else values[6])]
    n = len(spacing) + 1
    mass = tuple(values[7] * (1 + i) for i in range(n)) if per_wheel else values[7]
    load = tuple(values[8] * i for i in range(n)) if per_wheel else values[8]
    m = Model(
        Track(Rail(values[9], values[10]), support),
        Vehicle(
            speed=speed, wheel_mass=mass, axle_spacing=tuple(spacing), static_load=load, contact_stiffness=values[11]
        ),
    )
    assert io.loads(io.dumps(m)) == m
    assert io.model_from_dict(io.model_to_dict(m)) == m
    path = tmp_path_factory.mktemp("rt") / "model.toml"
    io.save_model(m, path)
    assert io.load_model(path) == m


def test_save_replaces_an_existing_file_atomically(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text("old")
    io.save_model(presets.mazilu_gheti(), path)
    assert io.load_model(path) == presets.mazilu_gheti()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.toml"]


def test_save_into_missing_directory_is_an_error_naming_it(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        io.save_model(presets.mazilu_gheti(), tmp_path / "nope" / "m.toml")


def test_damping_is_optional_and_defaults_to_zero():
    d = paper_dict()
    del d["support"][0]["damping"]
    assert io.model_from_dict(d).track.support[0].damping == 0.0


# -- the shipped files ------------------------------------------------------------------------------
def test_package_data_file_is_the_paper_preset():
    text = resources.files("symbogie.model").joinpath("data/mazilu_gheti.toml").read_text()
    assert io.loads(text) == presets.mazilu_gheti()


@pytest.mark.parametrize(
    "filename, preset",
    [
        ("mazilu_gheti.toml", "mazilu-gheti"),
        ("one_layer.toml", "mazilu-gheti-one-layer"),
        ("three_layer.toml", "mazilu-gheti-three-layer"),
        ("two_bogies.toml", "two-bogies"),
        ("timoshenko.toml", "mazilu-gheti-timoshenko"),
        ("slab_track.toml", "slab-track"),
        ("ballasted_sleepers.toml", "ballasted-sleepers"),
    ],
)
def test_examples_load_and_match_their_presets(filename, preset):
    m = io.load_model(EXAMPLES / filename)
    p = io.resolve_model(preset)
    assert m.track == p.track
    assert m.vehicle.masses == p.vehicle.masses
    assert m.vehicle.loads == p.vehicle.loads
    assert m.vehicle.offsets == pytest.approx(p.vehicle.offsets, rel=0, abs=1e-12)
    assert m.vehicle.speed == p.vehicle.speed


def test_example_topologies():
    topo = {f: io.load_model(EXAMPLES / f).track.topology for f in os.listdir(EXAMPLES)
            if f.endswith(".toml") and not f.startswith("study_")}  # study_*.toml: parameter studies
    assert topo == {
        "mazilu_gheti.toml": "SMS",
        "one_layer.toml": "S",
        "three_layer.toml": "SMSMS",
        "two_bogies.toml": "SMS",
        "timoshenko.toml": "SMS",
        "slab_track.toml": "SMS",
        "ballasted_sleepers.toml": "SMS",
        **({"bogie_body.toml": "SMS"} if (EXAMPLES / "bogie_body.toml").exists() else {}),
    }
    assert io.load_model(EXAMPLES / "two_bogies.toml").vehicle.n_wheels == 6


def test_resolve_model_prefers_files_and_suggests_presets(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert io.resolve_model("mazilu-gheti") == presets.mazilu_gheti()
    with pytest.raises(ValueError, match=r"MODEL: .*'mazilu-geti'.*did you mean 'mazilu-gheti'"):
        io.resolve_model("mazilu-geti")
    with pytest.raises(ValueError, match=r"nope\.toml: no such model file"):
        io.resolve_model("nope.toml")
    # a file of the preset's name wins
    m = presets.mazilu_gheti(speed=30.0)
    io.save_model(m, tmp_path / "mazilu-gheti")
    assert io.resolve_model("mazilu-gheti") == m


# -- bad input --------------------------------------------------------------------------------------
def mutate(fn):
    d = copy.deepcopy(paper_dict())
    fn(d)
    return d


BAD = [
    # (mutation, regex the message must match)
    (
        lambda d: d["support"][0].update(stifness=1.0),
        r"^support\[0\]\.stifness: unknown key; did you mean 'stiffness'\?",
    ),
    (
        lambda d: d["rail"].update(bending_stifness=1.0),
        r"^rail\.bending_stifness: unknown key; did you mean 'bending_stiffness'\?",
    ),
    (lambda d: d["vehicle"].update(sped=1.0), r"^vehicle\.sped: unknown key; did you mean 'speed'\?"),
    (lambda d: d.update(vehicel={}), r"^vehicel: unknown key; did you mean 'vehicle'\?"),
    (lambda d: d["vehicle"].update(colour="red"), r"^vehicle\.colour: unknown key; valid keys: speed, wheel_mass"),
    (
        lambda d: d["support"][1].update(stiffness=1.0),
        r"^support\[1\]\.stiffness: unknown key \(a mass layer has no stiffness: that is a spring layer's\); "
        r"valid keys: kind, name, mass, bending_stiffness",
    ),
    (
        lambda d: d["support"][0].update(kind="sprig"),
        r"^support\[0\]\.kind: expected 'spring' or 'mass', got 'sprig'; did you mean 'spring'\?",
    ),
    (lambda d: d["support"][0].pop("kind"), r"^support\[0\]\.kind: missing key"),
    (lambda d: d["support"][0].pop("stiffness"), r"^support\[0\]\.stiffness: missing key"),
    (lambda d: d["rail"].pop("mass"), r"^rail\.mass: missing key"),
    (lambda d: d["vehicle"].pop("axle_spacing"), r"^vehicle\.axle_spacing: missing key"),
    (lambda d: d.pop("rail"), r"^rail: missing table \[rail\]"),
    (lambda d: d.pop("support"), r"^support: missing array of tables \[\[support\]\]"),
    (lambda d: d.update(support=[]), r"^support: at least one layer is required"),
    (lambda d: d.update(support={"kind": "spring"}), r"^support: expected an array of tables"),
    (lambda d: d.update(rail=5), r"^rail: expected a table, got 5"),
    (lambda d: d["rail"].update(mass="60"), r"^rail\.mass: expected a number, got '60'"),
    (lambda d: d["rail"].update(mass=True), r"^rail\.mass: expected a number, got True"),
    (lambda d: d["support"][0].update(stiffness=[1.0]), r"^support\[0\]\.stiffness: expected a number, got \[1\.0\]"),
    (lambda d: d["rail"].update(bending_stiffness=0.0), r"^rail\.bending_stiffness: must be > 0, got 0\.0"),
    (lambda d: d["support"][0].update(stiffness=-4e8), r"^support\[0\]\.stiffness: must be > 0, got -400000000\.0"),
    (lambda d: d["support"][2].update(damping=-1.0), r"^support\[2\]\.damping: must be >= 0, got -1\.0"),
    (lambda d: d["support"][1].update(mass=0), r"^support\[1\]\.mass: must be > 0, got 0\.0"),
    (lambda d: d["support"][0].update(stiffness=math.inf), r"^support\[0\]\.stiffness: must be finite, got inf"),
    (lambda d: d["vehicle"].update(speed=math.nan), r"^vehicle\.speed: must be finite, got nan"),
    (lambda d: d["vehicle"].update(contact_stiffness=0.0), r"^vehicle\.contact_stiffness: must be > 0, got 0\.0"),
    (
        lambda d: d["vehicle"].update(wheel_mass=[1000.0, 1000.0]),
        r"^vehicle\.wheel_mass: 2 values given but vehicle\.axle_spacing \[2\.1, 2\.25\] describes 3 wheel",
    ),
    (lambda d: d["vehicle"].update(static_load=[1.0, 2.0, 3.0, 4.0]), r"^vehicle\.static_load: 4 values given"),
    (
        lambda d: d["vehicle"].update(wheel_mass=[1000.0, -1.0, 1000.0]),
        r"^vehicle\.wheel_mass\[1\]: must be > 0, got -1\.0",
    ),
    (lambda d: d["vehicle"].update(axle_spacing=[2.1, 0.0]), r"^vehicle\.axle_spacing\[1\]: must be > 0, got 0\.0"),
    (lambda d: d["vehicle"].update(axle_spacing=2.1), r"^vehicle\.axle_spacing: expected a list of spacings"),
    (lambda d: d["vehicle"].update(static_load=-5.0), r"^vehicle\.static_load: must be >= 0, got -5\.0"),
    (
        lambda d: d.update(support=[d["support"][0], d["support"][1]]),
        r"^support\[1\]\.kind: the chain must end in a spring",
    ),
    (lambda d: d.update(support=[d["support"][0], d["support"][0]]), r"^support\[1\]\.kind: expected 'mass'"),
]


@pytest.mark.parametrize("change, message", BAD)
def test_bad_dicts_name_the_field(change, message):
    with pytest.raises(ValueError, match=message):
        io.model_from_dict(mutate(change))


@pytest.mark.parametrize("change, message", BAD[:6])
def test_errors_from_files_also_name_the_file(tmp_path, change, message):
    path = tmp_path / "bad.toml"
    path.write_text(_dict_to_toml(mutate(change)))
    with pytest.raises(ValueError, match=message) as info:
        io.load_model(path)
    assert str(info.value).endswith(f"(in {path})")


def _dict_to_toml(d):
    lines = []
    for key, value in d.items():
        if isinstance(value, list):
            for layer in value:
                lines.append(f"[[{key}]]")
                lines += [f"{k} = {io._fmt(v)}" for k, v in layer.items()]
        else:
            lines.append(f"[{key}]")
            lines += [f"{k} = {io._fmt(v)}" for k, v in value.items()]
    return "\n".join(lines) + "\n"


def test_unknown_key_message_is_exactly_the_documented_one():
    d = mutate(lambda d: d["support"][0].update(stifness=1.0))
    with pytest.raises(ValueError) as info:
        io.model_from_dict(d)
    assert str(info.value) == "support[0].stifness: unknown key; did you mean 'stiffness'?"


def test_missing_file_names_the_path(tmp_path):
    path = tmp_path / "missing.toml"
    with pytest.raises(ValueError, match=rf"^{path}: no such model file$".replace("\\", "\\\\")):
        io.load_model(path)


def test_directory_is_not_a_model_file(tmp_path):
    with pytest.raises(ValueError, match="is a directory"):
        io.load_model(tmp_path)


@pytest.mark.parametrize("text", ["[rail\nmass = 1", "[rail]\nmass = = 1\n", "\x00", "a = 1\na = 2\n"])
def test_malformed_toml_names_the_path(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"bad\.toml: malformed TOML"):
        io.load_model(path)


def test_non_utf8_file_names_the_path(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_bytes(b"[rail]\nmass = 1 # \xff\n")
    with pytest.raises(ValueError, match=r"bad\.toml: not UTF-8"):
        io.load_model(path)


def test_model_to_dict_rejects_non_models():
    with pytest.raises(ValueError, match="model: expected a Model"):
        io.model_to_dict("mazilu-gheti")
