"""The add-on's Blender-free helpers (easing, raster, folders), imported without bpy."""

from __future__ import annotations

import tempfile

import numpy as np
import pytest

# The bpy-free helpers import without Blender (emm_addon's __init__ imports bpy lazily;
# conftest.py imports the repository as the package emm_src, as Blender does).
from emm_src.emm_addon import easing, folders, owner, raster


@pytest.mark.parametrize("kind", easing.EASINGS)
def test_easing_ends_and_monotonic(kind):
    a = easing.alphas(12, kind)
    assert a[0] == 0.0 and a[-1] == 1.0
    assert (np.diff(a) >= 0).all() and len(a) == 12


def test_easing_shapes():
    lin, ein, eout = (easing.alphas(11, k) for k in ("LINEAR", "EASE_IN", "EASE_OUT"))
    assert np.allclose(lin, np.linspace(0, 1, 11))
    assert ein[5] < 0.5 < eout[5]
    assert abs(easing.alphas(11, "EASE_IN_OUT")[5] - 0.5) < 1e-9
    with pytest.raises(ValueError, match="at least 2 frames"):
        easing.alphas(1)
    with pytest.raises(ValueError, match="unknown easing"):
        easing.alphas(5, "WOBBLE")


def test_raster_square_fills_its_pixels():
    origin = np.zeros(3)
    u, v = raster.plane_basis(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    # Two triangles of the square [0, 1] x [0, 1], and a triangle elsewhere to widen the canvas.
    square = np.array([[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]], float)
    far = np.array([[[3, 0, 0], [4, 0, 0], [3, 1, 0]]], float)
    flat_sq, flat_far = raster.project(square, origin, u, v), raster.project(far, origin, u, v)
    canvas = raster.fit_canvas([flat_sq, flat_far], origin, u, v, long_side=100, margin=0.0)
    assert (canvas.width, canvas.height) == (100, 25)
    mask = raster.rasterize(flat_sq, canvas)
    assert mask.sum() == 25 * 25
    assert mask[:, :25].all() and not mask[:, 25:].any()
    # Row 0 is the top: the far triangle's right angle is at the bottom left.
    tri = raster.rasterize(flat_far, canvas)
    assert tri[-1, 76] and not tri[0, 99]
    assert abs(raster.projected_area(flat_sq) - 1.0) < 1e-12


def test_raster_projection_along_normal():
    normal = np.array([0.0, 0.0, 1.0])
    tris = np.array([[[0, 0, 5], [1, 0, 5], [0, 1, 5]]], float)
    u, v = raster.plane_basis(normal, np.array([1.0, 0.0, 0.2]))
    assert np.allclose(u, [1, 0, 0]) and np.allclose(v, [0, 1, 0])
    flat = raster.project(tris, np.zeros(3), u, v)
    assert np.allclose(flat[0], [[0, 0], [1, 0], [0, 1]])
    # Front and back faces point opposite ways; the dominant normal still is +-Z.
    both = np.concatenate([tris, tris[:, ::-1]])
    assert abs(abs(raster.dominant_normal(both)[2]) - 1) < 1e-12
    assert raster.dominant_normal(np.zeros((1, 3, 3))) is None


def prism(w: float, h: float, depth: float) -> np.ndarray:
    """Triangles of a w x h rectangle in the XY plane extruded to +-depth/2 along Z."""
    x, y, z = w / 2, h / 2, depth / 2
    c = np.array([[a, b, s] for s in (-z, z) for a, b in ((-x, -y), (x, -y), (x, y), (-x, y))])
    quads = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    return np.array([c[[q[0], q[i], q[i + 1]]] for q in quads for i in (1, 2)], float)


def test_an_extruded_mesh_lies_in_the_plane_of_its_own_z_axis():
    # A stroke extruded ten times deeper than wide: its side walls hold 92 % of the area,
    # and the two long ones face one way (the old choice: "90 degrees apart").
    bar = prism(1.0, 0.1, 1.0)
    z = np.array([0.0, 0.0, 1.0])
    assert np.allclose(raster.dominant_normal(bar, z), z)
    assert abs(raster.dominant_normal(bar)[2]) < 1e-9  # without the hint: a side wall
    # A cube: three directions tie, the object's own Z wins.
    assert np.allclose(raster.dominant_normal(prism(1, 1, 1), z), z)
    # A sheet standing upright in its object (modelled so): its own face, not the hint.
    sheet = prism(1.0, 1.0, 0.0)[:2][:, :, [0, 2, 1]]
    assert abs(abs(raster.dominant_normal(sheet, z)[1]) - 1) < 1e-9


def test_swap_in_replaces_atomically(tmp_path):
    final = tmp_path / "emm" / "T"
    first = folders.staging_dir(final)
    (first / "a.png").write_bytes(b"1")
    folders.swap_in(first, final)
    second = folders.staging_dir(final)
    (second / "b.png").write_bytes(b"2")
    folders.swap_in(second, final)
    assert sorted(p.name for p in final.iterdir()) == ["b.png"]
    assert sorted(p.name for p in final.parent.iterdir()) == ["T"]
    with pytest.raises(folders.FolderError, match="does not exist"):
        folders.staging_dir(tmp_path / "no" / "such" / "x")


def test_only_the_addons_own_temporary_frame_folders_are_discarded(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    made = folders.temp_folder("T")
    assert made.parent.parent == tmp_path and folders.is_temp(made)
    made.mkdir(parents=True)
    (made / "emm_0001.png").write_bytes(b"1")
    assert folders.discard_temp(made) and not made.parent.exists()
    # Frames the add-on did not make there, or a file of someone's beside them, stay.
    lookalike = tmp_path / "emm-unsaved-nothex!" / "T"
    mine = folders.temp_folder("T")
    for folder in (lookalike, mine):
        folder.mkdir(parents=True)
        (folder / "emm_0001.png").write_bytes(b"1")
    (mine / "notes.txt").write_text("mine")
    assert not folders.is_temp(lookalike) and not folders.is_temp(tmp_path / "emm" / "T")
    assert not folders.discard_temp(lookalike) and not folders.discard_temp(mine)
    assert (lookalike / "emm_0001.png").exists() and (mine / "notes.txt").exists()


def test_raster_many_small_triangles_fill_like_one_square():
    # A unit square cut into 2 x 40 x 40 small triangles (the batched path) ...
    n = 40
    g = np.linspace(0.0, 1.0, n + 1)
    tris = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = (g[i], g[j]), (g[i + 1], g[j]), (g[i + 1], g[j + 1]), (g[i], g[j + 1])
            tris += [[a, b, c], [a, c, d]]
    small = np.array(tris, float)
    big = np.array([[[0, 0], [1, 0], [1, 1]], [[0, 0], [1, 1], [0, 1]]], float)
    u, v = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    canvas = raster.fit_canvas([big], np.zeros(3), u, v, long_side=97, margin=0.1)
    # ... covers exactly the pixels the two big triangles (the per-triangle path) cover.
    assert (x1 := raster.rasterize(small, canvas)).sum() > 0.6 * canvas.width * canvas.height
    assert (x1 == raster.rasterize(big, canvas)).all()


def test_a_stamped_frame_names_its_blend_and_keeps_its_pixels(tmp_path):
    from PIL import Image

    png = tmp_path / "emm_0001.png"
    pixels = np.random.default_rng(0).integers(0, 255, (6, 9, 4), dtype=np.uint8)
    Image.fromarray(pixels).save(png)
    assert owner.read(png) == ""
    blend = str(tmp_path / "Shot ü 1.blend")
    owner.stamp(png, blend)
    assert owner.read(png) == blend
    with Image.open(png) as img:
        img.load()  # checks every chunk's CRC
        assert (np.asarray(img) == pixels).all()
    (tmp_path / "text.png").write_text("not a png")
    assert owner.read(tmp_path / "text.png") == "" and owner.read(tmp_path / "none.png") == ""
    with pytest.raises(ValueError, match="not a PNG"):
        owner.stamp(tmp_path / "text.png", blend)


def test_a_frame_records_the_other_files_that_read_it(tmp_path):
    from PIL import Image

    png = tmp_path / "emm_0001.png"
    pixels = np.random.default_rng(1).integers(0, 255, (5, 7, 4), dtype=np.uint8)
    Image.fromarray(pixels).save(png)
    owner.stamp(png, str(tmp_path / "shot.blend"))
    assert not owner.add_user(png, str(tmp_path / "shot.blend"))  # its owner is no user
    assert owner.add_user(png, str(tmp_path / "versions" / "v2.blend"))
    assert not owner.add_user(png, str(tmp_path / "versions" / "v2.blend"))  # once only
    assert owner.add_user(png, str(tmp_path / "v3.blend"))
    assert sorted(owner.users(png)) == [
        str(tmp_path / "v3.blend"),
        str(tmp_path / "versions" / "v2.blend"),
    ]
    assert owner.read(png) == str(tmp_path / "shot.blend")
    with Image.open(png) as img:
        img.load()
        assert (np.asarray(img) == pixels).all()


@pytest.mark.parametrize(
    "name, clean",
    [
        ("Café_to_Straße", "Café_to_Straße"),  # bpy.path.clean_name: Caf__to_Stra_e
        ("Tïtle 1", "Tïtle_1"),
        ("日本_to_Ελλάδα", "日本_to_Ελλάδα"),
        ("../up/and.away", "___up_and_away"),
        ("a:b*c?", "a_b_c_"),
    ],
)
def test_names_keep_letters_of_any_script_and_lose_path_characters(name, clean):
    assert folders.clean_name(name) == clean


def test_outlines_shrink_by_a_turned_ellipse_as_an_erosion_does():
    from emm_src.core import outline
    from emm_src.emm_addon import inset

    # A sheared title's bevel grows its outline by an ellipse turned off the canvas's axes.
    yy, xx = np.mgrid[0:80, 0:100] + 0.5
    box = (abs(xx - 50) < 30) & (abs(yy - 40) < 25)
    ellipse = np.array([[6.0, 3.0], [3.0, 3.0]])
    got = outline.fill(inset.outlines(box.astype(float), ellipse), box.shape)
    # Pixel centres whose ellipse around them lies inside the box.
    t = np.linspace(0, 2 * np.pi, 256)
    kept = np.ones_like(box)
    for dx, dy in (ellipse @ np.stack([np.cos(t), np.sin(t)])).T:
        kept &= (abs(xx + dx - 50) < 30) & (abs(yy + dy - 40) < 25)
    assert kept.sum() > 1000 and (got != kept).sum() <= 0.01 * kept.sum()
    # Unturned, it is core's own elliptic inset.
    plain = inset.outlines(box.astype(float), np.diag([6.0, 3.0]))
    assert all(
        np.array_equal(a, b)
        for a, b in zip(plain, outline.outlines(box.astype(float), inset=(3.0, 6.0)), strict=True)
    )
