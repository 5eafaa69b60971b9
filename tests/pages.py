"""The documentation's pages (README.md and docs/**/*.md), taken apart by the tests that check
them against the code: sections, code blocks and the shell examples in them."""

import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def pages() -> list[Path]:
    """README.md and every page of docs/, README first, the others in path order."""
    return [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]


def page(name: str) -> str:
    """The text of ``README.md`` or of a page of docs/ (``"stages/run.md"``)."""
    path = ROOT / name if name == "README.md" else DOCS / name
    return path.read_text(encoding="utf-8")


def section(text: str, title: str) -> str:
    """The section of ``text`` whose heading starts with ``title``, up to the next heading."""
    match = re.search(rf"^#+ {re.escape(title)}.*?$(.*?)(?=^#+ |\Z)", text, re.M | re.S)
    assert match is not None, f"no section {title!r}"
    return match.group(1)


FENCE = re.compile(r"^( *)```(\w*)([^\n]*)\n(.*?)^\1```$", re.M | re.S)


def fences(text: str) -> list[tuple[str, str, str]]:
    """(language, the rest of the fence line, contents) of every fenced block of ``text``; a
    block indented in a list is de-indented."""
    found = []
    for indent, language, info, body in FENCE.findall(text):
        lines = [line.removeprefix(indent) for line in body.splitlines(keepends=True)]
        found.append((language, info, "".join(lines)))
    return found


def fenced_blocks(text: str, language: str = "") -> list[str]:
    """The contents of the ```language blocks of ``text`` (every block with ``""``)."""
    return [body for lang, _, body in fences(text) if not language or lang == language]


def indented_blocks(text: str) -> list[str]:
    """The contents of the blocks indented by four spaces, de-indented."""
    blocks = re.findall(r"(?:^ {4}.*\n)+", text, re.M)
    return ["".join(line[4:] + "\n" for line in b.splitlines()) for b in blocks]


@dataclass
class Command:
    """One shell example: the command line, the exit code it is shown with, what it prints."""

    line: str
    exit: int = 0
    output: list[str] = field(default_factory=list)

    @property
    def words(self) -> list[str]:
        return shlex.split(self.line, comments=True)


@dataclass
class File:
    """A block that names a file (```yaml title="my-extract.yaml"): written before what follows."""

    name: str
    text: str


EXIT = re.compile(r"\s#\s*exit\s+(\d+)\s*$")
TITLE = re.compile(r'title="([^"]+)"')


def _command(line: str) -> Command:
    code = EXIT.search(line)
    return Command(line, int(code.group(1)) if code else 0)


def _joined(lines: list[str]) -> list[str]:
    """The lines with each trailing backslash joined to the next line."""
    out: list[str] = []
    for line in lines:
        if out and out[-1].endswith("\\"):
            out[-1] = out[-1][:-1] + line.strip()
        else:
            out.append(line)
    return out


def examples(text: str) -> list[Command | File]:
    """The shell examples of a page and the files its blocks name, in the order they appear.

    ```console blocks: each ``$ `` line is a command, the lines after it (up to the next ``$ ``)
    its output. ```sh blocks: each line that is not blank or a comment is a command.
    """
    found: list[Command | File] = []
    for language, info, body in fences(text):
        title = TITLE.search(info)
        if title:
            found.append(File(title.group(1), body))
        elif language == "console":
            for line in _joined(body.splitlines()):
                if line.startswith("$ "):
                    found.append(_command(line[2:]))
                elif found and isinstance(found[-1], Command):
                    found[-1].output.append(line)
        elif language == "sh":
            lines = _joined(body.splitlines())
            found += [_command(line) for line in lines if line.strip() and line[0] != "#"]
    return found


def commands(text: str, program: str = "tsreg") -> list[Command]:
    """The shell examples of ``text`` that run ``program``."""
    return [c for c in examples(text) if isinstance(c, Command) and c.words[:1] == [program]]
