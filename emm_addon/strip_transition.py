"""The sequencer transition's input and plan: which two strips, where the morph goes.

Everything is checked and both inputs are read (each strip rendered alone) in
``plan()`` before anything changes; ``strip_result.apply()`` builds the result after.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import bpy
import numpy as np

from . import compat, crop, easing, folders, opacity, options, overlap, strips
from .opacity import record_of
from .runner import MorphJob
from .settings import ROWS, STRIP_ROWS
from .transition import InputError, folder_taken, frames_folder, other_blend, undo_safe_folder

MAX_CHANNEL = 128
MAX_NAME = 61  # bytes of a strip name (a char[64] that starts with a 2-letter code)


@dataclass
class Plan:
    """A checked sequencer morph: where it goes and the job that computes it."""

    scene: bpy.types.Scene
    first: str
    second: str
    values: dict
    name: str
    span: overlap.Span
    channel: int
    box: crop.Box  # the part of the frame the morph's images cover
    job: MorphJob
    folder_path: str
    warning: str = ""
    result_name: str = ""  # the morph strip a re-bake updates
    independent: bool = False  # a copy of another morph strip: it gets an id of its own
    previous_folder: str = ""  # where the re-baked strip's frames were (freed if unused)

    def check_alive(self) -> None:
        """Raise InputError if a strip of the plan was deleted or renamed (during a bake)."""
        everything = compat.all_strips(self.scene)
        names = [self.first, self.second] + ([self.result_name] if self.result_name else [])
        if any(everything.get(n) is None for n in names):
            raise InputError(
                "a strip of the morph was deleted or renamed during the bake; nothing was "
                "changed: bake again"
            )


def values(pg) -> dict:
    """The settings of a sequencer morph (scene defaults or a result strip) as a dict."""
    return {o.name: getattr(pg, o.name) for o in STRIP_ROWS}


def _strip(scene, name: str, role: str):
    strip = compat.all_strips(scene).get(name) if name else None
    if strip is None:
        raise InputError(f"there is no strip named {name!r} to use as the {role}")
    return strip


def _shown_level(scene):
    """The strips the Sequencer shows: those of the meta strip open for editing (Tab), if any."""
    # Inside a meta the strips the user selected are its own; counting the top level's
    # found only the open meta itself ("1 is selected"), not the two strips meant.
    stack = scene.sequence_editor.meta_stack
    if len(stack):
        meta = stack[-1]
        return meta.strips if hasattr(meta, "strips") else meta.sequences
    return compat.sequencer_strips(scene)


def find_strips(scene, first: str = "", second: str = "") -> tuple:
    """The two input strips, named or selected, ordered by start (the later one is the target)."""
    if scene.sequence_editor is None or not compat.all_strips(scene):
        others = [
            sc.name
            for sc in bpy.data.scenes
            if sc != scene and sc.sequence_editor is not None and compat.all_strips(sc)
        ]
        where = (
            f"; the scene {others[0]!r} has strips: switch to it (on the command line, "
            f"blender -b file.blend -S {others[0]!r} -c emm ...)"
            if others
            else "; add two strips first"
        )
        raise InputError(f"the scene {scene.name!r} has no sequencer strips{where}")
    if first or second:
        if not (first and second):
            raise InputError("give both a first and a second strip")
        pair = [_strip(scene, first, "first strip"), _strip(scene, second, "second strip")]
        if pair[0] == pair[1]:
            raise InputError("the first and the second strip must be two different strips")
    else:
        # Sound strips come along when movies are selected; they never take part.
        pair = [s for s in _shown_level(scene) if s.select and s.type != "SOUND"]
        if len(pair) != 2:
            raise InputError(
                f"select exactly two overlapping or touching strips (sound strips aside); "
                f"{len(pair)} {'is' if len(pair) == 1 else 'are'} selected"
            )
    pair.sort(key=lambda s: (s.frame_final_start, s.channel))
    return pair[0], pair[1]


def _draws(strip) -> bool:
    """Whether a strip shows in or changes the picture (not muted, not sound)."""
    return not strip.mute and strip.type != "SOUND"


def _free_channel(scene, span: overlap.Span, above: int, ignore=None) -> tuple[int, list]:
    """The lowest channel above `above` with no strip over the span's frames, not muted
    or locked (a muted channel would render nothing of the morph), and the strips that
    draw over the span on the channels it steps over (see _check_stepped_over)."""
    over = [
        s
        for s in compat.sequencer_strips(scene)
        if s != ignore and s.frame_final_start < span.end and s.frame_final_end > span.start
    ]
    channels = getattr(scene.sequence_editor, "channels", None)
    muted, shut = set(), set()
    if channels is not None:
        muted = {i for i in range(1, len(channels)) if channels[i].mute}
        shut = muted | {i for i in range(1, len(channels)) if channels[i].lock}
    stepped = []
    for ch in range(above + 1, MAX_CHANNEL + 1):
        here = [s for s in over if s.channel == ch]
        if not here and ch not in shut:
            return ch, stepped
        if ch not in muted:
            # Another morph there is one of ours (the same pair baked twice): stepped over.
            stepped += [s for s in here if _draws(s) and not s.emm.is_result]
    raise InputError(f"there is no free channel above channel {above} for the morph strip")


def _check_stepped_over(scene, stepped: list, span: overlap.Span, where) -> None:
    """Refuse a strip the morph strip would go above that lies over the two strips.

    The morph must sit right above its inputs: above an adjustment layer it escapes the
    grade, and above an overlay (a letterbox bar, a logo) it covers what covered the
    titles. A strip that shows nowhere near the titles (`where`: the box both titles'
    shapes lie in, which the morph does not leave) at every frame of the morph is
    stepped over, as before.
    """
    for strip in stepped:
        what = f"{strip.name!r} on channel {strip.channel}"
        fix = (
            f"the morph strip must go right under it, above the two strips, and there is no "
            f"free channel there: move {strip.name!r} up a channel (or the two strips down)"
        )
        if strip.type == "ADJUSTMENT":
            raise InputError(
                f"the adjustment strip {what} applies to the two strips during the morph "
                f"(frames {span.start} to {span.end - 1}); {fix}"
            )
        frame = _covering_frame(scene, strip, span, where)
        if frame is not None:
            raise InputError(
                f"{what} covers the two strips during the morph (frame {frame}); {fix}"
            )


def _covering_frame(scene, strip, span: overlap.Span, where) -> int | None:
    """The first frame of the morph at which `strip` shows inside `where`, or None."""
    # Every frame both share: a flash over the titles may last a frame or two.
    lo, hi = max(span.start, strip.frame_final_start), min(span.end, strip.frame_final_end)
    for frame in range(lo, hi):
        alpha = strips.render_alone(scene, strip, frame)[..., 3]
        if alpha.shape == where.shape and (alpha[where] > 0.02).any():
            return frame
    return None


def _between(scene, pair, span: overlap.Span) -> list:
    """The strips that draw over the span on the channels between the two strips'."""
    lo, hi = sorted(s.channel for s in pair)
    channels = getattr(scene.sequence_editor, "channels", None)
    return [
        s
        for s in compat.sequencer_strips(scene)
        if lo < s.channel < hi
        and _draws(s)
        and not s.emm.is_result
        and not (channels is not None and channels[s.channel].mute)
        and s.frame_final_start < span.end
        and s.frame_final_end > span.start
    ]


