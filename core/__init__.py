"""Earth Mover's Morphing: topology-free shape morphing by cluster-based EMD flows.

A Blender-free library (numpy, scipy, POT, PyMaxflow). ``morph`` implements
Makihara & Yagi, "Earth Mover's Morphing" (ACCV 2010), letter by letter: ``parts``
finds a silhouette's letters, each group of letters morphs on its own and moves by its
own similarity. ``sdf_morph`` is the signed-distance baseline it is compared with.
"""

from .letters import morph
from .pairing import PAIRINGS
from .parts import parts
from .pipeline import PACINGS, TRANSPORTS
from .progress import CancelledError
from .result import Flows, MorphResult
from .sdf import sdf_morph

__all__ = [
    "PACINGS",
    "PAIRINGS",
    "TRANSPORTS",
    "CancelledError",
    "Flows",
    "MorphResult",
    "morph",
    "parts",
    "sdf_morph",
]
__version__ = "0.1.0"
