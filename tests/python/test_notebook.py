"""The example notebook runs top to bottom (so it cannot rot)."""

import os

import nbformat
from nbclient import NotebookClient

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_paper_notebook_executes(tmp_path):
    nb = nbformat.read(os.path.join(ROOT, "examples", "paper.ipynb"), as_version=4)
    # A fresh kernel in a scratch folder; figures come back inline as PNG.
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    # The optimisation table was printed, and figures were drawn.
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "paper-ga" in text and "feasible True" in text
    assert any("image/png" in o.get("data", {}) for o in outputs)
