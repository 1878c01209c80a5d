"""Download the extension's third-party wheels for every platform it ships on.

Blender bundles numpy, so only scipy, POT and PyMaxflow are fetched, without their
dependencies, as binary wheels for Blender's Python (3.11). Versions come from
requirements/core.txt so the extension runs what the tests ran.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("scipy", "pot", "pymaxflow")
PYTHON_VERSION = "3.11"
# Blender platform -> pip platform tags, most preferred first: the oldest OS a wheel
# supports, so the zip runs on as many machines as Blender itself does.
PLATFORMS = {
    "linux-x64": [
        "manylinux2014_x86_64",
        "manylinux_2_17_x86_64",
        "manylinux_2_24_x86_64",
        "manylinux_2_28_x86_64",
    ],
    "windows-x64": ["win_amd64"],
    # scipy's arm64 wheels need macOS 12 (OpenBLAS) or 14 (Accelerate); prefer 12.
    "macos-arm64": ["macosx_11_0_arm64", "macosx_12_0_arm64", "macosx_14_0_arm64"],
    "macos-x64": [
        "macosx_10_9_x86_64",
        "macosx_10_13_x86_64",
        "macosx_10_15_x86_64",
        "macosx_12_0_x86_64",
        "macosx_14_0_x86_64",
    ],
}


def pinned(requirements: Path = ROOT / "requirements" / "core.txt") -> list[str]:
    """The `name==version` pins of the bundled packages, read from the requirements file."""
    pins = {}
    for line in requirements.read_text().splitlines():
        line = line.split("#")[0].strip()
        if "==" in line:
            name = line.split("==")[0].strip().lower()
            if name in PACKAGES:
                pins[name] = line
    missing = [p for p in PACKAGES if p not in pins]
    if missing:
        raise SystemExit(f"no '==' pin for {', '.join(missing)} in {requirements}")
    return [pins[p] for p in PACKAGES]


def fetch(dest: Path, platforms: list[str], python: str = sys.executable) -> list[Path]:
    """Download the pinned wheels for `platforms` into `dest`; return all wheels there."""
    dest.mkdir(parents=True, exist_ok=True)
    for platform in platforms:
        tags = [arg for tag in PLATFORMS[platform] for arg in ("--platform", tag)]
        cmd = [
            python,
            "-m",
            "pip",
            "download",
            "--disable-pip-version-check",
            "-q",
            "--only-binary=:all:",
            "--no-deps",
            "--python-version",
            PYTHON_VERSION,
            "--implementation",
            "cp",
            *tags,
            "--dest",
            str(dest),
            *pinned(),
        ]
        print(f"fetch_wheels: {platform}", flush=True)
        subprocess.run(cmd, check=True)
    return sorted(dest.glob("*.whl"))


def main(argv: list[str] | None = None) -> int:
    """Command line: fetch_wheels.py [--dest wheels] [--platform linux-x64 ...]."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dest", type=Path, default=ROOT / "wheels")
    p.add_argument(
        "--platform",
        action="append",
        choices=sorted(PLATFORMS),
        help="only this platform (repeatable; default all)",
    )
    args = p.parse_args(argv)
    for wheel in fetch(args.dest, args.platform or list(PLATFORMS)):
        print(wheel.name)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
