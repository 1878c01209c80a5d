"""The shapes we test and benchmark on, as boolean masks on a canvas of any size.

Every shape is defined in canvas units (the shorter side is 1, shapes are centred), so
the same call gives the same shape at 128, 256 or 1024 pixels. `pairs()` is the named
test set of the title-quality issue: letters, words, symbols, the paper's disk cases,
rigid motions (with their ideal moved shape) and a drawn gait silhouette.

Text needs Pillow and matplotlib's DejaVu fonts (dev-only); they are imported lazily.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path

import numpy as np

from core.imaging import require_pillow

Size = int | tuple[int, int]
Point = tuple[float, float]

FONTS = {
    "sans": "DejaVuSans.ttf",
    "sans-bold": "DejaVuSans-Bold.ttf",
    "serif": "DejaVuSerif.ttf",
    "serif-bold": "DejaVuSerif-Bold.ttf",
    "thin": "cmr10.ttf",  # Computer Modern Roman: a serif with hairline strokes
    "mono": "DejaVuSansMono.ttf",
    "stix": "STIXGeneral.ttf",  # a Times-like book serif
}
# Fonts of the outside review set (`tools.review`), from Debian's font packages (dev-only):
# name -> (file, package).
SYSTEM_FONTS = {
    "script": ("Z003-MediumItalic.otf", "fonts-urw-base35"),
    "palatino-italic": ("P052-Italic.otf", "fonts-urw-base35"),
    "narrow-bold": ("NimbusSansNarrow-Bold.otf", "fonts-urw-base35"),
    "gothic": ("URWGothic-Demi.otf", "fonts-urw-base35"),
    "century": ("C059-Roman.otf", "fonts-urw-base35"),
    "bookman": ("URWBookman-Demi.otf", "fonts-urw-base35"),
    "liberation-serif": ("LiberationSerif-Regular.ttf", "fonts-liberation2"),
    "liberation-sans": ("LiberationSans-Regular.ttf", "fonts-liberation2"),
    "noto-sans": ("NotoSans-Regular.ttf", "fonts-noto-core"),
    "noto-serif": ("NotoSerif-Regular.ttf", "fonts-noto-core"),
    "noto-symbols": ("NotoSansSymbols2-Regular.ttf", "fonts-noto-core"),
}
SYSTEM_FONT_DIRS = (Path("/usr/share/fonts"), Path("/usr/local/share/fonts"))


def _shape(size: Size) -> tuple[int, int]:
    """(H, W) of a canvas given as a side length or as (H, W)."""
    h, w = (size, size) if isinstance(size, int | np.integer) else size
    if int(h) < 2 or int(w) < 2:
        raise ValueError(f"canvas must be at least 2x2 pixels, got {w}x{h}")
    return int(h), int(w)


def _grid(size: Size) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates (y, x) in canvas units: shorter side 1, centred."""
    h, w = _shape(size)
    n = min(h, w)
    y = (np.arange(h) + 0.5 - (h - n) / 2) / n
    x = (np.arange(w) + 0.5 - (w - n) / 2) / n
    return y[:, None], x[None, :]


def _in_disk(y, x, centre: Point, r: float) -> np.ndarray:
    return (y - centre[0]) ** 2 + (x - centre[1]) ** 2 <= r * r


def _in_capsule(y, x, p0: Point, p1: Point, r: float) -> np.ndarray:
    """Points within r of the segment p0-p1 (a limb)."""
    (y0, x0), (y1, x1) = p0, p1
    dy, dx = y1 - y0, x1 - x0
    t = np.clip(((y - y0) * dy + (x - x0) * dx) / max(dy * dy + dx * dx, 1e-12), 0.0, 1.0)
    return (y - y0 - t * dy) ** 2 + (x - x0 - t * dx) ** 2 <= r * r


def _in_ellipse(y, x, centre: Point, ry: float, rx: float, angle: float = 0.0) -> np.ndarray:
    """Points inside an ellipse with semi-axes ry, rx, turned by `angle` radians."""
    c, s = np.cos(angle), np.sin(angle)
    v, u = y - centre[0], x - centre[1]
    return ((c * v - s * u) / ry) ** 2 + ((s * v + c * u) / rx) ** 2 <= 1.0


