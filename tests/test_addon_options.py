"""The options table (core/options.py and emm_addon/options.py) against core.morph, no bpy."""

from __future__ import annotations

import argparse
import inspect
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from emm_src import core
from emm_src.core import cli as core_cli
from emm_src.core import options as core_options
from emm_src.emm_addon import options

ROWS = options.ROWS


def test_every_user_setting_of_morph_has_a_row():
    # A keyword added to core.morph must get a row (or a reason not to be one).
    keywords = {
        n for n, p in inspect.signature(core.morph).parameters.items() if p.kind is p.KEYWORD_ONLY
    }
    rows = {o.name for o in core_options.ROWS}
    assert keywords == rows | set(core_options.NOT_OPTIONS), keywords ^ (
        rows | set(core_options.NOT_OPTIONS)
    )
    assert not rows & set(core_options.NOT_OPTIONS)


def test_both_transitions_have_every_morph_option_and_python_m_core_only_those():
    morph_flags = [o.flag for o in core_options.ROWS]
    for role in (options.OBJECT, options.STRIP):
        assert [o.flag for o in options.for_role(ROWS, role) if o.core] == morph_flags
    parser = core_cli.parser()
    (group,) = [g for g in parser._action_groups if "Morphing settings" in (g.title or "")]
    assert [a.option_strings[0] for a in group._group_actions] == morph_flags


def test_every_option_handed_to_core_is_a_keyword_of_morph():
    params = inspect.signature(core.morph).parameters
    handed = {o.name for o in ROWS if o.core}
    assert handed and handed <= set(params), handed - set(params)
    # With a row's default, core.morph runs as with its own default (same frames).
    a = np.zeros((64, 64), bool)
    a[12:52, 8:30] = True
    b = np.zeros((64, 64), bool)
    b[16:44, 26:58] = True
    alphas = np.linspace(0, 1, 4)
    defaults = {o.name: o.default for o in ROWS if o.core}
    frames = core.morph(a, b, alphas, **defaults).frames
    assert np.array_equal(frames, core.morph(a, b, alphas).frames)


def test_pacing_and_correspondence_offer_exactly_cores_names():
    (pacing,) = [o for o in ROWS if o.name == "pacing"]
    assert [i[0] for i in pacing.items] == list(core.PACINGS)
    assert pacing.default in core.PACINGS
    (pairing,) = [o for o in ROWS if o.name == "pairing"]
    assert [i[0] for i in pairing.items] == list(core.PAIRINGS)
    assert pairing.default in core.PAIRINGS


def test_a_row_added_to_cores_table_is_a_checked_flag_of_python_m_core(monkeypatch):
    row = core_options.Option(
        "wobble", "float", 0.5, "Wobble", "How much it wobbles", flag="--wobble", max=2.0
    )
    monkeypatch.setattr(core_options, "ROWS", (*core_options.ROWS, row))
    parser = core_cli.parser()
    assert "Wobble - how much it wobbles (at most 2; default 0.5)" in " ".join(
        parser.format_help().split()
    )
    args = parser.parse_args(["a.png", "b.png", "-o", "out", "--wobble", "1.5"])
    assert core_options.given_flags(args, core_options.ROWS) == {"wobble": 1.5}
    args = parser.parse_args(["a.png", "b.png", "-o", "out", "--wobble", "2.5"])
    with pytest.raises(core_cli.CliError, match=r"^--wobble must be at most 2, got 2.5$"):
        core_cli.run(args)


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--clusters", "0"], "--clusters must be between 1 and 5000, got 0"),
        (["--clusters", "5001"], "--clusters must be between 1 and 5000, got 5001"),
        (["--smoothness", "-0.5"], "--smoothness must be at least 0, got -0.5"),
        (["--nor-weight", "nan"], "--nor-weight must be a finite number, got nan"),
        (["--stagger", "0.95"], "--stagger must be between 0 and 0.9, got 0.95"),
        (["--seed", "-1"], "--seed must be between 0 and 2147483647, got -1"),
        (["--seed", "99999999999"], "--seed must be between 0 and 2147483647, got 99999999999"),
    ],
)
def test_out_of_range_flags_are_refused_by_name(flags, message):
    for role in (options.OBJECT, options.STRIP):
        parser = argparse.ArgumentParser()
        options.add_flags(parser, ROWS, role)
        with pytest.raises(options.FlagError) as err:
            options.given_flags(parser.parse_args(flags), ROWS, role)
        assert str(err.value) == message


@pytest.mark.parametrize("role", [options.OBJECT, options.STRIP])
def test_flags_parse_back_into_the_settings_they_name(role):
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, role)
    args = parser.parse_args(
        ["--clusters", "37", "--nor-weight", "2.5", "--no-dither", "--pacing", "linear"]
    )
    given = options.given_flags(args, ROWS, role)
    assert given == {"clusters": 37, "nor_weight": 2.5, "dither": False, "pacing": "linear"}
    assert options.given_flags(parser.parse_args([]), ROWS, role) == {}
    # Choices in any case, as a shell user types them; anything else is refused.
    assert options.given_flags(parser.parse_args(["--pacing", "EVEN"]), ROWS, role) == {
        "pacing": "even"
    }
    with pytest.raises(SystemExit):
        parser.parse_args(["--pacing", "fast"])


def test_object_only_settings_have_no_sequencer_flag():
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, options.STRIP)
    with pytest.raises(SystemExit):
        parser.parse_args(["--resolution", "64"])


def test_output_kind_flag_takes_its_identifiers_in_any_case():
    parser = argparse.ArgumentParser()
    options.add_flags(parser, ROWS, options.OBJECT)
    for word in ("geometry", "GEOMETRY", "Geometry"):
        assert options.given_flags(parser.parse_args(["--kind", word]), ROWS, "object") == {
            "kind": "GEOMETRY"
        }
    with pytest.raises(SystemExit):
        parser.parse_args(["--kind", "mesh"])
    strip = argparse.ArgumentParser()
    options.add_flags(strip, ROWS, options.STRIP)
    with pytest.raises(SystemExit):  # the sequencer has no Output setting
        strip.parse_args(["--kind", "geometry"])


def test_a_top_level_emm_addon_says_how_to_import_it():
    repo = Path(__file__).resolve().parents[1]
    r = subprocess.run(
        [sys.executable, "-c", "import emm_addon.options"],
        cwd=repo,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 1
    assert "ImportError: emm_addon is a part of the extension, beside core" in r.stderr
