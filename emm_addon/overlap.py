"""Where a sequencer transition between two strips lies in time (no bpy).

Frame ranges are half-open, [start, end), as Blender's frame_final_start/_end.
"""

from __future__ import annotations

from dataclasses import dataclass

from .options import MAX_LENGTH, MIN_LENGTH


class SpanError(Exception):
    """The two strips cannot be joined by a transition; the message says why."""


@dataclass(frozen=True)
class Span:
    """The transition's frames and the frame of each strip that the morph starts and ends on."""

    start: int
    end: int  # exclusive
    first_frame: int  # frame of the first strip to take the source silhouette from
    second_frame: int  # frame of the second strip to take the target silhouette from
    overlapping: bool  # True: the overlap decides the length; False: the length setting

    @property
    def length(self) -> int:
        """Frames in the transition."""
        return self.end - self.start


def span(
    first: tuple[int, int],
    second: tuple[int, int],
    length: int,
    names: tuple[str, str] = ("first", "second"),
) -> Span:
    """The transition from strip `first` to the later-starting `second` ((start, end) each).

    Overlapping strips morph across their overlap. Strips that touch or leave a gap
    morph across `length` frames centred on the cut (the gap included), so neither strip
    has to be trimmed: each is only hidden where the transition covers it.
    """
    (fs, fe), (ss, se) = first, second
    a, b = names
    if ss < fs:
        raise SpanError(f"the strip {b!r} must start after {a!r}")
    o_start, o_end = ss, min(fe, se)
    if o_end > o_start:
        if o_end - o_start < MIN_LENGTH:
            raise SpanError(
                f"{a!r} and {b!r} overlap by only 1 frame; overlap them by at least "
                f"{MIN_LENGTH} frames or let them touch and set the length"
            )
        if o_end - o_start > MAX_LENGTH:
            raise SpanError(
                f"{a!r} and {b!r} overlap by {o_end - o_start} frames, more than the "
                f"{MAX_LENGTH} a transition may last"
            )
        return Span(o_start, o_end, o_start, o_end - 1, True)
    if not MIN_LENGTH <= length <= MAX_LENGTH:
        raise SpanError(
            f"the length must be between {MIN_LENGTH} and {MAX_LENGTH} frames, got {length}"
        )
    gap = ss - fe
    if gap > length:
        raise SpanError(
            f"there are {gap} empty frames between {a!r} and {b!r}, more than the "
            f"{length}-frame transition can bridge; move them closer or raise the length"
        )
    # The frames the transition takes beyond the gap, split between the two strips.
    extra = length - gap
    start = fe - extra // 2
    end = start + length
    if start < fs:
        raise SpanError(
            f"the {length}-frame transition needs {fe - start} frames of {a!r} but it is only "
            f"{fe - fs} frames long; shorten the transition or lengthen the strip"
        )
    if end > se:
        raise SpanError(
            f"the {length}-frame transition needs {end - ss} frames of {b!r} but it is only "
            f"{se - ss} frames long; shorten the transition or lengthen the strip"
        )
    return Span(start, end, min(start, fe - 1), max(end - 1, ss), False)
