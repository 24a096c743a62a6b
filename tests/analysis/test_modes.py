"""Mode labels that tell the modes apart (symbogie.analysis.modes, issue 22).

The phase pattern of a label is checked against the null vector of ``A`` from a singular value
decomposition (not the Newton eigenvector the label is built from); the energy shares against the
modes' participation.
"""

from __future__ import annotations

import numpy as np

import symbogie
from symbogie import presets
from symbogie.analysis.modes import mode_label, phase_pattern, wheel_groups
from symbogie.analysis.scan import system_matrix_hz
from symbogie.model.io import resolve_model

PAPER = presets.mazilu_gheti()


def _null_vector(model, pole) -> np.ndarray:
    """The contact forces of the mode at ``pole`` by a singular value decomposition of ``A`` (not Newton's)."""
    A = system_matrix_hz(model, np.array([pole]))[0]
    return np.linalg.svd(A)[2][-1].conj()


def test_the_three_modes_of_the_paper_have_three_phase_patterns_checked_by_an_svd():
    res = symbogie.resonances(PAPER, undamped=True)
    patterns = [lab.split(" (")[0].removeprefix("wheels ") for lab in res.labels]
    assert patterns == ["+ - +", "+ 0 -", "+ + +"]  # three labels, three different modes
    for p, pat in zip(res.poles_hz, patterns):
        assert " ".join(phase_pattern(_null_vector(PAPER.without_damping(), p))) == pat
    for lab, d in zip(res.labels, res.participation):
        shares = [int(s) for s in lab.split("kinetic energy ")[1].split(" %")[0].split("/")]
        assert abs(sum(shares) - 100) <= 2  # rounded percentages of shares that add up to 1
        assert shares == [round(100 * d[f"wheel {i}"]) for i in (1, 2, 3)]
        assert lab.endswith("on track (P2-type)")


def test_two_bogies_give_in_phase_and_anti_phase_pairs_said_to_be_near_degenerate():
    model = resolve_model("two-bogies")
    res = symbogie.resonances(model, undamped=True, fmax=100.0)
    assert wheel_groups(model.vehicle) == [[0, 1, 2], [3, 4, 5]]
    assert len(res.labels) == 6 and len(set(res.labels)) == 6  # every mode told apart
    for k in range(3):
        pair = res.labels[2 * k : 2 * k + 2]
        assert {lab.split(", bogies in ")[1].split(";")[0] for lab in pair} == {"phase", "anti-phase"}
        for lab, other in zip(pair, res.poles_hz[2 * k : 2 * k + 2][::-1]):
            assert f"near-degenerate pair with {other.real:.4f} Hz" in lab
        # the pair splits by less than 1e-3 Hz (test_resonance: two bogies 8 m apart split by < 1e-3 Hz)
        assert abs(res.poles_hz[2 * k] - res.poles_hz[2 * k + 1]) < 1e-3
    for lab, p in zip(res.labels, res.poles_hz):  # the pattern of each bogie, by the SVD
        signs = phase_pattern(_null_vector(model.without_damping(), p))
        assert lab.startswith("wheels " + " ".join(signs[:3]) + " | " + " ".join(signs[3:]))


def test_phase_patterns_and_labels_of_single_bodies():
    assert phase_pattern([1.0, -0.9, 0.8]) == ["+", "-", "+"]
    assert phase_pattern([0.0, 2j, 0.05j, -1j]) == ["0", "+", "0", "-"]  # below 0.1 of the largest: at rest
    assert phase_pattern([1.0, 1j]) == ["+", "~"]  # a quarter period apart
    assert phase_pattern([0.0, 0.0]) == ["0", "0"]
    d = {"frame 1 bounce": 0.5, "frame 2 bounce": 0.5}
    anti = mode_label(d, {"frame 1 bounce": 1.0, "frame 2 bounce": -1.0})
    assert anti == "frame 1 bounce + frame 2 bounce in anti-phase"
    assert mode_label({"wheel 1": 1.0}, {"wheel 1": 1.0}) == "wheel 1 on track (P2-type)"
    body = resolve_model("mazilu-gheti-bogie-body")
    assert wheel_groups(body.vehicle) == [[0, 1, 2], [3, 4, 5]]
