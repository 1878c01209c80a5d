"""The whole Earth Mover's Morphing pipeline: fcm -> flows -> transport -> denoise -> dither."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

import numpy as np
from scipy import ndimage

from . import dither as dither_step
from .boxes import box_around
from .denoise import graph_cut, thresholds_for_area
from .despeckle import despeckle, remove_popups
from .fcm import histogram
from .flows import emd_flows, enclosed_nor
from .inputs import as_alphas, as_mask, check_count, check_pair, check_real
from .progress import STAGES, Progress, Stopwatch
from .result import Flows, MorphResult
from .topology import popup_radius, speck_size
from .transport import Deposits, blend_frame, branches, deposits

# Transport runs on a grid coarse enough that clusters are about this many working
# pixels apart; the blend is then resampled to the canvas. Structure finer than the
# cluster spacing is smoothed away by the fuzzy memberships anyway, so this costs no
# detail and bounds the work by the number of clusters, not by the canvas.
WORK_SPACING = 6.0
# Flows of one cluster whose displacements differ by less than this many cluster
# spacings move together (one branch); beyond it the cluster splits.
BRANCH_RADIUS = 2.0
# A piece born beyond the pop-up reach (core.topology) of the previous frame is a
# pop-up, removed up to POPUP_LIMIT times the smallest feature.
POPUP_LIMIT = 10.0
# Width, in cluster spacings, over which the coherent displacement field is averaged.
MOTION_SMOOTHING = 1.0
# The Potts weight between frames, relative to within a frame. Frames next to an end
# shape are close to it; a full weight would snap them onto it (a held frame).
TEMPORAL_WEIGHT = 0.3
# How far past its frame's threshold the cut moves a voxel it overrules (see below).
EDGE_MARGIN = np.float32(0.05)
# Gaussian width (working pixels) that rounds the edges the cut decided (see below).
EDGE_SMOOTHING = 0.6
# Cuts are repeated, at most AREA_PASSES times, until every frame's area is within
# this fraction of the linear interpolation.
AREA_TOLERANCE = 0.01
AREA_PASSES = 3
# Even pacing changes the speed along the flows by at most PACING_RANGE either way, and
# keeps the first cut where no frame would move by more than PACING_MIN_SHIFT.
PACING_RANGE = 4.0
PACING_MIN_SHIFT = 0.002
PACINGS = ("even", "linear")


@dataclass(frozen=True)
class _Grid:
    """The working grid: the canvas in blocks of factor x factor pixels."""

    factor: int
    shape: tuple[int, int]  # the part of the canvas worked on (H, W)
    spacing: float  # cluster spacing on the canvas, pixels
    origin: tuple[int, int] = (0, 0)  # where that part starts on the canvas

    @property
    def work_spacing(self) -> float:
        """The cluster spacing in working pixels."""
        return self.spacing / self.factor

    def down(self, mask: np.ndarray) -> np.ndarray:
        """Coverage of each block (the area-weighted silhouette)."""
        f = self.factor
        if f == 1:
            return mask.astype(np.float32)
        h, w = mask.shape
        hh, ww = -(-h // f), -(-w // f)
        pad = np.zeros((hh * f, ww * f), np.float32)
        pad[:h, :w] = mask
        return pad.reshape(hh, f, ww, f).mean(axis=(1, 3))

    def up(self, img: np.ndarray) -> np.ndarray:
        """Bilinear resampling of a working frame to the canvas (pixel centres aligned)."""
        if self.factor == 1:
            return img
        out = img
        for axis, n in enumerate(self.shape):
            src = np.clip((np.arange(n) + 0.5) / self.factor - 0.5, 0, img.shape[axis] - 1)
            i0 = np.floor(src).astype(np.intp)
            i1 = np.minimum(i0 + 1, img.shape[axis] - 1)
            f = (src - i0).astype(np.float32)
            a, b = np.take(out, i0, axis=axis), np.take(out, i1, axis=axis)
            f = f[:, None] if axis == 0 else f[None, :]
            out = a + (b - a) * f
        return out

    def flows_to_canvas(self, flows: Flows) -> Flows:
        """The flows with cluster means in canvas pixels instead of working pixels."""
        shift = (self.factor - 1) / 2 + np.asarray(self.origin, np.float64)
        return replace(
            flows,
            source_means=flows.source_means * self.factor + shift,
            target_means=flows.target_means * self.factor + shift,
        )


def _ramp(alpha: float) -> float:
    """How much of the full blend smoothing applies at alpha: 0 at the ends, 1 mid-way.

    Linear near the ends, so the first and last steps away from the exact end shapes
    are as small as the others.
    """
    return float(min(1.0, 4.0 * alpha * (1.0 - alpha)))


def _points(coverage: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centres (y, x) with non-zero coverage, and that coverage."""
    ys, xs = np.nonzero(coverage)
    return np.stack([ys, xs], axis=1).astype(np.float64), coverage[ys, xs].astype(np.float64)


