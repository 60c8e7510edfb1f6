"""Points added and removed without a kernel: the count tables of a saved
figure (splinekit.widgets.saved) hold what the kernel shows after a real add
or remove, the figure is put back exactly, and static_model.js (run in Node)
adds and removes points where the kernel puts them and then shows what the
kernel shows, step by step, or says that it works in Jupyter."""

from __future__ import annotations

import base64
import json
import math
import pathlib
import random
import shutil
import subprocess

import numpy as np
import pytest

from splinekit.widgets import CurveEditor
from splinekit.widgets.curve_editor import _insertion
from splinekit.widgets.editor_kinds import MAX_POINTS
from splinekit.widgets.saved import BUDGET, _Saver, saved_state, table_size

ROOT = pathlib.Path(__file__).resolve().parent.parent
DRIVER = ROOT / "tests" / "js" / "static_driver.mjs"
STATIC_MODEL = ROOT / "splinekit" / "widgets" / "static_model.js"
NODE = shutil.which("node")
needs_node = pytest.mark.skipif(NODE is None, reason="static_model.js runs in Node 20")

#: traits the page draws from (the picture and its meta are the saved ones)
COMPARED = ("scene", "update", "controls", "values", "message", "points", "weights_index",
            "weights")


@pytest.fixture(scope="module")
def saved_editor():
    editor = CurveEditor()
    page = editor.page
    before = (editor.state, {k: getattr(page, k) for k in ("scene", "controls", "values",
                                                           "points", "weights", "message")})
    return editor, saved_state(editor), before


def _record(state: dict, settings: dict | None = None) -> dict:
    table = state["tables"]["counts"]["points"]
    return next(r for r in table["sets"] if r["set"] == (settings or {}))


def _resolved(patch: dict, tables: dict) -> dict:
    out = dict(patch)
    if "weights" in out:
        out["weights"] = {k: base64.b64decode(tables["matrices"][v])
                          for k, v in out["weights"].items()}
    return out


def _following(scene: dict) -> set[str]:
    """The kernel's layers that follow the points (hidden on a page without it)."""
    return {layer["id"] for layer in scene["layers"]
            if layer["source"] == "data" and layer["target"] == "points"}


def _without_own(difference: dict, scene: dict) -> dict:
    """What a count's patch holds of a difference: not the points, the
    selection, the coordinates, or the hidden layers' data and text."""
    out = {k: v for k, v in difference.items() if k != "points"}
    following = _following(out.get("scene", scene))
    update = {k: v for k, v in out.get("update", {}).items() if k not in ("points", "selected")}
    if "data" in update:
        update["data"] = {k: v for k, v in update["data"].items() if k not in following}
    values = {k: v for k, v in out.get("values", {}).items() if k not in ("selected", "x", "y")}
    for name, value in (("update", update), ("values", values)):
        out.pop(name, None)
        if value:
            out[name] = value
    if "scene" in out:
        out["scene"] = {**out["scene"], "layers": [
            {**layer, "style": {k: v for k, v in layer["style"].items() if k != "text"}}
            if layer["id"] in following else layer for layer in out["scene"]["layers"]]}
    return out


def test_counts_nearest_the_saved_one_are_held_within_the_budget(saved_editor):
    _, state, _ = saved_editor
    tables = state["tables"]
    assert table_size(tables) <= BUDGET
    table = tables["counts"]["points"]
    assert table["selector"] == "selected"
    record = _record(state)
    assert (record["count"], record["step"], record["add"], record["remove"]) == (
        7, 1, "insert", "one")
    held = sorted(int(c) for c in record["patches"])
    # nearest first, none skipped: the page goes one step at a time
    assert held == [c for c in range(held[0], held[-1] + 1) if c != 7]
    assert held[0] == 2 and held[-1] >= 15, held
    assert record["left_out"] == list(range(held[-1] + 1, MAX_POINTS + 1))
    fewest = record["fewest"]
    assert fewest["count"] == 2
    assert fewest["patch"] == {"message": {
        "text": "Catmull-Rom (M_CR) needs at least 2 points: this point cannot go",
        "error": True}}
    # the products of pairs keep their place beside them: every kind with t
    assert {key.split(" x ")[0] for key in tables["pair_steps"] if key.endswith(" x t")} >= {
        f"kind={k}" for k in range(7)}


