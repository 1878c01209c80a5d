"""The Video Sequencer transition: morph one strip into another as an image strip above both.

Everything is checked and both inputs are read in ``plan()`` before anything changes;
``apply()`` then adds (or updates) the result strip and hides the inputs over the
transition with constant keys on their opacity (blend_alpha), which Remove takes out
again. The user's strips are never trimmed or deleted.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass

import bpy
import numpy as np
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    FloatProperty,
    IntProperty,
    IntVectorProperty,
    PointerProperty,
    StringProperty,
)

from . import checks, compat, crop, easing, folders, opacity, options, overlap, strips
from .opacity import record_of as _record
from .operators import _BakeModal, user_error
from .pngio import frame_name
from .props import add_options
from .runner import MorphJob, MorphTask
from .settings import ROWS, STRIP_ROWS, Settings
from .transition import InputError, frames_folder
from .ui import draw_options

MAX_CHANNEL = 128
MAX_NAME = 61  # bytes of a strip name (a char[64] that starts with a 2-letter code)


class EMM_PG_hidden(bpy.types.PropertyGroup):
    """On an input strip: one morph that keyed its opacity to hide it, and how to undo that."""

    morph: StringProperty(default="")  # the id of the morph strip (EMM_PG_sequencer.uid)
    role: StringProperty(default="")  # 'first' or 'second'
    start: IntProperty(default=0)  # the transition's frames when keyed
    end: IntProperty(default=0)
    origin: FloatProperty(default=0.0)  # the strip's start then: moving it moves its keys
    static: FloatProperty(default=1.0)  # its opacity before the keys


class EMM_PG_sequencer(bpy.types.PropertyGroup):
    """Settings of one sequencer morph: on the scene (next morph) and on each result strip."""

    # Set on results only.
    is_result: BoolProperty(default=False, options={"HIDDEN"})
    first: StringProperty(name="From", default="", description="The strip shown before")
    second: StringProperty(name="To", default="", description="The strip shown after")
    folder: StringProperty(name="Frames", default="", options=compat.path_options())
    start: IntProperty(default=0, options={"HIDDEN"})  # frames keyed at the last bake
    end: IntProperty(default=0, options={"HIDDEN"})
    # The render size the frames were placed for (the strip's offset is in its pixels).
    size: IntVectorProperty(size=2, default=(0, 0), options={"HIDDEN"})
    # Ties the morph strip to the records on its inputs, whatever either is renamed to.
    uid: StringProperty(default="", options={"HIDDEN"})
    # Set on input strips: the morphs that hide them.
    hidden: CollectionProperty(type=EMM_PG_hidden, options={"HIDDEN"})


add_options(EMM_PG_sequencer, options.STRIP)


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

    def check_alive(self) -> None:
        """Raise InputError if a strip of the plan was deleted or renamed (during a bake)."""
        everything = compat.all_strips(self.scene)
        names = [self.first, self.second] + ([self.result_name] if self.result_name else [])
        if any(everything.get(n) is None for n in names):
            raise InputError(
                "a strip of the morph was deleted or renamed during the bake; nothing was "
                "changed: bake again"
            )


def _values(pg) -> dict:
    return {o.name: getattr(pg, o.name) for o in STRIP_ROWS}


def _strip(scene, name: str, role: str):
    strip = compat.all_strips(scene).get(name) if name else None
    if strip is None:
        raise InputError(f"there is no strip named {name!r} to use as the {role}")
    return strip


def find_strips(scene, first: str = "", second: str = "") -> tuple:
    """The two input strips, named or selected, ordered by start (the later one is the target)."""
    if scene.sequence_editor is None:
        raise InputError("the scene has no sequencer strips; add two strips first")
    if first or second:
        if not (first and second):
            raise InputError("give both a first and a second strip")
        pair = [_strip(scene, first, "first strip"), _strip(scene, second, "second strip")]
        if pair[0] == pair[1]:
            raise InputError("the first and the second strip must be two different strips")
    else:
        # Sound strips come along when movies are selected; they never take part.
        pair = [s for s in compat.sequencer_strips(scene) if s.select and s.type != "SOUND"]
        if len(pair) != 2:
            raise InputError(
                f"select exactly two overlapping or touching strips (sound strips aside); "
                f"{len(pair)} {'is' if len(pair) == 1 else 'are'} selected"
            )
    pair.sort(key=lambda s: (s.frame_final_start, s.channel))
    return pair[0], pair[1]


def _free_channel(scene, span: overlap.Span, above: int, ignore=None) -> int:
    """The lowest channel above `above` with no strip over the span's frames, not muted
    or locked (a muted channel would render nothing of the morph)."""
    busy = {
        s.channel
        for s in compat.sequencer_strips(scene)
        if s != ignore and s.frame_final_start < span.end and s.frame_final_end > span.start
    }
    channels = getattr(scene.sequence_editor, "channels", None)
    if channels is not None:
        busy |= {i for i in range(1, len(channels)) if channels[i].mute or channels[i].lock}
    for ch in range(above + 1, MAX_CHANNEL + 1):
        if ch not in busy:
            return ch
    raise InputError(f"there is no free channel above channel {above} for the morph strip")


def own_key_frames(result, strip) -> set[float]:
    """The frames of the opacity keys that `result` put on its input `strip` (none if not)."""
    record = _record(strip, result.emm.uid) if result is not None else None
    return set() if record is None else opacity.record_frames(strip, record)


def inputs_of(scene, result) -> dict:
    """{'first': strip, 'second': strip} hidden by `result` (found by id, so renames are fine)."""
    found = {}
    for strip in compat.all_strips(scene):
        record = _record(strip, result.emm.uid)
        if record is not None:
            found[record.role] = strip
    return found


def orphans(scene, strip) -> list:
    """Records on `strip` of morphs whose strip is gone (deleted by hand)."""
    alive = {s.emm.uid for s in compat.all_strips(scene) if s.emm.is_result}
    return [r for r in strip.emm.hidden if r.morph not in alive]


def unique_name(scene, base: str) -> str:
    """A strip name not used in the scene (it also names the frames' folder)."""
    # Blender cuts strip names at 61 bytes; cut first so the folder keeps the same name.
    base = bpy.path.clean_name(base).encode()[:MAX_NAME].decode(errors="ignore")
    taken = compat.all_strips(scene)
    # A renamed morph strip keeps its folder: a new morph must not write into it.
    folders_in_use = {
        s.emm.folder.rstrip("/\\").rsplit("/", 1)[-1] for s in taken if s.emm.is_result
    }
    name, i = base, 1
    while taken.get(name) is not None or name in folders_in_use:
        i += 1
        suffix = f"_{i}"
        name = base.encode()[: MAX_NAME - len(suffix)].decode(errors="ignore") + suffix
    return name


def plan(context, first, second, values: dict, name: str = "", result=None) -> Plan:
    """Check the two strips, read both silhouettes, and prepare the job; change nothing."""
    scene = compat.sequencer_scene(context)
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
    if second.frame_final_end < first.frame_final_end:
        raise InputError(
            f"{second.name!r} ends before {first.name!r} does, so {first.name!r} would show "
            f"again after the morph; end {first.name!r} where {second.name!r} ends (or later "
            f"than it)"
        )
    for strip in (first, second):
        opacity.check_free(scene, strip, span)
    channel = _free_channel(scene, span, max(first.channel, second.channel), ignore=result)
    a = strips.silhouette(scene, first, span.first_frame, "first")
    b = strips.silhouette(scene, second, span.second_frame, "second")
    for role, strip, sil in (("first", first, a), ("second", second, b)):
        count = int(sil.mask.sum())
        if count < values["clusters"]:
            raise InputError(
                f"the {role} strip {strip.name!r} covers only {count} pixels, fewer than the "
                f"{values['clusters']} clusters: raise the render resolution or lower the clusters"
            )
    alphas = easing.alphas(span.length, values["easing"])
    colors = (1 - alphas)[:, None] * a.color + alphas[:, None] * b.color
    if not name:
        name = unique_name(scene, f"{first.name}_to_{second.name}")
    folder, folder_path, warning = frames_folder(Settings(output_dir=values["output_dir"]), name)
    folders.check_final(folder)
    morph_options = {o.name: values[o.name] for o in ROWS if o.core}
    box = crop.frame_box(a.mask, b.mask)
    job = MorphJob(
        source=box.take(a.mask),
        target=box.take(b.mask),
        alphas=alphas,
        colors=colors.astype(np.float64),
        folder=folder,
        morph_options=morph_options,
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


# -- the result in the sequencer ----------------------------------------------------------


def _release_inputs(scene, result) -> None:
    """Undo the hiding of the inputs of `result` (those still in the scene)."""
    for strip in inputs_of(scene, result).values():
        opacity.unhide(scene, strip, _record(strip, result.emm.uid))


def _set_frames(strip, plan_: Plan) -> None:
    """Point the image strip at the plan's frames, one element per frame."""
    n = plan_.span.length
    strip.directory = plan_.folder_path.rstrip("/\\") + "/"
    while len(strip.elements) > n:
        strip.elements.pop(len(strip.elements) - 1)
    for i, element in enumerate(strip.elements):
        element.filename = frame_name(i)
    for i in range(len(strip.elements), n):
        strip.elements.append(frame_name(i))
    strip.frame_offset_start = 0
    strip.frame_offset_end = 0
    strip.frame_start = plan_.span.start
    strip.channel = plan_.channel
    # The images cover only the box: place them 1:1 where it lies in the frame.
    t = strip.transform
    t.scale_x = t.scale_y = 1.0
    t.rotation = 0.0
    t.origin = (0.5, 0.5)
    t.offset_x, t.offset_y = plan_.box.offset()
    # Whole-pixel offsets keep 100 % exact; bilinear keeps reduced render sizes smooth.
    t.filter = "BILINEAR"
    c = strip.crop
    c.min_x = c.max_x = c.min_y = c.max_y = 0


def apply(context, plan_: Plan):
    """Add the result strip (or update the re-baked one) and hide the inputs."""
    scene = plan_.scene
    everything = compat.all_strips(scene)
    first, second = everything[plan_.first], everything[plan_.second]
    result = everything[plan_.result_name] if plan_.result_name else None
    if result is not None:
        if plan_.independent:
            result.emm.uid = ""  # the records on the inputs stay the original's
        else:
            _release_inputs(scene, result)
        _set_frames(result, plan_)
        result.invalidate_cache("RAW")
        strip = result
    else:
        strip = compat.sequencer_strips(scene).new_image(
            name=plan_.name,
            filepath=str(plan_.job.folder / frame_name(0)),
            channel=plan_.channel,
            frame_start=plan_.span.start,
            fit_method="ORIGINAL",
        )
        _set_frames(strip, plan_)
    strip.blend_type = "ALPHA_OVER"
    strip.blend_alpha = 1.0
    pg = strip.emm
    for k, v in plan_.values.items():
        setattr(pg, k, v)
    pg.is_result = True
    pg.first, pg.second = first.name, second.name
    pg.folder = plan_.folder_path
    pg.start, pg.end = plan_.span.start, plan_.span.end
    pg.size = (plan_.box.W, plan_.box.H)
    if not pg.uid:
        pg.uid = uuid.uuid4().hex
    opacity.hide(scene, first, plan_.span, pg.uid, "first")
    opacity.hide(scene, second, plan_.span, pg.uid, "second")
    for s in (first, second, strip):
        s.invalidate_cache("COMPOSITE")
    scene.frame_set(scene.frame_current)
    return strip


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
    first, second = found.get("first"), found.get("second")
    if first is None or second is None:
        gone = pg.first if first is None else pg.second
        raise InputError(
            f"the strip {gone!r} that {result.name!r} morphs was deleted; remove this "
            f"morph and make a new one"
        )
    first, second = sorted((first, second), key=lambda s: (s.frame_final_start, s.channel))
    values = {**_values(pg), **(overrides or {})}
    plan_ = plan(context, first, second, values, name=result.name, result=result)
    plan_.independent = bool(twins(scene, result))
    return plan_


def twins(scene, result) -> list:
    """Other morph strips with the same id as `result` (a copy of it, or its original)."""
    uid = result.emm.uid
    return [s for s in compat.all_strips(scene) if s != result and uid and s.emm.uid == uid]


def remove(context, result) -> None:
    """Delete a result strip and its keys on the inputs; the frames stay on disk."""
    scene = compat.sequencer_scene(context)
    if not twins(scene, result):  # a copy's inputs stay hidden by the original
        _release_inputs(scene, result)
    compat.sequencer_strips(scene).remove(result)
    scene.frame_set(scene.frame_current)


# -- operators ----------------------------------------------------------------------------


def _has_sequencer(context) -> bool:
    scene = compat.sequencer_scene(context)
    return scene is not None and scene.sequence_editor is not None


def _has_morphs(cls, context) -> bool:
    """Poll of re-bake and remove: the sequencer holds a morph strip (else say so)."""
    if _has_sequencer(context):
        scene = compat.sequencer_scene(context)
        if any(s.emm.is_result for s in compat.all_strips(scene)):
            return True
    cls.poll_message_set("The sequencer has no morph strip: make one first")
    return False


class _SeqBake(_BakeModal):
    """The sequencer back end of the bake (progress, Esc): a result strip over two strips."""

    def apply_plan(self, context):
        return apply(context, self._plan)

    def finished(self, context, strip) -> None:
        plan_ = self._plan
        plan_.scene.sequence_editor.active_strip = strip
        self.report(
            {"INFO"},
            f"Morphed {plan_.first!r} into {plan_.second!r} over frames {plan_.span.start} to "
            f"{plan_.span.end - 1}: {plan_.span.length} frames in {plan_.folder_path}",
        )


class EMM_OT_sequencer_morph(_SeqBake, bpy.types.Operator):
    """Morph the earlier of two selected strips into the later one, across their overlap"""

    bl_idname = "emm.sequencer_morph"
    bl_label = "Morph Transition"
    bl_options = {"REGISTER", "UNDO"}

    first: StringProperty(
        name="First", default="", options={"SKIP_SAVE"}, description="First strip (empty: selected)"
    )
    second: StringProperty(
        name="Second",
        default="",
        options={"SKIP_SAVE"},
        description="Second strip (empty: selected)",
    )
    length: IntProperty(
        name="Length",
        default=24,
        options={"SKIP_SAVE"},
        description="Frames of the transition when the strips only touch (default: the panel's)",
    )
    transition_name: StringProperty(
        name="Name",
        default="",
        options={"SKIP_SAVE"},
        description="Name of the morph strip (default: First_to_Second)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_sequencer(context)

    def make_plan(self, context) -> Plan:
        scene = compat.sequencer_scene(context)
        first, second = find_strips(scene, self.first, self.second)
        values = _values(scene.emm_sequencer)
        if self.is_set("length"):
            values["length"] = self.length
        name = unique_name(scene, self.transition_name) if self.transition_name.strip() else ""
        return plan(context, first, second, values, name=name)


class EMM_OT_sequencer_rebake(_SeqBake, bpy.types.Operator):
    """Bake a sequencer morph again with its settings, after its strips were edited or moved"""

    bl_idname = "emm.sequencer_rebake"
    bl_label = "Re-bake Morph Transition"
    bl_options = {"REGISTER", "UNDO"}

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The morph strip (empty: the active strip)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_morphs(cls, context)

    def make_plan(self, context) -> Plan:
        return plan_rebake(context, result_of(context, self.result))


class EMM_OT_sequencer_remove(bpy.types.Operator):
    """Delete a sequencer morph strip and show its two strips again over the transition"""

    bl_idname = "emm.sequencer_remove"
    bl_label = "Remove Morph Transition"
    bl_options = {"REGISTER", "UNDO"}

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The morph strip (empty: the active strip)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_morphs(cls, context)

    def execute(self, context) -> set[str]:
        try:
            result = result_of(context, self.result)
        except InputError as exc:
            self.report({"ERROR"}, user_error(exc))
            return {"CANCELLED"}
        name = result.name
        remove(context, result)
        self.report({"INFO"}, f"Removed {name}; its frames stay on disk")
        return {"FINISHED"}


class EMM_OT_sequencer_release(bpy.types.Operator):
    """Show a strip again whose morph strip was deleted by hand (take out that morph's keys)"""

    bl_idname = "emm.sequencer_release"
    bl_label = "Show Strip Again"
    bl_options = {"REGISTER", "UNDO"}

    strip: StringProperty(
        name="Strip",
        default="",
        options={"SKIP_SAVE"},
        description="The hidden strip (empty: the active strip)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_sequencer(context)

    def execute(self, context) -> set[str]:
        scene = compat.sequencer_scene(context)
        ed = scene.sequence_editor
        strip = compat.all_strips(scene).get(self.strip) if self.strip else ed.active_strip
        records = orphans(scene, strip) if strip is not None else []
        if not records:
            what = repr(self.strip) if self.strip else "the active strip"
            self.report({"ERROR"}, f"No deleted morph hides {what}; nothing to show again")
            return {"CANCELLED"}
        for record in records:
            opacity.unhide(scene, strip, record)
        strip.invalidate_cache("COMPOSITE")
        scene.frame_set(scene.frame_current)
        self.report({"INFO"}, f"Took out the keys of {len(records)} deleted morph(s)")
        return {"FINISHED"}


# -- UI -----------------------------------------------------------------------------------


def render_size(scene) -> tuple[int, int]:
    """(width, height) of the scene's render at 100 %, the size morphs are baked at."""
    return scene.render.resolution_x, scene.render.resolution_y


def draw_settings(layout, pg) -> None:
    """The settings of an EMM_PG_sequencer."""
    draw_options(layout, pg, options.STRIP)


class EMM_PT_sequencer(bpy.types.Panel):
    """Morph two selected strips; re-bake or remove the active morph strip."""

    bl_label = "Earth Mover's Morph"
    bl_idname = "EMM_PT_sequencer"
    bl_space_type = "SEQUENCE_EDITOR"
    bl_region_type = "UI"
    bl_category = "Morph"

    @classmethod
    def poll(cls, context) -> bool:
        return compat.sequencer_scene(context) is not None

    def draw(self, context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        scene = compat.sequencer_scene(context)
        ed = scene.sequence_editor
        active = ed.active_strip if ed is not None else None
        lost = orphans(scene, active) if active is not None else []
        if lost:
            box = layout.box()
            shift = round(active.frame_start - lost[0].origin)  # keys move with the strip
            frames = ", ".join(f"{r.start + shift}-{r.end - 1 + shift}" for r in lost)
            box.label(text=f"Hidden by a deleted morph (frames {frames})", icon="ERROR")
            box.operator("emm.sequencer_release", icon="HIDE_OFF")
        if active is not None and active.emm.is_result:
            pg = active.emm
            col = layout.column(align=True)
            col.label(text=f"{pg.first} \u2192 {pg.second}")
            col.label(text=pg.folder, icon="FILE_FOLDER")
            if checks.last_problem("strip", active.name):
                col.label(text="Frames missing on disk: copy them back or re-bake", icon="ERROR")
            if tuple(pg.size) != render_size(scene):
                col.label(text="The render size changed: re-bake", icon="ERROR")
            draw_settings(layout, pg)
            row = layout.row(align=True)
            row.operator("emm.sequencer_rebake", icon="FILE_REFRESH")
            row.operator("emm.sequencer_remove", icon="TRASH")
            layout.separator()
        layout.label(text="Select two strips (the later one is the target)", icon="INFO")
        draw_settings(layout, scene.emm_sequencer)
        layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")


class EMM_MT_sequencer(bpy.types.Menu):
    """Strip > Morph: the operators, so that F3 menu search finds them."""

    bl_label = "Morph"
    bl_idname = "EMM_MT_sequencer"

    def draw(self, context) -> None:
        layout = self.layout
        layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")
        layout.operator("emm.sequencer_rebake", icon="FILE_REFRESH")
        layout.operator("emm.sequencer_remove", icon="TRASH")
        layout.operator("emm.sequencer_release", icon="HIDE_OFF")


def draw_add_menu(self, context) -> None:
    """Add > Transition > Morph Transition."""
    self.layout.separator()
    self.layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")


def draw_strip_menu(self, context) -> None:
    """Strip > Morph submenu."""
    self.layout.separator()
    self.layout.menu(EMM_MT_sequencer.bl_idname)


MENUS = (
    ("SEQUENCER_MT_add_transitions", draw_add_menu),
    ("SEQUENCER_MT_strip", draw_strip_menu),
)


# -- command line ---------------------------------------------------------------------------


def add_cli_parser(sub) -> None:
    """Add the ``sequencer`` action to the ``emm`` command's subparsers."""
    p = sub.add_parser("sequencer", help="morph one sequencer strip into another, then save")
    p.add_argument("--first", help="strip shown before (default: the selection)")
    p.add_argument("--second", help="strip shown after (default: the selection)")
    p.add_argument("--name", help="name of the morph strip (default First_to_Second)")
    p.add_argument(
        "--rebake", metavar="STRIP", help="bake this morph strip again (with the options given)"
    )
    options.add_flags(p, ROWS, options.STRIP)
    p.add_argument("--no-save", action="store_true", help="do not save the .blend after")


def run_cli(args, progress=None) -> None:
    """Run ``-c emm sequencer ...`` (parsed `args`); errors propagate to the command."""
    context = bpy.context
    scene = compat.sequencer_scene(context)
    over = options.given_flags(args, ROWS, options.STRIP)
    if args.rebake:
        plan_ = plan_rebake(context, result_of(context, args.rebake), over)
    else:
        first, second = find_strips(scene, args.first or "", args.second or "")
        values = {**_values(scene.emm_sequencer), **over}
        name = unique_name(scene, args.name) if args.name else ""
        plan_ = plan(context, first, second, values, name=name)
    task = MorphTask(plan_.job)
    task.run(progress=progress)
    plan_.check_alive()
    task.commit()
    strip = apply(context, plan_)
    if plan_.warning:
        print(f"emm: warning: {plan_.warning}", flush=True)
    print(
        f"emm: morphed {plan_.first!r} into {plan_.second!r}: strip {strip.name!r} on channel "
        f"{strip.channel}, frames {plan_.span.start}-{plan_.span.end - 1}, in {plan_.folder_path}",
        flush=True,
    )


# -- registration ---------------------------------------------------------------------------

CLASSES = (
    EMM_PG_hidden,
    EMM_PG_sequencer,
    EMM_OT_sequencer_morph,
    EMM_OT_sequencer_rebake,
    EMM_OT_sequencer_remove,
    EMM_OT_sequencer_release,
    EMM_PT_sequencer,
    EMM_MT_sequencer,
)


def register() -> None:
    """Register the settings (scene and strips), operators, panel and menu entries."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.emm_sequencer = PointerProperty(type=EMM_PG_sequencer)
    compat.strip_rna_type().emm = PointerProperty(type=EMM_PG_sequencer)
    for menu, draw in MENUS:
        getattr(bpy.types, menu).append(draw)


def unregister() -> None:
    """Undo register()."""
    for menu, draw in MENUS:
        getattr(bpy.types, menu).remove(draw)
    del compat.strip_rna_type().emm
    del bpy.types.Scene.emm_sequencer
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