def _limb(y, x, joints: Sequence[Point], r: float) -> np.ndarray:
    """A chain of capsules through the joints."""
    out = np.zeros(np.broadcast_shapes(y.shape, x.shape), bool)
    for p0, p1 in zip(joints[:-1], joints[1:], strict=True):
        out |= _in_capsule(y, x, p0, p1, r)
    return out


def disk(size: Size, r: float = 0.3, centre: Point = (0.5, 0.5)) -> np.ndarray:
    """A disk of radius r (canvas units) around centre (y, x)."""
    y, x = _grid(size)
    return _in_disk(y, x, centre, r)


def annulus(size: Size, r_out: float = 0.3, r_in: float = 0.13) -> np.ndarray:
    """A centred ring (genus 1): the paper's disk -> annulus destination."""
    y, x = _grid(size)
    return _in_disk(y, x, (0.5, 0.5), r_out) & ~_in_disk(y, x, (0.5, 0.5), r_in)


def holed_disk(size: Size, holes: int, r: float = 0.3) -> np.ndarray:
    """A centred disk with 1-4 round holes on a ring (the paper's double, triple, quad annuli)."""
    if not 1 <= holes <= 4:
        raise ValueError(f"holes must be 1..4, got {holes}")
    if holes == 1:
        return annulus(size, r)
    y, x = _grid(size)
    out = _in_disk(y, x, (0.5, 0.5), r)
    ring, hole_r = 0.14, {2: 0.085, 3: 0.075, 4: 0.065}[holes]
    for k in range(holes):
        a = np.pi / 2 + 2 * np.pi * k / holes
        out &= ~_in_disk(y, x, (0.5 - ring * np.sin(a), 0.5 + ring * np.cos(a)), hole_r)
    return out


def two_disks(size: Size, r: float = 0.106, gap: float = 0.72) -> np.ndarray:
    """Two equal disks side by side, `gap` apart centre to centre: the split destination.

    The defaults keep them clear of the centred disk of radius 0.15 that has their total
    area (`split_disk`), so a method that only erodes and dilates must pop up.
    """
    y, x = _grid(size)
    return _in_disk(y, x, (0.5, 0.5 - gap / 2), r) | _in_disk(y, x, (0.5, 0.5 + gap / 2), r)


def pinched_disks(size: Size) -> np.ndarray:
    """Two disks close together, each overlapping the centred split source: the near split.

    The disk can pinch in two where it stands, so the morph needs no long move.
    """
    return two_disks(size, gap=0.24)


def split_disk(size: Size) -> np.ndarray:
    """The centred source disk of the split pair: the area of `two_disks`, touching neither."""
    return disk(size, 0.15)


# Rigid motions: start and end disks, and the ideal shape in between.
SLIDE = ((0.5, 0.24), (0.5, 0.76), 0.16)  # centre at alpha 0, centre at alpha 1, radius
GROW = ((0.3, 0.28), (0.6, 0.66), 0.12, 0.19)  # centres, radius at alpha 0 and 1


def slide_disk(size: Size, alpha: float) -> np.ndarray:
    """The sliding disk at transition alpha (0: left, 1: right; the ideal pure translation)."""
    (c0, c1, r) = SLIDE
    c = (c0[0] + alpha * (c1[0] - c0[0]), c0[1] + alpha * (c1[1] - c0[1]))
    return disk(size, r, c)


def grow_disk(size: Size, alpha: float) -> np.ndarray:
    """The moving, growing disk at alpha: centre interpolated, area linear in alpha.

    The radius follows sqrt((1-a) r0^2 + a r1^2), not the linear radius, because the
    morph keeps every frame's area on the linear interpolation of the end areas; with
    a linear radius the two requirements would disagree by up to ~5 % of IoU.
    """
    c0, c1, r0, r1 = GROW
    c = (c0[0] + alpha * (c1[0] - c0[0]), c0[1] + alpha * (c1[1] - c0[1]))
    return disk(size, float(np.sqrt((1 - alpha) * r0 * r0 + alpha * r1 * r1)), c)


