# SPDX-License-Identifier: MIT
"""The type stubs match the binding, and help() shows the docstrings."""
import ast
import pathlib
import pydoc
import subprocess
import sys

import nldyn

ROOT = pathlib.Path(__file__).resolve().parents[1]


# The classes a build without the batch layer (xsimd) does not have.
BATCH_LAYER = ("BatchSystems", "CartPoleVectorEnv", "PendulumVectorEnv")


def without_top_level(text, names):
    """The stub text without the lines of the top-level classes `names` and the blank line
    that follows each."""
    lines = text.splitlines(keepends=True)
    drop = set()
    for node in ast.parse(text).body:
        if isinstance(node, ast.ClassDef) and node.name in names:
            drop.update(range(node.lineno - 1, node.end_lineno + 1))  # + the separating line
    return "".join(line for i, line in enumerate(lines) if i not in drop)


def test_committed_stubs_are_what_the_generator_writes_for_this_build():
    generated = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "generate_stubs.py")], check=True,
        capture_output=True, text=True).stdout
    committed = (ROOT / "nldyn" / "_nldyn.pyi").read_text()
    missing = [name for name in BATCH_LAYER if not hasattr(nldyn._nldyn, name)]
    committed = without_top_level(committed, missing)
    assert generated == committed, "regenerate: python/tools/generate_stubs.py > _nldyn.pyi"


def test_stubs_without_the_batch_layer_drop_exactly_its_classes():
    committed = (ROOT / "nldyn" / "_nldyn.pyi").read_text()
    reduced = without_top_level(committed, BATCH_LAYER)
    tree = ast.parse(reduced)
    names = {node.name for node in tree.body if isinstance(node, ast.ClassDef)}
    full = {node.name for node in ast.parse(committed).body if isinstance(node, ast.ClassDef)}
    assert full - names == set(BATCH_LAYER)


def test_stubs_name_every_public_class_and_function():
    tree = ast.parse((ROOT / "nldyn" / "_nldyn.pyi").read_text())
    stubbed = {node.name for node in tree.body
               if isinstance(node, (ast.ClassDef, ast.FunctionDef))}
    public = {name for name in dir(nldyn._nldyn) if not name.startswith("_")}
    assert public <= stubbed, public - stubbed
    members = {node.name: {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
               for node in tree.body if isinstance(node, ast.ClassDef)}
    assert {"f", "jacobian_x", "jacobian_u", "energy", "linearize", "equilibria"} <= \
        members["Pendulum"]


def test_help_shows_the_docstrings():
    text = pydoc.render_doc(nldyn.Pendulum, renderer=pydoc.plaintext)
    assert "Khalil (A.2)" in text and "jacobian_x" in text and "A = df/dx" in text
    assert "C++ name of the method" in nldyn.integrate.__doc__
    assert "Khalil (A.6)" in nldyn.StickSlipMassSpring.__doc__
    for name in ("Duffing", "CartPole", "CartPoleReduced", "SmoothMassSpring",
                 "IntegrationResult", "Event", "CosineSignal"):
        assert getattr(nldyn, name).__doc__.strip()
