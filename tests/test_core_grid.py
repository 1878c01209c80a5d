"""The working grid: coarse enough everywhere, so a smaller canvas is never the dearer one."""

import numpy as np
import pytest

from core.grid import MAX_WORK_SPACING, work_grid
from tools.bench import title_pair
from tools.samples import pairs


def cells(source: np.ndarray, target: np.ndarray) -> int:
    """Working pixels per frame: what the transport, pacing and the cut cost grows with."""
    g = work_grid(source, target, 200, 0.8)
    assert g.work_spacing <= MAX_WORK_SPACING
    return -(-g.shape[0] // g.factor) * -(-g.shape[1] // g.factor)


@pytest.mark.parametrize("name", ["disk-annulus", "disk-2holes", "3-8", "A-B"])
def test_half_the_canvas_never_has_more_working_pixels(name):
    # round(spacing / 6) alone kept these at 256 px on a working grid finer than at 512.
    pair = pairs()[name]
    small, large = cells(*pair.masks(256)), cells(*pair.masks(512))
    assert small <= large, (small, large)


def test_the_middle_title_size_is_no_dearer_than_twice_its_size():
    # The case of the issue: 512 x 288 worked on the whole box, 1024 x 576 on a 3x grid.
    assert cells(*title_pair(512, 288)) <= cells(*title_pair(1024, 576))