def walker(size: Size, pose: str = "crossed") -> np.ndarray:
    """A walking person seen from the side, drawn from ellipses and limbs.

    pose "crossed": the back foot touches the front shin, closing a hole between the
    legs (genus 1, like the paper's gait source); "stride": legs apart, no hole (genus 0).
    """
    y, x = _grid(size)
    out = _in_disk(y, x, (0.16, 0.53), 0.062)  # head
    out |= _in_capsule(y, x, (0.2, 0.52), (0.26, 0.5), 0.03)  # neck
    out |= _in_ellipse(y, x, (0.37, 0.5), 0.15, 0.068, angle=0.08)  # torso
    out |= _limb(y, x, [(0.27, 0.52), (0.4, 0.57), (0.5, 0.62)], 0.026)  # front arm
    out |= _limb(y, x, [(0.27, 0.48), (0.4, 0.44), (0.49, 0.4)], 0.026)  # back arm
    if pose == "crossed":
        front = [(0.5, 0.52), (0.68, 0.6), (0.87, 0.6), (0.88, 0.67)]
        back = [(0.5, 0.48), (0.68, 0.39), (0.8, 0.58)]
    elif pose == "stride":
        front = [(0.5, 0.52), (0.69, 0.6), (0.86, 0.66), (0.87, 0.73)]
        back = [(0.5, 0.48), (0.69, 0.44), (0.85, 0.35), (0.87, 0.4)]
    else:
        raise ValueError(f"pose must be 'crossed' or 'stride', got {pose!r}")
    out |= _limb(y, x, front, 0.036)
    out |= _limb(y, x, back, 0.034)
    return out


# ---------------------------------------------------------------------------- text


@cache
def font_path(font: str) -> Path:
    """The font file for a name of FONTS (matplotlib's) or of SYSTEM_FONTS (Debian's)."""
    if font in SYSTEM_FONTS:
        return system_font(font)
    if font not in FONTS:
        names = ", ".join([*FONTS, *SYSTEM_FONTS])
        raise ValueError(f"font must be one of {names}, got {font!r}")
    spec = importlib.util.find_spec("matplotlib")
    if spec is None or spec.origin is None:
        raise ImportError(
            "text shapes use matplotlib's DejaVu fonts: pip install matplotlib "
            "(or run `make setup`)"
        )
    path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / FONTS[font]
    if not path.is_file():
        raise ImportError(f"font file {path} is missing; reinstall matplotlib")
    return path


def system_font(font: str) -> Path:
    """The file of a font of SYSTEM_FONTS, found under SYSTEM_FONT_DIRS."""
    name, package = SYSTEM_FONTS[font]
    for folder in SYSTEM_FONT_DIRS:
        found = sorted(folder.rglob(name)) if folder.is_dir() else []
        if found:
            return found[0]
    raise ImportError(
        f"font {font!r} ({name}) is not installed; on Debian or Ubuntu: "
        f"sudo apt-get install {package}"
    )


@lru_cache(maxsize=64)
def _font(font: str, px: float):
    return require_pillow().ImageFont.truetype(str(font_path(font)), px)


_REF_PX = 400.0  # metrics are measured at this size and scaled


def _ink_box(text: str, font: str) -> tuple[float, float, float, float]:
    """Ink box (x0, y0, x1, y1) of text at the reference size, origin at the left baseline."""
    return tuple(float(v) for v in _font(font, _REF_PX).getbbox(text, anchor="ls"))