def _check_between(scene, between: list, pair, span: overlap.Span, where) -> None:
    """Refuse a strip between the two strips' channels that covers the lower one.

    The morph strip goes above both: at the lower strip's end of the morph it would show
    that strip in front of what covered it (a background hid a title under it, a vignette
    darkened it), and leave an adjustment layer's grade behind.
    """
    lower = min(pair, key=lambda s: s.channel)
    for strip in between:
        what = f"{strip.name!r} on channel {strip.channel}"
        move = (
            f"move {strip.name!r} off the channels between the two strips (or put the two "
            f"strips on neighbouring channels)"
        )
        if strip.type == "ADJUSTMENT":
            raise InputError(
                f"the adjustment strip {what} lies between the two strips and applies to "
                f"{lower.name!r} during the morph (frames {span.start} to {span.end - 1}); "
                f"the morph strip goes above both, out of its reach: {move}"
            )
        frame = _covering_frame(scene, strip, span, where) if where is not None else None
        if frame is not None:
            raise InputError(
                f"{what} lies between the two strips and covers {lower.name!r} during the "
                f"morph (frame {frame}); the morph strip goes above both, where "
                f"{lower.name!r} would show in front of it: {move}"
            )


def hidden_by(scene, result) -> list:
    """Every strip that holds a record of `result` (found by id, so renames are fine)."""
    return [s for s in compat.all_strips(scene) if record_of(s, result.emm.uid) is not None]


