"""The map of the package in docs/development.md names every subpackage and module there is."""

from pathlib import Path

import tsreg_cli
from tests.pages import page, section

ROOT = Path(tsreg_cli.__file__).parent


def test_every_package_and_shared_module_is_on_the_map() -> None:
    text = page("development.md")
    assert "## Working on it" in text
    the_map = section(text, "The map")
    packages = sorted(p.name for p in ROOT.iterdir() if (p / "__init__.py").is_file())
    modules = sorted(p.name for p in ROOT.glob("*.py") if not p.name.startswith("__"))
    missing = [f"{p}/" for p in packages if f"`{p}/" not in the_map]
    missing += [m for m in modules if f"`{m}`" not in the_map]
    assert not missing, f"docs/development.md's map does not mention {missing}"
