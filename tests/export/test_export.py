"""`tsreg export`: the MCAP reads back with `mcap`, every message validates against its schema,
and the payloads carry the run's nodes, targets and gripper paths."""

import base64
import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from mcap.reader import make_reader
from typer.testing import CliRunner

from tests.goldens import assert_golden_json
from tests.report.fixtures import write_cloth_run, write_rope_run
from tsreg_cli.cli import app
from tsreg_cli.export.foxglove import SCHEMAS, schema_bytes
from tsreg_cli.fileio import load_model
from tsreg_cli.models.warp import Warp

runner = CliRunner()


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("export")
    write_cloth_run(root / "unfold-narrow")
    out = root / "unfold-narrow.mcap"
    result = runner.invoke(app, ["export", str(root / "unfold-narrow"), "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    return out


def _read(path: Path) -> list[tuple[str, str, int, dict[str, object], bytes]]:
    with path.open("rb") as fh:
        reader = make_reader(fh)
        out = []
        for schema, channel, message in reader.iter_messages():
            assert schema is not None, f"{channel.topic}: no schema"
            out.append(
                (
                    channel.topic,
                    schema.name,
                    message.log_time,
                    json.loads(message.data),
                    schema.data,
                )
            )
        return out


def test_every_message_validates_against_its_schema(exported: Path) -> None:
    messages = _read(exported)
    assert messages
    for topic, name, _, payload, data in messages:
        schema = json.loads(data)
        assert schema == SCHEMAS[name]
        errors = list(jsonschema.Draft202012Validator(schema).iter_errors(payload))
        assert not errors, f"{topic}: {errors[0].message}"


def test_channels_are_json_with_jsonschema_encoded_schemas(exported: Path) -> None:
    with exported.open("rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary is not None
    assert {c.message_encoding for c in summary.channels.values()} == {"json"}
    assert {s.encoding for s in summary.schemas.values()} == {"jsonschema"}
    assert {c.topic for c in summary.channels.values()} == {
        "/tsreg/cell/tf",
        "/tsreg/training/scene",
        "/tsreg/tangent/scene",
        "/tsreg/tangent/nodes",
        "/tsreg/tangent/target",
        "/tsreg/cartesian/scene",
        "/tsreg/cartesian/nodes",
        "/tsreg/cartesian/target",
    }


def test_point_clouds_carry_the_nodes_and_targets(exported: Path) -> None:
    run = exported.parent / "unfold-narrow"
    warp = load_model(run / "cartesian" / "warp.json", Warp)
    clouds = {
        topic: payload
        for topic, name, _, payload, _ in _read(exported)
        if name == "foxglove.PointCloud" and topic.startswith("/tsreg/cartesian/")
    }
    target = clouds["/tsreg/cartesian/target"]
    assert target["point_stride"] == 12
    points = np.frombuffer(base64.b64decode(str(target["data"])), dtype="<f4").reshape(-1, 3)
    np.testing.assert_allclose(points, warp.steps[0].target.nodes, atol=1e-6)


def test_scene_shows_targets_grasps_and_gripper_paths(exported: Path) -> None:
    scenes = [
        payload for topic, _, _, payload, _ in _read(exported) if topic == "/tsreg/tangent/scene"
    ]
    step, final = scenes
    ids = [e["id"] for e in step["entities"]]  # type: ignore[attr-defined]
    assert ids == [
        "test/before",
        "target",
        "grasp/left",
        "grasp/right",
        "gripper/left",
        "gripper/right",
    ]
    left = step["entities"][4]  # type: ignore[index]
    assert [t["text"] for t in left["texts"]][:2] == ["left approach", "left grasp"]
    assert [e["id"] for e in final["entities"]] == ["target", "played_back"]  # type: ignore[attr-defined]


def test_messages_are_stamped_from_the_test_state(exported: Path) -> None:
    times = {
        (topic, t) for topic, _, t, _, _ in _read(exported) if topic.startswith("/tsreg/tangent/")
    }
    assert ("/tsreg/tangent/scene", 2_000_000_000) in times
    assert ("/tsreg/tangent/scene", 3_000_000_000) in times  # the played-back state, after step 1


def test_export_is_byte_identical_on_rerun(exported: Path, tmp_path: Path) -> None:
    again = tmp_path / "again.mcap"
    result = runner.invoke(
        app, ["export", str(exported.parent / "unfold-narrow"), "--out", str(again)]
    )
    assert result.exit_code == 0, result.stderr
    assert again.read_bytes() == exported.read_bytes()


def test_rope_run_exports_pinned_node(tmp_path: Path) -> None:
    run = write_rope_run(tmp_path / "rope")
    out = tmp_path / "rope.mcap"
    assert runner.invoke(app, ["export", str(run), "--out", str(out)]).exit_code == 0
    before = next(
        e
        for topic, _, _, p, _ in _read(out)
        if topic == "/tsreg/tangent/scene"
        for e in p["entities"]  # type: ignore[attr-defined]
        if e["id"] == "test/before"
    )
    assert len(before["spheres"]) == 1  # the pinned end


@pytest.mark.parametrize("name", sorted(SCHEMAS))
def test_schemas_match_golden(name: str) -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMAS[name])
    assert_golden_json(f"export/{name}.schema.json", schema_bytes(name).decode())


def test_not_a_run_folder_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "x.mcap"
    result = runner.invoke(app, ["export", str(tmp_path / "nope"), "--out", str(out)])
    assert result.exit_code == 2
    assert result.stderr.startswith("tsreg export: error: ")
    assert not out.exists()


def test_schemas_reject_malformed_messages(exported: Path) -> None:
    messages = {name: payload for _, name, _, payload, _ in _read(exported)}
    cloud = dict(messages["foxglove.PointCloud"], point_stride="12")
    assert list(jsonschema.Draft202012Validator(SCHEMAS["foxglove.PointCloud"]).iter_errors(cloud))
    scene = json.loads(json.dumps(messages["foxglove.SceneUpdate"]))
    del scene["entities"][0]["lines"][0]["points"]
    validator = jsonschema.Draft202012Validator(SCHEMAS["foxglove.SceneUpdate"])
    assert any("'points' is a required property" in e.message for e in validator.iter_errors(scene))
    scene["entities"][0]["lines"][0]["type"] = 7
    assert len(list(validator.iter_errors(scene))) >= 2