def inputs_of(scene, result) -> dict:
    """{'first': [strips], 'second': [strips]} hidden by `result` (a copy of an input
    strip, Shift+D, carries its record too)."""
    found: dict[str, list] = {"first": [], "second": []}
    for strip in hidden_by(scene, result):
        found.setdefault(record_of(strip, result.emm.uid).role, []).append(strip)
    return found


def orphans(scene, strip) -> list:
    """Records on `strip` of morphs whose strip is gone (deleted by hand)."""
    alive = {s.emm.uid for s in compat.all_strips(scene) if s.emm.is_result}
    return [r for r in strip.emm_hidden if r.morph not in alive]


def unique_name(scene, base: str, output_dir: str = options.DEFAULT_OUTPUT) -> str:
    """A strip name not used in the scene (it also names the frames' folder), whose
    folder in `output_dir` no morph strip of the file uses and no other .blend's frames
    fill (a file beside this one)."""
    # Blender cuts strip names at 61 bytes; cut first so the folder keeps the same name.
    base = folders.cut(folders.clean_name(base), MAX_NAME)
    taken = compat.all_strips(scene)
    # A renamed morph strip keeps its folder: a new morph must not write into it; nor
    # into that of a morph in another scene of the file.
    folders_in_use = {
        str(Path(bpy.path.abspath(s.emm.folder)))
        for sc in bpy.data.scenes
        for s in compat.all_strips(sc)
        if s.emm.is_result and s.emm.folder
    }

    name, i = base, 1
    while taken.get(name) is not None or folder_taken(output_dir, name, folders_in_use):
        i += 1
        suffix = f"_{i}"
        name = folders.cut(base, MAX_NAME - len(suffix)) + suffix
    return name


def _rebake_name(result, output_dir: str) -> str:
    """The folder name a re-bake of `result` writes to: that of its frames' folder (a
    renamed morph strip keeps its folder), with a suffix where another morph strip's
    frames are (a copy's original) or another file's."""
    # Not the strip's name: renamed, it may be that of another morph's folder (whose
    # frames the re-bake replaced), or hold a slash or a backslash.
    pg = result.emm
    base = Path(pg.folder.rstrip("/\\")).name if pg.folder else ""
    base = folders.cut(folders.clean_name(base or result.name), MAX_NAME)
    others = {
        str(Path(bpy.path.abspath(s.emm.folder)))
        for sc in bpy.data.scenes
        for s in compat.all_strips(sc)
        if s.emm.is_result and s.emm.folder and s != result
    }
    name, i = base, 1
    while folder_taken(output_dir, name, others):
        i += 1
        suffix = f"_{i}"
        name = folders.cut(base, MAX_NAME - len(suffix)) + suffix
    return name


