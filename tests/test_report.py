"""Reports: the page is self-contained (checked statically and in a real headless
browser), the Markdown twin matches it, and every shipped sizing problem has one."""

from __future__ import annotations

import base64
import re
import shutil
import struct
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from seatopt.problem import is_sizing
from seatopt.studies import report

ROOT = Path(__file__).resolve().parents[1]
SIZING = sorted(p for p in (ROOT / "problems").glob("*.toml") if is_sizing(p))
CHECKED = ROOT / "reports" / "min-peak-transport-80" / "report.html"


class _Tags(HTMLParser):
    """Every start tag with its attributes, and the text of <style> elements."""

    def __init__(self):
        super().__init__()
        self.tags: list[tuple[str, dict]] = []
        self.style = ""
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        self._in_style = tag == "style"

    def handle_endtag(self, tag):
        self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            self.style += data


def _png_size(data: bytes) -> tuple[int, int]:
    """Width and height from a PNG's IHDR chunk (PNG spec: signature, length, "IHDR")."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def _check_self_contained(page: str) -> list[tuple[int, int]]:
    """No script, no external resource, every image an embedded PNG; the PNG sizes."""
    parser = _Tags()
    parser.feed(page)
    names = {t for t, _ in parser.tags}
    assert not names & {"script", "link", "iframe", "object", "embed", "base", "frame"}
    sizes = []
    for tag, attrs in parser.tags:
        for key, value in attrs.items():
            if key in ("src", "href", "srcset", "poster", "data", "action"):
                assert not re.match(r"\s*(https?:|//|ftp:|file:)", value or ""), (tag, key)
        if tag == "img":
            src = attrs["src"]
            assert src.startswith("data:image/png;base64,")
            sizes.append(_png_size(base64.b64decode(src.split(",", 1)[1])))
    assert "url(" not in parser.style and "@import" not in parser.style
    return sizes


def _tiny_png() -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(2, 1.5))
    ax.plot([0, 1], [0, 1])
    return report._png(fig, dpi=50)


def test_rendering_escapes_text_and_embeds_figures():
    """Text that looks like markup is shown, not run; a figure is a data: URI in the page
    and a file link in the Markdown twin; both carry the same headings and table rows."""
    png = _tiny_png()
    blocks = [
        report.Block("h1", "A <script>alert(1)</script> title"),
        report.Block("p", "**bold** and `code` & more"),
        report.Block("table", header=("a", "b|c"), rows=(("1.5 g", "x < y"),)),
        report.Block("figure", text="a figure", name="f.png", png=png),
    ]
    page = report.render_html(blocks, "t")
    assert "<script>" not in page and "&lt;script&gt;" in page
    assert "<b>bold</b>" in page and "<code>code</code>" in page and "&amp; more" in page
    assert _check_self_contained(page) == [_png_size(png)]
    md = report.render_markdown(blocks)
    assert "# A <script>alert(1)</script> title" in md
    assert "| a | b\\|c |" in md and "| 1.5 g | x < y |" in md
    assert "![a figure](f.png)" in md


@pytest.mark.parametrize("problem", SIZING, ids=[p.stem for p in SIZING])
def test_every_shipped_sizing_problem_has_a_self_contained_report(problem):
    """``make reports`` output is committed: the page, its twin and the twin's figures."""
    folder = ROOT / "reports" / problem.stem
    page = folder / "report.html"
    if not page.exists():
        pytest.fail(f"{page.relative_to(ROOT)} is missing: run `make reports`")
    sizes = _check_self_contained(page.read_text())
    assert len(sizes) >= 3  # pulses, a time history, the front
    md = (folder / "README.md").read_text()
    linked = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert len(linked) == len(sizes)
    for name in linked:
        assert (folder / name).is_file(), name
    for section in ("The problem", "The optimum", "Pareto front", "Gap to the physical limit"):
        assert f"## {section}" in md and f"<h2>{section}</h2>" in page.read_text()


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


_PROBE = """<script>
window.addEventListener("load", () => {
  const w = Array.from(document.images).map(i => (i.complete ? i.naturalWidth : -1));
  document.body.setAttribute("data-widths", w.join(","));
  document.body.setAttribute("data-fetched", String(performance.getEntriesByType("resource")
    .filter(e => !e.name.startsWith("data:")).length));
});
</script></body>"""


def test_report_figures_load_in_headless_chromium(tmp_path):
    """Open a committed report in a real browser: every <img> decodes (its naturalWidth is
    the width in its PNG header, read independently here) and the page fetched no resource.

    The probe script goes into a copy; the committed page has none.
    """
    browser = _chromium()
    if browser is None:
        pytest.skip("chromium is not installed here (.ci/run installs Debian's chromium)")
    page = CHECKED.read_text()
    expected = [w for w, _ in _check_self_contained(page)]
    probe = tmp_path / "probe.html"
    probe.write_text(page.replace("</body>", _PROBE))
    cmd = [
        browser,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tmp_path / 'profile'}",
        "--virtual-time-budget=5000",
        "--dump-dom",
        probe.as_uri(),
    ]
    dom = subprocess.run(cmd, capture_output=True, text=True, timeout=120).stdout
    widths = re.search(r'data-widths="([^"]*)"', dom)
    fetched = re.search(r'data-fetched="(\d+)"', dom)
    assert widths and fetched, "the probe did not run: " + dom[:300]
    assert [int(w) for w in widths.group(1).split(",")] == expected
    assert int(fetched.group(1)) == 0


@pytest.mark.slow
def test_build_report_end_to_end(tmp_path):
    """A small report of a shipped problem: every file written, the page self-contained,
    the optimum the solver's (the pinned 16.2346 g of tests/test_shipped.py to its
    printed digits) and the gap to the limit positive (no seat beats the LP)."""
    out = tmp_path / "r"
    written = report.build_report("problems/min-peak-transport-80.toml", out, points=3)
    names = {p.name for p in written}
    assert {"report.html", "README.md", "pareto.png", "pulses.png", "result.json"} <= names
    _check_self_contained((out / "report.html").read_text())
    md = (out / "README.md").read_text()
    assert re.search(r"\*\*peak_g = 16\.2[3-4]\d* g\*\*", md)  # pinned 16.2346 g
    gap = re.search(r"\| \+(\d+\.\d+) g \(\+", md)
    assert gap and float(gap.group(1)) > 0
    assert not (out / "report.checkpoint.jsonl").exists()


def test_a_report_does_not_discard_an_earlier_runs_points_unasked(tmp_path, capsys):
    """``seatopt report`` into a folder whose checkpoint holds finished points of this very
    study (problem file and points) refuses, before any work, to start afresh without
    ``--resume`` or ``--restart``, as ``pareto`` and ``robust`` do: exit 2, the message
    naming the checkpoint and both flags, the checkpoint untouched."""
    from seatopt.cli import main
    from seatopt.provenance import study
    from seatopt.studies.executor import Checkpoint

    problem, out = "problems/min-peak-transport-80.toml", tmp_path / "r"
    out.mkdir()
    saved = Checkpoint(out / report.CHECKPOINT, study(problem, {"points": 3}))
    saved.add("point 0", {"done": True})
    before = saved.path.read_bytes()
    assert main(["report", problem, "--points", "3", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert report.CHECKPOINT in err and "holds 1 finished point" in err
    assert "--resume" in err and "--restart" in err
    assert saved.path.read_bytes() == before
