"""Write benchmarks/RESULTS.md: the headline figures of every benchmark's last JSON output.

``make bench`` runs each ``benchmarks/bench_*.py`` into ``benchmarks/results/<name>.json``
and then this script, which lists, per benchmark, its scalar top-level figures (and its
targets) as a Markdown table: the docs point here for measured numbers instead of quoting
them.  Usage: ``python benchmarks/results_table.py [results folder]`` (prints Markdown).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _scalar(value) -> bool:
    return isinstance(value, bool | int | float | str) or value is None


def _text(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return "–" if value is None else str(value)


def rows(data: dict, prefix: str = "") -> list[tuple[str, str]]:
    """(figure, value) of the scalar entries of ``data`` and of its dict-valued entries one
    level down (``statuses``, ``targets``, ...); lists (per-problem rows) are left to the
    JSON file."""
    out = []
    for key, value in data.items():
        name = f"{prefix}{key}"
        if _scalar(value):
            out.append((name, _text(value)))
        elif isinstance(value, dict) and not prefix:
            out += rows(value, f"{name}.")
    return out


def table(folder: Path) -> str:
    """The Markdown page for every ``*.json`` in ``folder``."""
    lines = [
        "# Benchmark results",
        "",
        "Written by `make bench` (benchmarks/results_table.py) from `benchmarks/results/*.json`,",
        "one run each on the machine that ran it; the JSON files hold every row.",
        "",
    ]
    for path in sorted(folder.glob("*.json")):
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            lines += [f"## {path.stem}", "", f"unreadable: {exc}", ""]
            continue
        docs = data if isinstance(data, dict) else {"results": len(data)}
        lines += [f"## {path.stem}", "", "| figure | value |", "|---|---|"]
        lines += [f"| {k} | {v} |" for k, v in rows(docs)]
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "results"
    print(table(folder), end="")
