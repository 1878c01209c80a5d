"""The outside review set: pairs in fonts and shapes the test set does not hold.

Words of unequal length and case in six URW fonts (a script, an italic, a narrow bold, a
geometric sans, a Century and a Bookman), Liberation and Noto; digits that keep some;
script letters; symbols of several pieces; kept and carried letters (an anagram whose
four letters all meet); drawn silhouettes with thin parts. Words are laid on a 16 : 9
canvas (`size` wide), one part per letter as a title gives them; shapes on a square.

It is for looking, not a gate: `python -m tools.quality --review --out out/review` prints
every metric and writes the sheets, and exits 0 whatever bounds break. The fonts come from
Debian's packages fonts-urw-base35, fonts-liberation2 and fonts-noto-core (dev-only).
"""

from __future__ import annotations

from . import drawings as dr
from .samples import Pair, Size, _shape, _word_pair

# name: (source, target, font, alignment); "left" keeps shared leading letters in place.
WORDS = {
    "ocean-SKY": ("Ocean", "SKY", "palatino-italic", "centre"),
    "love-hope-script": ("Love", "Hope", "script", "centre"),
    "NEWS-Sports": ("NEWS", "Sports", "narrow-bold", "centre"),
    "gothic-ART": ("Gothic", "ART", "gothic", "centre"),
    "quick-BROWN": ("quick", "BROWN", "century", "centre"),
    "bold-type": ("Bold", "type", "bookman", "centre"),
    "Title-End": ("Title", "End", "liberation-serif", "centre"),
    "sale-SALE": ("sale", "SALE", "noto-sans", "centre"),
    "1999-2000": ("1999", "2000", "century", "left"),
    "0959-1000": ("09:59", "10:00", "liberation-sans", "left"),
    "24pc-100pc": ("24%", "100%", "gothic", "left"),
    "a-g-script": ("a", "g", "script", "centre"),
    "B-e-script": ("B", "e", "script", "centre"),
    "excl-quest": ("!", "?", "noto-serif", "centre"),
    "semi-colon-noto": (";", ":", "noto-sans", "centre"),
    "heart-star": ("\u2665", "\u2605", "noto-symbols", "centre"),
    "star-check": ("\u2605", "\u2713", "noto-symbols", "centre"),
    "umlaut-eszett": ("\u00dc", "\u00df", "noto-serif", "centre"),
    "Help-Hello": ("Help", "Hello", "palatino-italic", "left"),
    "cat-cart": ("cat", "cart", "bookman", "centre"),
    "STAR-RATS": ("STAR", "RATS", "narrow-bold", "centre"),
    # A word kept while the one before it goes (a copy of its E in that word), and one
    # letter into a word that has it (the outside review of the pairing).
    "THE-END": ("THE END", "END", "liberation-sans", "centre"),
    "X-MAX": ("X", "MAX", "noto-sans", "centre"),
}


def _wide(size: Size) -> tuple[int, int]:
    """A 16 : 9 canvas `size` wide (or the (H, W) given)."""
    h, w = _shape(size)
    return (h, w) if h != w else (max(2, round(w * 9 / 16)), w)


def _on_wide(pair: Pair) -> Pair:
    labels = pair.labels
    return Pair(
        pair.name,
        pair.description,
        pair.build,
        needs_fonts=True,
        labels=lambda size: labels(_wide(size)),
    )


def pairs() -> dict[str, Pair]:
    """The outside review set, in a stable order: name -> Pair."""
    items = [_on_wide(_word_pair(n, a, b, font, align)) for n, (a, b, font, align) in WORDS.items()]
    items += [
        Pair("bird-fly", "bird standing -> flying", lambda s: (dr.bird(s), dr.bird(s, "fly"))),
        Pair(
            "wave-down",
            "person waving -> arms down",
            lambda s: (dr.person(s), dr.person(s, "down")),
        ),
        Pair("bicycle-glasses", "bicycle -> glasses", lambda s: (dr.bicycle(s), dr.glasses(s))),
    ]
    return {p.name: p for p in items}
