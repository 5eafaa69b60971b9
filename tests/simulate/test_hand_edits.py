"""Programs edited by hand that must fail the playback: each edit is one a person could make on the
pendant or in the .LS text, and each removes a safeguard the planned program has. The unedited
program passes (checked first), so every failure below is the edit's."""

import re
from collections.abc import Callable

import numpy as np
import pytest

from tests.plan.samples import cloth_edge_warp, relay_warp, rope_drag_warp
from tsreg_cli.fanuc.frames import base_to_world, tool_matrix
from tsreg_cli.fanuc.parser import parse_ls
from tsreg_cli.kinematics.lrmate import from_fanuc
from tsreg_cli.kinematics.poses import matrix_wpr
from tsreg_cli.kinematics.solver import forward
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.models.warp import Warp
from tsreg_cli.plan.gate import gate, warp_goal
from tsreg_cli.simulate.playback import Playback, play_back

CELL = Cell()
Texts = dict[str, str]


def planned(warp: Warp) -> Texts:
    """The gate's programs as .LS text, arm -> text (the plan passes the gate)."""
    result = gate(warp, CELL, force=False)
    assert result.problems == []
    return {e.arm: result.files[e.file] for e in result.manifest.programs}


def played(warp: Warp, texts: Texts, cell: Cell = CELL) -> Playback:
    programs = {arm: parse_ls(text)[0] for arm, text in texts.items()}
    return play_back(programs, cell, warp.steps[0].before, warp_goal(warp))  # type: ignore[arg-type]


def mn(text: str, fragment: str, nth: int = 0) -> int:
    """The /MN number of the nth line containing ``fragment``."""
    body = text.split("/MN", 1)[1].split("/POS", 1)[0]
    lines = [ln for ln in body.splitlines() if fragment in ln]
    return int(lines[nth].split(":", 1)[0])


def replace_line(text: str, number: int, statement: str) -> str:
    """/MN line ``number`` replaced by ``statement`` (keeping the numbering)."""
    return re.sub(rf"(?m)^(\s*{number}:  ).*;$", rf"\g<1>{statement} ;", text, count=1)


def kinds(report: PlaybackReport, arm: str) -> list[tuple[str, int]]:
    return [(v.kind, v.line) for v in report.violations if v.arm == arm]


def straightening() -> Warp:
    """The paper's Fig. 2 rope straightening, warped in tangent space (it passes the gate)."""
    from tsreg_cli.models.registration import RegistrationParams
    from tsreg_cli.studies.straightening import rope_straightening
    from tsreg_cli.warp import warp_demonstration

    case = rope_straightening()
    return warp_demonstration(
        case.demonstration, case.test, "tangent", params=RegistrationParams()
    )[0]


def test_deleting_the_gripper_close_block_fails_on_the_grasp_and_the_shape() -> None:
    warp = straightening()
    texts = planned(warp)
    right = texts["right"]
    close = mn(right, "RO[1]=ON")
    for number in range(close - 1, close + 4):  # RO[2]=OFF .. WAIT 0.20(sec)
        right = replace_line(right, number, "!deleted")
    report = played(warp, {**texts, "right": right}).report
    assert report.verdict == "fail"
    assert ("grasp_missing", 0) in kinds(report, "right")
    missing = next(v for v in report.violations if v.kind == "grasp_missing")
    node = warp.steps[0].grasp_nodes["right"]
    assert missing.message == (
        f"step 1: the gripper never closed on the object (the warp grasps node {node})"
    )
    shape = next(v for v in report.violations if v.kind == "final_shape")
    assert report.final_mean_distance > report.final_shape_tolerance
    assert "tolerance 20 mm" in shape.message


def test_a_user_frame_the_cell_does_not_define_stops_the_arm_at_its_line() -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    edited = texts["right"].replace("UFRAME_NUM=1 ;", "UFRAME_NUM=2 ;", 1)
    report = played(warp, {**texts, "right": edited}).report
    frame = next(v for v in report.violations if v.kind == "frame")
    assert frame.line == mn(edited, "UFRAME_NUM=2")
    assert "the cell defines UFRAME 1 (the cell world) and 0 (the robot world)" in frame.message
    assert not report.feasible


