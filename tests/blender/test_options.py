"""One options table: a row of core's reaches every interface, and the three command lines
(`python -m core`, `-c emm bake`, `-c emm sequencer`) show and check the morph's flags alike."""

from __future__ import annotations

import re

# A morph option added to core's table before the add-on is registered (as a new row in
# core/options.py would be): no other edit.
NEW_ROW = """
import contextlib, io
mod = import_addon()
from emm_src.core import options as core_options
row = core_options.Option("wobble", "float", 0.5, "Wobble", "How much it wobbles",
                          core=True, flag="--wobble", min=0.0, max=2.0, soft_max=1.0)
core_options.ROWS = (*core_options.ROWS, row)
mod.register()
from emm_src.core import cli as core_cli
from emm_src.emm_addon import cli, compat, options, strip_transition
new_file()
text("A", "A"); text("B", "B")
out = {}
def prop(owner, pointer):
    p = owner.bl_rna.properties[pointer].fixed_type.properties["wobble"]
    return [p.name, p.description, p.default, p.hard_min, p.hard_max, p.soft_max]
out["props"] = {
    "scene": prop(bpy.types.Scene, "emm_settings"),
    "object_result": prop(bpy.types.Object, "emm"),
    "sequencer": prop(bpy.types.Scene, "emm_sequencer"),
    "strip_result": prop(compat.strip_rna_type(), "emm"),
}
bpy.context.scene.emm_settings.wobble = 0.25
bake = cli._parser().parse_args(["bake", "--source", "A", "--target", "B", "--wobble", "1.5"])
seq = cli._parser().parse_args(["sequencer", "--wobble", "1.5"])
core = core_cli.parser().parse_args(["a.png", "b.png", "-o", "o", "--wobble", "1.5"])
out["given"] = {
    "bake": cli._bake_settings(bake).morph_options()["wobble"],
    "bake_unset": cli._bake_settings(cli._parser().parse_args(
        ["bake", "--source", "A", "--target", "B"])).morph_options()["wobble"],
    "sequencer": options.given_flags(seq, options.ROWS, options.STRIP),
    "sequencer_default": strip_transition.values(bpy.context.scene.emm_sequencer)["wobble"],
    "core": core_options.given_flags(core, core_options.ROWS),
}
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    out["help"] = [cli.execute(["bake", "--help"]), cli.execute(["sequencer", "--help"])]
    out["too_big"] = cli.execute(["bake", "--source", "A", "--target", "B", "--wobble", "3",
                                  "--no-save"])
out["stdout"] = buf.getvalue()
out["objects"] = sorted(o.name for o in bpy.data.objects)
emit(out)
"""


def test_a_row_in_cores_table_reaches_both_transitions_and_all_three_command_lines(blender):
    r = blender(NEW_ROW, name="new_row")
    expect = ["Wobble", "How much it wobbles", 0.5, 0.0, 2.0, 1.0]
    groups = ("scene", "object_result", "sequencer", "strip_result")
    assert r["props"] == dict.fromkeys(groups, expect)
    g = r["given"]
    assert g["bake"] == 1.5 and g["bake_unset"] == 0.25  # the flag, else the scene's value
    assert g["sequencer"] == {"wobble": 1.5} and g["sequencer_default"] == 0.5
    assert g["core"] == {"wobble": 1.5}
    assert r["help"] == [0, 0]
    assert " ".join(r["stdout"].split()).count("Wobble - how much it wobbles (0 to 2)") == 2
    assert r["too_big"] == 1
    assert "emm: error: --wobble must be between 0 and 2, got 3" in r["stdout"]
    assert r["objects"] == ["A", "B"]


