"""The lock make setup installs from: every requirement of pyproject.toml (the dev extra
included) is pinned there, at one exact version inside its range, with hashes."""

import re
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements-dev.txt"


def _pins() -> dict[str, tuple[str, int]]:
    """name -> (version, number of hashes) of every package the lock pins."""
    pins: dict[str, tuple[str, int]] = {}
    for block in re.split(r"\n(?=\S)", LOCK.read_text(encoding="utf-8")):
        match = re.match(r"([A-Za-z0-9_.\-]+)==([^\s;\\]+)", block)
        if match:
            name = canonicalize_name(match.group(1))
            assert name not in pins, f"{LOCK.name} pins {name} twice"
            pins[name] = (match.group(2), block.count("--hash=sha256:"))
    return pins


def _requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    extras = project["optional-dependencies"]
    return [Requirement(r) for r in [*project["dependencies"], *extras["dev"], *extras["cluster"]]]


def test_every_requirement_is_pinned_inside_its_range_with_hashes() -> None:
    pins = _pins()
    for requirement in _requirements():
        name = canonicalize_name(requirement.name)
        assert name in pins, f"{LOCK.name} does not pin {requirement} (run make lock)"
        version, hashes = pins[name]
        assert requirement.specifier.contains(version, prereleases=True), (
            f"{LOCK.name} pins {name}=={version}, outside pyproject's {requirement} (run make lock)"
        )
        assert hashes >= 1, f"{LOCK.name} gives no hash for {name}"


def test_make_setup_installs_the_lock_and_only_the_lock() -> None:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert "pip install -q --require-hashes -r $(LOCK)" in makefile
    assert "LOCK := requirements-dev.txt" in makefile
    # the project itself goes in without resolving anything more
    assert "pip install -q --no-deps --no-build-isolation -e ." in makefile
