"""The documentation site (docs/): Sphinx builds it from the docstrings, with the CLI page
(vocabulary and every --help) and the gallery of the report's figures (issue 25 item 5).

The build runs with warnings as errors (``-W``): a docstring that docutils cannot read, a
broken cross-reference or a page that warns fails it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_sphinx_builds_the_site(tmp_path):
    pytest.importorskip("sphinx")
    pytest.importorskip("numpydoc")
    out = tmp_path / "html"
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                        "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(out)],
                       capture_output=True, text=True, timeout=1800)
    warnings = [line for line in p.stderr.splitlines() if "WARNING" in line or "ERROR" in line]
    assert p.returncode == 0 and warnings == [], p.stderr[-4000:]
    api = out / "_generated" / "api"
    for module in ("mgc.instance", "mgc.solvers.greedy", "mgc.sim.simulation", "mgc.cli.vocabulary"):
        assert (api / f"{module}.html").is_file(), module
    # One "Parameters" list an object (numpydoc's; annotations are in the signature, not in
    # a second list under it): each object's part of a page runs to the next signature.
    doubled = [(page.name, part[:120]) for page in api.glob("*.html")
               for part in page.read_text().split('<dt class="sig')[1:]
               if part.count(">Parameters<") > 1]
    assert doubled == []
    greedy = (api / "mgc.solvers.greedy.html").read_text()
    sig = greedy[greedy.index('id="mgc.solvers.greedy.greedy"'):]
    assert "mgc.instance.Instance" in sig[:sig.index("</dt>")]  # the signature's annotation
    cli = (out / "_generated" / "cli.html").read_text()
    assert "output-dir" in cli and "mgc generate geometric" in cli and "vocabulary" in cli
    gallery = (out / "_generated" / "gallery.html").read_text()
    pngs = sorted((ROOT / "benchmarks" / "results").glob("*.png"))
    assert pngs and all(f'alt="{p.stem.replace("_", " ")}"' in gallery for p in pngs)
    assert all((out / "_images" / p.name).is_file() for p in pngs)
