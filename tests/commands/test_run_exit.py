"""`tsreg run`'s exit code says whether every requested space passed (a failing one: exit 1 and
one error line naming it); its summary names forced programs. (`run_pair` is stood in for: the
stages themselves are tested in tests/pipeline.)"""

from pathlib import Path

import pytest
from typer.testing import CliRunner

from tsreg_cli.cli import app
from tsreg_cli.models.run import RunSummary, SpaceSummary

runner = CliRunner()


def _space(space: str, verdict: str, *, forced: bool) -> SpaceSummary:
    return SpaceSummary.model_validate(
        {
            "space": space,
            "verdict": verdict,
            "max_stretch": 0.0,
            "max_compression": 0.0,
            "target_length_change": 0.0,
            "final_length_change": 0.0,
            "final_mean_distance": 0.001,
            "grasp_nodes": [{"right": 49}],
            "violations": int(verdict == "fail"),
            "folder": space,
            "programs": [f"{space}/plan/TSREG_L.LS", f"{space}/plan/TSREG_R.LS"],
            "forced": forced,
        }
    )


@pytest.mark.parametrize(
    ("verdicts", "code"),
    [
        ({"tangent": "pass"}, 0),
        ({"tangent": "pass", "cartesian": "fail"}, 1),
        ({"tangent": "fail"}, 1),
    ],
)
def test_run_exits_1_when_a_requested_space_fails(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, verdicts: dict[str, str], code: int
) -> None:
    import tsreg_cli.pipeline

    def fake_run_pair(*args: object, **kwargs: object) -> RunSummary:
        spaces = [_space(s, v, forced=v == "fail") for s, v in verdicts.items()]
        return RunSummary(
            experiment="scene/test", train="t", test="u", kind="rope", steps=1,
            object_length=0.5, spaces=spaces,
        )  # fmt: skip

    monkeypatch.setattr(tsreg_cli.pipeline, "run_pair", fake_run_pair)
    (tmp_path / "t.bag").write_text("")
    space = "both" if len(verdicts) == 2 else "tangent"
    result = runner.invoke(
        app, ["run", str(tmp_path / "t.bag"), str(tmp_path / "u"), "--out", str(tmp_path / "o"),
              "--space", space],
    )  # fmt: skip
    assert result.exit_code == code, result.stderr
    lines = [ln for ln in result.stderr.splitlines() if ln.startswith("  ")]
    assert len(lines) == len(verdicts)
    for line, (name, verdict) in zip(lines, verdicts.items(), strict=True):
        assert line.split()[:2] == [name, verdict.upper()]
        assert line.endswith("(FORCED despite problems: not safe to run)") == (verdict == "fail")
    errors = [ln for ln in result.stderr.splitlines() if ln.startswith("tsreg run: error: ")]
    failed = " and the ".join(s for s, v in verdicts.items() if v == "fail")
    assert errors == (
        [f"tsreg run: error: the playback of the {failed} space failed; the run folder is "
         f"complete ({tmp_path / 'o' / 'summary.json'})"] if code else []
    )  # fmt: skip
