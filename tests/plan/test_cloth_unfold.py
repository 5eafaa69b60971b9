"""The paper's cloth unfolding on the sample scenes (section VI-A): tangent plans neither stretch
nor compress the edge under either settings (the narrower cloth's keeps the arms' clearance by the
collision meshes, which its capsules alone do not). The Cartesian baseline read as the paper's
text (3-D metres, not normalised) over-stretches the wider and compresses the narrower cloth's
edge, as the paper saw; as the authors' code ran it (the edge in the plane, each set normalised)
its map also rescales the training edge by the ratio of the two folded edges' sizes, which turns
the rotated cloth's compression into a stretch and the narrower cloth's too, and lets the wider
pass."""

from typing import Literal

import pytest

from tests.plan.scenes import demonstration, state
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.registration import RegistrationParams
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.plan.gate import gate
from tsreg_cli.sample.scenes import unfold
from tsreg_cli.warp import warp_demonstration

SETTINGS = {
    "authors": RegistrationParams(),
    "text": RegistrationParams(normalize=False, cartesian="3d", tol=1e-5),
}


@pytest.fixture(scope="module")
def reports() -> dict[tuple[str, str, str], PlaybackReport]:
    demo = demonstration(unfold("train"))
    out: dict[tuple[str, str, str], PlaybackReport] = {}
    for name in ("test_rotated", "test_wide", "test_narrow"):
        test = state(unfold(name), 0)
        spaces: tuple[Literal["tangent", "cartesian"], ...] = ("tangent", "cartesian")
        for settings, params in SETTINGS.items():
            for space in spaces:
                warp, _ = warp_demonstration(demo, test, space, params=params)
                out[(settings, name, space)] = gate(warp, Cell(), force=False).report
    return out


Reports = dict[tuple[str, str, str], PlaybackReport]


@pytest.mark.parametrize("settings", SETTINGS)
def test_tangent_plans_neither_stretch_nor_compress(reports: Reports, settings: str) -> None:
    for name in ("test_rotated", "test_wide", "test_narrow"):
        report = reports[(settings, name, "tangent")]
        assert report.max_stretch <= 0.01
        assert report.max_compression <= 0.01
        assert abs(report.target_length_change) < 1e-9
        assert report.verdict == "pass", (name, report.violations)
        if name == "test_narrow":
            # the narrower cloth's corners are placed near each other: the forearms' capsules
            # come within the cell's 50 mm, their collision meshes do not
            assert report.arm_clearance is not None
            assert report.arm_clearance.distance >= Cell().clearances.arms
            assert report.arm_clearance.between == "left forearm and right forearm"


def _fails_by(report: PlaybackReport, kind: str) -> bool:
    return report.verdict == "fail" and any(v.kind == kind for v in report.violations)


def test_text_cartesian_over_stretches_the_wider_and_compresses_the_narrower(
    reports: Reports,
) -> None:
    wide, narrow = (
        reports[("text", "test_wide", "cartesian")],
        reports[("text", "test_narrow", "cartesian")],
    )
    assert wide.max_stretch > 0.01 and _fails_by(wide, "stretch")
    assert narrow.max_compression > 0.02 and narrow.target_length_change < -0.02
    assert _fails_by(narrow, "compression")
    rotated = reports[("text", "test_rotated", "cartesian")]
    assert rotated.target_length_change < -0.1 and _fails_by(rotated, "compression")


def test_authors_cartesian_rescales_by_the_folded_edges_sizes(reports: Reports) -> None:
    rotated = reports[("authors", "test_rotated", "cartesian")]
    assert rotated.target_length_change > 0.03 and _fails_by(rotated, "stretch")
    narrow = reports[("authors", "test_narrow", "cartesian")]
    assert narrow.max_stretch > 0.01 and _fails_by(narrow, "stretch")
    wide = reports[("authors", "test_wide", "cartesian")]
    assert wide.verdict == "pass" and wide.target_length_change < -0.01
