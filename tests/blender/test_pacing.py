"""Pacing (even or linear): from the panel to core.morph, on results, and on older results."""

from __future__ import annotations

import pytest

SCENARIO = """
import hashlib, os
from dataclasses import replace
from pathlib import Path
load_addon()
from emm_src.emm_addon import transition
from emm_src.emm_addon.settings import Settings
tmp = Path(os.environ["EMM_TMP"])
out = {}

def frames(folder):
    return [hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(Path(folder).iterdir())]

new_file()
a, b = text("Title1", "EMM"), text("Title2", "OK")
bpy.ops.wm.save_as_mainfile(filepath=str(tmp / "pacing.blend"))
pg = settings()
out["default"] = [pg.pacing, Settings.from_pg(pg).morph_options()["pacing"]]

# The panel's value reaches the job that calls core.morph, in core's spelling.
out["options"] = {}
for pacing in ("linear", "even"):
    pg.pacing = pacing
    plan = transition.plan(bpy.context, a, b, Settings.from_pg(pg))
    out["options"][pacing] = plan.job.morph_options["pacing"]

# Settings <-> property group, both ways.
pg.pacing = "linear"
s = Settings.from_pg(pg)
replace(s, pacing="even").to_pg(pg)
out["round_trip"] = [s.pacing, pg.pacing]

# A bake stores its pacing on the result; a re-bake reads it back.
pg.pacing = "linear"
bpy.ops.emm.bake(source="Title1", target="Title2")
plane = bpy.data.objects["Title1_to_Title2"]
folder = tmp / "emm" / "Title1_to_Title2"
linear = frames(folder)
out["stored"] = [plane.emm.pacing, transition.plan_rebake(bpy.context, plane).job.morph_options]
plane.emm.pacing = "even"
out["rebake_even"] = sorted(bpy.ops.emm.rebake(result=plane.name))
even = frames(folder)
out["frames"] = {"count": len(even), "ends_equal": [linear[0] == even[0], linear[-1] == even[-1]],
                 "inner_differ": sum(x != y for x, y in zip(linear[1:-1], even[1:-1]))}

# A result baked before pacing existed holds no value for it: it re-bakes with 'even'.
plane.emm.pacing = "linear"
out["stored_before"] = "pacing" in plane.emm.keys()
plane.emm.property_unset("pacing")
bpy.ops.wm.save_mainfile()
bpy.ops.wm.open_mainfile(filepath=str(tmp / "pacing.blend"))
plane = bpy.data.objects["Title1_to_Title2"]
out["old"] = {"stored": "pacing" in plane.emm.keys(), "value": plane.emm.pacing,
              "plan": transition.plan_rebake(bpy.context, plane).job.morph_options["pacing"],
              "rebake": sorted(bpy.ops.emm.rebake(result=plane.name))}
out["old"]["frames_as_even"] = frames(folder) == even
emit(out)
"""


@pytest.fixture(scope="module")
def pacing(blender_module):
    return blender_module(SCENARIO, name="pacing")


def test_default_is_even_as_in_the_library(pacing):
    assert pacing["default"] == ["even", "even"]


def test_the_chosen_pacing_is_passed_to_core(pacing):
    assert pacing["options"] == {"linear": "linear", "even": "even"}
    assert pacing["round_trip"] == ["linear", "even"]


def test_result_keeps_its_pacing_and_rebakes_with_it(pacing):
    stored, options = pacing["stored"]
    assert stored == "linear" and options["pacing"] == "linear"
    assert pacing["rebake_even"] == ["FINISHED"]
    # Same end frames; the re-timed frames in between are other images.
    frames = pacing["frames"]
    assert frames["count"] == 10 and frames["ends_equal"] == [True, True]
    assert frames["inner_differ"] > 0


def test_result_without_a_stored_pacing_rebakes_even(pacing):
    old = pacing["old"]
    assert pacing["stored_before"] is True  # so unsetting it did make an older result
    assert old["stored"] is False and old["value"] == "even"
    assert old["plan"] == "even" and old["rebake"] == ["FINISHED"]
    assert old["frames_as_even"]
