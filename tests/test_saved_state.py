"""The saved state of a live figure (splinekit.widgets.saved) and its one-file
HTML (splinekit.widgets.export): the page model's traits as they are, tables
equal to what the kernel shows at their stops, the figure put back exactly,
the size within its budget, nothing fetched from the internet."""

from __future__ import annotations

import base64
import json
import re

import numpy as np
import pytest

from splinekit.widgets import BlendingExplorer, CurveEditor
from splinekit.widgets.export import figure_html, page_scripts, save_html
from splinekit.widgets.saved import (
    _COUNTERS,
    BUDGET,
    MAX_STOPS,
    _Saver,
    pack_tables,
    saved_state,
    table_size,
)


@pytest.fixture(scope="module")
def editor_state():
    editor = CurveEditor()
    before = (editor.state, {k: getattr(editor.page, k) for k in editor.page.traits(sync=True)
                             if not k.startswith("_")})
    return editor, saved_state(editor), before


def _resolved(patch: dict, tables: dict) -> dict:
    """A patch with its pooled pictures and matrices as bytes."""
    out = dict(patch)
    if "image" in out:
        out["image"] = base64.b64decode(tables["images"][out["image"]])
    if "weights" in out:
        out["weights"] = {k: base64.b64decode(tables["matrices"][v])
                          for k, v in out["weights"].items()}
    return out


def test_the_state_is_the_page_models_traits(editor_state):
    editor, state, _ = editor_state
    page = editor.page
    json.dumps(state)  # JSON as it is
    assert set(state["_bytes"]) == {"image", "weights"}
    for name in ("scene", "update", "controls", "values", "message", "points", "words",
                 "notice", "pacing", "image_meta", "weights_index"):
        value = json.loads(json.dumps(getattr(page, name)))
        saved = dict(state[name]) if isinstance(state[name], dict) else state[name]
        if name in _COUNTERS:  # numbers that count the publishes, not the state
            value.pop(_COUNTERS[name]), saved.pop(_COUNTERS[name])
        assert saved == value, name
    assert base64.b64decode(state["image"]) == page.image
    assert base64.b64decode(state["weights"]) == page.weights
    assert state["image_meta"]["scale"] == 1  # a picture at device pixel ratio 1
    assert not any(k.startswith(("_model_", "_view_")) or k in ("layout", "_esm")
                   for k in state)


def test_the_figure_is_put_back_exactly(editor_state):
    editor, _, (state_before, traits_before) = editor_state
    after = editor.state
    assert after.keys() == state_before.keys()
    for key, value in state_before.items():
        if isinstance(value, np.ndarray):
            assert np.array_equal(after[key], value), key
        else:
            assert after[key] == value, key
    for name in ("scene", "controls", "values", "message", "points", "weights"):
        assert getattr(editor.page, name) == traits_before[name], name
    upd, was = dict(editor.page.update), dict(traits_before["update"])
    upd.pop("seq"), was.pop("seq")
    assert upd == was


def test_every_control_has_its_stops(editor_state):
    editor, state, _ = editor_state
    tables = state["tables"]
    specs = {s["name"]: s for s in state["controls"]}
    # menus every option, int sliders every value, sliders at most MAX_STOPS
    assert tables["stops"]["kind"] == list(range(len(specs["kind"]["options"])))
    assert tables["stops"]["selected"] == list(range(specs["selected"]["max"] + 1))
    assert 50 <= len(tables["stops"]["t"]) <= MAX_STOPS + 1
    assert tables["stops"]["t"][0] == specs["t"]["min"]
    assert tables["stops"]["t"][-1] == specs["t"]["max"]
    assert tables["steps"]["t"] > specs["t"]["step"]  # coarser, and the state says so
    assert len(tables["stops"]["overlays"]) == 2 ** len(specs["overlays"]["options"])
    # x and y move the selected point: the page moves it itself
    assert tables["coordinates"] == {"x": {"target": "points", "axis": 0},
                                     "y": {"target": "points", "axis": 1}}
    # the kind changes what t does: products of the two
    pairs = [e["set"] for e in tables["entries"] if len(e["set"]) == 2]
    assert {tuple(sorted(s)) for s in pairs} >= {("kind", "t")}
    kinds = {s["kind"] for s in pairs if "t" in s}
    t_spec = specs["t"]
    changes_t = set()
    for entry in tables["entries"]:
        if list(entry["set"]) == ["kind"]:
            spec = {c["name"]: c for c in entry["patch"].get("controls", state["controls"])}["t"]
            if spec != t_spec:
                changes_t.add(entry["set"]["kind"])
    assert changes_t and kinds >= changes_t  # every kind with another range of t
    assert len(tables["picks"]["points"]) == len(state["update"]["points"]["points"])