def test_the_figure_is_put_back_exactly(saved_editor):
    editor, _, (state, traits) = saved_editor
    after = editor.state
    assert after.keys() == state.keys()
    for key, value in state.items():
        assert np.array_equal(after[key], value) if isinstance(value, np.ndarray) \
            else after[key] == value, key
    for name, value in traits.items():
        assert getattr(editor.page, name) == value, name


def _kernel_at(saver: _Saver, count: int, rng: random.Random) -> None:
    """Points added or removed at random places until there are ``count``."""
    while True:
        points = saver.driver.snapshot()["update"]["points"]["points"]
        if len(points) == count:
            return
        if len(points) > count:
            saver.driver.message({"type": "remove", "target": "points",
                                  "index": rng.randrange(len(points))})
        else:
            saver.driver.message({"type": "add", "target": "points",
                                  "xy": [rng.uniform(0, 10), rng.uniform(0, 6)]})
        saver.driver.ack_pictures()


def test_recorded_patches_are_what_the_kernel_shows_after_a_real_add_or_remove(saved_editor):
    _, state, _ = saved_editor
    tables = state["tables"]
    record = _record(state)
    held = sorted(int(c) for c in record["patches"])
    rng = random.Random(7)
    checked = 0
    for count in sorted({held[0], 3, 6, 8, 11, held[-1]}):
        fresh = _Saver(CurveEditor().page)
        _kernel_at(fresh, count, rng)
        snapshot = fresh.driver.snapshot()
        expected = _resolved(record["patches"][str(count)], tables)
        shown = _without_own(fresh.tables.difference(snapshot), state["scene"])
        assert shown == _without_own(expected, state["scene"]), count
        assert len(snapshot["update"]["points"]["points"]) == count
        checked += 1
    assert checked >= 5


# -- the page's own rule, against the kernel's ------------------------------------------

def _node(script: str, data) -> object:
    completed = subprocess.run([NODE, "--input-type=module", "-e", script], cwd=ROOT,
                               input=json.dumps(data), capture_output=True, text=True,
                               timeout=120)
    assert completed.returncode == 0, completed.stderr[-3000:]
    return json.loads(completed.stdout)


_INSERTIONS = f"""
import {{ readFileSync }} from "node:fs";
const source = readFileSync({json.dumps(str(STATIC_MODEL))});
const m = await import(`data:text/javascript;base64,${{source.toString("base64")}}`);
const cases = JSON.parse(readFileSync(0, "utf8"));
process.stdout.write(JSON.stringify(cases.map(([P, xy]) => m.insertion(P, xy))));
"""


@needs_node
def test_the_page_puts_a_new_point_where_the_kernel_does():
    rng = np.random.default_rng(11)
    cases = []
    for k in range(3000):
        count = int(rng.integers(2, MAX_POINTS + 1))
        P = rng.uniform(-5, 5, size=(count, 2))
        if k % 7 == 0:  # a point twice: an edge of length zero
            P[int(rng.integers(1, count))] = P[0]
        if k % 11 == 0:  # on a grid: ties and ends exactly at the edges
            P = np.round(P)
        xy = rng.uniform(-7, 7, size=2)
        if k % 5 == 0:  # beyond an end, along its edge
            xy = P[-1] + (P[-1] - P[-2]) * rng.uniform(0, 1) if k % 2 else \
                P[0] + (P[0] - P[1]) * rng.uniform(0, 1)
        cases.append((P.tolist(), xy.tolist()))
    page = _node(_INSERTIONS, cases)
    kernel = [_insertion(np.asarray(P), np.asarray(xy)) for P, xy in cases]
    assert page == kernel
    assert {0, *range(2, 10)} <= set(kernel)  # both ends and the middle


# -- the static model, step by step beside the kernel ----------------------------------

