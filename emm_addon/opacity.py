"""The opacity keys that hide a sequencer morph's input strips, derived from every morph.

Each morph leaves a record on each of its two input strips (EMM_PG_hidden: its id and
frames). The morph keys on a strip are never edited one morph at a time: whenever a
record is added or dropped, all morph keys come out and the strip is hidden again over
the union of its records' frames, on top of the user's own opacity curve (a fade
elsewhere). So a strip between two morphs, or two morphs of the same pair, agree.
"""

from __future__ import annotations

import json

from . import compat
from .overlap import Span
from .transition import InputError

# Interpolations whose segments split exactly into two of the same kind (see _split).
EXACT = ("BEZIER", "LINEAR", "CONSTANT")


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
    """Refuse a strip whose opacity the user keyed where the morph hides it, or that a
    driver or the NLA animates (either would override the keys that hide it)."""
    path = strip.path_from_id("blend_alpha")
    anim = scene.animation_data
    if anim is not None and any(d.data_path == path for d in anim.drivers):
        raise InputError(
            f"the opacity of {strip.name!r} has a driver, which would override the keys "
            f"that hide it during the morph (it would show under the morph); delete the "
            f"driver (right-click Opacity > Delete Driver) first"
        )
    if anim is not None and anim.use_tweak_mode:
        raise InputError(
            f"the scene's animation is in NLA tweak mode (editing a strip's action), where "
            f"the keys that hide {strip.name!r} cannot go; leave it (NLA Editor > Tab) first"
        )
    in_strips = [name for name, fc in compat.nla_strip_fcurves(scene) if fc.data_path == path]
    if in_strips:
        raise InputError(
            f"the opacity of {strip.name!r} is keyed in the NLA strip {in_strips[0]!r}, "
            f"which the morph's keys would override at every frame; move those keys back "
            f"into the scene's action (or delete them) first"
        )
    fc = alpha_fcurve(scene, strip)
    if fc is None:
        return
    if len(fc.modifiers):
        kind = fc.modifiers[0].type.title()
        raise InputError(
            f"the opacity of {strip.name!r} has an F-curve modifier ({kind}), which would "
            f"also change the keys that hide it during the morph; remove it "
            f"(Graph Editor > Sidebar > Modifiers) first"
        )
    if fc.extrapolation != "CONSTANT":
        raise InputError(
            f"the opacity of {strip.name!r} extrapolates linearly, which would carry the "
            f"keys that hide it on past the morph; set it to Constant (Graph Editor > "
            f"Channel > Extrapolation Mode) first"
        )
    lo, hi = span.start - 1, span.end
    ours = morph_frames(strip)
    user = sorted((k.co[0], k.interpolation) for k in fc.keyframe_points if k.co[0] not in ours)
    for frame in (lo, hi):
        before = [(t, style) for t, style in user if t < frame]
        if before and any(t > frame for t, _ in user) and before[-1][1] not in EXACT:
            # An eased segment split in two eases twice: the fade would change shape.
            raise InputError(
                f"the opacity of {strip.name!r} fades across the morph with "
                f"{before[-1][1].title()} easing (from frame {int(before[-1][0])}), which "
                f"the keys that hide it cannot split without bending the fade; give that key "
                f"Bezier or Linear interpolation, or end the fade before frame {lo}"
            )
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


def _lerp(a: tuple[float, float], b: tuple[float, float], t: float) -> tuple[float, float]:
    return a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t


def _bezier_points(k0, k1) -> list[tuple[float, float]]:
    """The segment's control points as Blender evaluates it (handles kept within it)."""
    p0, p1 = tuple(k0.co), tuple(k0.handle_right)
    p2, p3 = tuple(k1.handle_left), tuple(k1.co)
    # As BKE_fcurve_correct_bezpart: handles that overlap in time are shortened in
    # proportion, so the curve stays a function of time.
    h1, h2 = (p0[0] - p1[0], p0[1] - p1[1]), (p3[0] - p2[0], p3[1] - p2[1])
    length, l1, l2 = p3[0] - p0[0], abs(h1[0]), abs(h2[0])
    if l1 + l2 > length > 0:
        fac = length / (l1 + l2)
        p1 = (p0[0] - fac * h1[0], p0[1] - fac * h1[1])
        p2 = (p3[0] - fac * h2[0], p3[1] - fac * h2[1])
    return [p0, p1, p2, p3]


def _freeze(strip, key, keep: dict) -> None:
    """Remember a user key's handles before a split frees them (see _thaw)."""
    name = repr(float(key.co[0] - strip.frame_start))
    if name not in keep:
        keep[name] = [
            list(key.handle_left), list(key.handle_right),
            key.handle_left_type, key.handle_right_type,
        ]  # fmt: skip


def _key_at(fc, frame: float):
    """The key at `frame` (fetched anew: inserting a key invalidates earlier references)."""
    return next(k for k in fc.keyframe_points if k.co[0] == frame)