@pytest.mark.parametrize(("field", "short"), [("UF : 1, UT : 1,\t\tCONFIG", "UF"), ("UT", "UT")])
def test_a_position_taught_in_another_frame_is_refused_at_its_motion(
    field: str, short: str
) -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    block = texts["right"].split('P[3:"grasp"]')[1].split("};")[0]
    changed = (
        block.replace("UF : 1", "UF : 3") if short == "UF" else block.replace("UT : 1", "UT : 2")
    )
    edited = texts["right"].replace(block, changed, 1)
    report = played(warp, {**texts, "right": edited}).report
    frame = next(v for v in report.violations if v.kind == "frame")
    assert frame.line == mn(edited, "P[3:grasp]")
    expected = "UF 3 but UFRAME_NUM is 1" if short == "UF" else "UT 2 but UTOOL_NUM is 1"
    assert frame.message == f"P[3] is taught in {expected}"


def test_a_position_in_uframe_0_is_applied_in_the_robot_world() -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    # the same HOME-side approach written in UF 0: the robot world is the cell world shifted by
    # the base (y +0.42 m for the right arm) and the J2 height (-0.330 m)
    block = texts["right"].split('P[2:"approach"]')[1].split("};")[0]
    x, y, z = (float(v) for v in re.findall(r"[XYZ] =\s+(-?[\d.]+)", block))
    moved = block.replace("UF : 1", "UF : 0")
    moved = re.sub(r"Y =\s+-?[\d.]+", f"Y = {y + 420.0:9.3f}", moved)
    moved = re.sub(r"Z =\s+-?[\d.]+", f"Z = {z - 330.0:9.3f}", moved)
    edited = texts["right"].replace(block, moved, 1)
    edited = edited.replace("UFRAME_NUM=1 ;", "UFRAME_NUM=0 ;", 1)
    # the rest of the program is taught in UF 1: it must stop at the first of those positions
    report = played(warp, {**texts, "right": edited}).report
    frame = next(v for v in report.violations if v.kind == "frame")
    assert frame.line == mn(edited, "P[3:grasp]")
    playback = played(warp, {**texts, "right": edited})
    reached = playback.samples["right"].tcp[playback.samples["right"].lines == mn(edited, "P[2:")]
    np.testing.assert_allclose(reached[-1] * 1000.0, (x, y, z), atol=1e-6)


def test_cnt_before_a_vertical_descent_is_refused() -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    line = mn(texts["right"], "J P[2:approach]")
    edited = replace_line(texts["right"], line, "J P[2:approach] 30% CNT50")
    report = played(warp, {**texts, "right": edited}).report
    blend = next(v for v in report.violations if v.kind == "blend")
    assert blend.line == line
    assert blend.message.startswith("CNT corner before a 80 mm vertical descent")


@pytest.mark.parametrize(
    ("move", "action"), [("L P[3:grasp]", "close"), ("L P[6:release]", "open")]
)
def test_cnt_on_the_move_before_a_gripper_output_is_refused_at_the_output(
    move: str, action: str
) -> None:
    """The controller sets an output that follows a CNT move as the arm starts rounding that
    point: the jaws would close (or open) before the arm arrives, not where the playback puts
    them."""
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    line = mn(texts["right"], move)
    edited = re.sub(
        rf"(?m)^(\s*{line}:  {re.escape(move)} [^ ]+) FINE ;$", r"\g<1> CNT100 ;", texts["right"]
    )
    assert edited != texts["right"]
    report = played(warp, {**texts, "right": edited}).report
    assert report.verdict == "fail"
    blend = next(v for v in report.violations if v.kind == "blend")
    assert blend.line > line
    assert blend.message.startswith(f"the gripper is told to {action} right after the CNT move")
    assert f"of line {line}:" in blend.message


def _home_yaw(arm: str) -> float:
    home = from_fanuc(np.array(CELL.arm(arm).home_deg))  # type: ignore[arg-type]
    pose = base_to_world(CELL.arm(arm), forward(home[None], tool_matrix(CELL))[0])  # type: ignore[arg-type]
    return float(matrix_wpr(pose)[1][2])


