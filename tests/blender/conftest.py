"""Blender test helpers: every scenario runs in its own Python that imports bpy."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]

HAS_BPY = importlib.util.find_spec("bpy") is not None


def pytest_collection_modifyitems(config, items):
    """Mark every test here as a Blender test, and skip them all where bpy is missing."""
    skip = pytest.mark.skip(reason="bpy is not installed in this Python")
    for item in items:
        if HERE in item.path.resolve().parents:
            item.add_marker(pytest.mark.blender)
            if not HAS_BPY:
                item.add_marker(skip)


class BlenderRun:
    """Runs a scenario script in a fresh Blender and returns what it emit()ted."""

    def __init__(self, tmp_path: Path) -> None:
        self.tmp = tmp_path

    def __call__(
        self,
        body: str,
        *,
        python: str = sys.executable,
        env: dict | None = None,
        timeout: float = 300,
        expect_rc: int = 0,
        name: str = "scenario",
    ):
        script = self.tmp / f"{name}.py"
        # bscene and the scenarios' shared helpers (scenarios/seq_helpers.py) import by name.
        paths = [str(HERE), str(HERE / "scenarios")]
        prelude = f"import sys\nsys.path[:0] = {paths!r}\nfrom bscene import *  # noqa\n"
        # bpy 4.2 can crash while tearing down its GPU context at exit (EGL); a scenario that
        # got to its end has passed, so leave without the teardown.
        epilogue = "\nsys.stdout.flush()\nsys.stderr.flush()\nimport os\nos._exit(0)\n"
        script.write_text(prelude + textwrap.dedent(body) + epilogue)
        run_env = {**os.environ, "EMM_REPO": str(REPO), "EMM_TMP": str(self.tmp), **(env or {})}
        proc = subprocess.run(
            [python, str(script)],
            cwd=self.tmp,
            env=run_env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        self.stdout, self.stderr = proc.stdout, proc.stderr
        if proc.returncode != expect_rc:
            raise AssertionError(
                f"{name} exited with {proc.returncode}, expected {expect_rc}\n"
                f"--- stdout ---\n{proc.stdout[-4000:]}\n"
                f"--- stderr ---\n{proc.stderr[-4000:]}"
            )
        lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("EMM-RESULT ")]
        return json.loads(lines[-1][len("EMM-RESULT ") :]) if lines else None


@pytest.fixture
def blender(tmp_path: Path) -> BlenderRun:
    """Run a scenario script (with bscene's helpers) in a subprocess that imports bpy."""
    return BlenderRun(tmp_path)


@pytest.fixture(scope="module")
def blender_module(tmp_path_factory) -> BlenderRun:
    """Like `blender`, with one folder for the whole test module (scenarios shared by tests)."""
    return BlenderRun(tmp_path_factory.mktemp("blender"))
