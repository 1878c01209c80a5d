"""Which .blend baked a folder of frames, and which others saved results that read it:
text chunks in its first PNG (no bpy).

Two files beside each other (two shots, or a version saved with Save As) resolve the
same ``//emm/<name>/`` folder; the stamp tells a bake whose frames it would replace, and
the users tell Clean Up whose frames it would take away. They live inside the PNG, so
the folder holds nothing but the frames.
"""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path

SIGNATURE = b"\x89PNG\r\n\x1a\n"
KEYWORD = b"emm:blend"
# Past the signature and the IHDR chunk (length, type, 13 bytes of data, CRC).
AFTER_IHDR = len(SIGNATURE) + 4 + 4 + 13 + 4


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _insert_text(png: Path, keyword: bytes, text: str) -> None:
    """Put an iTXt chunk `keyword`: `text` first after the PNG's header, in one replace."""
    data = png.read_bytes()
    if not data.startswith(SIGNATURE) or data[12:16] != b"IHDR":
        raise ValueError(f"{png} is not a PNG file")
    # iTXt: keyword, NUL, uncompressed, method 0, no language, no translation, UTF-8 text.
    body = keyword + b"\0\0\0\0\0" + text.encode("utf-8")
    tmp = png.with_name(png.name + ".stamp")
    tmp.write_bytes(data[:AFTER_IHDR] + _chunk(b"iTXt", body) + data[AFTER_IHDR:])
    os.replace(tmp, png)


def stamp(png: Path, blend: str) -> None:
    """Record the absolute path of the .blend `blend` in the PNG file `png` (an iTXt chunk)."""
    _insert_text(png, KEYWORD, os.path.abspath(blend))


def _texts(png: Path) -> list[tuple[bytes, str]]:
    """(keyword, text) of the iTXt chunks before the image data ([]: not a readable PNG)."""
    out = []
    try:
        with open(png, "rb") as f:
            if f.read(len(SIGNATURE)) != SIGNATURE:
                return []
            while True:
                head = f.read(8)
                if len(head) < 8:
                    return out
                length, kind = struct.unpack(">I", head[:4])[0], head[4:]
                if kind in (b"IDAT", b"IEND"):
                    return out  # text chunks that come first are the ones stamp() writes
                body = f.read(length + 4)
                if kind == b"iTXt" and b"\0" in body[:80]:
                    key = body[: body.index(b"\0")]
                    text = body[len(key) + 5 : length].decode("utf-8", errors="replace")
                    out.append((key, text))
    except OSError:
        return []


def read(png: Path) -> str:
    """The .blend path stamp() recorded in `png`, or '' (none, or not a readable PNG)."""
    return next((text for key, text in _texts(png) if key == KEYWORD), "")


# Another .blend that saved a result reading the folder (a copy made with Save As, which
# reads the frames of the file it was saved from): Clean Up must leave the frames to it.
USER = b"emm:user"


def users(png: Path) -> list[str]:
    """The .blend paths add_user() recorded in `png`."""
    return [text for key, text in _texts(png) if key == USER]


def add_user(png: Path, blend: str) -> bool:
    """Record that the .blend `blend` reads the frames of `png`'s folder; True if new."""
    path = os.path.abspath(blend)
    owner = read(png)
    if not owner or path == os.path.abspath(owner) or path in users(png):
        return False  # not a stamped frame, its own file, or recorded already
    _insert_text(png, USER, path)
    return True
