"""docs/architecture.md's worked examples run as written (a vehicle, a wheel defect, a track layout, a model
variant): every ```python block, in order, in one fresh interpreter; a block whose first line is ``# file: NAME.py``
is saved as that module (importable by the later blocks) instead of being run."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

DOC = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"


def blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, re.S)


def test_the_page_has_the_four_worked_examples():
    text = DOC.read_text(encoding="utf-8")
    for part in ("a vehicle", "a wheel defect", "a track layout", "a model variant"):
        assert f"## How to add {part}: a worked example" in text
    assert len(blocks(text)) >= 5


def test_every_example_runs(tmp_path):
    script = []
    for code in blocks(DOC.read_text(encoding="utf-8")):
        first = code.splitlines()[0].strip()
        m = re.match(r"# file: ([A-Za-z_][A-Za-z0-9_]*\.py)$", first)
        if m:
            (tmp_path / m.group(1)).write_text(code)
        else:
            script.append(code)
    main = tmp_path / "examples.py"
    main.write_text("\n\n".join(script))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), *sys.path]))
    out = subprocess.run([sys.executable, str(main)], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "largest centre drop" in out.stdout and "40 mm flat at 60 km/h" in out.stdout