def plan(
    context, first, second, values: dict, name: str = "", result=None, reuse: str = ""
) -> Plan:
    """Check the two strips, read both silhouettes, and prepare the job; change nothing.

    `reuse`: the re-baked strip's temporary folder, written over (transition.frames_folder).
    """
    scene = compat.sequencer_scene(context)
    r = scene.render
    if r.frame_map_old != r.frame_map_new:
        # Strips play at their own frames, but the scene's keys (the opacity keys that
        # hide the inputs) are evaluated at the remapped time: they would act elsewhere.
        raise InputError(
            f"Time Remapping is on (Output Properties > Frame Range > Time Stretching, "
            f"Old {r.frame_map_old}, New {r.frame_map_new}): the keys that hide the two "
            f"strips would act at other frames than the strips'; set Old and New to the "
            f"same value"
        )
    top = compat.sequencer_strips(scene)
    for role, strip in (("first", first), ("second", second)):
        if strip.emm.is_result:
            raise InputError(f"the {role} strip {strip.name!r} is itself a morph result")
        if strip.name not in top:
            raise InputError(
                f"the {role} strip {strip.name!r} is inside a meta strip; morph strips at "
                f"the top level of the sequencer (ungroup the meta strip first)"
            )
        strips.check_input(strip, role)
        _check_shown(scene, strip, role)
    try:
        span = overlap.span(
            (first.frame_final_start, first.frame_final_end),
            (second.frame_final_start, second.frame_final_end),
            values["length"],
            (first.name, second.name),
        )
    except overlap.SpanError as exc:
        raise InputError(str(exc)) from None
    # Read at the frames the morph reads them: a sequence may open on a slate.
    strips.check_image_alpha(first, "first", span.first_frame)
    strips.check_image_alpha(second, "second", span.second_frame)
    if second.frame_final_end < first.frame_final_end:
        raise InputError(
            f"{second.name!r} ends before {first.name!r} does, so {first.name!r} would show "
            f"again after the morph; end {first.name!r} where {second.name!r} ends (or later "
            f"than it)"
        )
    for role, strip in (("first", first), ("second", second)):
        _check_not_fed(scene, strip, role, span)
        opacity.check_free(scene, strip, span)
    _check_hand_over(scene, (first, second), span, result)
    metas = _metas_holding(result) if result is not None else []
    _check_in_metas(result, metas, span)
    # A morph strip the user grouped (Ctrl+G) stays in its meta strip, on its channel
    # there; the meta strip holding it is no strip to step over (it shows the morph).
    ignore = metas[-1] if metas else result
    channel, stepped = _free_channel(scene, span, max(first.channel, second.channel), ignore=ignore)
    if metas:
        channel = result.channel
    # An adjustment layer is refused before the titles are read (no render needed).
    _check_stepped_over(scene, [s for s in stepped if s.type == "ADJUSTMENT"], span, None)
    between = _between(scene, (first, second), span)
    _check_between(
        scene, [s for s in between if s.type == "ADJUSTMENT"], (first, second), span, None
    )
    a = strips.silhouette(scene, first, span.first_frame, "first")
    b = strips.silhouette(scene, second, span.second_frame, "second")
    if stepped or between:
        box = crop.frame_box(a.mask, b.mask)
        where = np.zeros(a.mask.shape, bool)
        where[box.y0 : box.y0 + box.h, box.x0 : box.x0 + box.w] = True
        _check_between(scene, between, (first, second), span, where)
        _check_stepped_over(scene, stepped, span, where)
    for role, strip, sil in (("first", first, a), ("second", second, b)):
        count = int(sil.mask.sum())
        if count < values["clusters"]:
            raise InputError(
                f"the {role} strip {strip.name!r} covers only {count} pixels, fewer than the "
                f"{values['clusters']} clusters: raise the render resolution or lower the clusters"
            )
    alphas = easing.alphas(span.length, values["easing"])
    colors = (1 - alphas)[:, None] * a.color + alphas[:, None] * b.color
    # A strip shown at part opacity is met at it: the frames' alpha goes from the first's
    # opacity where the morph starts to the second's where it ends.
    o0 = opacity.user_opacity(scene, first, span.start - 1) * a.alpha
    o1 = opacity.user_opacity(scene, second, span.end) * b.alpha
    fade = None if min(o0, o1) >= 1.0 else (1 - alphas) * o0 + alphas * o1
    if not name:
        name = unique_name(scene, f"{first.name}_to_{second.name}", values["output_dir"])
    folder, folder_path, warning = frames_folder(values["output_dir"], name, reuse)
    if result is None and not warning:
        folder, folder_path = undo_safe_folder(values["output_dir"], name, folder, folder_path)
    folders.check_final(folder)
    morph_options = options.morph_kwargs(ROWS, SimpleNamespace(**values))
    box = crop.frame_box(a.mask, b.mask)
    pictures = None
    if a.picture is not None or b.picture is not None:
        # A strip of several colours keeps them: each frame blends the two pictures.
        pictures = tuple(
            box.take(s.picture)
            if s.picture is not None
            else np.broadcast_to(s.color.astype(np.float32), (box.h, box.w, 3))
            for s in (a, b)
        )
    job = MorphJob(
        source=box.take(a.mask),
        target=box.take(b.mask),
        alphas=alphas,
        colors=colors.astype(np.float64),
        folder=folder,
        morph_options=morph_options,
        blend=bpy.data.filepath,
        opacity=fade,
        pictures=pictures,
    )
    return Plan(
        scene=scene,
        first=first.name,
        second=second.name,
        values=values,
        name=name,
        span=span,
        channel=channel,
        box=box,
        job=job,
        folder_path=folder_path,
        warning=warning,
        result_name=result.name if result is not None else "",
    )