def test_a_161_degree_wrist_twist_is_refused() -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    twisted = 180.0 - (180.0 - (_home_yaw("right") + 161.0)) % 360.0
    right = texts["right"]
    for label in ("approach", "grasp"):
        block = right.split(f'P[{2 if label == "approach" else 3}:"{label}"]')[1].split("};")[0]
        right = right.replace(block, re.sub(r"R =\s+-?[\d.]+", f"R = {twisted:9.3f}", block), 1)
    report = played(warp, {**texts, "right": right}).report
    twist = next(v for v in report.violations if v.kind == "wrist_twist")
    assert twist.line == mn(right, "J P[2:approach]")
    assert twist.message.startswith("turns the open jaws 161 deg about the tool axis")
    assert "a half turn less (19 deg) gives the same grasp" in twist.message
    assert report.max_wrist_twist_deg == pytest.approx(161.0, abs=0.5)


def test_an_idle_arm_left_where_the_other_arm_comes_collides() -> None:
    warp = relay_warp()
    texts = planned(warp)
    clean = played(warp, texts).report
    assert clean.arm_clearance is not None
    assert clean.arm_clearance.distance > CELL.clearances.arms
    # without its park move the right arm waits at its retreat, where the left arm's approach goes
    right = replace_line(texts["right"], mn(texts["right"], "!park") + 1, "!stays")
    report = played(warp, {**texts, "right": right}).report
    hits = [v for v in report.violations if v.kind == "collision"]
    assert {v.arm for v in hits} == {"left", "right"}
    assert report.arm_clearance is not None and report.arm_clearance.distance < 0.0
    left = next(v for v in hits if v.arm == "left")
    assert left.line == mn(texts["left"], "J P[2:approach]")


def test_a_gripper_turned_up_puts_its_flange_under_the_table_while_the_tcp_is_above() -> None:
    warp = rope_drag_warp(0.64)
    texts = planned(warp)
    block = texts["right"].split('P[2:"approach"]')[1].split("};")[0]
    up = re.sub(r"W =\s+-?[\d.]+", "W =     0.000", block)
    up = re.sub(r"Z =\s+-?[\d.]+", "Z =   100.000", up)
    edited = texts["right"].replace(block, up, 1)
    report = played(warp, {**texts, "right": edited}).report
    assert not [v for v in report.violations if v.kind == "reach"]
    table = [v for v in report.violations if v.kind == "link_table" and v.arm == "right"]
    assert table and table[0].line == mn(edited, "J P[2:approach]")
    assert not [v for v in report.violations if v.kind == "table"]  # the TCP stays above
    assert report.table_clearance is not None and report.table_clearance.distance < 0.0


def test_a_stale_partner_output_keeps_the_arm_from_starting() -> None:
    warp = cloth_edge_warp(0.4594)
    texts = planned(warp)
    # the left controller still shows DO[11] ON from an aborted run: its program does nothing else
    stale = texts["left"].split("/MN")[0] + "/MN\n   1:  DO[11]=ON ;\n   2:  ABORT ;\n/POS\n/END\n"
    stale = re.sub(r"LINE_COUNT\t= \d+;", "LINE_COUNT\t= 2;", stale)
    playback = played(warp, {**texts, "left": stale})
    report = playback.report
    start = mn(texts["right"], "WAIT DI[11]=OFF")
    assert ("handshake_timeout", start) in kinds(report, "right")
    assert ("alarm", mn(texts["right"], "UALM[4]")) in kinds(report, "right")
    moved = playback.samples["right"].tcp
    assert np.allclose(moved, moved[0])  # the right arm never left HOME


def test_every_alarm_branch_resets_the_hand_shake_output_before_its_alarm() -> None:
    from tsreg_cli.fanuc.program import Label, SetOutput, UserAlarm

    program = parse_ls(planned(cloth_edge_warp(0.4594))["left"])[0]
    instructions = list(program.instructions)
    alarms = [k for k, ins in enumerate(instructions) if isinstance(ins, UserAlarm)]
    assert len(alarms) == 4
    for k in alarms:
        assert isinstance(instructions[k - 2], Label)
        assert instructions[k - 1] == SetOutput("DO", CELL.left.handshake.out_do, False)