def _layout(text, size, font, margin, fit, align="centre"):
    """Where `text` goes on the canvas: (h, w, the font at its size, baseline origin x, y).

    fit: texts (or (text, font) pairs) laid out together with this one: all of them get
    the same font size and baseline. Each text is centred horizontally on its own ink
    (align "left": all start at one place); vertically the common ink band is centred.
    """
    if not text or not text.strip():
        raise ValueError("text must contain at least one visible character")
    h, w = _shape(size)
    items = [(text, font)] + [(t, font) if isinstance(t, str) else tuple(t) for t in fit or ()]
    boxes = [_ink_box(t, f) for t, f in items]
    width = max(b[2] - b[0] for b in boxes)
    top, bottom = min(b[1] for b in boxes), max(b[3] for b in boxes)
    scale = min(w * (1 - 2 * margin) / width, h * (1 - 2 * margin) / (bottom - top))
    if align == "left":
        left = min(b[0] for b in boxes)
        ox = w / 2 - scale * (left + left + width) / 2
    else:
        ox = w / 2 - scale * (boxes[0][0] + boxes[0][2]) / 2
    return h, w, _font(font, _REF_PX * scale), ox, h / 2 - scale * (top + bottom) / 2


def glyphs(
    text: str,
    size: Size,
    font: str = "sans",
    *,
    margin: float = 0.12,
    fit: Sequence[str | tuple[str, str]] | None = None,
) -> np.ndarray:
    """Text rendered as a mask, centred, as large as fits within `margin` of each side.

    fit: texts (or (text, font) pairs) laid out together with this one: all of them get
    the same font size and baseline, so a pair of words morphs on a shared line. Each
    text is centred horizontally on its own ink; vertically the common ink band is centred.
    """
    h, w, face, ox, oy = _layout(text, size, font, margin, fit)
    pil = require_pillow()
    img = pil.Image.new("L", (w, h), 0)
    pil.ImageDraw.Draw(img).text((ox, oy), text, fill=255, font=face, anchor="ls")
    mask = np.asarray(img) >= 128
    if not mask.any():
        raise ValueError(f"{text!r} renders to no pixel on a {w}x{h} canvas")
    return mask


def text_parts(
    text: str,
    size: Size,
    font: str = "sans",
    *,
    margin: float = 0.12,
    fit: Sequence[str | tuple[str, str]] | None = None,
    align: str = "centre",
) -> np.ndarray:
    """Text laid out as `glyphs` does, one label per character (0 outside, k for the k-th).

    Characters are drawn one by one at their place on the line (as a title's letters are
    separate glyphs), so the mask is the union of the parts; a later character wins a
    pixel two share. align "left": every text of `fit` starts at the same place (letters
    kept from one text to the next stay where they were).
    """
    h, w, face, ox, oy = _layout(text, size, font, margin, fit, align)
    pil = require_pillow()
    labels = np.zeros((h, w), np.int32)
    k = 0
    for i, ch in enumerate(text):
        if ch.isspace():
            continue
        k += 1
        img = pil.Image.new("L", (w, h), 0)
        at = (ox + face.getlength(text[:i]), oy)
        pil.ImageDraw.Draw(img).text(at, ch, fill=255, font=face, anchor="ls")
        labels[np.asarray(img) >= 128] = k
    if not labels.any():
        raise ValueError(f"{text!r} renders to no pixel on a {w}x{h} canvas")
    return labels


def turned_glyph(
    text: str, size: Size, font: str, centre: Point, height: float, angle: float
) -> np.ndarray:
    """A glyph `height` canvas units tall, centred (filled centroid) at `centre`, turned
    counter-clockwise by `angle` degrees."""
    from scipy import ndimage

    h, w = _shape(size)
    n = min(h, w)
    px = 512
    big = text_parts(text, (px, px), font, margin=0.05) > 0
    ys, xs = np.nonzero(big)
    cy, cx = ys.mean(), xs.mean()
    zoom = height * n / (np.ptp(ys) + 1)
    th = np.radians(angle)
    rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    # Output pixel o (canvas) reads the big glyph at c_big + R^-1 (o - c_out) / zoom.
    m = rot.T / zoom
    c_out = np.array([centre[0] * n + (h - n) / 2, centre[1] * n + (w - n) / 2]) - 0.5
    offset = np.array([cy, cx]) - m @ c_out
    out = ndimage.affine_transform(big.astype(np.float32), m, offset, (h, w), order=1)
    return out >= 0.5


# ---------------------------------------------------------------------------- pairs


