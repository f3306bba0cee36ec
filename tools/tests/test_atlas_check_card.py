"""The card's decoupling section says "met" exactly where a figure is within its goal."""
import json

from tools.atlas_check.card import card_section


def figures(span=0.04, change=0.0015, folds=0, midline_mm=0.5):
    level = {"corners": {"priorBodies": 10, "priorMax": folds, "priorMean": float(folds), "singleTotal": folds,
                         "allMin": folds, "allMax": 0}}
    return {
        "span": {"rank": 76, "fraction": span, "randomFraction": 0.0019},
        "measures": {"sigma": 2.5, "changes": {k: [change, change / 2] for k in
                                               ("stature", "armSpan", "inseam", "shoulderWidth")}},
        "folds": {"base": level},
        "midline": {"worst": "clavicle.L", "joints": {"clavicle.L": {"maxMm": midline_mm, "verticesOver1mm": 0,
                                                                    "groupsMm": {"clavicle.L": midline_mm}}}},
        "seconds": {"span": 1.0, "measures": 1.0, "folds": 1.0, "midline": 1.0},
    }


def test_every_goal_met_or_missed_as_measured(tmp_path):
    path = tmp_path / "figures.json"
    path.write_text(json.dumps(figures()))
    met = card_section(path)
    assert met.count("| met |") == 4 and "not met" not in met
    path.write_text(json.dumps(figures(span=0.06, change=0.0021, folds=1, midline_mm=1.2)))
    missed = card_section(path)
    assert missed.count("**not met**") == 4 and "| met |" not in missed
    assert "6.0 %" in missed and "2.1 / 2.1 / 2.1 / 2.1 mm" in missed


def test_absent_figures_leave_the_section_out(tmp_path):
    assert card_section(tmp_path / "missing.json") == ""
