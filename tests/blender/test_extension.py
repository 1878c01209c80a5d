"""The built extension zip installs and bakes in a Blender whose Python has only bpy."""

from __future__ import annotations

import importlib.metadata
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import build_extension  # noqa: E402
import fetch_wheels  # noqa: E402

EXT_ID = "earth_movers_morphing"

INSTALL = """
import os
from pathlib import Path
tmp = Path(os.environ["EMM_TMP"])
user = Path(os.environ["BLENDER_USER_RESOURCES"])
out = {}
try:
    import scipy  # noqa
    out["scipy_before"] = scipy.__file__
except ImportError:
    out["scipy_before"] = None
bpy.ops.extensions.package_install_files(filepath=os.environ["EMM_ZIP"], repo="user_default",
                                         enable_on_install=True)
module = "bl_ext.user_default.earth_movers_morphing"
out["enabled"] = module in bpy.context.preferences.addons
import scipy, ot, maxflow, numpy
out["paths"] = {m.__name__: m.__file__ for m in (scipy, ot, maxflow, numpy)}
out["core"] = sys.modules[module + ".core"].__file__
out["user"] = str(user)
# Factory settings would disable the extension again: empty the scene instead.
for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
text("Title1", "EMM"); text("Title2", "OK")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "installed.blend"))
s = bpy.context.scene.emm_settings
s.resolution, s.clusters, s.length = 96, 40, 6
out["bake"] = list(bpy.ops.emm.bake(source="Title1", target="Title2"))
out["frames"] = sorted(p.name for p in (tmp / "emm" / "Title1_to_Title2").iterdir())
emit(out)
"""


@pytest.fixture(scope="module")
def linux_zip(tmp_path_factory) -> Path:
    """The linux-x64 zip, built from the repository's wheels/ or freshly fetched ones."""
    wheels = REPO / "wheels"
    try:
        build_extension.pick_wheels(wheels, "linux-x64")
    except SystemExit:
        wheels = tmp_path_factory.mktemp("wheels")
        fetch_wheels.fetch(wheels, ["linux-x64"])
    out = tmp_path_factory.mktemp("dist")
    zips = build_extension.build(
        wheels, out, ["linux-x64"], staging=tmp_path_factory.mktemp("stage") / "ext"
    )
    assert [z.name for z in zips] == [f"{EXT_ID}-0.1.0-linux_x64.zip"]
    return zips[0]


@pytest.fixture(scope="module")
def bpy_only_python() -> str:
    """A Python with only bpy (and what bpy itself needs), cached between runs."""
    version = importlib.metadata.version("bpy")
    venv = Path(tempfile.gettempdir()) / "emm-test-venvs" / f"bpy-{version}"
    python = venv / "bin" / "python"
    if not (venv / ".ready").exists():
        subprocess.run([sys.executable, "-m", "venv", "--clear", str(venv)], check=True)
        subprocess.run(
            [
                str(python),
                "-m",
                "pip",
                "install",
                "-q",
                "--disable-pip-version-check",
                f"bpy=={version}",
            ],
            check=True,
        )
        (venv / ".ready").touch()
    return str(python)


def test_zip_contents(linux_zip):
    names = zipfile.ZipFile(linux_zip).namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert "emm_addon/transition.py" in names and "core/pipeline.py" in names
    wheels = sorted(n.split("/")[1].split("-")[0].lower() for n in names if n.startswith("wheels/"))
    assert wheels == ["pot", "pymaxflow", "scipy"]
    assert all("manylinux" in n for n in names if n.startswith("wheels/"))
    # The developer tools never ship; core ships whole, its command line included.
    assert not [n for n in names if n.startswith(("tools/", "tests/", "scripts/", "docs/"))]
    assert not [n for n in names if n.startswith(".") or "/." in n or "__pycache__" in n]
    assert {n.split("/")[0] for n in names} <= {
        "__init__.py",
        "blender_manifest.toml",
        "LICENSE",
        "emm_addon",
        "core",
        "wheels",
    }
    core_files = {f"core/{p.name}" for p in (REPO / "core").glob("*.py")}
    assert core_files <= set(names) and "core/cli.py" in names
    manifest = zipfile.ZipFile(linux_zip).read("blender_manifest.toml").decode()
    assert 'platforms = ["linux-x64"]' in manifest and 'files = "' in manifest


def test_installs_and_bakes_with_only_bpy(blender, linux_zip, bpy_only_python, tmp_path):
    user = tmp_path / "blender_user"
    r = blender(
        INSTALL,
        python=bpy_only_python,
        name="install",
        env={
            "BLENDER_USER_RESOURCES": str(user),
            "EMM_ZIP": str(linux_zip),
            "PYTHONPATH": "",
            "PYTHONNOUSERSITE": "1",
        },
    )
    assert r["scipy_before"] is None  # the bundled wheels are what runs
    assert r["enabled"]
    site = user / "extensions" / ".local" / "lib" / "python3.11" / "site-packages"
    for name in ("scipy", "ot", "maxflow"):
        assert Path(r["paths"][name]).is_relative_to(site), r["paths"][name]
    assert Path(r["core"]).is_relative_to(user / "extensions" / "user_default" / EXT_ID)
    assert r["bake"] == ["FINISHED"]
    assert r["frames"] == [f"emm_{i:04d}.png" for i in range(1, 7)]
    assert os.path.getsize(tmp_path / "emm" / "Title1_to_Title2" / "emm_0003.png") > 100
