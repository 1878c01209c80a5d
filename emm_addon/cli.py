"""The command line: ``blender -b file.blend -c emm bake --source A --target B ...``.

``execute()`` is the one place that catches: whatever goes wrong, the command prints one
``emm: error: ...`` line and exits with 1. Every check (the file can be saved included)
runs before the first frame is written.
"""

from __future__ import annotations

import argparse
import os
import uuid
from dataclasses import replace

import bpy

from . import checks, compat, geometry_result, options, strip_result, strip_transition, transition
from .bake import run_headless, user_error
from .settings import ROWS, Settings

COMMAND = "emm"
_handle = None


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=f"blender -b FILE.blend -c {COMMAND}",
        description="Earth Mover's Morphing transitions, headless.",
    )
    sub = p.add_subparsers(dest="action", required=True)
    bake = sub.add_parser("bake", help="morph one object into another, then save the file")
    bake.add_argument("--source", required=True, help="name of the object shown before")
    bake.add_argument("--target", required=True, help="name of the object shown after")
    options.add_flags(bake, ROWS, options.OBJECT)
    rebake = sub.add_parser("rebake", help="bake a result again with its stored settings")
    rebake.add_argument("--result", required=True, help="name of the result (plane or Empty)")
    rebake.add_argument(
        "--kind",
        type=str.upper,
        choices=["PLANE", "GEOMETRY"],
        help="re-bake as this output (default: the result's own)",
    )
    for q in (bake, rebake):
        q.add_argument("--no-save", action="store_true", help="do not save the .blend after")
    _add_sequencer_parser(sub)
    return p


def _bake_settings(args) -> Settings:
    """The scene's settings with the flags given."""
    given = options.given_flags(args, ROWS, options.OBJECT)
    s = replace(Settings.from_pg(bpy.context.scene.emm_settings), **given)
    if "resolution" in given:
        s = replace(s, resolution_mode="FIXED")
    return s


class _Progress:
    """Prints the bake's progress in steps of 10 %, so logs stay short."""

    def __init__(self) -> None:
        self.shown = -1

    def __call__(self, fraction: float, status: str) -> None:
        step = int(fraction * 10)
        if step > self.shown:
            self.shown = step
            print(f"emm: {fraction:4.0%} {status}", flush=True)


class CommandError(Exception):
    """The command cannot run as asked; the message says why."""


def check_can_save() -> None:
    """Raise CommandError when the .blend cannot be saved where it is (before any bake)."""
    if not bpy.data.filepath:
        raise CommandError(
            "the file has never been saved, so it cannot be saved after the bake; "
            "open a saved .blend or pass --no-save"
        )
    folder = os.path.dirname(bpy.data.filepath)
    probe = os.path.join(folder, f".emm-save-probe-{uuid.uuid4().hex[:8]}")
    try:
        with open(probe, "wb"):
            pass
        os.remove(probe)
    except OSError as exc:
        raise CommandError(
            f"the file cannot be saved to {folder!r} ({exc.strerror or exc}); "
            f"make the folder writable or pass --no-save"
        ) from None
    if os.path.isdir(bpy.data.filepath):
        raise CommandError(f"{bpy.data.filepath!r} is a folder now; pass --no-save")


def error_line(exc: BaseException) -> str:
    """The one line the command prints for `exc`."""
    # A flag's range error names the flag: not a failed morph.
    msg = str(exc) if isinstance(exc, options.FlagError) else user_error(exc)
    if msg is None and isinstance(exc, CommandError):
        msg = str(exc)
    if msg is None:
        msg = f"unexpected {type(exc).__name__}: {exc} (a bug in the add-on: please report it)"
    return f"emm: error: {msg[:1].upper() + msg[1:]}"


def _bake(args):
    """Plan ``bake`` or ``rebake``; return (plan, back end)."""
    context = bpy.context
    if args.action == "bake":
        src, tgt = transition.find_inputs(context, args.source, args.target)
        plan = transition.plan(context, src, tgt, _bake_settings(args))
    else:
        result = transition.result_of(context, args.result)
        plan = transition.plan_rebake(context, result, kind=args.kind)
    return plan, geometry_result.backend_for(plan)


def _add_sequencer_parser(sub) -> None:
    p = sub.add_parser("sequencer", help="morph one sequencer strip into another, then save")
    p.add_argument("--first", help="strip shown before (default: the selection)")
    p.add_argument("--second", help="strip shown after (default: the selection)")
    p.add_argument("--name", help="name of the morph strip (default First_to_Second)")
    p.add_argument(
        "--rebake", metavar="STRIP", help="bake this morph strip again (with the options given)"
    )
    options.add_flags(p, ROWS, options.STRIP)
    p.add_argument("--no-save", action="store_true", help="do not save the .blend after")


def _sequencer(args):
    """Plan ``sequencer`` (a new morph, or --rebake); return (plan, back end)."""
    context = bpy.context
    given = options.given_flags(args, ROWS, options.STRIP)
    if args.rebake:
        result = strip_transition.result_of(context, args.rebake)
        return strip_transition.plan_rebake(context, result, given), strip_result
    scene = compat.sequencer_scene(context)
    first, second = strip_transition.find_strips(scene, args.first or "", args.second or "")
    settings = {**strip_transition.values(scene.emm_sequencer), **given}
    name = args.name and strip_transition.unique_name(scene, args.name, settings["output_dir"])
    return strip_transition.plan(context, first, second, settings, name=name), strip_result


def _run(argv: list[str]) -> int:
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:  # argparse exits on --help and on errors
        return int(exc.code or 0)
    if not args.no_save:
        check_can_save()
    plan, backend = (_sequencer if args.action == "sequencer" else _bake)(args)
    result = run_headless(plan, backend, progress=_Progress())
    if plan.warning:
        print(f"emm: warning: {plan.warning}", flush=True)
    if isinstance(result, bpy.types.Object) and (
        hidden := checks.hidden_problem(bpy.context.scene, result)
    ):
        print(f"emm: warning: {hidden}", flush=True)
    print(f"emm: {backend.summary(plan, result)}", flush=True)
    if not args.no_save:
        try:
            bpy.ops.wm.save_mainfile()
        except RuntimeError as exc:
            raise CommandError(f"the bake is done but saving the file failed: {exc}") from None
        print(f"emm: saved {bpy.data.filepath}", flush=True)
    return 0


def execute(argv: list[str]) -> int:
    """Run the command with `argv` (the words after ``-c emm``); return the exit code."""
    try:
        return _run(argv)
    except Exception as exc:
        print(error_line(exc), flush=True)
        return 1


def register() -> None:
    """Register the ``emm`` command line."""
    global _handle
    _handle = bpy.utils.register_cli_command(COMMAND, execute)


def unregister() -> None:
    """Undo register()."""
    global _handle
    if _handle is not None:
        bpy.utils.unregister_cli_command(_handle)
        _handle = None