@dataclass(frozen=True)
class Pair:
    """A named source -> target test case; `ideal` gives the ideally moved shape, if known."""

    name: str
    description: str
    build: Callable[[Size], tuple[np.ndarray, np.ndarray]]
    ideal: Callable[[Size, float], np.ndarray] | None = None
    needs_fonts: bool = False
    # (source labels, target labels), one part per letter, as a title would give them.
    labels: Callable[[Size], tuple[np.ndarray, np.ndarray]] | None = None
    # The ideal covers only some letters (the kept ones): judge it near them only.
    partial: bool = False
    # The least IoU with the ideal (issue 11: 0.97 for a letter moved, grown and turned
    # and for letters kept in place, 0.95 for letters carried and for the disks).
    rigid_bound: float = 0.95

    def masks(self, size: Size) -> tuple[np.ndarray, np.ndarray]:
        """(source, target) on a canvas of `size`."""
        if self.labels is not None:
            a, b = self.labels(size)
            return a > 0, b > 0
        return self.build(size)

    def parts(self, size: Size) -> tuple[np.ndarray | None, np.ndarray | None]:
        """(source parts, target parts), or (None, None) where the pair has none."""
        return (None, None) if self.labels is None else self.labels(size)


def _text_pair(a: str, fa: str, b: str, fb: str) -> Callable[[Size], tuple]:
    def build(size: Size) -> tuple[np.ndarray, np.ndarray]:
        return glyphs(a, size, fa, fit=[(b, fb)]), glyphs(b, size, fb, fit=[(a, fa)])

    return build


def _text(name: str, a: str, fa: str, b: str, fb: str | None = None) -> Pair:
    fb = fb or fa
    desc = f"{a!r} ({fa}) -> {b!r} ({fb})"
    return Pair(name, desc, _text_pair(a, fa, b, fb), needs_fonts=True)


def _word_pair(name: str, a: str, b: str, font: str, align: str = "centre", kept: str = "") -> Pair:
    """Two words, one part per letter; `kept`: the letters that should not move at all
    ("same"), or travel as themselves ("moved")."""

    @lru_cache(maxsize=4)
    def _labels(size: Size) -> tuple[np.ndarray, np.ndarray]:
        return (
            text_parts(a, size, font, fit=[b], align=align),
            text_parts(b, size, font, fit=[a], align=align),
        )

    def labels(size: Size) -> tuple[np.ndarray, np.ndarray]:
        # Copies of the cached renders: the ideal asks for them once per frame.
        la, lb = _labels(size)
        return la.copy(), lb.copy()

    ideal = None
    if kept == "same":
        # The letters both texts have at one place stay: their pixels are the ideal.
        def ideal(size: Size, alpha: float) -> np.ndarray:
            la, lb = labels(size)
            # Labels count the characters that draw (not spaces), in each text.
            at = [i for i in range(min(len(a), len(b))) if a[i] == b[i] and not a[i].isspace()]
            keep_a = [sum(not c.isspace() for c in a[:i]) + 1 for i in at]
            keep_b = [sum(not c.isspace() for c in b[:i]) + 1 for i in at]
            return np.isin(la, keep_a) & np.isin(lb, keep_b)
    elif kept == "moved":
        # Every letter travels on a straight line to its twin: its own pixels, moved by
        # alpha times the move of its centre (resampled as a signed distance, so a
        # fraction of a pixel moves the outline by as much).
        @lru_cache(maxsize=4)
        def letters(size: Size) -> list[tuple[np.ndarray, np.ndarray]]:
            """Each source letter's signed distance and its move to its twin."""
            from scipy import ndimage

            la, lb = _labels(size)
            out, used = [], set()
            chars_a = [c for c in a if not c.isspace()]
            chars_b = [c for c in b if not c.isspace()]
            for i, ch in enumerate(chars_a):
                j = next(j for j, c in enumerate(chars_b) if c == ch and j not in used)
                used.add(j)
                ma, mb = la == i + 1, lb == j + 1
                move = np.subtract(ndimage.center_of_mass(mb), ndimage.center_of_mass(ma))
                dist = ndimage.distance_transform_edt(~ma) - ndimage.distance_transform_edt(ma)
                out.append((dist, move))
            return out

        def ideal(size: Size, alpha: float) -> np.ndarray:
            from scipy import ndimage

            out = np.zeros(_shape(size), bool)
            for dist, move in letters(size):
                out |= ndimage.shift(dist, alpha * move, order=1, mode="nearest") < 0
            return out

    desc = f"{a!r} -> {b!r} ({font}, one part per letter)"
    return Pair(
        name,
        desc,
        lambda s: labels(s),
        ideal=ideal,
        needs_fonts=True,
        labels=labels,
        partial=kept == "same",
        rigid_bound=0.97 if kept == "same" else 0.95,
    )