def test_tables_hold_what_the_kernel_shows_at_sampled_stops(editor_state):
    _, state, _ = editor_state
    tables = state["tables"]
    fresh = _Saver(CurveEditor().page)
    entries = tables["entries"]
    pairs = [e for e in entries if len(e["set"]) == 2]
    sample = entries[:: max(1, len(entries) // 25)] + pairs[::40]
    assert len(sample) >= 20
    for entry in sample:
        got = fresh.entry(entry["set"])
        fresh.restore(list(entry["set"]))
        expected = _resolved(entry["patch"], tables)
        shown = _resolved(got, fresh.tables.as_dict())
        assert shown == expected, entry["set"]


def test_tables_fit_their_budget(editor_state):
    _, state, _ = editor_state
    assert table_size(state["tables"]) <= BUDGET
    explorer = BlendingExplorer()
    full = saved_state(explorer)
    budget = table_size(full["tables"]) - 20_000  # the t slider must get coarser
    small = saved_state(explorer, budget=budget)
    assert table_size(small["tables"]) <= budget
    assert small["tables"]["steps"]["t"] > full["tables"]["steps"].get("t", 0.0)
    with pytest.raises(ValueError, match="budget"):
        saved_state(explorer, budget=0)
    with pytest.raises(TypeError, match="live figure"):
        saved_state(object())


def test_saved_without_tables_is_the_traits_only():
    state = saved_state(BlendingExplorer(), tables=False)
    assert "tables" not in state and state["scene"]["layers"]


_REMOTE = re.compile(r"""(?:src|href|action)\s*=\s*["']?\s*(?:https?:)?//|"""
                     r"""url\(\s*["']?(?:https?:)?//|"""
                     r"""import\s*\(?\s*["'](?:https?:)?//""", re.IGNORECASE)


def test_save_html_is_one_file_that_fetches_nothing(tmp_path):
    path = save_html(CurveEditor(), tmp_path / "figure.html")
    text = path.read_text(encoding="utf-8")
    assert path.stat().st_size <= 420_000, path.stat().st_size
    assert not _REMOTE.search(text), _REMOTE.search(text)
    assert "http://" not in text.replace("http://www.w3.org", "")
    assert text.count('id="splinekit-modules"') == 1
    assert "createStaticModel" in text and "export default" in text
    # the state inline, packed, and readable back
    holder = re.search(r'<script type="application/json" class="splinekit-state">(.*?)</script>',
                       text, re.S).group(1)
    state = json.loads(holder)
    assert "tables_z" in state and "matrices_z" in state and "tables" not in state
    assert "</" not in holder


def test_figure_html_checks_its_state_and_escapes_the_script_end():
    with pytest.raises(TypeError, match="saved state"):
        figure_html("nope")
    html = figure_html({"notice": "</script><b>", "_bytes": []})
    assert html.count("</script>") == 1
    assert page_scripts().count("<script") == 2


def test_pack_tables_keeps_everything():
    import zlib

    state = {"a": 1, "tables": {"entries": [], "matrices": [
        base64.b64encode(np.arange(3.0).tobytes()).decode()]}}
    packed = pack_tables(state)
    tables = json.loads(zlib.decompress(base64.b64decode(packed["tables_z"])))
    data = zlib.decompress(base64.b64decode(packed["matrices_z"]))
    assert tables["matrices"] == [[0, 3]]
    assert np.array_equal(np.frombuffer(data), np.arange(3.0))
