"""The opacity keys that hide a sequencer morph's input strips, derived from every morph.

Each morph leaves a record on each of its two input strips (EMM_PG_hidden: its id and
frames). The morph keys on a strip are never edited one morph at a time: whenever a
record is added or dropped, all morph keys come out and the strip is hidden again over
the union of its records' frames, on top of the user's own opacity curve (a fade
elsewhere). So a strip between two morphs, or two morphs of the same pair, agree.
"""

from __future__ import annotations

from . import compat
from .overlap import Span
from .transition import InputError


def alpha_fcurve(scene, strip):
    """The F-curve animating the strip's opacity, or None."""
    path = strip.path_from_id("blend_alpha")
    return next((fc for fc in compat.action_fcurves(scene) if fc.data_path == path), None)


def user_opacity(scene, strip, frame: int) -> float:
    """The strip's opacity at `frame` as its user set it (a frame no morph hides it at)."""
    fc = alpha_fcurve(scene, strip)
    if fc is not None:
        return float(fc.evaluate(frame))
    records = strip.emm_hidden
    return float(records[0].static if len(records) else strip.blend_alpha)


def record_of(strip, uid: str):
    """The record on `strip` of the morph with id `uid`, or None."""
    return next((r for r in strip.emm_hidden if uid and r.morph == uid), None)


def record_frames(strip, record) -> set[float]:
    """Where the keys of `record` are now (they moved along if the strip was moved)."""
    shift = strip.frame_start - record.origin
    return {record.start - 1 + shift, record.start + shift, record.end + shift}


def morph_frames(strip) -> set[float]:
    """The frames of every key that morphs put on the strip's opacity."""
    frames: set[float] = set()
    for record in strip.emm_hidden:
        frames |= record_frames(strip, record)
    return frames


def check_free(scene, strip, span: Span) -> None:
    """Refuse a strip whose opacity the user keyed where the morph hides it."""
    fc = alpha_fcurve(scene, strip)
    if fc is None:
        return
    lo, hi = span.start - 1, span.end
    ours = morph_frames(strip)
    theirs = [k.co[0] for k in fc.keyframe_points if lo <= k.co[0] <= hi and k.co[0] not in ours]
    if theirs:
        raise InputError(
            f"the opacity of {strip.name!r} is keyed at frame {int(theirs[0])}, where the morph "
            f"hides it (frames {lo} to {hi}); remove those keys (a fade?) first"
        )


def _intervals(strip) -> list[tuple[int, int]]:
    """The union of the records' frames [start, end), merged where they touch or overlap."""
    spans = sorted((round(r.start), round(r.end)) for r in strip.emm_hidden)
    out: list[list[int]] = []
    for a, b in spans:
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]


def _sync(scene, strip, old: set[float]) -> None:
    """Take out the morph keys at `old`, then key the strip hidden over its records."""
    records = list(strip.emm_hidden)
    static = records[0].static if records else strip.blend_alpha
    fc = alpha_fcurve(scene, strip)
    if fc is not None:
        for kp in reversed(list(fc.keyframe_points)):
            if kp.co[0] in old:
                fc.keyframe_points.remove(kp)
        if len(fc.keyframe_points) == 0:
            compat.remove_fcurves(scene, {fc.data_path})
            fc = None
    # Records now say where their keys are, so later moves shift from here.
    for r in records:
        shift = round(strip.frame_start - r.origin)
        r.start, r.end, r.origin = r.start + shift, r.end + shift, r.origin + shift

    def users(frame: int) -> float:
        return fc.evaluate(frame) if fc is not None else static

    keys: dict[int, float] = {}
    for a, b in _intervals(strip):
        keys.setdefault(a - 1, users(a - 1))
        keys[a] = 0.0
        keys.setdefault(b, users(b))
    for frame, value in sorted(keys.items()):
        if fc is None:
            # keyframe_insert makes the curve (in the scene action's slot on 5.0).
            strip.blend_alpha = value
            strip.keyframe_insert("blend_alpha", frame=frame)
            fc = alpha_fcurve(scene, strip)
            key = next(k for k in fc.keyframe_points if k.co[0] == frame)
        else:
            key = fc.keyframe_points.insert(frame, value, options={"FAST"})
        key.interpolation = "CONSTANT"
    if fc is not None:
        fc.update()
    strip.blend_alpha = static


def hide(scene, strip, span: Span, uid: str, role: str) -> None:
    """Record that morph `uid` hides `strip` over `span`, and re-key the strip."""
    old = morph_frames(strip)
    records = strip.emm_hidden
    static = records[0].static if len(records) else strip.blend_alpha
    record = records.add()
    record.morph, record.role = uid, role
    record.start, record.end = span.start, span.end
    record.origin, record.static = strip.frame_start, static
    _sync(scene, strip, old)


def unhide(scene, strip, record) -> None:
    """Drop `record` from `strip` and re-key the strip from the records left."""
    old = morph_frames(strip)
    static = record.static
    hidden = strip.emm_hidden
    hidden.remove(next(i for i, r in enumerate(hidden) if r == record))
    _sync(scene, strip, old)
    if not len(hidden):
        strip.blend_alpha = static
