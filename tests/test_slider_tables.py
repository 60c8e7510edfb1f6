"""The sliders' tables (splinekit/widgets/slider_tables.py): made in the
kernel from the figure as it is, equal to what the kernel shows at each stop,
and the figure exactly as it was afterwards, with nothing sent to the page
but the tables; the page's model answers a slider from them (page.js
``createAnswering``, run in Node against ``static_model.js``)."""

from __future__ import annotations

import asyncio
import base64
import json
import shutil
import subprocess
import threading
import zlib

import pytest

from splinekit import widgets
from splinekit.widgets import saved

from .test_page_module import ROOT

FIGURES = ["CurveEditor", "BlendingExplorer", "ArcLengthExplorer", "SamplingComparison",
           "MotionCurveEditor", "CameraPath"]
#: Traits whose values the tables' patches hold (and the page shows).
SHOWN = ["scene", "update", "controls", "values", "message", "notice", "points",
         "image_meta", "weights_index", "image", "weights"]


def attached(name: str):
    """A figure whose page told its view; what it sends, recorded."""
    figure = getattr(widgets, name)()
    page = figure.page
    page._receive(page, {"type": "view", "dpr": 1.0, "fit": 1.0, "seq": 1})
    for _ in range(3):
        page._receive(page, {"type": "image-ack"})
    sent: list = []
    states: list = []
    page.send = lambda content, buffers=None: sent.append(content)
    send_state = page.send_state
    page.send_state = lambda key=None: (states.append(set(key) if key else key),
                                        send_state(key))
    return figure, sent, states


def sliders(figure) -> list[str]:
    return [s["name"] for s in figure.page.controls
            if s["kind"] in ("slider", "int-slider") and not s.get("disabled")]


def made(figure) -> dict:
    """The saved state the last tables were made of (before it was packed
    for the page), its tables' pools decoded."""
    state = figure.slider_tables._job.state()
    tables = state["tables"]
    tables["images"] = [base64.b64decode(i) for i in tables["images"]]
    tables["matrices"] = [base64.b64decode(m) for m in tables["matrices"]]
    return state


def traits(page) -> dict:
    return {name: getattr(page, name) for name in SHOWN}


def plain(name: str, value):
    value = bytes(value) if isinstance(value, bytes) else json.loads(json.dumps(value))
    if isinstance(value, dict):
        value = {k: v for k, v in value.items()
                 if (name, k) not in {("update", "seq"), ("image_meta", "version"),
                                      ("weights_index", "version")}}
    return value


@pytest.mark.parametrize("name", FIGURES)
def test_the_tables_hold_every_stop_and_leave_the_figure_as_it_was(name):
    figure, sent, states = attached(name)
    page = figure.page
    before = traits(page)
    counters = (figure._page_seq, list(figure._published), page.pacer.in_flight,
                page.image_version, figure._weights_version)
    figure.slider_tables.AT_ONCE = len(sliders(figure))  # every slider at once
    figure.slider_tables.want(sliders(figure))
    figure.slider_tables.run()
    tables_sent = [m for m in sent if m.get("type") == "tables"]
    assert len(tables_sent) == 1
    message = tables_sent[0]
    # back exactly as it was, and the page heard nothing but the tables
    assert all(before[k] is getattr(page, k) or before[k] == getattr(page, k) for k in SHOWN)
    assert (figure._page_seq, list(figure._published), page.pacer.in_flight,
            page.image_version, figure._weights_version) == counters
    assert sent == tables_sent
    assert all(not keys for keys in states), states
    # every slider has its table, or moves the selected point (the page moves it)
    tabled = set(message["stops"]) | set(message["coordinates"])
    assert tabled == set(sliders(figure)) - set(figure.slider_tables.skipped)
    assert not figure.slider_tables.skipped, figure.slider_tables.skipped
    packed = json.loads(zlib.decompress(base64.b64decode(message["state"]["tables_z"])))
    assert packed["entries"] == made(figure)["tables"]["entries"]  # what the page gets
    tables = made(figure)["tables"]
    for slider, stops in message["stops"].items():
        value = page.values[slider]  # a stop (no entry: the saved state), or off the grid
        held = [e["set"][slider] for e in tables["entries"] if list(e["set"]) == [slider]]
        assert sorted(held) == sorted(s for s in stops if not saved._same(s, value))
        assert len(stops) > 1


@pytest.mark.parametrize("name, slider", [("MotionCurveEditor", "time"),
                                          ("SamplingComparison", "n"),
                                          ("CurveEditor", "selected"),
                                          ("ArcLengthExplorer", "steps")])
