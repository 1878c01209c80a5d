"""Blender loads the extension from the __init__.py beside blender_manifest.toml: forward it."""

from .emm_addon import register, unregister

__all__ = ["register", "unregister"]
