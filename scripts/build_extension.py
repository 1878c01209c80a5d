"""Build one extension zip per platform with Blender's own extension tool, and validate each.

The extension is staged first: only SOURCES (the manifest, the root `__init__.py`, the
add-on, `core` and the licence) and each platform's wheels, with a manifest that lists
those wheels, so the repository's manifest stays free of version-specific file names
and of an exclude list (the developer tools live in `tools/`, which is never staged).
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from fetch_wheels import PACKAGES, PLATFORMS

ROOT = Path(__file__).resolve().parent.parent
# What the zip holds, relative to the repository: nothing else is staged.
SOURCES = ("__init__.py", "blender_manifest.toml", "emm_addon", "core", "LICENSE")


def blender_ext_tool() -> Path:
    """Blender's extension command line as shipped in the bpy module (bl_pkg/cli/blender_ext.py)."""
    import importlib.util

    spec = importlib.util.find_spec("bpy")
    if spec is None or spec.origin is None:
        raise SystemExit("bpy is not installed in this Python: run `make setup` first")
    found = sorted(Path(spec.origin).parent.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
    if not found:
        raise SystemExit(f"no blender_ext.py below {Path(spec.origin).parent}")
    return found[-1]


def _wheel_package(path: Path) -> str:
    return path.name.split("-")[0].lower()


def pick_wheels(wheels: Path, platform: str) -> list[Path]:
    """One wheel per bundled package for `platform`, the most widely compatible one."""
    tags = PLATFORMS[platform]
    chosen = []
    for package in PACKAGES:
        best = None
        for whl in sorted(wheels.glob("*.whl")):
            if _wheel_package(whl) != package or "-cp311-" not in whl.name:
                continue
            wheel_tags = whl.stem.split("-")[-1].split(".")
            ranks = [tags.index(t) for t in wheel_tags if t in tags]
            if ranks and (best is None or min(ranks) < best[0]):
                best = (min(ranks), whl)
        if best is None:
            raise SystemExit(
                f"no {package} wheel for {platform} in {wheels}: run scripts/fetch_wheels.py"
            )
        chosen.append(best[1])
    return chosen


def stage(dest: Path, wheels: Path, platforms: list[str]) -> Path:
    """Copy the extension's files and wheels into `dest`, with the manifest listing them."""
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".*")
    for name in SOURCES:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=ignore)
        elif src.exists():
            shutil.copy2(src, dest / name)
    (dest / "wheels").mkdir()
    listed = []
    for platform in platforms:
        for whl in pick_wheels(wheels, platform):
            if not (dest / "wheels" / whl.name).exists():
                shutil.copy2(whl, dest / "wheels" / whl.name)
                listed.append(f"./wheels/{whl.name}")
    manifest = (dest / "blender_manifest.toml").read_text()
    extra = (
        f"platforms = [{', '.join(repr(p).replace(chr(39), chr(34)) for p in platforms)}]\n"
        "wheels = [\n" + "".join(f'  "{w}",\n' for w in listed) + "]\n"
    )
    # Top-level keys must come before the first [table] of the TOML file.
    manifest, n = re.subn(
        r"^(blender_version_min = .*\n)",
        lambda m: m.group(1) + extra,
        manifest,
        count=1,
        flags=re.M,
    )
    if n != 1:
        raise SystemExit("blender_manifest.toml has no blender_version_min line")
    (dest / "blender_manifest.toml").write_text(manifest)
    return dest


def build(
    wheels: Path,
    out: Path,
    platforms: list[str],
    staging: Path | None = None,
    python: str = sys.executable,
) -> list[Path]:
    """Stage, build with --split-platforms and validate; return the zips."""
    tool = blender_ext_tool()
    src = stage(staging or ROOT / "build" / "extension", wheels, platforms)
    out.mkdir(parents=True, exist_ok=True)
    before = set(out.glob("*.zip"))
    subprocess.run(
        [
            python,
            str(tool),
            "build",
            "--source-dir",
            str(src),
            "--output-dir",
            str(out),
            "--split-platforms",
        ],
        check=True,
    )
    zips = sorted(set(out.glob("*.zip")) - before) or sorted(out.glob("*.zip"))
    for z in zips:
        subprocess.run([python, str(tool), "validate", str(z)], check=True)
        names = zipfile.ZipFile(z).namelist()
        allowed = {*SOURCES, "wheels"}
        stray = [n for n in names if n.split("/")[0] not in allowed]
        if stray:
            raise SystemExit(f"{z.name} holds files that must not ship: {stray[:5]}")
    return zips


def main(argv: list[str] | None = None) -> int:
    """Command line: build_extension.py [--wheels wheels] [--out dist] [--platform ...]."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--wheels", type=Path, default=ROOT / "wheels")
    p.add_argument("--out", type=Path, default=ROOT / "dist")
    p.add_argument(
        "--platform",
        action="append",
        choices=sorted(PLATFORMS),
        help="only this platform (repeatable; default all)",
    )
    args = p.parse_args(argv)
    for z in build(args.wheels, args.out, args.platform or list(PLATFORMS)):
        print(z)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