def _close(a, b, path="") -> str | None:
    """Where two JSON values differ (numbers to 1e-12), or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return f"{path}: keys {sorted(set(a) ^ set(b))}"
        for key in a:
            if (where := _close(a[key], b[key], f"{path}.{key}")) is not None:
                return where
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} != {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            if (where := _close(x, y, f"{path}[{i}]")) is not None:
                return where
        return None
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not (
            isinstance(a, bool) or isinstance(b, bool)):
        return None if math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12) else f"{path}: {a} != {b}"
    return None if a == b else f"{path}: {a!r} != {b!r}"


def _page_view(traits: dict, following: set[str]) -> dict:
    """What a page shows of the traits: W as numbers; the layers that follow
    the points without their data, visibility and text (the page hides
    them), the readouts' update counter left out."""
    out = {name: traits[name] for name in COMPARED}
    raw = base64.b64decode(out["weights"]) if isinstance(out["weights"], str) \
        else bytes(out["weights"])
    W = np.frombuffer(raw, dtype=float)
    layers = out["weights_index"].get("layers", {})
    out["weights"] = {k: W[o: o + r * c].reshape(r, c).tolist() if r * c else []
                      for k, (o, r, c) in layers.items()}
    out["weights_index"] = {k: v[1:] for k, v in layers.items()}
    update = {k: v for k, v in out["update"].items() if k != "seq"}
    update["visible"] = {k: v for k, v in update["visible"].items() if k not in following}
    update["data"] = {k: v for k, v in update["data"].items() if k not in following}
    out["update"] = update
    out["scene"] = {**out["scene"], "layers": [
        {**layer, "style": {k: v for k, v in layer["style"].items() if k != "text"}}
        if layer["id"] in following else layer for layer in out["scene"]["layers"]]}
    return out


def _steps(state: dict, rng: random.Random, total: int) -> list[dict]:
    """Random steps of a student: double-clicks and keys that add or remove
    points (within the counts the tables hold), presses, drags, the point
    selector."""
    record = _record(state)
    held = {record["count"], *(int(c) for c in record["patches"])}
    points = [list(p) for p in state["update"]["points"]["points"]]
    selected, steps = 0, []
    x0, x1, y0, y1 = state["image_meta"]["axes"][0]["limits"]
    while len(steps) < total:
        roll = rng.random()
        count = len(points)
        if roll < 0.3 and count + 1 in held:
            if rng.random() < 0.7:
                xy = [rng.uniform(x0, x1), rng.uniform(y0, y1)]
                steps.append({"type": "add", "target": "points", "xy": xy})
                index = _insertion(np.asarray(points), np.asarray(xy))
            else:
                after = rng.randrange(count)
                nxt = points[after + 1] if after + 1 < count else None
                xy = [(points[after][0] + nxt[0]) / 2, (points[after][1] + nxt[1]) / 2] \
                    if nxt else [points[after][0] + 0.1, points[after][1]]
                steps.append({"type": "add", "target": "points", "xy": xy, "after": after})
                index = after + 1
            points.insert(index, xy)
            selected = index
        elif roll < 0.55 and count - 1 in held:
            index = rng.randrange(count)
            steps.append({"type": "remove", "target": "points", "index": index})
            del points[index]
            selected = min(index, len(points) - 1)
        elif roll < 0.7:
            selected = rng.randrange(count)
            steps.append({"type": "press", "target": "points", "index": selected})
        elif roll < 0.85:
            xy = [rng.uniform(x0, x1), rng.uniform(y0, y1)]
            steps.append({"type": "release", "target": "points", "index": selected, "xy": xy})
            points[selected] = xy
        else:
            selected = rng.randrange(count)
            steps.append({"values": {"selected": selected}})
    return steps


def _kernel_steps(steps: list[dict]) -> list[dict]:
    """What the kernel shows after each step, a fresh default CurveEditor."""
    saver = _Saver(CurveEditor().page)
    out = []
    for step in steps:
        if "values" in step:
            saver.driver.set_values({**saver.driver.snapshot()["values"], **step["values"]})
        else:
            saver.driver.message(step)
        saver.driver.ack_pictures()
        out.append(saver.driver.snapshot())
    return out


@needs_node
def test_the_page_adds_and_removes_points_as_the_kernel_does(saved_editor):
    _, state, _ = saved_editor
    steps = _steps(state, random.Random(3), 60)
    kinds = {s.get("type") for s in steps}
    assert {"add", "remove", "press", "release"} <= kinds
    assert any(s.get("after") is not None for s in steps if s.get("type") == "add")
    page = _node_steps(state, steps)
    kernel = _kernel_steps(steps)
    counts = set()
    for number, (step, shown, expected) in enumerate(zip(steps, page, kernel, strict=True)):
        following = _following(expected["scene"])
        where = _close(_page_view(shown, following), _page_view(expected, following))
        assert where is None, (number, step, where)
        counts.add(len(expected["update"]["points"]["points"]))
        assert "works in Jupyter" not in shown["notice"], (number, step)
    assert len(counts) >= 4, counts


