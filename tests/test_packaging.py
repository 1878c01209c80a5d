"""Wheel choice per platform and the pins it follows (no network, no Blender)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "scripts"))

import build_extension  # noqa: E402
import fetch_wheels  # noqa: E402

NAMES = [
    "scipy-1.15.3-cp311-cp311-macosx_14_0_arm64.whl",
    "scipy-1.15.3-cp311-cp311-macosx_12_0_arm64.whl",
    "scipy-1.15.3-cp311-cp311-macosx_10_13_x86_64.whl",
    "scipy-1.15.3-cp312-cp312-macosx_12_0_arm64.whl",
    "pot-0.9.6.post1-cp311-cp311-macosx_11_0_arm64.whl",
    "PyMaxflow-1.3.2-cp311-cp311-macosx_11_0_arm64.whl",
    "PyMaxflow-1.3.2-cp311-cp311-win_amd64.whl",
]


def test_pick_wheels_prefers_the_oldest_os(tmp_path):
    for name in NAMES:
        (tmp_path / name).write_bytes(b"")
    picked = [p.name for p in build_extension.pick_wheels(tmp_path, "macos-arm64")]
    assert picked == [
        "scipy-1.15.3-cp311-cp311-macosx_12_0_arm64.whl",
        "pot-0.9.6.post1-cp311-cp311-macosx_11_0_arm64.whl",
        "PyMaxflow-1.3.2-cp311-cp311-macosx_11_0_arm64.whl",
    ]
    with pytest.raises(SystemExit, match="no scipy wheel for windows-x64"):
        build_extension.pick_wheels(tmp_path, "windows-x64")


def test_pins_come_from_requirements():
    pins = fetch_wheels.pinned()
    core = (REPO / "requirements" / "core.txt").read_text()
    assert [p.split("==")[0] for p in pins] == ["scipy", "pot", "pymaxflow"]
    assert all(p in core for p in pins)
    assert set(fetch_wheels.PLATFORMS) == {"linux-x64", "windows-x64", "macos-arm64", "macos-x64"}


def test_stage_lists_the_wheels_in_the_manifest(tmp_path):
    wheels = tmp_path / "wheels"
    wheels.mkdir()
    for name in NAMES:
        (wheels / name).write_bytes(b"")
    (wheels / "pot-0.9.6.post1-cp311-cp311-win_amd64.whl").write_bytes(b"")
    (wheels / "scipy-1.15.3-cp311-cp311-win_amd64.whl").write_bytes(b"")
    staged = build_extension.stage(tmp_path / "stage", wheels, ["windows-x64"])
    manifest = (staged / "blender_manifest.toml").read_text()
    head = manifest.split("[permissions]")[0]  # top-level keys, before the first table
    assert 'platforms = ["windows-x64"]' in head
    assert '"./wheels/scipy-1.15.3-cp311-cp311-win_amd64.whl"' in head
    assert sorted(p.name for p in (staged / "wheels").iterdir()) == [
        "PyMaxflow-1.3.2-cp311-cp311-win_amd64.whl",
        "pot-0.9.6.post1-cp311-cp311-win_amd64.whl",
        "scipy-1.15.3-cp311-cp311-win_amd64.whl",
    ]
    # All of core ships (the engine, its API and command line); nothing else is staged.
    shipped = {p.name for p in (staged / "core").glob("*.py")}
    assert shipped == {p.name for p in (REPO / "core").glob("*.py")}
    assert "__init__.py" in shipped and "quality.py" not in shipped
    top = {p.name for p in staged.iterdir()}
    assert top == {"__init__.py", "blender_manifest.toml", "emm_addon", "core", "LICENSE", "wheels"}
