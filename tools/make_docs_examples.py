"""Write the output of every console example of the README and docs/ from a real run.

A console example is a Markdown block fenced with ```` ```console ````: lines starting
with ``$ acdm`` are commands (a trailing ``\\`` continues one), the lines after each
command are its output. This script runs each command (``acdm`` is this checkout's
command line, run as ``python -m acdm.cli.main``) in a scratch folder where
``examples/`` is the repository's, and writes what it printed (standard output, then
standard error) below it; the commands of one block share a scratch folder, each block
has its own. ``tests/docs/test_console_examples.py`` runs the same
commands and compares, with the parts that change from run to run masked
(:func:`mask`), so an example cannot go stale.

    python tools/make_docs_examples.py            # rewrite the examples in place
    python tools/make_docs_examples.py --check    # exit 1 when one is out of date
    python tools/make_docs_examples.py docs/ik.md # only the pages named
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```console\n(.*?)^```", re.MULTILINE | re.DOTALL)
#: What changes between runs of the same command: durations, rates, overheads, and the
#: number of workers (the machine's cores).
_VOLATILE = re.compile(r"\b\d+(?:\.\d+)?(?:e[-+]?\d+)? ?(?:s|ms|µs|min)\b"
                       r"|\b\d+(?:\.\d+)?(?:/s|cand/s)"
                       r"|overhead \d+(?:\.\d+)?%|\b\d+:\d\d(?::\d\d)?\b"
                       r"|workers: \d+|on \d+ worker\(s\)")


def mask(text: str) -> str:
    """``text`` with durations and rates replaced by ``<t>``."""
    return _VOLATILE.sub("<t>", text)


def commands(block: str) -> list[tuple[str, int]]:
    """The commands of a console block, each with the index of its first line."""
    lines = block.split("\n")
    found = []
    i = 0
    while i < len(lines):
        if lines[i].startswith("$ "):
            start, command = i, lines[i][2:]
            while command.endswith("\\"):
                i += 1
                command = command[:-1] + " " + lines[i].strip()
            found.append((command.split("  #")[0].strip(), start))
        i += 1
    return found


def run(command: str, folder: Path) -> str:
    """What ``command`` prints (stdout then stderr), run in ``folder``."""
    argv = shlex.split(command)
    if argv[0] != "acdm":
        raise SystemExit(f"a console example runs acdm commands only: {command!r}")
    env = {**os.environ, "PYTHONWARNINGS": "ignore", "COLUMNS": "100"}
    done = subprocess.run([sys.executable, "-m", "acdm.cli.main", *argv[1:]], cwd=folder,
                          capture_output=True, text=True, env=env, timeout=900)
    return (done.stdout + done.stderr).rstrip("\n")


def render(block: str, folder: Path) -> str:
    """The block with each command's output from a fresh run."""
    lines = block.rstrip("\n").split("\n")
    out: list[str] = []
    for command, start in commands(block):
        end = start
        while lines[end].endswith("\\"):
            end += 1
        out.extend(lines[start:end + 1])
        out.extend(run(command, folder).split("\n"))
    return "\n".join(out) + "\n"


def scratch() -> tempfile.TemporaryDirectory[str]:
    """A folder where ``examples`` is the repository's: a link to it, or a copy where
    links cannot be made (Windows without the privilege)."""
    folder = tempfile.TemporaryDirectory(prefix="acdm-docs-")
    try:
        os.symlink(ROOT / "examples", Path(folder.name) / "examples",
                   target_is_directory=True)
    except OSError:
        shutil.copytree(ROOT / "examples", Path(folder.name) / "examples")
    return folder


def fresh(block: str) -> str:
    """:func:`render` in a scratch folder of its own (the commands of one block share it)."""
    with scratch() as name:
        return render(block, Path(name))


def main(argv: list[str]) -> int:
    check = "--check" in argv
    named = {(ROOT / a).resolve() for a in argv if not a.startswith("--")}
    unknown = named - {p.resolve() for p in PAGES}
    if unknown:
        raise SystemExit(f"not a page with console examples: {sorted(map(str, unknown))}")
    from acdm.cli.kernel_notice import compile_all

    compile_all(sys.stderr)  # the examples show an installation past its first run
    stale = []
    for page in PAGES:
        if named and page.resolve() not in named:
            continue
        text = page.read_text(encoding="utf-8")
        new = BLOCK.sub(lambda m: "```console\n" + fresh(m.group(1)) + "```", text)
        if mask(new) != mask(text):
            stale.append(page.relative_to(ROOT).as_posix())
            if not check:
                page.write_text(new, encoding="utf-8")
    for page in stale:
        print(f"{'out of date' if check else 'rewrote'}: {page}")
    return 1 if check and stale else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