def _blend_volume(
    fwd: Deposits,
    bwd: Deposits,
    times: np.ndarray,
    cov_s: np.ndarray,
    cov_d: np.ndarray,
    sigma: float,
    report: Progress,
    stages: tuple[str, str] = ("flows", "transport"),
) -> np.ndarray:
    """I_blend at every transport time on the working grid, smoothed by sigma ramped over it.

    Progress is reported from the end of the first of `stages` to the end of the second.
    """
    blend = np.empty((len(times), *cov_s.shape), np.float32)
    for i, a in enumerate(times):
        if a == 0.0:
            blend[i] = cov_s
        elif a == 1.0:
            blend[i] = cov_d
        else:
            frame = blend_frame(fwd, bwd, float(a), cov_s.shape)
            if sigma * _ramp(float(a)) > 0:
                # Three sigmas hold all but 0.3 % of the kernel, at 3/4 of the cost of four.
                frame = ndimage.gaussian_filter(
                    frame, sigma * _ramp(float(a)), mode="constant", truncate=3.0
                )
            blend[i] = frame
        lo, hi = STAGES[stages[0]], STAGES[stages[1]]
        report(lo + (hi - lo) * (i + 1) / len(times))
    return blend


def _boundary(masks: np.ndarray) -> np.ndarray:
    """Length of each frame's outline, counted in pixel edges between inside and outside."""
    return (masks[:, 1:] != masks[:, :-1]).sum(axis=(1, 2)) + (
        masks[:, :, 1:] != masks[:, :, :-1]
    ).sum(axis=(1, 2))


