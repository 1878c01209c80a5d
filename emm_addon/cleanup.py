"""File > Clean Up > Unused Morph Frames: the frame folders this file baked that no result
uses any more (a result removed, deleted, or baked again into name_2) go from the disk.

Removing a result keeps its frames, so that Undo can bring it back whole; over a session
the folders of removed results pile up beside the file. Only folders whose first frame
this saved file stamped (``owner``) and that no morph result of any scene reads are
deleted, unless another .blend still reads them: a copy saved with Save As reads the
frames of the file it was saved from. Every save (of a copy too) records the saved file
in the first frame of each folder its results read (``owner.add_user``), wherever it
lies; copies made before that are found by searching every .blend in the folders the
frames' paths start from for the folder's name, and one that cannot be read keeps them
all. Another file's frames and anything else in the folder stay. Files cannot be undone,
so the interface asks first, and a result brought back by Undo afterwards shows
Blender's missing-image magenta until it is re-baked.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path

import bpy
from bpy.app.handlers import persistent

from . import compat, handlers, owner
from .options import DEFAULT_OUTPUT
from .pngio import frame_name

NOTHING = "No unused morph frames: every frame folder this file baked is in use"


def _real(path: str | Path) -> str:
    return os.path.realpath(str(path))


def _used_folders() -> set[str]:
    """The frame folders every result of the file reads (3D results and sequencer strips)."""
    used = {bpy.path.abspath(o.emm.folder) for o in bpy.data.objects if o.emm.is_result}
    for scene in bpy.data.scenes:
        if scene.sequence_editor is not None:
            used |= {
                bpy.path.abspath(s.emm.folder) for s in compat.all_strips(scene) if s.emm.is_result
            }
    return {_real(f) for f in used if f}


def _roots(used: set[str]) -> set[str]:
    """The folders frame folders of this file may lie in: the output folders of the
    scenes' settings, the default one and those of every result."""
    roots = {bpy.path.abspath(DEFAULT_OUTPUT)}
    for scene in bpy.data.scenes:
        for pg in (getattr(scene, "emm_settings", None), getattr(scene, "emm_sequencer", None)):
            if pg is not None and getattr(pg, "output_dir", ""):
                roots.add(bpy.path.abspath(pg.output_dir))
    roots |= {os.path.dirname(f) for f in used}
    return {_real(r) for r in roots if r}


# The first bytes of a .blend file: as saved, and compressed (zstd, "Compress" on).
BLEND_MAGIC = b"BLENDER"
ZSTD_MAGIC = b"\x28\xb5\x2f\xfd"


def _blend_bytes(path: Path) -> bytes | None:
    """The bytes of a .blend file, uncompressed; None when they cannot be read."""
    try:
        with open(path, "rb") as f:
            head = f.read(7)
            f.seek(0)
            if head.startswith(BLEND_MAGIC):
                return f.read()
            if not head.startswith(ZSTD_MAGIC):
                return None
            import zstandard  # comes with Blender's Python

            try:
                with zstandard.ZstdDecompressor().stream_reader(f, read_across_frames=True) as z:
                    return z.read()
            except zstandard.ZstdError:  # damaged
                return None
    except (OSError, ImportError):
        return None


def _named_elsewhere(folders: set[Path], here: str) -> set[Path]:
    """The folders that another .blend file where their paths may start from names.

    A file saved as a copy (Save As) beside this one reads the same //emm/ folders.
    Its paths hold the folder's name between slashes, or at the end of the string.
    """
    dirs = {Path(here).parent} | {f.parent.parent for f in folders}
    others = [
        p
        for d in dirs
        if d.is_dir()
        for p in d.glob("*.blend")
        if p.is_file() and _real(p) != _real(here)
    ]
    named = set()
    for other in others:
        data = _blend_bytes(other)
        if data is None:
            return set(folders)  # unreadable: it may use any of them
        named |= {f for f in folders - named if _names(data, f)}
    return named


def _names(data: bytes, folder: Path) -> bool:
    """Whether a .blend's bytes hold a path to `folder` (its name between slashes, or
    ending a string)."""
    name = folder.name.encode()
    return b"/" + name + b"/" in data or b"/" + name + b"\x00" in data