def _node_steps(state: dict, steps: list[dict], language: str = "en") -> list[dict]:
    completed = subprocess.run([NODE, str(DRIVER)], cwd=ROOT, capture_output=True, text=True,
                               input=json.dumps({"state": state, "steps": steps,
                                                 "language": language}), timeout=120)
    assert completed.returncode == 0, completed.stderr[-3000:]
    return json.loads(completed.stdout)


@needs_node
def test_beyond_the_tables_the_page_says_it_works_in_jupyter(saved_editor):
    _, state, _ = saved_editor
    record = _record(state)
    top = max(int(c) for c in record["patches"])
    points = state["update"]["points"]["points"]
    steps = [{"type": "add", "target": "points", "xy": points[-1], "after": 6 + k}
             for k in range(top - 7 + 1)]
    steps += [{"type": "control", "name": "t", "value": 1.0},
              {"type": "remove", "target": "points", "index": 0}]
    shown = _node_steps(state, steps)
    assert len(shown[top - 8]["points"]["points"]) == top
    beyond = shown[top - 7]  # one more than the tables hold: nothing changes
    assert len(beyond["points"]["points"]) == top
    assert "Adding and removing points works in Jupyter:" in beyond["notice"]
    assert 'href="https://example.org/lab"' in beyond["notice"]
    # another control with another count of points: the kernel's alone
    assert beyond["values"]["t"] == shown[top - 8]["values"]["t"]
    t_moved = shown[top - 6]
    assert t_moved["values"]["t"] == beyond["values"]["t"]
    assert "<b>t</b> with points added or removed follows in Jupyter:" in t_moved["notice"]
    after = shown[-1]  # a removal goes again, and the notes go
    assert len(after["points"]["points"]) == top - 1
    assert "works in Jupyter" not in after["notice"]


@needs_node
def test_the_fewest_points_are_refused_with_the_kernels_message(saved_editor):
    _, state, _ = saved_editor
    steps = [{"type": "remove", "target": "points", "index": 0} for _ in range(6)]
    steps.append({"type": "press", "target": "points", "index": 1})
    shown = _node_steps(state, steps)
    kernel = _kernel_steps(steps)
    assert len(shown[4]["points"]["points"]) == 2
    for page, expected in zip(shown[5:], kernel[5:], strict=True):
        assert page["message"] == expected["message"]
        assert page["points"] == expected["points"]
    assert shown[5]["message"]["error"] and "needs at least 2 points" in shown[5]["message"]["text"]
    assert shown[6]["message"] == {"text": "", "error": False}  # a press: the line clears


def test_bezier_splines_remove_a_joint_with_its_handles():
    editor = CurveEditor(kind="bezier-spline")
    saver = _Saver(editor.page)
    saver.coordinates()
    saver.picks()
    saver.counts(BUDGET)
    saver.finish_counts()
    record = saver.tables.counts["points"]["sets"][0]
    assert (record["step"], record["remove"], record["add"]) == (3, "joint", None)
    assert sorted(record["patches"]) == ["4"]
    assert record["fewest"]["count"] == 4
    assert "remove a joint" in record["handle"]["patch"]["message"]["text"]
    # the kernel removes the same points for a joint in the middle
    points = saver.driver.snapshot()["update"]["points"]["points"]
    saver.driver.message({"type": "remove", "target": "points", "index": 3})
    assert saver.driver.snapshot()["update"]["points"]["points"] == points[:2] + points[5:]


def test_the_most_points_are_refused_with_the_kernels_message():
    points = np.column_stack([np.linspace(0, 10, MAX_POINTS - 1),
                              np.sin(np.linspace(0, 6, MAX_POINTS - 1))])
    editor = CurveEditor(points=points, kind="b-spline")
    saver = _Saver(editor.page)
    saver.coordinates()
    saver.picks()
    saver.counts(10 * BUDGET)
    saver.finish_counts()
    record = saver.tables.counts["points"]["sets"][0]
    assert str(MAX_POINTS) in record["patches"]
    assert record["most"] == {"count": MAX_POINTS, "patch": {"message": {
        "text": f"at most {MAX_POINTS} points here; remove one first", "error": True}}}
    assert record["fewest"]["count"] == 4
    assert sorted(int(c) for c in record["patches"]) == [
        c for c in range(4, MAX_POINTS + 1) if c != MAX_POINTS - 1]
