"""A text whose colour is see-through (alpha below 1) is met at its own strength: the
morph neither turns it opaque nor refuses it as showing nothing."""

from __future__ import annotations

import pytest

SCENARIO = """
from seq_helpers import edit, seq_render, text_strip
out = {}
for alpha in (0.7, 0.4):
    scene = edit(f"see_through_{alpha}")
    a = text_strip("A", "EMM", 1, 1, 30, (1.0, 0.0, 0.0))
    text_strip("B", "OK", 2, 21, 30, (0.0, 0.0, 1.0))
    a.color[3] = alpha
    try:
        bpy.ops.emm.sequencer_morph(first="A", second="B", length=10)
    except RuntimeError as exc:
        out[str(alpha)] = str(exc)
        continue
    out[str(alpha)] = {f: float(seq_render(f, "see")[..., 3].max()) for f in (20, 21, 30)}
emit(out)
"""


def test_a_see_through_text_is_met_at_its_alpha(blender):
    r = blender(SCENARIO, name="seq_see_through")
    for alpha in ("0.7", "0.4"):
        peaks = r[alpha]
        # Before the fix 0.7 jumped to 1.0 on the morph's first frame, and 0.4 was
        # refused: "'A' shows nothing opaque at frame 21 ... make it larger".
        assert isinstance(peaks, dict), peaks
        assert peaks["21"] == pytest.approx(peaks["20"], abs=0.02)
        assert peaks["20"] < 0.8 and peaks["30"] == pytest.approx(1.0, abs=0.02)