def _metas_holding(strip) -> list:
    """The meta strips `strip` lies in, innermost first (none at the top level)."""
    out = []
    meta = strip.parent_meta()
    while meta is not None:
        out.append(meta)
        meta = meta.parent_meta()
    return out


def _check_in_metas(result, metas: list, span: overlap.Span) -> None:
    """Refuse to re-bake a grouped morph strip onto frames its meta strip does not show."""
    for meta in metas:
        lo, hi = meta.frame_final_start, meta.frame_final_end
        if lo > span.start or hi < span.end:
            raise InputError(
                f"the morph strip {result.name!r} is inside the meta strip {meta.name!r} "
                f"(frames {lo} to {hi - 1}), which would cut off the re-baked morph (frames "
                f"{span.start} to {span.end - 1}); extend {meta.name!r} over those frames or "
                f"ungroup it (Alt+G) first"
            )


def _check_hand_over(scene, inputs, span: overlap.Span, result=None) -> None:
    """Refuse a morph that brings a strip in while another morph takes it away (or the
    other way round) over shared frames: both morph strips would show it, stacked."""
    alive = {s.emm.uid: s for s in compat.all_strips(scene) if s.emm.is_result and s != result}
    for strip, role in zip(inputs, ("first", "second"), strict=True):
        for record in strip.emm_hidden:
            other = alive.get(record.morph)
            if other is None or record.role == role:
                continue
            shift = round(strip.frame_start - record.origin)
            start, end = record.start + shift, record.end + shift
            if start < span.end and span.start < end:
                raise InputError(
                    f"{strip.name!r} is the {record.role} strip of {other.name!r} (frames "
                    f"{start} to {end - 1}) and would be the {role} strip of this morph over "
                    f"frames {span.start} to {span.end - 1}; a strip cannot come in and go away at "
                    f"once: move the strips so that the two transitions do not overlap"
                )


