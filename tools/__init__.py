"""Developer tools around core: quality metrics and their runner, the benchmark, test shapes.

Never shipped with the extension (scripts/build_extension.py stages only what runs in
Blender); they need Pillow and matplotlib's fonts (`make setup`).
"""
