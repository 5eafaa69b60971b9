"""README.md, the front page and the package's long description (pyproject's ``readme``): it
renders as CommonMark with GitHub's tables (markdown-it, as PyPI's renderer reads Markdown),
holds no merge-conflict marker, closes every fenced block, and every image and relative link in
it names a file of the repository. It stays a front page: at most 200 lines."""

import re
import tomllib
from urllib.parse import urlparse

from markdown_it import MarkdownIt
from markdown_it.token import Token

from tests.pages import ROOT

README = ROOT / "README.md"
TEXT = README.read_text(encoding="utf-8")
MARKERS = re.compile(r"^(<{7} |={7}$|>{7} )", re.M)


def tokens() -> list[Token]:
    flat: list[Token] = []
    for token in MarkdownIt("commonmark").enable("table").parse(TEXT):
        flat += [token, *(token.children or [])]
    return flat


def test_it_is_the_long_description() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert project["readme"] == "README.md"


def test_no_conflict_marker_and_every_fence_closed() -> None:
    assert not MARKERS.findall(TEXT)
    fences = [line for line in TEXT.splitlines() if line.lstrip().startswith("```")]
    assert len(fences) % 2 == 0, "a fenced block is not closed"


def test_it_renders_with_its_headings_tables_and_figure() -> None:
    html = MarkdownIt("commonmark").enable("table").render(TEXT)
    assert html.count("<h2>") >= 6 and "<table>" in html
    assert '<img src="docs/demo.png"' in html
    assert len(TEXT.splitlines()) <= 200


def test_images_and_relative_links_name_files_of_the_repository() -> None:
    targets = [t.attrs["src"] for t in tokens() if t.type == "image"]
    targets += [t.attrs["href"] for t in tokens() if t.type == "link_open"]
    local = [str(t) for t in targets if not urlparse(str(t)).scheme]
    assert local, "no relative links"
    missing = [t for t in local if not (ROOT / t.split("#")[0]).exists()]
    # the measured pages are written by the measuring scripts, not tracked with the README
    assert all(t.startswith("docs/results/") for t in missing), missing