def _split(fc, frame: int, strip, ours: set[float], keep: dict) -> None:
    """Put a key at `frame` that leaves the curve's shape as it was (Bezier, linear, constant).

    Inserting a key into a Bezier segment would recompute the handles around it and bend
    the user's fade on either side of the morph; splitting the segment (de Casteljau)
    keeps it: the new key and its neighbours take the halves' handles, made free.
    """
    times = sorted(k.co[0] for k in fc.keyframe_points)
    f0 = max((t for t in times if t < frame), default=None)
    f1 = min((t for t in times if t > frame), default=None)
    value = float(fc.evaluate(frame))
    p = None
    if f0 is not None and f1 is not None:
        k0, k1 = _key_at(fc, f0), _key_at(fc, f1)
        style, easing = k0.interpolation, k0.easing
        if style == "BEZIER":
            p = _bezier_points(k0, k1)
            for k in (k0, k1):
                if k.co[0] not in ours:
                    _freeze(strip, k, keep)
    else:
        # Before the first key or after the last the curve is flat (constant
        # extrapolation): the key holds its value.
        style, easing = "CONSTANT", "AUTO"
    fc.keyframe_points.insert(frame, value, options={"FAST"})
    key = _key_at(fc, frame)
    key.interpolation, key.easing = style, easing
    if p is None:
        return
    lo, hi = 0.0, 1.0
    for _ in range(50):  # x(t) rises with t on a corrected segment
        t = 0.5 * (lo + hi)
        q = _lerp(_lerp(_lerp(p[0], p[1], t), _lerp(p[1], p[2], t), t),
                  _lerp(_lerp(p[1], p[2], t), _lerp(p[2], p[3], t), t), t)  # fmt: skip
        lo, hi = (t, hi) if q[0] < frame else (lo, t)
    t = 0.5 * (lo + hi)
    q0, q1, q2 = _lerp(p[0], p[1], t), _lerp(p[1], p[2], t), _lerp(p[2], p[3], t)
    r0, r1 = _lerp(q0, q1, t), _lerp(q1, q2, t)
    k0, k1 = _key_at(fc, f0), _key_at(fc, f1)
    for k in (k0, k1, key):
        k.handle_left_type = k.handle_right_type = "FREE"
    k0.handle_right = q0
    k1.handle_left = q2
    key.handle_left, key.handle_right = r0, r1
    key.co = (frame, _lerp(r0, r1, t)[1])


def _thaw(strip, fc) -> None:
    """Give the user's keys back the handles a split froze (the morph keys are out)."""
    keep = json.loads(strip.emm.frozen or "{}")
    by_frame = {float(k.co[0] - strip.frame_start): k for k in fc.keyframe_points}
    for name, (left, right, left_type, right_type) in keep.items():
        key = by_frame.get(float(name))
        if key is None:  # the user moved or deleted it since
            continue
        # Handles were stored relative to the strip, which moving it moves with its keys.
        shift = key.co[0] - (float(name) + strip.frame_start)
        key.handle_left_type, key.handle_right_type = left_type, right_type
        key.handle_left = (left[0] + shift, left[1])
        key.handle_right = (right[0] + shift, right[1])
    strip.emm.frozen = ""


def _sync(scene, strip, old: set[float]) -> None:
    """Take out the morph keys at `old`, then key the strip hidden over its records.

    The user's own curve keeps its shape on either side: the keys that hold the strip's
    value before and after the morph split its segments instead of bending them.
    """
    records = list(strip.emm_hidden)
    static = records[0].static if records else strip.blend_alpha
    fc = alpha_fcurve(scene, strip)
    if fc is not None:
        for kp in reversed(list(fc.keyframe_points)):
            if kp.co[0] in old:
                fc.keyframe_points.remove(kp)
        _thaw(strip, fc)
        fc.update()
        if len(fc.keyframe_points) == 0:
            compat.remove_fcurves(scene, {fc.data_path})
            fc = None
    # Records now say where their keys are, so later moves shift from here.
    for r in records:
        shift = round(strip.frame_start - r.origin)
        r.start, r.end, r.origin = r.start + shift, r.end + shift, r.origin + shift

    holds: dict[int, str] = {}  # our key frames -> what they do
    for a, b in _intervals(strip):
        holds.setdefault(a - 1, "before")
        holds[a] = "hidden"
        holds.setdefault(b, "after")
    if fc is None:
        for frame in sorted(holds):
            # keyframe_insert makes the curve (in the scene action's slot on 5.0).
            strip.blend_alpha = 0.0 if holds[frame] == "hidden" else static
            strip.keyframe_insert("blend_alpha", frame=frame)
            fc = alpha_fcurve(scene, strip)
            key = next(k for k in fc.keyframe_points if k.co[0] == frame)
            key.interpolation = "CONSTANT"
    else:
        keep: dict = {}
        ours = {float(f) for f in holds}
        # Every split first, on the user's curve as it is; then the holds.
        for frame in sorted(holds):
            _split(fc, frame, strip, ours, keep)
        for frame in sorted(holds):
            key = _key_at(fc, frame)
            if holds[frame] != "after":
                # Held up to the morph, hidden under it; after it the user's curve goes on.
                key.interpolation = "CONSTANT"
            if holds[frame] == "hidden":
                key.co = (frame, 0.0)
        strip.emm.frozen = json.dumps(keep)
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