def _read_by_users(folder: Path, here: str) -> bool:
    """Whether a .blend recorded as reading `folder` (owner.users) still does."""
    for user in owner.users(folder / frame_name(0)):
        path = Path(user)
        if _real(path) == _real(here) or not path.is_file():
            continue
        data = _blend_bytes(path)
        if data is None or _names(data, folder):
            return True
    return False


@persistent
def note_users(filepath: str = "", *_args) -> None:
    """On every save (a copy saved with Save As too): record the saved .blend as a user of
    the frame folders this file's results read, wherever the copy lies."""
    if not filepath:
        return
    for folder in _used_folders():
        first = Path(folder) / frame_name(0)
        if first.is_file() and owner.read(first):
            with contextlib.suppress(OSError):  # a read-only folder: nothing to record
                owner.add_user(first, filepath)


def unused_folders() -> list[Path]:
    """The frame folders this saved file baked that no result of it, nor another .blend
    that reads them (a Save As copy), uses, sorted."""
    here = bpy.data.filepath
    if not here:
        return []  # an unsaved file's frames are temporary (temp_frames deletes them)
    used = _used_folders()
    found: set[Path] = set()
    for root in _roots(used):
        if not os.path.isdir(root):
            continue
        for entry in os.scandir(root):
            first = Path(entry.path) / frame_name(0)
            if not entry.is_dir() or _real(entry.path) in used or not first.is_file():
                continue
            stamped = owner.read(first)
            if stamped and _real(stamped) == _real(here):
                found.add(Path(entry.path))
    found = {f for f in found if not _read_by_users(f, here)}
    return sorted(found - _named_elsewhere(found, here)) if found else []


def _size(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


class EMM_OT_clean_frames(bpy.types.Operator):
    """Delete the frame folders this file baked that no morph result uses any more
    (removed results' frames, kept for Undo). This cannot be undone"""

    bl_idname = "emm.clean_frames"
    bl_label = "Unused Morph Frames"
    # No UNDO: files on disk do not come back with Ctrl+Z.
    bl_options = {"REGISTER"}

    def invoke(self, context, event):
        folders = unused_folders()
        if not folders:
            self.report({"INFO"}, NOTHING)
            return {"CANCELLED"}
        mib = sum(_size(f) for f in folders) / 2**20
        return context.window_manager.invoke_confirm(
            self,
            event,
            title=f"Delete {len(folders)} unused morph frame folders ({mib:.1f} MiB)?",
            message=(
                "Removed results brought back by Undo will need a re-bake "
                "(frames another .blend still reads are kept)"
            ),
            confirm_text="Delete",
        )

    def execute(self, context):
        if not bpy.data.filepath:
            self.report({"ERROR"}, "Save the file first: an unsaved file's frames are temporary")
            return {"CANCELLED"}
        folders = unused_folders()
        if not folders:
            self.report({"INFO"}, NOTHING)
            return {"CANCELLED"}
        freed, failed = 0, []
        for folder in folders:
            size = _size(folder)
            try:
                shutil.rmtree(folder)
            except OSError as exc:
                failed.append(f"{folder.name} ({exc.strerror or exc})")
            else:
                freed += size
        done = len(folders) - len(failed)
        if failed:
            kept = ", ".join(failed)
            self.report({"WARNING"}, f"Deleted {done} folders; could not delete {kept}")
        else:
            self.report(
                {"INFO"}, f"Deleted {done} unused morph frame folders ({freed / 2**20:.1f} MiB)"
            )
        return {"FINISHED"}


def _menu(self, context) -> None:
    self.layout.operator(EMM_OT_clean_frames.bl_idname)


HANDLERS = (("save_post", note_users),)


def register() -> None:
    """Register the operator, its entry in File > Clean Up and the save handler."""
    bpy.utils.register_class(EMM_OT_clean_frames)
    bpy.types.TOPBAR_MT_file_cleanup.append(_menu)
    handlers.add(HANDLERS)


def unregister() -> None:
    """Undo register()."""
    handlers.remove(HANDLERS)
    bpy.types.TOPBAR_MT_file_cleanup.remove(_menu)
    bpy.utils.unregister_class(EMM_OT_clean_frames)