SAME_FLAGS = """
import contextlib, io
load_addon()
from emm_src.core import cli as core_cli
from emm_src.core import options as core_options
from emm_src.emm_addon import cli
new_file()
text("A", "A"); text("B", "B")
out = {"core_help": core_cli.parser().format_help(), "errors": {}}
for action in ("bake", "sequencer"):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        cli.execute([action, "--help"])
    out[action + "_help"] = buf.getvalue()
BAD = [["--clusters", "0"], ["--clusters", "6000"], ["--stagger", "0.95"],
       ["--smoothness", "-1"], ["--nor-weight", "inf"], ["--seed", "-2"], ["--seed", "3000000000"]]
for flags in BAD:
    err, buf = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err):
        core_rc = core_cli.main(["a.png", "b.png", "-o", "never", *flags])
    with contextlib.redirect_stdout(buf):
        bake_rc = cli.execute(["bake", "--source", "A", "--target", "B", "--no-save", *flags])
        seq_rc = cli.execute(["sequencer", "--first", "A", "--second", "B", "--no-save", *flags])
    out["errors"][" ".join(flags)] = [core_rc, err.getvalue(), bake_rc, seq_rc, buf.getvalue()]
out["flags"] = [o.flag for o in core_options.ROWS]
out["objects"] = sorted(o.name for o in bpy.data.objects)
emit(out)
"""


def _blocks(help_text: str) -> dict[str, str]:
    """{first flag: its help, whitespace normalised} of an argparse help text."""
    blocks, flag = {}, None
    for line in help_text.splitlines():
        m = re.match(r"^ {2}(--?[\w-]+)", line)
        if m:
            flag = m.group(1)
            blocks[flag] = line
        elif flag and line.startswith("   "):
            blocks[flag] += " " + line
        else:
            flag = None
    return {k: " ".join(v.split()) for k, v in blocks.items()}


def test_the_three_command_lines_show_and_check_the_morph_flags_alike(blender):
    r = blender(SAME_FLAGS, name="same_flags", env={"COLUMNS": "1000"})
    core, bake, seq = (_blocks(r[k]) for k in ("core_help", "bake_help", "sequencer_help"))
    assert len(r["flags"]) >= 8
    for flag in r["flags"]:
        # python -m core adds core's defaults; -c emm's are the scene's settings.
        shown = re.sub(r"; default [^;)]+| ?\(default [^)]+\)", "", core[flag])
        assert shown == bake[flag] == seq[flag], flag
    assert "Clusters - fuzzy clusters per shape" in bake["--clusters"]
    assert "(1 to 5000; default 200)" in core["--clusters"] and "(1 to 5000)" in bake["--clusters"]
    for flags, (core_rc, core_err, bake_rc, seq_rc, emm_out) in r["errors"].items():
        (line,) = core_err.strip().splitlines()
        assert core_rc == 2 and line.startswith("error: --"), (flags, core_err)
        message = line.removeprefix("error: ")
        assert bake_rc == seq_rc == 1, (flags, emm_out)
        assert emm_out.splitlines() == [f"emm: error: {message}"] * 2, flags
    assert r["errors"]["--clusters 0"][1] == "error: --clusters must be between 1 and 5000, got 0\n"
    assert r["objects"] == ["A", "B"]


# Both transitions make core.morph's keywords with the one helper of the table: a change
# there (here: a seed put in) reaches the 3D plan and the sequencer plan alike.
ONE_HELPER = """
from seq_helpers import edit, strip_transition, text_strip
from emm_src.emm_addon import options, transition
from emm_src.emm_addon.settings import Settings
scene = edit("one_helper")
text_strip("First", "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
text_strip("Second", "OK", 2, 11, 20, (0.0, 0.0, 1.0))
a, b = text("A", "EMM"), text("B", "OK")
settings()
made = options.morph_kwargs
options.morph_kwargs = lambda rows, values: {**made(rows, values), "seed": 7}
first, second = strip_transition.find_strips(scene, "First", "Second")
values = strip_transition.values(scene.emm_sequencer)
strip = strip_transition.plan(bpy.context, first, second, values).job.morph_options
plane = transition.plan(bpy.context, a, b, Settings.from_pg(scene.emm_settings))
options.morph_kwargs = made
emit({"strip": strip, "object": plane.job.morph_options, "seed": values["seed"]})
"""


def test_both_transitions_hand_core_the_keywords_of_one_helper(blender):
    r = blender(ONE_HELPER, name="one_helper")
    assert r["seed"] == 0 and r["strip"]["seed"] == r["object"]["seed"] == 7
    assert r["strip"].keys() == r["object"].keys()
