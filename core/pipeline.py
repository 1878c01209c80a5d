"""The whole Earth Mover's Morphing pipeline: grid -> fcm -> flows -> transport -> pacing ->
cut -> refinement, each stage in the module of its step."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from . import shapeblend
from .bridges import join_torn, significant, torn_piece_size
from .counters import carve, counter_cores, matched_counters
from .denoise import area_keeping_cut
from .despeckle import BLINK_LIMIT, clean
from .fcm import histograms
from .flows import emd_flows, enclosed_nor
from .fragments import FRAGMENT_LIMIT
from .grid import points, work_grid
from .inputs import (
    MAX_SIDE,
    as_alphas,
    as_mask,
    check_clusters,
    check_flag,
    check_pair,
    check_settings,
    check_work_grid,
)
from .pacing import PACINGS, pace_evenly
from .progress import STAGES, Progress, Stopwatch
from .refine import CanvasFrames, edge_field
from .result import MorphResult
from .topology import popup_radius, speck_size
from .transport import TRANSPORTS, blend_frame, blend_volume, both_ways

__all__ = ["PACINGS", "TRANSPORTS", "morph"]


def morph(
    source: np.ndarray,
    target: np.ndarray,
    frames: int | Sequence[float] = 24,
    *,
    clusters: int = 200,
    fuzziness: float = 2.0,
    nor_weight: float = 20.0,
    smoothness: float = 0.25,
    blur: float = 0.8,
    coherent: bool = True,
    transport: str = "auto",
    min_feature: float = 0.005,
    dither: bool = True,
    seed: int = 0,
    neighbours: int = 4,
    pacing: str = "even",
    progress: Callable[[float], bool | None] | None = None,
    canvas_length: float | None = None,
    spare_pieces: int = 0,
) -> MorphResult:
    r"""Morph silhouette `source` into `target` by Earth Mover's Morphing.

    Each shape S is summarised by a floating-bin histogram of :math:`N_c` fuzzy clusters
    (means :math:`\mu_j`, weights :math:`w_j`, eq. (2)-(3)); the optimal flows

    .. math::
        f = \arg\min_{f \ge 0} \sum_{j,k} f_{jk} t_{jk}
        \quad \text{s.t.} \quad \sum_k f_{jk} = w^S_j, \ \sum_j f_{jk} = w^D_k

    with the cost :math:`t_{jk}` of eq. (5) (see `core.flows.emd_flows`) move each cluster's
    pixels along straight lines; the blend at transition value :math:`\alpha` is

    .. math:: I_{blend} = (1 - \alpha) I_F(\alpha) + \alpha I_B(1 - \alpha)   \quad (8)

    of the forward-moved source and the backward-moved target. One graph cut over
    :math:`(\alpha, y, x)` (eq. (9)-(11), see `core.denoise.graph_cut`) binarises the
    blend with each frame's area held at :math:`(1 - \alpha)|S| + \alpha|D|`; a frame
    torn into more pieces than the larger end has is joined back along the blend's
    ridges and cut again (`core.bridges`, not in the paper), and the boundary pixels are
    dithered with the blend (eq. (12)). The expensive steps run on a
    working grid of about 6 pixels per cluster spacing; only the last one works in canvas
    pixels, one frame at a time (`MorphResult.frame`).

    Parameters
    ----------
    source, target: 2-D masks of one shape (bool, 0/1, 0..1 float or 0..255 uint8).
    frames: number of evenly spaced transition values alpha in [0, 1], or the values.
    clusters: N_c, fuzzy clusters per shape (the floating-bin histogram's bins).
    fuzziness: the FCM fuzzifier m > 1 (2 is the textbook value; smaller is more local).
    nor_weight: lambda_NOR of eq. (5), the cost of crossing the NOR region, in the flows
        (`MorphResult.flows`, and the pixels' moves where the flows make them). Only the
        NOR space that the two shapes enclose together (counters) is charged, so that
        translations and splits, which must cross open space, are not. Lengths are
        divided by the canvas's long side, so the value means the same at every size.
    smoothness: the Potts weight of eq. (11) per unit of edge length in the graph cut,
        against a data term of at most 1 per voxel; it removes pixel-scale noise.
    blur: Gaussian smoothing of the blend before the cut, in units of the cluster
        spacing sqrt(area / clusters), so it is the same at every resolution. It is
        ramped up from 0 at the end frames so they join their neighbours smoothly.
        Not in the paper: it removes the cluster-scale mottling that the cut alone
        turns into torn edges and pinholes (0 gives the paper's literal blend).
    transport: how the pixels move. "flows": each cluster's pixels move along its EMD
        flows, as the paper does (eq. (5)-(7), with `coherent` and `nor_weight`).
        "monotone" (not in the paper): each shape's pixels move as a whole along a
        monotone map onto the other shape's clusters, the barycentric projection of an
        entropic plan between them (`core.monotone`). Such a map is the gradient of a
        convex function and never folds a shape onto itself, so a shape squeezed into an
        unrelated one does not pile its mass into ridges (the lumps of 8 -> i); holes
        open and pieces part where the map tears. "auto" (default): the flows, unless
        they fold a shape (`core.transport.FOLD_RATIO`), then the map; and where both
        shapes' strokes suit it, one plan between their pixels moves both, and each
        frame is the halves' mean shape instead of eq. (8)'s blend (`core.shapeblend`:
        unrelated letters keep their strokes), unless that tears a stroke or makes a
        hole flicker.
    coherent: where the flows move the pixels, move each pixel as a whole where its
        clusters' flows agree (within BRANCH_RADIUS cluster spacings), scattering only
        clusters whose mass splits. Not in the paper: it keeps translated, scaled and
        bent shapes solid. False scatters every cluster along every flow, as the paper
        does.
    min_feature: pieces and enclosed holes that stay smaller than this fraction of the
        mean end area for their whole life (followed over the frames) are removed from
        the labelling; 0 keeps them. Not in the paper: specks that the cut leaves.
    dither: soften the boundary pixels with the blend (eq. 12).
    seed: fixes the FCM initialisation, so equal inputs give bit-identical output.
    neighbours: K, each pixel's nearest clusters kept in its fuzzy membership.
    pacing: "even" moves the clusters along their flows at the pace that changes the
        silhouette by about equal steps from frame to frame (a neck breaking or a hole
        opening no longer jumps); "linear" moves them at constant speed, alpha being the
        transport time, as in the paper. Either way a frame's area follows its alpha.
    spare_pieces: pieces a frame may have beyond the larger end's before its torn pieces
        are joined back. 0 (default): a leg or a stroke never comes off. With 1, one
        stroke may come apart for a while where the flows part (a Q's tail leaving its
        bowl for the S's spine), where a join can only move from frame to frame (a
        larger step when it does).
    canvas_length: the long side of the canvas the masks were cut from (default: theirs),
        which the NOR lengths and the pop-up reach are fractions of.
    progress: called now and then with the fraction of the work done (0 to 1); if it
        returns False the morph stops by raising `CancelledError`. It runs in the calling
        thread, so a UI can run the morph in a worker thread and poll a flag here.

    Returns
    -------
    MorphResult: `frame(i)` makes frame i at canvas resolution (float32 (H, W), inside
    where >= 0.5); `frames`, `binary` and `blend` build the (T, H, W) stacks on first
    access; `alphas`, `times`, `flows` (cluster means in canvas pixels) and `timings`.
    """
    report, clock = Progress(progress), Stopwatch()
    # A letter's own morph (canvas_length given: core.letters) may run in a frame turned
    # or grown past the title's canvas; its work is bounded by the working grid instead.
    side = None if canvas_length is not None else MAX_SIDE
    s, d = as_mask(source, "source", side), as_mask(target, "target", side)
    alphas = as_alphas(frames)
    check_pair(s, d)
    opt = check_settings(
        clusters, fuzziness, nor_weight, smoothness, blur, min_feature, neighbours, seed,
        pacing, PACINGS, transport, TRANSPORTS,
    )  # fmt: skip
    check_flag(coherent, "coherent")
    check_flag(dither, "dither")
    check_clusters(opt["clusters"], s, d)
    grid = work_grid(s, d, opt["clusters"], opt["blur"])
    check_work_grid(grid.shape, grid.factor, len(alphas))
    # Lengths are fractions of the canvas's long side; a morph of a part cut out of a
    # larger canvas is told that canvas's side, so its settings mean the same.
    length = float(canvas_length or max(s.shape))
    rows, cols = grid.box
    cov_s, cov_d = grid.down(s[rows, cols]), grid.down(d[rows, cols])
    (pts_s, wts_s), (pts_d, wts_d) = points(cov_s), points(cov_d)
    clock.lap("setup")

    hist_s, hist_d = histograms(
        [(pts_s, wts_s), (pts_d, wts_d)],
        opt["clusters"], opt["fuzziness"], opt["neighbours"], opt["seed"],
    )  # fmt: skip
    clock.lap("fcm")
    report(STAGES["fcm"])

    nor = enclosed_nor(cov_s >= 0.5, cov_d >= 0.5)
    flows = emd_flows(
        hist_s.means, hist_s.weights, hist_d.means, hist_d.weights,
        nor, opt["nor_weight"], length / grid.factor,
    )  # fmt: skip
    clock.lap("flows")
    report(STAGES["flows"])

    # Where both shapes' strokes suit it, the frames are the halves' mean shape, so
    # unrelated letters keep their strokes (core.shapeblend); if that breaks a stroke
    # into pieces or opens and shuts a hole, the density blend of eq. (8) is used.
    sigma = opt["blur"] * grid.work_spacing
    source, target = (pts_s, wts_s, hist_s), (pts_d, wts_d, hist_d)
    shaped = transport == "auto" and shapeblend.applies(
        (pts_s, wts_s), (pts_d, wts_d), sigma, cov_s.shape
    )
    # Frames are cut in order of alpha, so that temporal neighbours are alpha neighbours.
    order = np.argsort(alphas, kind="stable")
    a_sorted = alphas[order]
    fixed = (a_sorted == 0.0) | (a_sorted == 1.0)
    ends = np.where((a_sorted[fixed] == 0.0)[:, None, None], cov_s >= 0.5, cov_d >= 0.5)
    areas = ((1.0 - a_sorted) * s.sum() + a_sorted * d.sum()) / grid.factor**2

    # Counters both shapes have are carved out of the blend on the way (core.counters).
    least = torn_piece_size(s, d, opt["min_feature"]) / grid.factor**2
    counters = matched_counters(cov_s >= 0.5, cov_d >= 0.5, least)
    speck = speck_size(s, d, opt["min_feature"]) / grid.factor**2
    reach = popup_radius(length, grid.factor)
    allowed = spare_pieces + max(significant(cov_s >= 0.5, least), significant(cov_d >= 0.5, least))

    def frames_cut(shaped: bool):
        """The labelling, thresholds, volume and times with the shape or the density blend."""
        if shaped:
            fwd, bwd = shapeblend.one_plan(source, target, grid.work_spacing, cov_s.shape)
            frame, blur = shapeblend.blend_frame, sigma * shapeblend.BLUR_SCALE
        else:
            fwd, bwd = both_ways(
                flows, source, target, coherent, grid.work_spacing, cov_s.shape, transport
            )
            frame, blur = blend_frame, sigma

        def volume(times: np.ndarray, first: str, last: str) -> np.ndarray:
            lo, hi = STAGES[first], STAGES[last]
            vol = blend_volume(
                fwd, bwd, times, (cov_s, cov_d), blur,
                lambda done: report(lo + (hi - lo) * done), frame,
            )  # fmt: skip
            return carve(vol, counter_cores(counters, times, cov_s.shape)) if counters else vol

        def cut(
            vol: np.ndarray, keep: np.ndarray = fixed, kept: np.ndarray = ends, **kwargs
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            return area_keeping_cut(vol, areas, keep, kept, opt["smoothness"], **kwargs)

        vol, times, aim = volume(a_sorted, "flows", "transport"), a_sorted, None
        clock.lap("transport")
        if pacing == "even":
            times, vol, aim = pace_evenly(
                vol,
                a_sorted,
                lambda v: cut(v, passes=1)[::2],
                lambda t: volume(t, "transport", "pacing"),
            )
        report(STAGES["pacing"])
        clock.lap("pacing")

        def labelling(vol: np.ndarray, keep: np.ndarray, kept: np.ndarray):
            labels, thresholds, _ = cut(vol, keep, kept, aim=aim)
            return (clean(labels, keep, speck, reach) if speck > 0 else labels), thresholds

        labels, thresholds = labelling(vol, fixed, ends)
        # Strokes torn into pieces mid-way are joined back along the blend's ridges.
        blink = BLINK_LIMIT * speck
        labels, thresholds, vol = join_torn(
            labels, thresholds, vol, fixed, allowed, least, labelling, blink, spare_pieces,
            counter_cores(counters, times, cov_s.shape) if counters else None,
            FRAGMENT_LIMIT * speck,
        )  # fmt: skip
        return labels, thresholds, vol, times

    labels, thresholds, vol, times = frames_cut(shaped)
    if shaped and not shapeblend.keeps_topology(
        labels, (cov_s >= 0.5, cov_d >= 0.5), least, allowed
    ):
        labels, thresholds, vol, times = frames_cut(False)
    field = edge_field(vol, labels, thresholds, grid.factor)
    clock.lap("denoise")
    report(1.0)

    canvas = CanvasFrames(grid, (s, d), order, alphas, field, vol, thresholds, dither)
    return MorphResult(
        frames=canvas,
        binary=None,
        blend=None,
        alphas=alphas,
        flows=grid.flows_to_canvas(flows),
        timings=clock.total(),
        times=times[np.argsort(order)],
    )
