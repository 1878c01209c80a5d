"""`python -m core` in a subprocess, on PNGs written by the test."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from core import outline
from tools import samples

Image = pytest.importorskip("PIL.Image")

ROOT = Path(__file__).resolve().parents[1]
N = 48


def cli(*args: str | Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "core", *map(str, args)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


def write(path: Path, mask: np.ndarray, *, dark_on_light: bool = False) -> Path:
    grey = (mask ^ dark_on_light).astype(np.uint8) * 255
    Image.fromarray(grey).save(path)
    return path


def read(path: Path) -> np.ndarray:
    with Image.open(path) as img:
        return np.asarray(img).copy()


@pytest.fixture(scope="module")
def shapes():
    return samples.disk(N, 0.3), samples.annulus(N, 0.3, 0.13)


@pytest.fixture
def pngs(tmp_path, shapes):
    return write(tmp_path / "src.png", shapes[0]), write(tmp_path / "dst.png", shapes[1])


def assert_error(result: subprocess.CompletedProcess, *words: str) -> None:
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word in lines[0]


def test_writes_grey_frames_and_a_sheet(tmp_path, pngs, shapes):
    out, sheet = tmp_path / "frames", tmp_path / "sheets" / "sheet.png"
    r = cli(*pngs, "-o", out, "--frames", "6", "--sheet", sheet, "--clusters", "40")
    assert r.returncode == 0, r.stderr
    assert "wrote 6 frames" in r.stdout
    files = sorted(out.iterdir())
    assert [f.name for f in files] == [f"frame_{i:04d}.png" for i in range(1, 7)]
    for f in files:
        with Image.open(f) as img:
            assert img.mode == "L" and img.size == (N, N)
    assert np.array_equal(read(files[0]), shapes[0] * np.uint8(255))
    assert np.array_equal(read(files[-1]), shapes[1] * np.uint8(255))
    assert sheet.is_file() and read(sheet).shape[1] > 6 * N


def test_rgba_frames_carry_coverage_in_alpha(tmp_path, pngs, shapes):
    out = tmp_path / "rgba"
    # Frames of a longer earlier run must not stay behind in the sequence.
    out.mkdir()
    (out / "frame_0009.png").write_bytes(b"old")
    (out / "notes.txt").write_text("keep me")
    r = cli(*pngs, "-o", out, "--frames", "4", "--rgba", "--sdf")
    assert r.returncode == 0, r.stderr
    assert sorted(f.name for f in out.glob("frame_*.png")) == [
        f"frame_{i:04d}.png" for i in range(1, 5)
    ]
    assert (out / "notes.txt").is_file()
    first, last = read(out / "frame_0001.png"), read(out / "frame_0004.png")
    assert first.shape == (N, N, 4) and (first[..., :3] == 255).all()
    assert np.array_equal(first[..., 3], shapes[0] * np.uint8(255))
    assert np.array_equal(last[..., 3], shapes[1] * np.uint8(255))


def test_svg_writes_each_frames_outlines_beside_its_png(tmp_path, pngs, shapes):
    out = tmp_path / "svg"
    out.mkdir()
    (out / "frame_0009.svg").write_text("<svg/>")  # from a longer earlier run
    r = cli(*pngs, "-o", out, "--frames", "5", "--svg", "--clusters", "40")
    assert r.returncode == 0, r.stderr
    assert "wrote 5 frames and SVGs" in r.stdout
    names = [f"frame_{i:04d}" for i in range(1, 6)]
    assert sorted(f.name for f in out.glob("*.svg")) == [n + ".svg" for n in names]
    assert sorted(f.name for f in out.glob("*.png")) == [n + ".png" for n in names]
    ns = {"svg": "http://www.w3.org/2000/svg"}
    for i, name in enumerate(names):
        root = ET.parse(out / f"{name}.svg").getroot()
        (path,) = root.findall("svg:path", ns)
        assert path.get("fill-rule") == "evenodd" and root.get("viewBox") == f"0 0 {N} {N}"
        subpaths = re.findall(r"M([^MZ]*)Z", path.get("d"))
        rings = [np.array(p.split(), float).reshape(-1, 2) for p in subpaths]
        filled = outline.fill(rings, (N, N))
        labels = read(out / f"{name}.png") >= 128
        assert (filled & labels).sum() >= 0.99 * (filled | labels).sum(), name
        if i == len(names) - 1:  # the annulus: an outline and a hole running the other way
            assert sorted(outline.signed_area(r) > 0 for r in rings) == [False, True]
            assert np.array_equal(filled, shapes[1])


def test_alpha_channel_wins_over_colour(tmp_path, shapes):
    src, dst = shapes
    rgba = np.zeros((N, N, 4), np.uint8)
    rgba[..., :3] = np.random.default_rng(0).integers(0, 256, (N, N, 3))  # noise colour
    rgba[..., 3] = src * np.uint8(255)
    Image.fromarray(rgba).save(tmp_path / "src.png")
    dst_png = write(tmp_path / "dst.png", dst)
    r = cli(tmp_path / "src.png", dst_png, "-o", tmp_path / "o", "--frames", "3", "--sdf")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "o" / "frame_0001.png"), src * np.uint8(255))


def test_invert_reads_dark_shapes_on_light(tmp_path, shapes):
    src, dst = shapes
    pngs = [
        write(tmp_path / f"{n}.png", m, dark_on_light=True)
        for n, m in zip("ab", shapes, strict=True)
    ]
    r = cli(*pngs, "-o", tmp_path / "o", "--frames", "3", "--invert", "--sdf")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "o" / "frame_0001.png"), src * np.uint8(255))
    assert np.array_equal(read(tmp_path / "o" / "frame_0003.png"), dst * np.uint8(255))
    # Without --invert the light ground would be the shape: every pixel but the disk.
    assert_error(
        cli(write(tmp_path / "white.png", np.ones((N, N), bool)), pngs[1], "-o", tmp_path / "p"),
        "every pixel",
        "lighter than 50 % grey",
    )


def test_missing_file(tmp_path, pngs):
    assert_error(cli(tmp_path / "nope.png", pngs[1], "-o", tmp_path / "o"), "not found", "nope.png")


def test_unreadable_image(tmp_path, pngs):
    junk = tmp_path / "junk.png"
    junk.write_text("not an image")
    assert_error(cli(pngs[0], junk, "-o", tmp_path / "o"), "cannot read target", "junk.png")


def test_size_mismatch(tmp_path, pngs):
    small = write(tmp_path / "small.png", samples.disk(32))
    assert_error(cli(pngs[0], small, "-o", tmp_path / "o"), "48x48", "32x32", "same size")


def test_empty_silhouette_says_what_inside_is(tmp_path, pngs):
    blank = write(tmp_path / "blank.png", np.zeros((N, N), bool))
    r = cli(blank, pngs[1], "-o", tmp_path / "o")
    # Not "try --invert": inverted, a blank image has every pixel inside.
    assert_error(r, "no pixel", "lighter than 50 % grey")
    assert "--invert" not in r.stderr
    r = cli(blank, pngs[1], "-o", tmp_path / "o", "--invert")
    assert_error(r, "every pixel", "darker than 50 % grey")


def _palette_labels(mask: np.ndarray) -> Image.Image:
    """A label PNG as segmentation data sets store them: index 1 is shown dark red."""
    img = Image.frombytes("P", mask.shape[::-1], mask.astype(np.uint8).tobytes())
    img.putpalette([0, 0, 0, 128, 0, 0])
    return img


@pytest.mark.parametrize(
    "kind",
    ["L 0/1", "I;16 0/1000", "P labels"],
)
def test_two_level_masks_are_read_as_masks(tmp_path, shapes, kind):
    src, dst = shapes
    make = {
        "L 0/1": lambda m: Image.fromarray(m.astype(np.uint8)),
        "I;16 0/1000": lambda m: Image.fromarray(m.astype(np.uint16) * 1000),
        "P labels": _palette_labels,
    }[kind]
    make(src).save(tmp_path / "a.png")
    make(dst).save(tmp_path / "b.png")
    r = cli(tmp_path / "a.png", tmp_path / "b.png", "-o", tmp_path / "o", "--frames", "3", "--sdf")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "o" / "frame_0001.png"), src * np.uint8(255))
    assert np.array_equal(read(tmp_path / "o" / "frame_0003.png"), dst * np.uint8(255))
    r = cli(
        tmp_path / "a.png",
        tmp_path / "b.png",
        "-o",
        tmp_path / "i",
        "--frames",
        "3",
        "--sdf",
        "--invert",
    )
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "i" / "frame_0001.png"), ~src * np.uint8(255))


def test_core_value_errors_are_one_line(tmp_path, pngs):
    assert_error(cli(*pngs, "-o", tmp_path / "o", "--frames", "1"), "frames must be at least 2")
    assert_error(cli(*pngs, "-o", tmp_path / "o", "--clusters", "0"), "clusters")
    assert_error(cli(*pngs, "-o", tmp_path / "o", "--sdf", "--seed", "3"), "--seed", "--sdf")
    assert not (tmp_path / "o").exists()


def test_out_of_range_settings_are_refused_by_their_flag(tmp_path, pngs):
    # The options table's ranges, the same as the Blender add-on's, checked before any work.
    bad = {
        "--clusters=6000": "--clusters must be between 1 and 5000, got 6000",
        "--stagger=0.95": "--stagger must be between 0 and 0.9, got 0.95",
        "--smoothness=-1": "--smoothness must be at least 0, got -1",
    }
    for flag, message in bad.items():
        assert_error(cli(*pngs, "-o", tmp_path / "o", flag), message)
    assert not (tmp_path / "o").exists()


def test_every_earlier_flag_still_parses_into_the_same_setting():
    # Public flags of earlier releases: a row's flag renamed in the table must keep these.
    from core import cli as core_cli
    from core import options

    earlier = {
        "--clusters": ("7", "clusters", 7),
        "--nor-weight": ("2.5", "nor_weight", 2.5),
        "--smoothness": ("0.5", "smoothness", 0.5),
        "--pacing": ("linear", "pacing", "linear"),
        "--seed": ("3", "seed", 3),
        "--correspondence": ("whole", "pairing", "whole"),
        "--stagger": ("0.25", "stagger", 0.25),
    }
    argv = ["a.png", "b.png", "-o", "out"]
    for flag, (text, _, _) in earlier.items():
        argv += [flag, text]
    given = options.given_flags(core_cli.parser().parse_args(argv), options.ROWS)
    assert given == {name: value for _, name, value in earlier.values()}


def test_no_dither_writes_hard_edges(tmp_path, pngs):
    greys = {}
    for flag in ("--dither", "--no-dither"):
        r = cli(*pngs, "-o", tmp_path / flag, "--frames", "5", "--clusters", "40", flag)
        assert r.returncode == 0, r.stderr
        frames = [read(p) for p in sorted((tmp_path / flag).glob("*.png"))]
        greys[flag] = set(np.unique(np.stack(frames[1:-1])))
    assert greys["--no-dither"] == {0, 255}
    assert len(greys["--dither"] - {0, 255}) > 10  # soft edges: the blend's greys


def test_pacing_is_passed_to_the_morph(tmp_path, pngs):
    runs = {}
    for pacing in ("even", "linear"):
        r = cli(*pngs, "-o", tmp_path / pacing, "--frames", "6", "--pacing", pacing)
        assert r.returncode == 0, r.stderr
        runs[pacing] = np.stack([read(p) for p in sorted((tmp_path / pacing).glob("*.png"))])
    assert np.array_equal(runs["even"][[0, -1]], runs["linear"][[0, -1]])
    assert not np.array_equal(runs["even"], runs["linear"])
    bad = cli(*pngs, "-o", tmp_path / "o", "--pacing", "fast")
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert "--pacing: invalid choice: 'fast'" in bad.stderr and not (tmp_path / "o").exists()


def test_correspondence_and_stagger_are_passed_to_the_morph(tmp_path):
    # Two dots that trade places: letter by letter each is carried to the other's place,
    # staggered the left one leaves first; as one shape the pair morphs in place.
    a = samples.disk(N, 0.1, (0.5, 0.2)) | samples.disk(N, 0.14, (0.5, 0.75))
    b = samples.disk(N, 0.14, (0.5, 0.25)) | samples.disk(N, 0.1, (0.5, 0.8))
    src, dst = write(tmp_path / "a.png", a), write(tmp_path / "b.png", b)
    runs = {}
    for name, flags in {
        "auto": ["--correspondence", "auto"],
        "whole": ["--correspondence", "whole"],
        "stagger": ["--stagger", "0.5"],
    }.items():
        r = cli(src, dst, "-o", tmp_path / name, "--frames", "5", "--clusters", "20", *flags)
        assert r.returncode == 0, r.stderr
        runs[name] = np.stack([read(p) for p in sorted((tmp_path / name).glob("*.png"))])
    assert not np.array_equal(runs["auto"], runs["whole"])
    assert not np.array_equal(runs["auto"], runs["stagger"])
    for run in runs.values():
        assert np.array_equal(run[0] >= 128, a) and np.array_equal(run[-1] >= 128, b)
    bad = cli(src, dst, "-o", tmp_path / "o", "--stagger", "1")
    assert bad.returncode == 2 and "stagger" in bad.stderr and "Traceback" not in bad.stderr


def test_help_tells_the_exit_status():
    r = cli("-h")
    assert r.returncode == 0
    assert "Exit status: 0 when the frames are written; 2 for bad input" in " ".join(
        r.stdout.split()
    )


def test_bad_arguments_exit_2(tmp_path, pngs):
    # One line, as the README promises for every error, not argparse's usage block.
    assert_error(cli(*pngs), "-o", "python -m core -h")  # no -o
    assert_error(cli(*pngs, "-o", tmp_path / "o", "--frames", "2.5"), "--frames", "'2.5'")
    assert_error(cli(*pngs, "-o", tmp_path / "o", "--pacing", "ease"), "--pacing", "'ease'")


def test_frames_are_written_as_they_are_made(tmp_path, pngs, shapes, monkeypatch):
    import core
    from core import cli as core_cli
    from core.imaging import to_uint8

    def no_stack(self):
        raise AssertionError("the command line built the whole stack of frames")

    # In-process, so that building the (T, H, W) stack would fail the run.
    monkeypatch.setattr(core.MorphResult, "frames", property(no_stack))
    code = core_cli.main([*map(str, pngs), "-o", str(tmp_path / "o"), "--frames", "7"])
    assert code == 0
    written = [read(p) for p in sorted((tmp_path / "o").glob("frame_*.png"))]
    m = core.morph(*shapes, 7)
    assert len(written) == 7
    assert all(np.array_equal(w, to_uint8(m.frame(i))) for i, w in enumerate(written))


@pytest.mark.parametrize(
    ("where", "words"),
    [
        (lambda t: ["-o", t / "o", "--sheet", t / "sheet"], ["--sheet", "sheet.png"]),
        (lambda t: ["-o", t / "o", "--sheet", t / "sheet.xyz"], ["--sheet", "extension"]),
        (lambda t: ["-o", t / "o", "--sheet", t / "taken" / "s.png"], ["contact sheet", "a file"]),
        (lambda t: ["-o", t / "taken"], ["the frames", "not a folder"]),
        (lambda t: ["-o", t / "taken" / "sub"], ["the frames", "not a folder"]),
    ],
    ids=[
        "sheet-no-extension",
        "sheet-unknown-extension",
        "sheet-under-a-file",
        "out-is-a-file",
        "out-under-a-file",
    ],
)
def test_outputs_that_cannot_be_written_are_refused_before_the_morph(tmp_path, pngs, where, words):
    (tmp_path / "taken").write_text("a file of the user's")
    assert_error(cli(*pngs, *where(tmp_path), "--frames", "3", "--clusters", "20"), *words)
    assert not (tmp_path / "o").exists()  # refused before any frame was written
    assert (tmp_path / "taken").read_text() == "a file of the user's"


def test_ctrl_c_is_one_line_and_exit_130(tmp_path, pngs, monkeypatch, capsys):
    import core
    from core import cli as core_cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(core, "morph", interrupted)
    code = core_cli.main([*map(str, pngs), "-o", str(tmp_path / "o"), "--frames", "3"])
    err = capsys.readouterr().err
    assert code == 130
    assert err.startswith("error: interrupted") and err.count("\n") == 1


def test_a_run_without_svg_removes_an_earlier_runs_outlines(tmp_path, pngs):
    out = tmp_path / "o"
    assert cli(*pngs, "-o", out, "--frames", "3", "--svg", "--sdf").returncode == 0
    assert len(list(out.glob("frame_*.svg"))) == 3
    (out / "mine.svg").write_text("<svg/>")
    r = cli(*reversed(pngs), "-o", out, "--frames", "3", "--sdf")
    assert r.returncode == 0, r.stderr
    assert sorted(f.name for f in out.iterdir()) == [f"frame_000{i}.png" for i in (1, 2, 3)] + [
        "mine.svg"
    ]


def test_frames_fed_back_into_their_own_folder_are_not_overwritten(tmp_path, pngs):
    out = tmp_path / "o"
    assert cli(*pngs, "-o", out, "--frames", "4", "--sdf").returncode == 0
    last = out / "frame_0004.png"
    before = last.read_bytes()
    # The source is frame 4 of the earlier run; a 3-frame run would delete it.
    r = cli(last, pngs[0], "-o", out, "--frames", "3", "--sdf")
    assert_error(r, "source", "frame_0004.png", "another folder")
    assert last.read_bytes() == before
    assert cli(last, pngs[0], "-o", tmp_path / "p", "--frames", "3", "--sdf").returncode == 0


@pytest.mark.parametrize("scale", [1.0, 255.0])
def test_float_images_are_read_on_their_own_scale(tmp_path, scale):
    yy, xx = np.mgrid[:N, :N]
    soft = np.clip((12 - np.hypot(yy - N / 2, xx - N / 2)) / 4 + 0.5, 0, 1)  # grey edges
    Image.fromarray((soft * scale).astype(np.float32)).save(tmp_path / "a.tif")
    write(tmp_path / "b.png", samples.annulus(N))
    r = cli(tmp_path / "a.tif", tmp_path / "b.png", "-o", tmp_path / "o", "--frames", "2", "--sdf")
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "o" / "frame_0001.png") > 0, soft > 0.5)


def test_without_pillow_it_says_to_install_pillow_alone(tmp_path, pngs):
    # Pillow hidden as if never installed: the only extra the command line needs.
    code = (
        "import sys; sys.modules['PIL'] = None\n"
        "from core.cli import main\n"
        f"raise SystemExit(main([{str(pngs[0])!r}, {str(pngs[1])!r}, '-o', 'unused']))"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert_error(r, "needs Pillow", "pip install pillow")
    assert "matplotlib" not in r.stderr


def test_enum_flags_take_any_case(tmp_path, pngs):
    r = cli(*pngs, "-o", tmp_path / "o", "--frames", "3", "--pacing", "EVEN",
            "--correspondence", "Whole", "--clusters", "20")  # fmt: skip
    assert r.returncode == 0, r.stderr


def test_a_silhouette_that_looks_like_the_background_is_warned_about(tmp_path, shapes):
    # A black drawing on white reads as a white silhouette around a black hole: the run
    # goes on (it may be meant) but says which flag reads it the other way.
    src = write(tmp_path / "s.png", shapes[0], dark_on_light=True)
    dst = write(tmp_path / "d.png", shapes[1], dark_on_light=True)
    r = cli(src, dst, "-o", tmp_path / "o", "--frames", "3", "--clusters", "20")
    assert r.returncode == 0, r.stderr
    assert "warning: the source silhouette covers" in r.stderr and "with --invert" in r.stderr
    fixed = cli(src, dst, "-o", tmp_path / "p", "--frames", "3", "--clusters", "20", "--invert")
    assert fixed.returncode == 0 and "warning" not in fixed.stderr
