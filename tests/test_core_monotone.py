"""The monotone transport (core.monotone): pixels move along a map that never folds them."""

import numpy as np
import pytest

import core
from core import monotone, pipeline, transport
from tools import metrics as q
from tools.samples import pairs


def test_the_map_is_the_gradient_of_a_convex_function():
    # Monotone: <T(x) - T(y), x - y> >= 0 for every pair, which is what keeps two pixels
    # from crossing on their way. One point per pooled block, so the map is exact there.
    rng = np.random.default_rng(1)
    yy, xx = np.mgrid[0:80:2, 0:80:2]
    keep = (yy - 40) ** 2 + (xx - 40) ** 2 < 35**2
    points = np.stack([yy[keep], xx[keep]], 1).astype(float)
    mass = rng.uniform(0.5, 1.0, len(points))
    own = (points[rng.choice(len(points), 40, replace=False)], np.full(40, 1.0))
    # Unrelated atoms: a thin column far to the right, unevenly weighted.
    atoms = (
        np.stack([rng.uniform(0, 80, 30), rng.uniform(150, 156, 30)], 1),
        rng.uniform(1, 3, 30),
    )
    image = points + monotone.moves(points, mass, own, atoms, 6.0)
    dx = points[:, None, :] - points[None, :, :]
    dt = image[:, None, :] - image[None, :, :]
    assert ((dx * dt).sum(-1) >= -1e-9).all()
    # And it is a transport onto the atoms, not a collapse onto one: it spreads the disk
    # over the column's whole height.
    assert np.ptp(image[:, 0]) > 0.6 * np.ptp(atoms[0][:, 0])


def _forward_peak(monkeypatch, name: str, transport_name: str) -> float:
    """The most mass on one pixel of the source moved half-way (the forward morph)."""
    seen = {}
    both_ways = pipeline.both_ways

    def spy(*args, **kwargs):
        seen["moved"] = out = both_ways(*args, **kwargs)
        seen["shape"] = args[5]
        return out

    monkeypatch.setattr(pipeline, "both_ways", spy)
    s, d = pairs()[name].masks(256)
    core.morph(s, d, 3, pairing="whole", transport=transport_name)
    h, w = seen["shape"]
    index, weight = transport._bilinear(seen["moved"][0], 0.5, 1.0, (h, w))
    return float(np.bincount(index, weight, minlength=h * w).max())


def test_a_shape_squeezed_into_an_unrelated_one_piles_up_no_ridges(monkeypatch):
    # An 8 moved half-way into an i: the cluster flows fold it and pile up to 14 pixels'
    # worth of mass on one pixel (the ridges the cut takes for strokes); the monotone map
    # squeezes it evenly, a little under twice the coverage (the i is smaller).
    flows = _forward_peak(monkeypatch, "8-i", "flows")
    moved = _forward_peak(monkeypatch, "8-i", "monotone")
    assert moved < 2.5 < 5.0 < flows


def test_unrelated_symbols_morph_with_smoother_outlines():
    # ÷ -> @: the flows' ridges make ragged outlines mid-way (wobble 2.6); the monotone
    # map's moving strokes stay smooth (1.7).
    p = pairs()["divide-at"]
    s, d = p.masks(256)
    ps, pd = p.parts(256)
    wob = {}
    for name in ("flows", "monotone"):
        m = core.morph(s, d, 24, source_parts=ps, target_parts=pd, transport=name)
        wob[name] = q.wobble(m.frames, m.alphas, s, d)
    assert wob["monotone"] < 2.0 < wob["flows"]


@pytest.mark.parametrize("name", ["disk-annulus", "disk-3holes", "A-B", "8-i"])
def test_the_pipelines_promises_hold(name):
    # Exact ends and the linear area; a hole opening in a disk tears it where the
    # destination's holes are, so they open together and stay.
    p = pairs()[name]
    s, d = p.masks(256)
    m = core.morph(s, d, 12, pairing="whole", transport="monotone")
    assert np.array_equal(m.binary[0], s) and np.array_equal(m.binary[-1], d)
    assert q.area_error(m.binary, m.alphas, s, d) <= 0.05
    if name.startswith("disk"):
        least = 0.002 * 0.5 * (s.sum() + d.sum())
        counts = q.hole_counts(m.binary, least)
        assert np.all(np.diff(counts) >= 0) and counts[-2] == counts[-1]


def test_auto_takes_the_map_only_where_the_flows_fold(monkeypatch):
    # 8 -> i folds under the flows (their half-way peak is 8 x the map's); a disk
    # splitting in two does not, and keeps the flows, which hold its area better.
    chosen = {}
    both_ways = pipeline.both_ways

    def spy(*args, **kwargs):
        out = both_ways(*args, **kwargs)
        flows = both_ways(*args[:6], "flows")
        chosen["flows"] = all(
            np.array_equal(a.dx, f.dx) and np.array_equal(a.weight, f.weight)
            for a, f in zip(out, flows, strict=True)
        )
        return out

    monkeypatch.setattr(pipeline, "both_ways", spy)
    picked = {}
    for name in ("8-i", "disk-split"):
        s, d = pairs()[name].masks(256)
        core.morph(s, d, 3, pairing="whole")
        picked[name] = "flows" if chosen["flows"] else "monotone"
    assert picked == {"8-i": "monotone", "disk-split": "flows"}
