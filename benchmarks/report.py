"""Machine description, result rows and the Markdown of benchmarks/RESULTS.md."""

from __future__ import annotations

import cProfile
import datetime
import io
import os
import platform
import pstats
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata

__all__ = ["Row", "machine", "markdown_table", "profile_text", "results_markdown"]


@dataclass(frozen=True)
class Row:
    """One target: what was measured, the figures, the ratio and the verdict.

    ``ratio`` is oriented so that ``higher_is_better`` says which way passes;
    ``passed`` is ``None`` for a figure measured without a target.
    """

    target: str
    acdm: str
    peer: str
    ratio: float | None
    threshold: str
    passed: bool | None
    note: str = ""
    profile: str = ""

    @property
    def verdict(self) -> str:
        return "—" if self.passed is None else "pass" if self.passed else "falls short"


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def _load() -> str:
    try:
        one, five, fifteen = os.getloadavg()
    except OSError:
        return "unknown"
    return f"{one:.2f} / {five:.2f} / {fifteen:.2f}"


def machine() -> dict[str, str]:
    """What the figures came from (CPU, cores, versions, date, load)."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count() or 1
    return {
        "date": datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"),
        "cpu": _cpu_model(),
        "cores": f"{os.cpu_count()} (usable by this process: {usable})",
        "os": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": _version("numpy"),
        "numba": _version("numba"),
        "pinocchio": _version("pin"),
        "roboticstoolbox-python": _version("roboticstoolbox-python"),
        "acdm": _version("acdm"),
        "load average (1/5/15 min) at start": _load(),
    }


def profile_text(fn: Callable[[], object], calls: int, lines: int = 12) -> str:
    """The top of a cProfile of ``calls`` calls of ``fn`` (by own time)."""
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(calls):
        fn()
    prof.disable()
    out = io.StringIO()
    pstats.Stats(prof, stream=out).strip_dirs().sort_stats("tottime").print_stats(lines)
    text = out.getvalue()
    start = text.find("ncalls")
    return text[start:].rstrip() if start >= 0 else text.rstrip()


def markdown_table(rows: list[Row]) -> str:
    """The results as a Markdown table."""
    out = ["| target | acdm | peer | ratio | threshold | result |",
           "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        ratio = "—" if r.ratio is None else f"{r.ratio:.3g}×"
        out.append(f"| {r.target} | {r.acdm} | {r.peer} | {ratio} | {r.threshold} | "
                   f"{r.verdict} |")
    return "\n".join(out)


def results_markdown(rows: list[Row], info: dict[str, str], command: str,
                     notes: list[str]) -> str:
    """The whole of benchmarks/RESULTS.md."""
    lines = ["# Performance results", "",
             f"Measured by `{command}` on the paper's robot (examples/paper-6dof.yaml), "
             "acdm and its peers in the same run, interleaved repeat by repeat; every "
             "figure is a median of at least 5 repeats. Ratios compare the two columns "
             "in the direction of the threshold.", "",
             markdown_table(rows), "", "## Machine", ""]
    lines += [f"- {k}: {v}" for k, v in info.items()]
    if notes:
        lines += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    details = [r for r in rows if r.note and r.passed]
    if details:
        lines += ["", "## Per target", ""] + [f"- **{r.target}**: {r.note}" for r in details]
    short = [r for r in rows if r.passed is False]
    if short:
        lines += ["", "## Targets that fall short", ""]
        for r in short:
            lines += [f"### {r.target}", "", r.note or "", ""]
            if r.profile:
                lines += ["Profile of the acdm side:", "", "```", r.profile, "```", ""]
    return "\n".join(lines).rstrip() + "\n"
