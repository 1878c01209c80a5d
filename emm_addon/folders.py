"""Output folders: where frames go, and replacing a folder of frames in one step (no bpy)."""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import tempfile
import uuid
from pathlib import Path

# What a folder of frames may hold: the frames (emm_0001.png ...), nothing of the user's.
FRAME_FILE = re.compile(r"emm_\d{4,}\.png")
# The folder a bake in an unsaved file makes in the system's temporary folder, one per
# bake (two unsaved files may both have a "Title1_to_Title2"); its frames go inside.
TEMP_HOLDER = re.compile(r"emm-unsaved-[0-9a-f]{8}")


def clean_name(name: str) -> str:
    """A name fit for a file or folder: letters and digits of any script, - and _ kept,
    everything else (slashes, dots, spaces, symbols) made _."""
    # bpy.path.clean_name also replaces the Latin-1 letters (Café -> Caf_, Straße ->
    # Stra_e) while it keeps Japanese: a title's name should survive in any language.
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def cut(name: str, limit: int) -> str:
    """`name` cut to at most `limit` bytes of UTF-8, between characters."""
    return name.encode()[:limit].decode(errors="ignore")


# Folders of results removed (Remove, X, a Redo of either) in this session: their frames
# stay on disk because Undo can bring the result back, so a new bake must not write
# there. An undone bake is not among them: a new bake after it clears the Redo history.
# Cleared when a file is opened (its Undo history starts empty).
_released: set[str] = set()


def release(folder: Path | str) -> None:
    """Record that `folder`'s result was removed: Undo may bring it back."""
    _released.add(os.path.realpath(folder))


def is_released(folder: Path | str) -> bool:
    """Whether `folder` holds the frames of a removed result that Undo may bring back."""
    return os.path.realpath(folder) in _released


def forget_released() -> None:
    """A file was opened: no Undo step of another file brings a result back here."""
    _released.clear()


class FolderError(Exception):
    """The output folder cannot be used; the message says why and what to do."""


def check_final(final: Path) -> None:
    """Refuse a frames folder whose place holds the user's own file or files."""
    if final.exists() and not final.is_dir():
        raise FolderError(
            f"there is a file where the frames' folder goes ({str(final)!r}); move or "
            f"rename it, or give the transition another name"
        )
    if final.is_dir():
        theirs = sorted(p.name for p in final.iterdir() if not FRAME_FILE.fullmatch(p.name))
        if theirs:
            raise FolderError(
                f"the folder {str(final)!r} holds files that are not morph frames "
                f"({theirs[0]!r}…), which a bake would replace; move them, or give the "
                f"transition another name"
            )


def temp_folder(name: str) -> Path:
    """A new temporary frames folder for the transition `name` (not created yet)."""
    return Path(tempfile.gettempdir()) / f"emm-unsaved-{uuid.uuid4().hex[:8]}" / name


def is_temp(folder: Path) -> bool:
    """True for a frames folder temp_folder() made: emm-unsaved-<id>/<name> in the temp folder."""
    holder = folder.parent
    return holder.parent == Path(tempfile.gettempdir()) and bool(TEMP_HOLDER.fullmatch(holder.name))


def discard_temp(folder: Path) -> bool:
    """Delete a temporary frames folder and its emm-unsaved holder, if temp_folder() made
    it and it holds frames only (a file someone put there keeps it); True if deleted."""
    if not is_temp(folder) or not folder.is_dir():
        return False
    if any(not FRAME_FILE.fullmatch(p.name) for p in folder.iterdir()):
        return False
    shutil.rmtree(folder, ignore_errors=True)
    discard_parent(folder.parent)
    return not folder.exists()


def discard_parent(parent: Path) -> None:
    """Remove a folder this bake created for its frames if nothing ended up in it."""
    with contextlib.suppress(OSError):  # not empty, or gone: leave it
        parent.rmdir()


def staging_dir(final: Path) -> Path:
    """Create and return a fresh hidden folder beside `final` to write new frames into."""
    parent = final.parent
    if not parent.exists():
        grand = parent.parent
        if not grand.is_dir():
            raise FolderError(
                f"the output folder {str(parent)!r} does not exist and neither does "
                f"its parent: create it or pick another folder"
            )
        try:
            parent.mkdir()
        except OSError as exc:
            raise FolderError(
                f"cannot create the output folder {str(parent)!r}: {exc.strerror or exc}"
            ) from None
    if not parent.is_dir():
        raise FolderError(f"the output path {str(parent)!r} is not a folder")
    staging = parent / f".{final.name}.new-{uuid.uuid4().hex[:8]}"
    try:
        staging.mkdir()
        # Root may create folders anywhere; a test write finds read-only file systems too.
        probe = staging / ".probe"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        shutil.rmtree(staging, ignore_errors=True)
        raise FolderError(
            f"cannot write frames into {str(parent)!r}: {exc.strerror or exc} "
            f"(read-only?): pick a writable output folder"
        ) from None
    return staging


def swap_in(staging: Path, final: Path) -> None:
    """Replace `final` by `staging` with renames only, so readers never see half a sequence."""
    old = None
    if final.exists():
        old = final.parent / f".{final.name}.old-{uuid.uuid4().hex[:8]}"
        os.replace(final, old)
    try:
        os.replace(staging, final)
    except OSError:
        if old is not None:
            os.replace(old, final)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def discard(staging: Path | None) -> None:
    """Delete an unfinished staging folder (cancelled or failed bake)."""
    if staging is None:
        return
    if staging.is_dir():
        shutil.rmtree(staging, ignore_errors=True)
    elif staging.exists():
        staging.unlink(missing_ok=True)


def missing_frames(folder: Path, names: list[str]) -> str | None:
    """What is missing of a baked sequence in `folder` (None when every frame is there)."""
    if not folder.is_dir():
        return f"its frame folder {str(folder)!r} is missing"
    gone = [n for n in names if not (folder / n).is_file()]
    if not gone:
        return None
    return f"{len(gone)} of its {len(names)} frames are missing from {str(folder)!r} ({gone[0]}…)"