def _check_not_fed(scene, strip, role: str, span: overlap.Span) -> None:
    """Refuse a strip that an effect strip shows over the transition (Speed, Glow, a
    Cross...): the effect renders its input whatever the input's own opacity, so the
    title would stay on screen under the morph."""
    channels = getattr(scene.sequence_editor, "channels", None)
    for effect in compat.all_strips(scene):
        inputs = [getattr(effect, f"input_{i}", None) for i in (1, 2)]
        if strip not in inputs or effect.mute or (channels and channels[effect.channel].mute):
            continue
        if effect.frame_final_start < span.end and effect.frame_final_end > span.start:
            raise InputError(
                f"the {role} strip {strip.name!r} is the input of the {effect.type.lower()} "
                f"effect strip {effect.name!r}, which would keep showing it during the morph "
                f"(frames {span.start} to {span.end - 1}); mute or delete that effect strip, "
                f"or end it before the morph"
            )


def _check_shown(scene, strip, role: str) -> None:
    """Refuse a muted strip, or one on a muted channel: the cut does not show it."""
    channels = getattr(scene.sequence_editor, "channels", None)
    muted_channel = channels is not None and channels[strip.channel].mute
    if strip.mute or muted_channel:
        where = "is muted" if strip.mute else f"is on the muted channel {strip.channel}"
        raise InputError(
            f"the {role} strip {strip.name!r} {where}, so the cut does not show it; "
            f"unmute it to morph it"
        )


def result_of(context, name: str = ""):
    """The named result strip, else the active strip if it is one."""
    scene = compat.sequencer_scene(context)
    ed = scene.sequence_editor
    if name:
        strip = compat.all_strips(scene).get(name)
    else:
        strip = ed.active_strip if ed is not None else None
    if strip is None or not strip.emm.is_result:
        what = f"{name!r} is not" if name else "the active strip is not"
        raise InputError(f"{what} a sequencer morph; select the morph's image strip")
    return strip


def plan_rebake(context, result, overrides: dict | None = None) -> Plan:
    """Plan a re-bake of a result strip from its settings (with `overrides`) and its inputs."""
    scene = compat.sequencer_scene(context)
    pg = result.emm
    found = inputs_of(scene, result)
    for role, holders in found.items():
        if len(holders) > 1:
            names = " and ".join(repr(s.name) for s in holders)
            raise InputError(
                f"{names} both count as the {role} strip of {result.name!r} (one is a copy); "
                f"delete the copy, or remove this morph and make a new one"
            )
    first, second = (found[r][0] if found[r] else None for r in ("first", "second"))
    if first is None or second is None:
        gone = pg.first if first is None else pg.second
        raise InputError(
            f"the strip {gone!r} that {result.name!r} morphs was deleted; remove this "
            f"morph and make a new one"
        )
    first, second = sorted((first, second), key=lambda s: (s.frame_final_start, s.channel))
    settings = {**values(pg), **(overrides or {})}
    independent = bool(twins(scene, result))
    # So does a copy of the file saved beside it (Save As): its strip gets a folder of
    # its own, so that the other file keeps its frames.
    other_file = pg.folder and other_blend(Path(bpy.path.abspath(pg.folder)), pg.folder)
    # A copy shares the original's folder: only a result of its own writes over it.
    reuse = "" if independent or other_file else pg.folder
    name = _rebake_name(result, settings["output_dir"])
    plan_ = plan(context, first, second, settings, name=name, result=result, reuse=reuse)
    plan_.independent = independent
    plan_.previous_folder = pg.folder
    if other_file:
        note = f"{result.name!r} shared its frames with the file {other_file!r}; it now has "
        note += f"its own, in {plan_.folder_path}"
        plan_.warning = f"{note}; {plan_.warning}" if plan_.warning else note
    return plan_


def twins(scene, result) -> list:
    """Other morph strips with the same id as `result` (a copy of it, or its original)."""
    uid = result.emm.uid
    return [s for s in compat.all_strips(scene) if s != result and uid and s.emm.uid == uid]