TURN = ((0.6, 0.25), (0.45, 0.68), 0.22, 0.44, 30.0)  # centres, heights, angle


def turned_letter(size: Size, alpha: float) -> np.ndarray:
    """The letter R moving right, growing 2x and turning 30 degrees: ideal at alpha."""
    (c0, c1, h0, h1, turn) = TURN
    c = (c0[0] + alpha * (c1[0] - c0[0]), c0[1] + alpha * (c1[1] - c0[1]))
    height = float(np.sqrt((1 - alpha) * h0 * h0 + alpha * h1 * h1))
    return turned_glyph("R", size, "sans-bold", c, height, alpha * turn)


def deer(size: Size, mirrored: bool = False) -> np.ndarray:
    """A deer seen from the side: body, neck, head, antlers and four thin legs."""
    y, x = _grid(size)
    out = _in_ellipse(y, x, (0.5, 0.5), 0.09, 0.2)  # body
    out |= _limb(y, x, [(0.46, 0.66), (0.34, 0.72), (0.27, 0.75)], 0.035)  # neck
    out |= _in_ellipse(y, x, (0.26, 0.79), 0.035, 0.06, angle=-0.3)  # head
    out |= _limb(y, x, [(0.24, 0.74), (0.14, 0.7), (0.08, 0.74)], 0.008)  # antler
    out |= _limb(y, x, [(0.14, 0.7), (0.1, 0.64)], 0.008)
    out |= _limb(y, x, [(0.5, 0.32), (0.44, 0.26), (0.47, 0.22)], 0.012)  # tail
    for x0, x1 in ((0.36, 0.33), (0.42, 0.44), (0.6, 0.58), (0.66, 0.69)):  # legs
        out |= _limb(y, x, [(0.55, x0), (0.7, (x0 + x1) / 2), (0.86, x1)], 0.011)
    return out[:, ::-1] if mirrored else out


def _dot_letter(size: Size) -> tuple[np.ndarray, np.ndarray]:
    """A small dot at the left growing into a large bold B at the centre."""
    big = glyphs("B", size, "sans-bold", margin=0.1)
    return disk(size, 0.03, (0.6, 0.15)), big


