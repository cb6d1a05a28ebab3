"""docs/python.md's examples run as written, and say what they return."""
import re
import shutil

import pytest

import capsule
from conftest import SOURCE_DIR


def test_the_guides_examples_run(tmp_path, monkeypatch):
    shutil.copytree(SOURCE_DIR / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    # The guide reads "capsule.stl" in millimetres: a small Gemini written so, for it to read.
    mm = capsule.shape("gemini", segments=48)
    capsule.Mesh(mm.vertices * 1e3, mm.triangles, mm.parts).write("capsule.stl")
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    ns = {}
    for i, block in enumerate(blocks):
        # The guide's placeholder arrays for Mesh(...) are the mesh's own.
        code = block.replace("capsule.Mesh(vertices, triangles)", "capsule.Mesh(mesh.vertices, mesh.triangles)")
        exec(compile(code, f"docs/python.md block {i}", "exec"), ns)
    # The shapes the guide states in its comments.
    assert ns["r"]["Cm"].shape == (41, 2, 2, 2)
    assert ns["table"].values("Cm").shape == (3, 41, 1)
    assert ns["mesh"].vertices.shape[1] == 3
    assert ns["mesh"].bounds()[0][0] == pytest.approx(-3.35, rel=1e-6)  # read in mm, in metres
    assert (tmp_path / "out" / "db" / "database.json").exists()
