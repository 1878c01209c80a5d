"""The add-on is imported as Blender imports the extension: the repository is one package.

``emm_addon`` imports ``core`` relatively (``from ..core import ...``), as it must inside
the extension, where ``core`` is bundled beside it. So the bpy-free add-on tests import
``emm_src.emm_addon`` (the repository loaded as the package ``emm_src``, as
``tests/blender/bscene.py`` does in Blender), never a top-level ``emm_addon``.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _import_repository(name: str = "emm_src") -> None:
    """Import the repository as package `name` (its __init__ imports no bpy)."""
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            name, REPO / "__init__.py", submodule_search_locations=[str(REPO)]
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)


_import_repository()
