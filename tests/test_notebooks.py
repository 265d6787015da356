"""The notebooks: each opens with the question it answers and ends with its written answer, every
clause of which a code cell just before checks with assertions on the run's own numbers (issue
25: the answer must not state numbers a run could contradict); each is committed with its
outputs (figures a reader sees without running it) under 1 MB, and runs end to end through a
real Jupyter kernel (nbclient with ipykernel) in its quick mode (``MGC_NOTEBOOK_QUICK=1``),
failing on any cell error -- a failed check is one -- and writing nothing into the folder it
runs in."""

from __future__ import annotations

from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")  # the test extras; a clear skip without them
nbclient = pytest.importorskip("nbclient")

FOLDER = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(FOLDER.glob("*.ipynb"))
#: The topics issue 10 asks for, by file.
TOPICS = {"greedy_vs_optimum", "adversarial_search", "theorem1", "sensing_and_simulation"}
MAX_BYTES = 1_000_000
#: Seconds a notebook may take in quick mode (each takes 5-15 s on the 2-core machine).
TIMEOUT = 240


def test_the_four_notebooks_are_there():
    assert {p.stem for p in NOTEBOOKS} >= TOPICS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_committed_with_its_outputs(path):
    assert path.stat().st_size < MAX_BYTES
    nb = nbformat.read(path, as_version=4)
    first = nb.cells[0]
    assert first.cell_type == "markdown" and "**Question**" in first.source
    assert "full mode" in first.source and "MGC_NOTEBOOK_QUICK=1" in first.source
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), "every code cell was run"
    outputs = [o for c in code for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs), "a figure a reader sees"
    assert any("full mode" in o.get("text", "") for o in outputs), "saved from a full run"
    assert "plt.subplots" not in "".join(c.source for c in code), "figures go through mgc.plotting"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_ends_with_an_answer_its_last_code_cell_checks(path):
    nb = nbformat.read(path, as_version=4)
    last = nb.cells[-1]
    assert last.cell_type == "markdown" and last.source.startswith("**Answer**")
    check = [c for c in nb.cells if c.cell_type == "code"][-1]
    assert "assert all(checks.values())" in check.source
    printed = "".join(o.get("text", "") for o in check.outputs)
    assert "held:" in printed and "FAILED" not in printed  # the saved full run held them all


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs_in_a_jupyter_kernel(path, tmp_path, monkeypatch):
    monkeypatch.setenv("MGC_NOTEBOOK_QUICK", "1")
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")  # jupyter_core's future default, no warning
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))  # the kernel's temporary files
    # The kernel runs in a temporary folder, outside the clone, and CI installs mgc with
    # `pip install .` (the package in site-packages): name the clone's library.
    monkeypatch.setenv("MGC_INSTANCES", str(Path(__file__).resolve().parents[1] / "instances"))
    work = tmp_path / "work"
    work.mkdir()
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
    client = nbclient.NotebookClient(nb, timeout=TIMEOUT, kernel_name="python3",
                                     resources={"metadata": {"path": str(work)}})
    client.execute()  # raises CellExecutionError on the first failing cell
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert any("quick mode" in o.get("text", "") for o in outputs)
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert list(work.iterdir()) == [], "the notebook wrote into its working folder"
    assert list(scratch.glob("mgc-notebook-*")) == [], "its figures' temporary folders are removed"
