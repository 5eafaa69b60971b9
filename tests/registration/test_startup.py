"""`tsreg register` on a rope imports only what it uses (start-up is most of its time there)."""

import json
import subprocess
import sys
from pathlib import Path

from tsreg_cli.fileio import save_model
from tsreg_cli.studies.straightening import rope_straightening

UNUSED = ("scipy", "yaml", "matplotlib", "open3d", "rosbags", "mcap", "distributed", "rich")


def test_register_on_a_rope_imports_no_library_it_does_not_use(tmp_path: Path) -> None:
    case = rope_straightening()
    save_model(tmp_path / "train.json", case.demonstration.steps[0].before)
    save_model(tmp_path / "test.json", case.test)
    script = f"""
import json, sys
from tsreg_cli.cli import app
try:
    app(["register", {str(tmp_path / "train.json")!r}, {str(tmp_path / "test.json")!r},
         "--out", {str(tmp_path / "r.json")!r}], prog_name="tsreg")
except SystemExit as exit:
    assert exit.code == 0, exit.code
models = sorted(m for m in sys.modules if m.startswith("tsreg_cli.models."))
print(json.dumps([[m for m in {UNUSED!r} if m in sys.modules], models]))
"""
    done = subprocess.run(
        [sys.executable, "-c", script], check=False, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    unused, models = json.loads(done.stdout.splitlines()[-1])
    assert unused == []
    # the files it reads and writes, and the models those are made of; none of the others
    assert models == [
        "tsreg_cli.models.base",
        "tsreg_cli.models.nodes",
        "tsreg_cli.models.registration",
        "tsreg_cli.models.tangent",
    ]
