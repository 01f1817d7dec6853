"""The registry's `figures` section: the paper's captions, validated on load like the entries."""

from pathlib import Path

import pytest

from replication.claims.registry import figure, load_figures, parse_figures, printed
from replication.claims.readings import option_text
from replication.errors import RegistryError

BASELINE = Path(__file__).parent / "baseline" / "figures" / "fast"


def test_every_drawn_figure_has_one_caption():
    figs = load_figures()
    assert sorted(f.key for f in figs) == sorted(p.stem for p in BASELINE.glob("*.png"))
    assert [f.key for f in figs if f.supplementary] == ["fig06_envelope", "fig11_redesign"]
    for f in figs:
        assert f.caption.startswith(f"Figure {int(f.key[3:5])}") and f.location == f"Fig. {int(f.key[3:5])}"


@pytest.mark.parametrize("item, message", [
    ("- {key: fig01, location: Fig. 1}", r"registry figure 'fig01' \(line 2\): missing field 'caption'"),
    ("- {key: fig01, location: Fig. 1, caption: x, colour: red}", r"unknown field\(s\) \['colour'\]"),
    ("- {key: figure1, location: Fig. 1, caption: x}", r"key: expected a figure file stem"),
    ("- {key: fig01, location: figure one, caption: x}", r"location: expected the paper's labels"),
    ("- {key: fig01, location: Fig. 1, caption: x, supplementary: 1}", r"supplementary: expected true or false"),
    ("- {key: fig01, location: Fig. 1, caption: x}\n- {key: fig01, location: Fig. 1, caption: y}",
     r"'fig01' \(line 3\): duplicate key \(first at line 2\)"),
])
def test_malformed_figures_fail_in_one_line(item, message):
    with pytest.raises(RegistryError, match=message) as exc:
        parse_figures("figures:\n" + item + "\nentries: []\n")
    assert "\n" not in str(exc.value)


def test_no_figures_section_and_unknown_key():
    assert parse_figures("entries: []\n") == ()
    with pytest.raises(KeyError, match="fig99"):
        figure("fig99")


def test_printed_numbers_in_texts_come_from_the_registry():
    assert printed("beam.rho") == "0.585 kg/m" and printed("dk.order") == "16"
    assert option_text("beam_data", "printed").startswith(f"I = {printed('beam.I')}, rho = {printed('beam.rho')}")
    assert "{" not in option_text("lambdas", "printed")
