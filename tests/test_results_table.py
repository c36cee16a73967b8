"""benchmarks/results_table.py: the RESULTS.md page lists each benchmark's scalar figures
and its nested tables' one level down, and names a file it cannot read."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "benchmarks" / "results_table.py"


def _module():
    spec = importlib.util.spec_from_file_location("results_table", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_table_lists_scalars_and_one_level_of_tables(tmp_path):
    data = {"median_s": 2.14441, "met": False, "rows": [{"seed": 1}], "targets": {"max_s": 5}}
    (tmp_path / "bench_a.json").write_text(json.dumps(data))
    (tmp_path / "bench_b.json").write_text("{not json")
    page = _module().table(tmp_path)
    assert "## bench_a" in page and "| median_s | 2.144 |" in page
    assert "| met | False |" in page and "| targets.max_s | 5 |" in page
    assert "seed" not in page  # per-problem rows stay in the JSON file
    assert "## bench_b" in page and "unreadable" in page
