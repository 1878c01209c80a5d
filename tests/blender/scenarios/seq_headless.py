"""The sequencer morph from the command line, saved."""

import bpy
from bscene import emit
from seq_helpers import cli, edit, text_strip

scene = edit("farm")
text_strip("Title1", "EMM", 1, 1, 20, (1.0, 0.0, 0.0))
text_strip("Title2", "OK", 1, 21, 20, (0.0, 0.0, 1.0))  # touching, same channel
bpy.ops.wm.save_mainfile()
rc = cli.execute(
    ["sequencer", "--first", "Title1", "--second", "Title2", "--length", "8", "--name", "Cut"]
)
emit({"rc": rc})
