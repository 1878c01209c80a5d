"""Earth Mover's Morphing: topology-free shape morphing by cluster-based EMD flows.

A Blender-free library (numpy, scipy, POT, PyMaxflow). ``morph`` implements
Makihara & Yagi, "Earth Mover's Morphing" (ACCV 2010); ``sdf_morph`` is the
signed-distance baseline it is compared with.
"""

from .pipeline import PACINGS, morph
from .progress import CancelledError
from .result import Flows, MorphResult
from .sdf import sdf_morph

__all__ = ["PACINGS", "CancelledError", "Flows", "MorphResult", "morph", "sdf_morph"]
__version__ = "0.1.0"
