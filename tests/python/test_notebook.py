"""examples/gemini.ipynb runs headless from top to bottom (nbconvert --execute), as a user's would."""
import json
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_the_gemini_notebook_runs_and_draws_its_figures(tmp_path):
    env = dict(os.environ, CAPSULE_FIGURES=str(tmp_path), MPLBACKEND="Agg")
    # The kernel is the interpreter the module was built for; PYTHONPATH (absolute, set by ctest)
    # reaches it through the environment.
    p = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=600", "--output-dir", str(tmp_path),
                        str(SOURCE_DIR / "examples" / "gemini.ipynb")], capture_output=True, text=True, env=env,
                       timeout=900)
    assert p.returncode == 0, p.stderr[-4000:]
    nb = json.loads((tmp_path / "gemini.ipynb").read_text())
    errors = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
    figures = sorted(f.name for f in tmp_path.glob("*.png"))
    assert figures == ["gemini_cg_whatif.png", "gemini_cm_alpha.png", "gemini_entry.png", "gemini_pitch.png",
                       "gemini_pressure_map.png"]
    assert all((tmp_path / f).stat().st_size > 10_000 for f in figures)
