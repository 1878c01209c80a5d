"""Results and their frame folders keep the titles' names in any script."""

from __future__ import annotations

SCENARIO = """
from pathlib import Path
load_addon()
from seq_helpers import compat, edit, text_strip
tmp = saved_file("names")
settings(resolution=64, clusters=30, length=6)
text("Café", "Hi"); text("Straße", "OK", location=(0.1, 0, 0))
bpy.ops.emm.bake(source="Café", target="Straße", start=1)
result = next(o for o in bpy.data.objects if o.emm.is_result)
out = {"result": result.name, "frames": sorted(p.name for p in (tmp / "emm").iterdir())}
# Names that differ only in case get folders that differ in more than case: on the disks
# of Windows and macOS they would be one folder.
text("CAFÉ", "Hi", location=(0, 2, 0)); text("STRASSE", "OK", location=(0.1, 2, 0))
bpy.ops.emm.bake(source="CAFÉ", target="STRASSE", start=1, transition_name="café_TO_straße")
out["cased"] = sorted(p.name for p in (tmp / "emm").iterdir())
scene = edit("names_seq")
text_strip("Tïtle", "EMM", 1, 1, 30, (1, 1, 1))
text_strip("Ünder", "OK", 2, 21, 30, (1, 1, 0))
bpy.ops.emm.sequencer_morph(first="Tïtle", second="Ünder", length=10)
strip = next(s for s in compat.sequencer_strips(scene) if s.emm.is_result)
out["strip"], out["folder"] = strip.name, Path(bpy.path.abspath(strip.directory)).name
emit(out)
"""


def test_accented_names_survive(blender):
    r = blender(SCENARIO, name="names")
    # Before the fix: Caf__to_Stra_e, T_tle_to__nder.
    assert r["result"] == "Café_to_Straße" and "Café_to_Straße" in r["frames"]
    assert r["cased"] == ["Café_to_Straße", "café_TO_straße_2"]
    assert r["strip"] == "Tïtle_to_Ünder" and r["folder"] == "Tïtle_to_Ünder"


LONG = """
load_addon()
tmp = saved_file("long")
settings(resolution=64, clusters=20, length=4)
out = {}
# 5.0 takes names of 255 bytes (the titles keep theirs); 4.2 cuts them at 63.
text("S" * 150, "Hi"); text("タイトル" * 15, "OK", location=(0.1, 0, 0))
src, tgt = sorted(o.name for o in bpy.data.objects)
for kind in ("PLANE", "GEOMETRY"):
    settings(kind=kind)
    bpy.ops.emm.bake(source=src, target=tgt, start=1)
    result = next(o for o in bpy.data.objects if o.emm.is_result and o.emm.kind == kind)
    out[kind] = {
        "name": result.name,
        "recorded": result.emm.name,
        "collections": [c.name for c in bpy.data.collections],
        "children": sorted(c.name for c in result.children),
    }
out["folders"] = sorted(p.name for p in (tmp / "emm").iterdir())
emit(out)
"""


def test_long_names_are_cut_before_blender_or_the_disk_cuts_them(blender):
    r = blender(LONG, name="long_names")
    # 5.0 failed after the morph ("File name too long"); 4.2 cut the collection's name
    # and the frame objects' below what the result records.
    plane, geometry = r["PLANE"], r["GEOMETRY"]
    for made in (plane, geometry):
        assert made["name"] == made["recorded"] and len(made["name"].encode()) <= 55
        assert "EMM " + made["name"] in made["collections"]
    assert plane["name"].startswith("SSSS") and plane["name"] in r["folders"]
    assert geometry["children"] and all(
        c.startswith(geometry["name"] + " ") for c in geometry["children"]
    )