def test_a_program_without_its_start_check_fails_the_playback_at_its_first_motion() -> None:
    """Deleting the start's WAIT DI[11]=OFF lets the arm start alone on a stale partner output:
    the nominal run does not show it, the stale-partner run does."""
    warp = cloth_edge_warp(0.4594)
    texts = planned(warp)
    edited = replace_line(texts["left"], mn(texts["left"], "WAIT DI[11]=OFF"), "!no start check")
    report = played(warp, {**texts, "left": edited}).report
    assert report.verdict == "fail"
    home = mn(texts["left"], "J P[1:HOME]")
    assert kinds(report, "left") == [("io", home)]
    assert "left ON by an aborted run, the arm moves here" in report.violations[0].message


@pytest.mark.parametrize("branch", [0, 1, 2, 3])
def test_an_alarm_branch_without_its_reset_fails_the_playback_at_its_abort(branch: int) -> None:
    warp = cloth_edge_warp(0.4594)
    texts = planned(warp)
    label = sorted(mn(texts["left"], f"LBL[9{k}:") for k in range(1, 5))[branch]
    assert "DO[11]=OFF" in texts["left"].split(f"{label + 1}:  ", 1)[1].split(";", 1)[0]
    edited = replace_line(texts["left"], label + 1, "!no reset")
    report = played(warp, {**texts, "left": edited}).report
    assert report.verdict == "fail"
    assert kinds(report, "left") == [("io", label + 3)]  # LBL, (reset), UALM, ABORT
    assert report.violations[0].message.startswith("ABORT without DO[11]=OFF in its branch")


def test_an_aborting_partner_does_not_release_the_other_arm() -> None:
    warp = cloth_edge_warp(0.4594)
    texts = planned(warp)
    # the left gripper jams: its alarm branch resets DO[11] and aborts; the right arm must not lift
    left = replace_line(texts["left"], mn(texts["left"], "RO[1]=ON"), "!jammed")
    playback = played(warp, {**texts, "left": left})
    report = playback.report
    assert ("alarm", mn(left, "UALM[1]")) in kinds(report, "left")
    lift = mn(texts["right"], "L P[4:lift]")
    assert lift not in playback.samples["right"].lines.tolist()
    assert any(v.kind == "handshake_timeout" for v in report.violations if v.arm == "right")


EDITS: dict[str, Callable[[str], str]] = {
    "0mm/sec": lambda t: t.replace("80mm/sec FINE", "0mm/sec FINE", 1),
    "WAIT 1e12(sec)": lambda t: t.replace("WAIT   0.20(sec)", "WAIT 1e12(sec)", 1),
    "WAIT 5000(sec)": lambda t: t.replace("WAIT   0.20(sec)", "WAIT 5000.00(sec)", 1),
    "CNT150": lambda t: t.replace("CNT50", "CNT150", 1),
    "X = 1e9": lambda t: t.replace("X =   640.000", "X = 1000000000.000", 1),
    "W = 270": lambda t: t.replace("W =   180.000", "W =   270.000", 1),
    "long remark": lambda t: t.replace("!step 1 ;", "!step 1 of the rope drag, by the right arm ;"),
    "UTOOL_NUM=0": lambda t: t.replace("UTOOL_NUM=1 ;", "UTOOL_NUM=0 ;", 1),
}
EXPECTED = {
    "0mm/sec": "speed (mm/sec) 0 is outside 1..2000",
    "WAIT 1e12(sec)": "cannot read 'WAIT 1e12(sec)': expected 'WAIT <0-3600>(sec)'",
    "WAIT 5000(sec)": "WAIT (sec) 5000 is outside 0..3600",
    "CNT150": "CNT 150 is outside 0..100",
    "X = 1e9": "X (mm) 1e+09 is outside -10000..10000",
    "W = 270": "W (deg) 270 is outside -180..180",
    "long remark": "has 41 characters, the pendant keeps 32",
    "UTOOL_NUM=0": "UTOOL_NUM 0 is outside 1..10",
}


@pytest.mark.parametrize("name", sorted(EDITS))
def test_numbers_out_of_range_are_refused_with_their_line(name: str) -> None:
    from tsreg_cli.fanuc.parser import LsSyntaxError

    text = EDITS[name](planned(rope_drag_warp(0.64))["right"])
    with pytest.raises(LsSyntaxError) as err:
        parse_ls(text)
    assert EXPECTED[name] in str(err.value)
    assert str(err.value).startswith(f"line {err.value.line}: ")
    assert err.value.exit_code == 2
