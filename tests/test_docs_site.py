"""The documentation site (docs/): Sphinx builds it from the docstrings, with the CLI page
(vocabulary and every --help) and the gallery of the report's figures (issue 25 item 5).

Warnings are not yet errors: docstrings written before the site (RST tables, ``|x|`` read as
substitutions, generated tables) still warn. The pages docs/ writes itself must not warn,
and the docstrings' warnings may not grow past :data:`MAX_DOCSTRING_WARNINGS` (measured with
Sphinx 9.0 when this test was written); lower it as they are fixed, to 0 and then ``-W``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

MAX_DOCSTRING_WARNINGS = 22


@pytest.mark.slow
def test_sphinx_builds_the_site(tmp_path):
    pytest.importorskip("sphinx")
    pytest.importorskip("numpydoc")
    out = tmp_path / "html"
    p = subprocess.run([sys.executable, "-m", "sphinx", "--keep-going", "-q", "-b", "html",
                        "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(out)],
                       capture_output=True, text=True, timeout=1800)
    assert p.returncode == 0, p.stderr[-4000:]
    warnings = [line for line in p.stderr.splitlines() if "WARNING" in line or "ERROR" in line]
    own = [w for w in warnings if any(page in w for page in (
        "index.rst", "quickstart.rst", "api.rst", "_generated/cli", "_generated/gallery"))]
    assert own == [], own
    assert len(warnings) <= MAX_DOCSTRING_WARNINGS, "\n".join(warnings)
    api = out / "_generated" / "api"
    for module in ("mgc.instance", "mgc.solvers.greedy", "mgc.sim.simulation", "mgc.cli.vocabulary"):
        assert (api / f"{module}.html").is_file(), module
    cli = (out / "_generated" / "cli.html").read_text()
    assert "output-dir" in cli and "mgc generate geometric" in cli and "vocabulary" in cli
    gallery = (out / "_generated" / "gallery.html").read_text()
    pngs = sorted((ROOT / "benchmarks" / "results").glob("*.png"))
    assert pngs and all(f'alt="{p.stem.replace("_", " ")}"' in gallery for p in pngs)
    assert all((out / "_images" / p.name).is_file() for p in pngs)