def _even_times(labels: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Transport times at which the outline of a first cut moves at an even speed.

    Transport moves mass at constant speed, but the outline does not follow at one:
    where a neck thins and breaks or a hole opens, much changes at once, and the frame
    step across it jumps. How far the outline moves between two frames is the area it
    sweeps over its length; the frames are re-spaced to equal steps of that distance
    between the first and last time, so an event shares its step with less motion.
    A shape that only moves or scales sweeps evenly and keeps its constant speed.
    labels: the first cut, frames in order of `times` (non-decreasing).
    """
    if len(times) < 3 or times[-1] <= times[0]:
        return times
    swept = np.count_nonzero(labels[1:] ^ labels[:-1], axis=(1, 2))
    outline = _boundary(labels)
    moved = swept / np.maximum(0.5 * (outline[1:] + outline[:-1]), 1)
    span = np.diff(times)
    if not moved.any():
        return times
    # Speeds are kept within PACING_RANGE of the mean, so that a still stretch is not
    # skipped and one event does not take every frame.
    mean = moved.sum() / span.sum()
    moved = np.clip(moved, span * mean / PACING_RANGE, span * mean * PACING_RANGE)
    distance = np.r_[0.0, np.cumsum(moved)]
    even = (times - times[0]) / (times[-1] - times[0]) * distance[-1]
    paced = np.interp(even, distance, times)
    paced[[0, -1]] = times[[0, -1]]
    return paced


def _labelling(
    vol: np.ndarray,
    areas: np.ndarray,
    fixed: np.ndarray,
    ends: np.ndarray,
    smoothness: float,
    passes: int = AREA_PASSES,
    aim: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The area-keeping graph-cut labelling of the volume, each frame's threshold, next aim.

    The Potts term trims or fills what the threshold alone would decide (thin parts,
    corners, gaps), so the area after a cut misses the target; further cuts aim past it
    by the miss, and the cut whose worst frame is closest is kept. aim: the areas the
    first cut's thresholds aim at (default: the targets); the aim a further cut would
    use is returned, so a later labelling of a similar volume can start from it.
    """
    aim = areas.copy() if aim is None else aim.copy()
    best = None
    for _ in range(passes):
        thresholds = thresholds_for_area(vol, np.maximum(aim, 1))
        labels = graph_cut(
            vol,
            thresholds,
            fixed,
            ends,
            weight_xy=smoothness,
            weight_t=smoothness * TEMPORAL_WEIGHT,
            band_radius=1,
        )
        miss = (areas - labels.sum(axis=(1, 2)))[~fixed]
        worst = float(np.max(np.abs(miss) / areas[~fixed], initial=0.0))
        if best is None or worst < best[0]:
            best = (worst, labels, thresholds)
        aim[~fixed] += miss
        if worst <= AREA_TOLERANCE:
            break
    return best[1], best[2], aim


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
    min_feature: float = 0.005,
    dither: bool = True,
    seed: int = 0,
    neighbours: int = 4,
    pacing: str = "even",
    progress: Callable[[float], bool | None] | None = None,
    canvas_length: float | None = None,
) -> MorphResult:
    """Morph silhouette `source` into `target` by Earth Mover's Morphing.

    source, target: 2-D masks of one shape (bool, 0/1, 0..1 float or 0..255 uint8).
    frames: number of evenly spaced transition values alpha in [0, 1], or the values.
    clusters: N_c, fuzzy clusters per shape (the floating-bin histogram's bins).
    fuzziness: the FCM fuzzifier m > 1 (2 is the textbook value; smaller is more local).
    nor_weight: lambda_NOR of eq. (5), the cost of crossing the NOR region. Only the NOR
        space that the two shapes enclose together (counters) is charged, so that
        translations and splits, which must cross open space, are not. Lengths are
        divided by the canvas's long side, so the value means the same at every size.
    smoothness: the Potts weight of eq. (11) between 6-neighbour voxels of the graph cut,
        against a data term of at most 1 per voxel; it removes pixel-scale noise.
    blur: Gaussian smoothing of the blend before the cut, in units of the cluster
        spacing sqrt(area / clusters), so it is the same at every resolution. It is
        ramped up from 0 at the end frames so they join their neighbours smoothly.
        Not in the paper: it removes the cluster-scale mottling that the cut alone
        turns into torn edges and pinholes (0 gives the paper's literal blend).
    coherent: move each pixel as a whole where its clusters' flows agree (within
        BRANCH_RADIUS cluster spacings), scattering only clusters whose mass splits.
        Not in the paper: it keeps translated, scaled and bent shapes solid. False
        scatters every cluster along every flow, as the paper does.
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
    canvas_length: the long side of the canvas the masks were cut from (default: theirs),
        which the NOR lengths and the pop-up reach are fractions of.
    progress: called now and then with the fraction of the work done (0 to 1); if it
        returns False the morph stops by raising `CancelledError`. It runs in the calling
        thread, so a UI can run the morph in a worker thread and poll a flag here.
    """
    report = Progress(progress)
    clock = Stopwatch()
    s = as_mask(source, "source")
    d = as_mask(target, "target")
    alphas = as_alphas(frames)
    check_pair(s, d, alphas)
    clusters = check_count(clusters, "clusters", 1)
    fuzziness = check_real(fuzziness, "fuzziness", 1.0, low_open=True)
    nor_weight = check_real(nor_weight, "nor_weight", 0.0)
    smoothness = check_real(smoothness, "smoothness", 0.0)
    blur = check_real(blur, "blur", 0.0)
    min_feature = check_real(min_feature, "min_feature", 0.0, 1.0)
    neighbours = check_count(neighbours, "neighbours", 1)
    seed = check_count(seed, "seed", 0)
    if pacing not in PACINGS:
        raise ValueError(f"pacing must be one of {', '.join(map(repr, PACINGS))}, got {pacing!r}")
    fewest = min(int(s.sum()), int(d.sum()))
    if clusters > fewest:
        raise ValueError(
            f"clusters={clusters} is more than the {fewest} pixels of the smaller "
            f"shape: use at most {fewest} clusters or a larger canvas"
        )

    # Lengths are fractions of the canvas's long side; a morph of a part cut out of a
    # larger canvas is told that canvas's side, so its settings mean the same.
    length = float(canvas_length or max(s.shape))
    spacing = float(np.sqrt(min(s.sum(), d.sum()) / clusters))
    factor = max(1, round(spacing / WORK_SPACING))
    # Everything is computed on the shapes' box: a title is often a small part of its
    # canvas. The margin covers the blend's blur (4 sigma) and the edge smoothing.
    rows, cols = box_around([s, d], 4 * blur * spacing + 3 * factor + 2, factor)
    full_s, full_d = s, d
    s, d = s[rows, cols], d[rows, cols]
    h, w = s.shape
    grid = _Grid(factor, (h, w), spacing, (rows.start, cols.start))
    cov_s, cov_d = grid.down(s), grid.down(d)
    pts_s, wts_s = _points(cov_s)
    pts_d, wts_d = _points(cov_d)
    clock.lap("setup")
    # The two histograms are independent and their k-d tree queries release the GIL.
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = [
            pool.submit(histogram, p, wt, clusters, fuzziness, neighbours, seed)
            for p, wt in ((pts_s, wts_s), (pts_d, wts_d))
        ]
        hist_s, hist_d = (j.result() for j in jobs)
    clock.lap("fcm")
    report(STAGES["fcm"])

    nor = enclosed_nor(cov_s >= 0.5, cov_d >= 0.5)
    flows = emd_flows(
        hist_s.means,
        hist_s.weights,
        hist_d.means,
        hist_d.weights,
        nor,
        nor_weight,
        length / grid.factor,
    )
    clock.lap("flows")
    report(STAGES["flows"])

    radius = BRANCH_RADIUS * grid.work_spacing if coherent else 0.0
    smooth = MOTION_SMOOTHING * grid.work_spacing
    fwd = deposits(
        pts_s,
        wts_s,
        hist_s,
        branches(flows.matrix, hist_s.means, hist_d.means, radius),
        coherent,
        smooth,
        cov_s.shape,
    )
    bwd = deposits(
        pts_d,
        wts_d,
        hist_d,
        branches(flows.matrix.T, hist_d.means, hist_s.means, radius),
        coherent,
        smooth,
        cov_d.shape,
    )
    sigma = blur * grid.work_spacing
    # Frames are cut in order of alpha, so that temporal neighbours are alpha neighbours.
    order = np.argsort(alphas, kind="stable")
    a_sorted = alphas[order]
    fixed = (a_sorted == 0.0) | (a_sorted == 1.0)
    ends = np.where((a_sorted[fixed] == 0.0)[:, None, None], cov_s >= 0.5, cov_d >= 0.5)
    areas = ((1.0 - a_sorted) * s.sum() + a_sorted * d.sum()) / grid.factor**2
    vol = _blend_volume(fwd, bwd, a_sorted, cov_s, cov_d, sigma, report)
    times = a_sorted
    clock.lap("transport")
    aim = None
    if pacing == "even":
        # A first, rough cut shows where the outline jumps; the frames are then moved
        # along the flows to even it out, keeping the areas of their alphas. The first
        # cut's area misses tell the final cut where to aim.
        first, _, aim = _labelling(vol, areas, fixed, ends, smoothness, passes=1)
        times = _even_times(first, a_sorted)
        if np.max(np.abs(times - a_sorted), initial=0.0) > PACING_MIN_SHIFT:
            vol = _blend_volume(
                fwd, bwd, times, cov_s, cov_d, sigma, report, ("transport", "pacing")
            )
        else:
            times = a_sorted
    report(STAGES["pacing"])
    clock.lap("pacing")

    labels, thresholds, _ = _labelling(vol, areas, fixed, ends, smoothness, aim=aim)
    if min_feature > 0:
        smallest = speck_size(s, d, min_feature) / grid.factor**2
        labels = despeckle(labels, fixed, smallest)
        reach = popup_radius(length, grid.factor)
        labels = remove_popups(labels, fixed, reach, POPUP_LIMIT * smallest)
    # Where the cut overruled the threshold, move the blend just across it, so that the
    # edge refined from the blend is the labelling's edge.
    tau = thresholds[:, None, None].astype(np.float32)
    field = np.where(labels, np.maximum(vol, tau + EDGE_MARGIN), np.minimum(vol, tau - EDGE_MARGIN))
    if grid.factor > 1 and EDGE_SMOOTHING > 0:
        # Where the cut overruled the blend, its edge is only known to a working pixel;
        # a little smoothing within each frame rounds that staircase off.
        field = ndimage.gaussian_filter(field, (0, EDGE_SMOOTHING, EDGE_SMOOTHING))
    clock.lap("denoise")
    report(STAGES["denoise"])

    out = np.zeros((len(alphas), *full_s.shape), np.float32)
    for j, i in enumerate(order):
        if fixed[j]:
            out[i] = full_s if a_sorted[j] == 0.0 else full_d
            continue
        # The labelling decided cluster-scale shape on the working grid; its edges are
        # refined to canvas pixels from the (moved) blend.
        up = grid.up(field[j])
        inside = up > thresholds[j]
        frame = dither_step.dither_frame(inside, up, thresholds[j]) if dither else inside
        out[i, rows, cols] = frame
        report(STAGES["denoise"] + (1.0 - STAGES["denoise"]) * (j + 1) / len(order))
    binary = out >= 0.5
    clock.lap("dither")
    timings = clock.total()
    report(1.0)

    def full_blend() -> np.ndarray:
        full = np.zeros((len(alphas), *full_s.shape), np.float32)
        for j, i in enumerate(order):
            a = a_sorted[j]
            if a == 0.0 or a == 1.0:
                full[i] = full_s if a == 0.0 else full_d
            else:
                full[i, rows, cols] = grid.up(vol[j])
        return full

    flows_px = grid.flows_to_canvas(flows)
    return MorphResult(
        frames=out,
        binary=binary,
        blend=full_blend,
        alphas=alphas,
        flows=flows_px,
        timings=timings,
        times=times[np.argsort(order)],
    )
