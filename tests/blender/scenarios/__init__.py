"""Scenario scripts run in a fresh Blender process each (see conftest.BlenderRun)."""