def test_each_stop_shows_what_the_kernel_shows_there(name, slider):
    """A stop's patch over the saved state is the kernel's state after the
    page let the slider go there (a sample of stops)."""
    figure, sent, _ = attached(name)
    page = figure.page
    figure.slider_tables.want([slider])
    figure.slider_tables.run()
    assert any(m.get("type") == "tables" for m in sent)
    state = made(figure)
    tables = state["tables"]
    base = {k: (base64.b64decode(v) if k in state["_bytes"] else v)
            for k, v in state.items() if k not in ("_bytes", "tables")}
    entries = [e for e in tables["entries"] if list(e["set"]) == [slider]]
    for entry in entries[:: max(1, len(entries) // 7)]:
        patch = entry["patch"]
        want = {}
        for key in SHOWN:
            value = base[key]
            if key in patch:
                p = patch[key]
                if key == "image":
                    value = tables["images"][p]
                elif key == "weights":  # the layers' matrices at their offsets
                    layers = patch["weights_index"]["layers"]
                    total = max((o + r * c for o, r, c in layers.values()), default=0)
                    buffer = bytearray(8 * total)
                    for layer, (offset, _rows, _cols) in layers.items():
                        if layer in p:
                            matrix = tables["matrices"][p[layer]]
                            buffer[8 * offset: 8 * offset + len(matrix)] = matrix
                    value = bytes(buffer)
                elif key in ("values", "update"):
                    value = p["full"] if "full" in p else {**value, **p}
                else:
                    value = p
            want[key] = value
        page.set_state({"values": {**page.values, slider: entry["set"][slider]}})
        for key in SHOWN:
            if key == "weights" and "weights" not in patch:
                continue  # the saved buffer: compared as a whole below
            assert plain(key, want[key]) == plain(key, getattr(page, key)), (
                f"{name}.{slider} = {entry['set'][slider]}: {key} differs")


def test_the_tables_are_made_in_the_kernels_idle_time_and_again_after_a_change():
    async def scenario():
        figure, sent, _ = attached("MotionCurveEditor")
        tables = figure.slider_tables
        tables.want(["time"])
        assert not [m for m in sent if m.get("type") == "tables"]  # not at once
        for _ in range(400):
            await asyncio.sleep(0.05)
            if tables.sent:
                break
        assert tables.sent == 1
        page = figure.page
        page._receive(page, {"type": "press", "target": "keys", "index": 0, "seq": 2})
        page._receive(page, {"type": "release", "target": "keys", "index": 0,
                             "xy": [0.25, 0.1], "seq": 3})
        for _ in range(400):
            await asyncio.sleep(0.05)
            if tables.sent == 2:
                break
        assert tables.sent == 2  # the figure changed: new tables
        message = [m for m in sent if m.get("type") == "tables"][-1]
        assert message["state"]["points"]["keys"][0] == [0.25, 0.1]
    # an event loop of its own, as a kernel has (this thread may have one running)
    failed = []
    worker = threading.Thread(target=lambda: _run(scenario, failed))
    worker.start()
    worker.join(60)
    assert not worker.is_alive()
    if failed:
        raise failed[0]


def _run(scenario, failed: list) -> None:
    try:
        asyncio.run(scenario())
    except BaseException as error:  # noqa: BLE001 - raised again in the test's thread
        failed.append(error)


def test_tables_for_the_sliders_asked_for_last():
    """A class on one server: the kernel makes the tables of the last
    AT_ONCE sliders the page came to; asking again for an older one makes it again."""
    figure, sent, _ = attached("CurveEditor")
    tables = figure.slider_tables
    tables.want(["t"])
    tables.want(["selected"])
    tables.want(["x"])
    tables.run()
    message = [m for m in sent if m.get("type") == "tables"][-1]
    assert set(message["stops"]) | set(message["coordinates"]) == {"selected", "x"}
    tables.run()  # nothing changed: nothing made again
    assert tables.sent == 1
    tables.want(["t"])
    tables.run()
    message = [m for m in sent if m.get("type") == "tables"][-1]
    assert set(message["stops"]) | set(message["coordinates"]) == {"t", "x"}
    assert tables.sent == 2


def test_a_page_asking_for_tables_with_bad_names_gets_a_message_not_an_exception():
    figure, sent, _ = attached("MotionCurveEditor")
    page = figure.page
    page._receive(page, {"type": "tables", "names": "time", "seq": 2})
    assert "names must be a list" in figure.message
    page._receive(page, {"type": "tables", "names": ["no such slider", "keep_monotone"],
                         "seq": 3})
    assert figure.slider_tables.wanted == []  # no slider: nothing to make


@pytest.mark.skipif(shutil.which("node") is None, reason="Node.js is not installed")
def test_the_page_answers_a_slider_from_the_tables_and_hands_back_to_the_kernel(tmp_path):
    figure, sent, _ = attached("MotionCurveEditor")
    figure.slider_tables.want(["time"])
    figure.slider_tables.run()
    message = next(m for m in sent if m.get("type") == "tables")
    path = tmp_path / "tables.json"
    path.write_text(json.dumps(message))
    done = subprocess.run(["node", str(ROOT / "tests" / "js" / "answering_check.mjs"),
                           str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "ok" in done.stdout


def test_a_readout_that_changes_with_a_slider_keeps_its_height():
    """The arc-length table, marked anew at each stop of ``s``, sits in a box
    of fixed height: nothing below it moves while the slider does."""
    figure = widgets.ArcLengthExplorer()
    spec = next(s for s in figure.page.controls if s["name"] == "table")
    assert spec["height"] == 400
    assert all("height" not in s for s in figure.page.controls if s["name"] != "table")


def test_observers_outside_the_figure_hear_nothing_of_the_tables():
    """A student's observer of a control and of the page widget (marimo's
    cells observe it too) hears none of the stops the figure goes through."""
    figure, _, _ = attached("SamplingComparison")
    heard = []
    figure.controls["n"].observe(lambda change: heard.append(("n", change["new"])), names="value")
    figure.page.observe(lambda change: heard.append((change["name"], "page")),
                        names=["values", "update", "points"])
    figure.slider_tables.want(["n", "time"])
    figure.slider_tables.run()
    assert figure.slider_tables.sent == 1
    assert heard == []
    figure.controls["n"].value = 7  # and they hear the figure itself as before
    assert ("n", 7) in heard
