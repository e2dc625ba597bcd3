"""benchmarks/RESULTS.md holds one section per benchmark script, each between markers; a script
rewrites its own section only, so the figures of different scripts stand side by side."""

from __future__ import annotations

from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "RESULTS.md"
HEADER = "# Benchmarks\n\nEach section says how to reproduce its figures; each script rewrites its own section.\n\n"


def write_section(name: str, text: str, path: Path = RESULTS) -> None:
    begin, end = f"<!-- {name}: begin -->", f"<!-- {name}: end -->"
    section = f"{begin}\n{text.strip()}\n{end}"
    old = path.read_text() if path.exists() else HEADER
    if begin in old and end in old:
        new = old[: old.index(begin)] + section + old[old.index(end) + len(end):]
    else:
        new = old.rstrip() + "\n\n" + section + "\n"
    path.write_text(new)


def cpu_name() -> str:
    """The processor's model name from /proc/cpuinfo, else what platform knows."""
    import platform

    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def reproduce(*commands: str) -> list[str]:
    """The lines of a section's "Reproduce:" block running `commands`."""
    return ["Reproduce:", "", "```", *commands, "```"]
