#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the Python example of README.md verbatim (in a scratch directory, without a display)
and checks that it drew its figure. Registered in ctest as python_readme_example."""
import os
import pathlib
import re
import subprocess
import sys
import tempfile

readme = (pathlib.Path(__file__).resolve().parents[2] / "README.md").read_text()
blocks = re.findall(r"<!-- python-example[^>]*-->\n```python\n(.*?)```", readme, re.S)
if not blocks:
    sys.exit("README.md has no <!-- python-example --> block")
with tempfile.TemporaryDirectory() as directory:
    for number, block in enumerate(blocks):
        script = pathlib.Path(directory) / f"example_{number}.py"
        script.write_text(block)
        environment = dict(os.environ, MPLBACKEND="Agg")
        subprocess.run([sys.executable, str(script)], cwd=directory, env=environment, check=True)
    figure = pathlib.Path(directory) / "pendulum.png"
    if not figure.is_file() or figure.stat().st_size < 10000:
        sys.exit("the README example did not write pendulum.png")
print(f"README's {len(blocks)} Python examples ran; the first wrote pendulum.png")
