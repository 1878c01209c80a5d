"""The working grid: never finer than a coarser grid leaves, so no middle size is slow."""

import numpy as np

from core.grid import WORK_SPACING, work_grid


def _disk(n: int) -> np.ndarray:
    yy, xx = np.mgrid[:n, :n]
    return (yy - n / 2) ** 2 + (xx - n / 2) ** 2 < (0.35 * n) ** 2


def test_clusters_are_never_more_than_the_cap_apart_on_the_working_grid():
    # One disk drawn at canvas sides whose cluster spacing sweeps 3 to 40 pixels: round()
    # alone kept the canvas as the working grid up to 9 pixels per spacing.
    spacings = []
    for n in range(48, 640, 7):
        disk = _disk(n)
        grid = work_grid(disk, disk, 200, 0.8)
        spacings.append(grid.spacing)
        assert grid.work_spacing <= 7.5 + 1e-9, (n, grid.spacing, grid.factor)
        # Where round(spacing / 6) already coarsens, the cap changes nothing.
        assert grid.factor >= round(grid.spacing / WORK_SPACING)
    assert min(spacings) < 7.5 < 9.0 < max(spacings)


def test_half_a_canvas_never_has_much_more_working_pixels_than_the_whole():
    # Integer factors leave some jump: the half canvas at 7.5 px per spacing (factor 2)
    # against the whole at 6 (factor 5) has 1.56 x its cells. Without the cap a title at
    # 8.9 px (factor 1) had 2.25 x the cells of itself at twice the size (factor 3).
    for n in range(60, 400, 3):
        small, large = _disk(n), _disk(2 * n)
        a = work_grid(small, small, 200, 0.8)
        b = work_grid(large, large, 200, 0.8)
        cells = lambda g: np.prod(np.ceil(np.divide(g.shape, g.factor)))  # noqa: E731
        assert cells(a) <= 1.6 * cells(b), (n, a.factor, b.factor)