def pairs() -> dict[str, Pair]:
    """The named test set (issue 5), in a stable order: name -> Pair."""
    from . import drawings as dr

    items = [
        Pair("disk-annulus", "disk -> annulus (genus 0 -> 1)", lambda s: (disk(s), annulus(s))),
        Pair("disk-2holes", "disk -> disk with 2 holes", lambda s: (disk(s), holed_disk(s, 2))),
        Pair("disk-3holes", "disk -> disk with 3 holes", lambda s: (disk(s), holed_disk(s, 3))),
        Pair("disk-4holes", "disk -> disk with 4 holes", lambda s: (disk(s), holed_disk(s, 4))),
        Pair(
            "disk-split",
            "disk -> two distant disks (1 piece -> 2)",
            lambda s: (split_disk(s), two_disks(s)),
        ),
        Pair(
            "disk-pinch",
            "disk -> two touching-close disks (1 piece -> 2, pinching in place)",
            lambda s: (split_disk(s), pinched_disks(s)),
        ),
        Pair(
            "slide",
            "disk sliding sideways (pure translation)",
            lambda s: (slide_disk(s, 0.0), slide_disk(s, 1.0)),
            ideal=slide_disk,
        ),
        Pair(
            "slide-grow",
            "disk moving and growing (translation + scaling)",
            lambda s: (grow_disk(s, 0.0), grow_disk(s, 1.0)),
            ideal=grow_disk,
        ),
        Pair(
            "walker",
            "walking silhouette, legs crossed (genus 1) -> striding (genus 0)",
            lambda s: (walker(s, "crossed"), walker(s, "stride")),
        ),
        _text("A-B", "A", "sans", "B"),
        _text("B-C", "B", "serif", "C"),
        _text("3-8", "3", "sans-bold", "8"),
        _text("Q-S", "Q", "serif-bold", "S"),
        _text("a-a", "a", "serif", "a", "sans-bold"),
        _text("8-i", "8", "serif", "i"),
        _text("percent-and", "%", "sans", "&"),
        _text("Hi-OK", "Hi", "sans-bold", "OK"),
        _text("EMM-OK", "EMM", "sans", "OK"),
        # Per-letter classes (issue 11): one part per letter, as Blender's titles give.
        _word_pair("lemon-melon", "LEMON", "MELON", "sans", kept="moved"),
        _word_pair("v1.2-v1.3", "v1.2", "v1.3", "sans", align="left", kept="same"),
        _word_pair("2025-2026", "2025", "2026", "serif", align="left", kept="same"),
        _word_pair("blender-morph", "BLENDER", "MORPH", "sans-bold"),
        _word_pair("earth-moon", "Earth", "Moon", "serif"),
        _word_pair("summer-fall", "Summer", "Fall", "thin"),
        Pair(
            "letter-turn",
            "letter R moving, growing 2x and turning 30 degrees",
            lambda s: (turned_letter(s, 0.0), turned_letter(s, 1.0)),
            ideal=turned_letter,
            needs_fonts=True,
            rigid_bound=0.97,
        ),
        Pair(
            "deer-mirror",
            "deer with thin legs and antlers -> its mirror image",
            lambda s: (deer(s), deer(s, mirrored=True)),
        ),
        _text("divide-at", "÷", "sans", "@"),
        Pair("dot-B", "small dot -> large bold B", _dot_letter, needs_fonts=True),
        # Wider classes (issue 11, added after a review outside the set): a mono and a
        # book serif font, a change of case, a kept word before a space, symbols with
        # pieces, and drawn silhouettes with thin parts or many pieces.
        _word_pair("hello-world", "Hello", "World", "mono"),
        _word_pair("motion-design", "Motion", "Design", "stix"),
        _word_pair("ABC-abc", "ABC", "abc", "sans"),
        _word_pair("hi-mom-dad", "Hi Mom", "Hi Dad", "sans", align="left", kept="same"),
        _text("hash-percent", "#", "sans", "%"),
        # Glyphs of as many pieces on both sides, one part each as a title gives them: each
        # piece morphs with the one at its place (no mass crosses the gaps between them).
        _word_pair("semi-colon", ";", ":", "serif"),
        _word_pair("percent-divide", "%", "\u00f7", "sans"),
        Pair("hand-fist", "open hand (thin fingers) -> fist", lambda s: (dr.hand(s), dr.fist(s))),
        Pair(
            "stick-step",
            "stick figure, thin limbs, taking a step",
            lambda s: (dr.stick_figure(s, "A"), dr.stick_figure(s, "B")),
        ),
        Pair(
            "tree-cloud",
            "bare tree (branches, twigs) -> cloud",
            lambda s: (dr.tree(s), dr.cloud(s)),
        ),
        Pair("spinner-ring", "eight dots -> a thin ring", lambda s: (dr.spinner(s), dr.ring(s))),
        # Limbs that swing about their joints (a leg kicked up, an arm raised) while the
        # rest of the figure stays.
        Pair(
            "dancer-kick",
            "figure kicking a leg up and raising an arm",
            lambda s: (dr.dancer(s), dr.dancer(s, "kick")),
        ),
        # Limbs only one end has, which slide into or out of their joints: a flying bird
        # landing (its wings in, its legs out; the review set has it taking off).
        Pair("bird-land", "bird flying -> standing", lambda s: (dr.bird(s, "fly"), dr.bird(s))),
    ]
    return {p.name: p for p in items}
