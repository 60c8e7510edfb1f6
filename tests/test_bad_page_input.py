"""Bad input from the page: 500 random messages to the kernel side of each
live figure (wrong types, objects that are no objects, NaN, infinity,
1e308, unknown targets and controls, indices out of range, huge arrays;
control messages for every kind of control; page-set ``values`` and
``points`` traits), then one good move. Each message is refused with one clear line in the
figure's message (a ValueError or TypeError naming what was wrong), or
ignored as :mod:`splinekit.widgets.page` documents; the figure keeps its
last good state and keeps answering."""

import matplotlib

matplotlib.use("Agg")

import logging  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from splinekit import widgets  # noqa: E402
from tests.helpers.fakepage import FakePage  # noqa: E402
from tests.helpers.widgets import WIDGETS  # noqa: E402

MESSAGES = 500
SEED = 21

#: The page's kinds of message, and how often each is sent (a view message
#: makes a new picture, the slowest thing here: a few of them).
KINDS = {"press": 1.0, "move": 3.0, "release": 2.0, "add": 1.0, "remove": 1.0,
         "mouse": 1.0, "control": 3.0, "view": 0.25, "image-ack": 0.5,
         "set-values": 1.0, "set-points": 1.0}
#: Not messages: the page sets a synced trait (``values``, ``points``).
TRAITS = {"set-values": "values", "set-points": "points"}
HUGE = 200_000  # numbers in a huge array


class Garbage:
    """Random page messages for one live figure: most of them wrong in one
    or more ways, some of them good (a good move now and then, so that the
    last good state changes during the run)."""

    def __init__(self, live, seed: int):
        self.rng = np.random.default_rng(seed)
        self.live = live
        self.targets = [name for name, _ax, _points in live._targets()]
        self.specs = {spec["name"]: spec for spec in live.page.controls}
        self.sliders = [name for name, spec in self.specs.items()
                        if spec["kind"] in ("slider", "int-slider")]
        self.controls = list(self.specs)

    def pick(self, options):
        return options[int(self.rng.integers(len(options)))]

    def number(self):
        return self.pick([math.nan, math.inf, -math.inf, 1e308, -1e308, 1e200, 2**70,
                          -(2**70), 0, -1, 0.5, 3, 7.25, -1e-320, True, False])

    def anything(self, depth: int = 0):
        """A JSON-like value of any type (and a few that JSON has not)."""
        choice = int(self.rng.integers(10 if depth < 2 else 7))
        if choice == 0:
            return None
        if choice == 1:
            return self.number()
        if choice == 2:
            return self.pick(["", "points", "a", "NaN", "1e308", "x" * 10_000, "\u0000"])
        if choice == 3:
            return [self.number() for _ in range(int(self.rng.integers(0, 5)))]
        if choice == 4:
            return self.pick([[HUGE * 1.0] * HUGE, list(range(HUGE)), [[1.0, 2.0]] * 5000])
        if choice == 5:
            return float(self.rng.normal())
        if choice == 6:
            return int(self.rng.integers(-5, 20))
        if choice == 7:
            return {self.pick(["x", "y", "type", "0"]): self.anything(depth + 1)}
        if choice == 8:
            return [self.anything(depth + 1) for _ in range(2)]
        return [[self.anything(depth + 1)]]

    def good_xy(self, target):
        axes = {name: ax for name, ax, _points in self.live._targets()}[target]
        (x0, x1), (y0, y1) = axes.get_xlim(), axes.get_ylim()
        return [float(self.rng.uniform(x0, x1)), float(self.rng.uniform(y0, y1))]

    def xy(self, target):
        if target in self.targets and self.rng.random() < 0.3:
            return self.good_xy(target)
        return self.pick([
            lambda: [self.number(), self.number()],
            lambda: [self.number()],
            lambda: [1.0, 2.0, 3.0],
            lambda: {"x": 1.0, "y": 2.0},
            lambda: "1, 2",
            lambda: self.anything(),
        ])()

    def target(self):
        if self.targets and self.rng.random() < 0.6:
            return self.pick(self.targets)
        return self.pick(["nowhere", "", None, 3, ["points"], {"name": "points"}, "POINTS"])

    def index(self, target):
        count = self._count(target)
        if count and self.rng.random() < 0.5:
            return int(self.rng.integers(count))
        return self.pick([-1, count, count + 1, 10**12, 2**70, 1.0, 0.5, "0", None,
                          True, [0], math.nan])

    def control_value(self, name):
        """A value for control ``name``: often of the right JSON type for its
        kind (in range or not), else anything."""
        spec = self.specs.get(name)
        if spec is None or self.rng.random() < 0.3:
            return self.anything()
        kind = spec["kind"]
        if kind in ("slider", "int-slider"):
            low, high = spec["min"], spec["max"]
            value = float(self.rng.uniform(low - (high - low), high + (high - low)))
            return round(value) if kind == "int-slider" and self.rng.random() < 0.7 else value
        if kind in ("menu", "toggle"):
            return self.pick([0, len(spec["options"]) - 1, len(spec["options"]), -1,
                              int(self.rng.integers(len(spec["options"]))), 1.0, True, "0"])
        if kind == "multi":
            count = len(spec["options"])
            return self.pick([[], [0], [0, 0], [count], [-1], list(range(count)),
                              [int(self.rng.integers(count))], [True], 0, None])
        if kind == "checkbox":
            return self.pick([True, False, 0, 1, "true", None])
        return self.anything()  # a readout: takes nothing

    def values(self):
        """A page-set ``values``: the shown values with one or two changed."""
        values = dict(self.live.page.values)
        for _ in range(int(self.rng.integers(1, 3))):
            name = self.pick(self.controls + ["nothing"])
            values[name] = self.control_value(name)
        return self.pick([values, values, values, [], None, "values"])

    def points(self):
        """A page-set ``points``: the shown points with one changed, or wrong."""
        points = {name: [list(p) for p in value]
                  for name, value in self.live.page.points.items()}
        if points and self.rng.random() < 0.8:
            target = self.pick(list(points))
            if points[target] and self.rng.random() < 0.8:
                points[target][int(self.rng.integers(len(points[target])))] = self.xy(target)
            else:
                points[target] = self.pick([[], points[target][:-1], "points", None])
        else:
            points[self.pick(["nowhere", "", "0"])] = [[1.0, 2.0]]
        return self.pick([points, points, points, [], None])

    def _count(self, target):
        for name, _ax, points in self.live._targets():
            if name == target:
                return len(points)
        return 0

    def message(self):
        """One message: an object with a type (known or not), or no object at all."""
        roll = self.rng.random()
        if roll < 0.06:
            return self.pick([None, [], [1, 2], "move", 3, 2.5, True, b"move"])
        if roll < 0.9:
            weights = np.array(list(KINDS.values()))
            kind = list(KINDS)[int(self.rng.choice(len(KINDS), p=weights / weights.sum()))]
        else:
            kind = self.pick(["drag", "", None, 7, ["move"], "MOVE", "ack"])
        content = {"type": kind}
        target = self.target()
        if kind in ("press", "move", "release", "remove"):
            content.update(target=target, index=self.index(target))
        if kind in ("move", "release", "add"):
            content.update(target=target, xy=self.xy(target))
        if kind == "add":
            content["after"] = self.pick([None, 0, 1, -1, 99, "1", 1.5])
        if kind == "mouse":
            content.update(event=self.pick(["press", "move", "release", "scroll", None, 1]),
                           x=self.anything(), y=self.anything(),
                           button=self.pick([1, 2, 3, None, "left", 99, math.nan]))
        if kind == "control":
            names = self.sliders + self.controls + ["nothing", "", None, 5]
            name = self.pick(names)
            content.update(name=name, value=self.control_value(name))
        if kind == "set-values":
            return {"type": kind, "values": self.values()}
        if kind == "set-points":
            return {"type": kind, "points": self.points()}
        if kind == "view":
            content.update(dpr=self.anything(), fit=self.anything())
        if kind == "image-ack":
            content["version"] = self.anything()
        for key in list(content):  # a key missing, or one more
            if key != "type" and self.rng.random() < 0.05:
                del content[key]
        if self.rng.random() < 0.05:
            content[self.pick(["extra", "xy", "seq"])] = self.anything()
        return content


def snapshot(live) -> dict:
    """The figure's state, as values (arrays copied)."""
    return {key: (value.copy() if isinstance(value, np.ndarray) else value)
            for key, value in live._state.items()}


def same(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for key in a:
        x, y = a[key], b[key]
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if not (isinstance(x, np.ndarray) and isinstance(y, np.ndarray)
                    and x.shape == y.shape and np.array_equal(x, y)):
                return False
        elif not (x == y or (isinstance(x, float) and isinstance(y, float)
                             and math.isnan(x) and math.isnan(y))):
            return False
    return True


def check_points(live) -> None:
    """Every draggable point is finite and lies where its axes can show it."""
    for name, ax, points in live._targets():
        points = np.asarray(points, dtype=float)
        assert np.all(np.isfinite(points)), (name, points)
        low, high = live._reach(ax)
        assert np.all(points >= low) and np.all(points <= high), (name, points, low, high)


def good_move(live) -> None:
    """A press, a move and a release of a point, inside the view, by the page."""
    page = live.page
    targets = live._targets()
    if not targets:  # a figure without draggable points: its first slider
        name = next(spec["name"] for spec in page.controls if spec["kind"] == "slider")
        control = live.controls[name]
        value = (control.min + control.max) / 2
        page._receive(page, {"type": "control", "name": name, "value": value, "seq": 10**6})
        assert live.message == ""
        assert live.controls[name].value == pytest.approx(value)
        return
    name, ax, points = targets[0]
    index = len(points) // 2
    before = np.asarray(points, dtype=float)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    xy = [x0 + 0.52 * (x1 - x0), y0 + 0.47 * (y1 - y0)]
    for kind in ("press", "move", "release"):
        content = {"type": kind, "target": name, "index": index, "seq": 10**6}
        if kind != "press":
            content["xy"] = xy
        page._receive(page, content, [])
    after = np.asarray(live._targets()[0][2], dtype=float)
    assert not live.last_error, live.message
    assert not np.array_equal(after[index], before[index])  # it moved ...
    others = np.delete(np.arange(len(after)), index)
    if isinstance(live, widgets.CurveEditor):  # ... to where the page let go
        np.testing.assert_allclose(after[index], xy)
    np.testing.assert_array_equal(after[others], before[others])
    update = page.update
    np.testing.assert_allclose(update["points"][name], after)


@pytest.mark.parametrize(("fixture", "cls"), WIDGETS, ids=[name for name, _ in WIDGETS])
def test_random_page_messages_are_refused_clearly_and_keep_the_last_good_state(
        request, caplog, fixture, cls):
    live = request.getfixturevalue(fixture)
    page = FakePage(live)
    garbage = Garbage(live, SEED + len(fixture))
    caplog.set_level(logging.WARNING, logger="splinekit.widgets")
    refused = ignored = taken = 0
    started = time.perf_counter()
    for k in range(MESSAGES):
        content = garbage.message()
        before = snapshot(live)
        acks = len(page.acks)
        live.last_error = None
        kind = content.get("type") if isinstance(content, dict) else None
        trait = TRAITS.get(kind) if isinstance(kind, str) else None
        if trait is not None:  # the page sets a synced trait: no message, no answer
            live.page.set_state({trait: content[trait]})
            content = None
        elif isinstance(content, dict) and content.get("type") not in ("view", "image-ack") \
                and "seq" not in content:
            content["seq"] = k + 1
        if content is not None:
            live.page._receive(live.page, content, [])
        # nothing escaped the figure's own handling
        assert not caplog.records, (content, caplog.text[:2000])
        if isinstance(content, dict) and type(content.get("seq")) is int \
                and 0 <= content["seq"] < 2**53:
            assert len(page.acks) == acks + 1  # every numbered message answered
        error = live.last_error
        if error is not None:
            refused += 1
            assert isinstance(error, (ValueError, TypeError)), (content, repr(error))
            text = live.message
            assert text and "\n" not in text and len(text) <= 240, (content, text)
            assert same(snapshot(live), before), (content, text)
        elif same(snapshot(live), before):
            ignored += 1
        else:
            taken += 1
        check_points(live)
    elapsed = time.perf_counter() - started
    logging.getLogger(__name__).info("%s: %d refused, %d ignored, %d taken in %.1f s",
                                     fixture, refused, ignored, taken, elapsed)
    assert refused >= MESSAGES // 4  # the run did send garbage ...
    assert taken >= 1 or not live._targets()  # ... and good moves among it
    # the figure still draws and still answers a good move
    live.to_png()
    good_move(live)


# -- the public calls: a point the figure cannot show is refused, not stored -------------

FAR = [(1e308, 1e308), (-1e308, 0.0), (1e200, 1.0), (0.0, 1e20)]


def _move(live):
    """The widget's public call that moves a point: ``(call, target)``."""
    if isinstance(live, widgets.MotionCurveEditor):
        return live.move_key, "keys"
    return live.move_point, "points"


@pytest.mark.parametrize(("fixture", "cls"),
                         [w for w in WIDGETS if w[0] != "camera"],
                         ids=[name for name, _ in WIDGETS if name != "camera"])
@pytest.mark.parametrize("far", FAR, ids=[f"{x:g},{y:g}" for x, y in FAR])
def test_a_point_beyond_the_figures_reach_is_a_value_error_and_is_not_stored(
        request, fixture, cls, far):
    live = request.getfixturevalue(fixture)
    move, target = _move(live)
    before = snapshot(live)
    assert move(1, far) is False
    assert isinstance(live.last_error, ValueError)
    name = "key" if target == "keys" else "xy"
    assert live.message.startswith(f"{name} must lie where the figure can show it")
    assert same(snapshot(live), before)
    live.to_png()  # the figure still draws ...
    _, ax, points = live._targets()[0]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    inside = (x0 + 0.5 * (x1 - x0), y0 + 0.5 * (y1 - y0))
    assert move(0, inside) is True, live.message  # ... and takes a good move
    assert live.message in ("", "kept monotone: a key stays between its neighbours")


def test_curve_editor_refuses_far_points_and_widens_its_view_to_near_ones(editor):
    points = editor.points
    assert editor.move_point(1, (1e308, 1e308)) is False
    assert "xy must lie where the figure can show it" in editor.message
    np.testing.assert_array_equal(editor.points, points)
    assert np.all(np.isfinite(editor.ax.get_xlim() + editor.ax.get_ylim()))
    assert editor.add_point((1e308, 0.0)) is False and len(editor.points) == len(points)
    assert "xy must lie" in editor.message
    # within reach but outside the view: taken, and the view widens to it
    (x0, x1) = editor.ax.get_xlim()
    far_x = x1 + 20 * (x1 - x0)
    assert editor.move_point(1, (far_x, 2.0)) is True, editor.message
    assert editor.ax.get_xlim()[1] >= far_x
    editor.to_png()


@pytest.mark.parametrize("content", [None, [], [1, 2], "move", 3, 2.5, True],
                         ids=repr)
def test_a_page_message_that_is_not_an_object_is_ignored(editor, content):
    """Through the widget's comm handler, as Jupyter delivers it."""
    page = FakePage(editor)
    before = snapshot(editor)
    editor.page._handle_msg({"content": {"data": {"method": "custom", "content": content}},
                             "buffers": []})
    assert editor.message == "" and same(snapshot(editor), before)
    assert page.acks == []


# -- every kind of control, from the page ---------------------------------------------------


def _other_value(spec, shown):
    """A good JSON value for the control of ``spec`` other than ``shown``."""
    kind = spec["kind"]
    if kind in ("slider", "int-slider"):
        low, high = spec["min"], spec["max"]
        value = low + (high - low) * (0.25 if shown > (low + high) / 2 else 0.75)
        return round(value) if kind == "int-slider" else value
    if kind in ("menu", "toggle"):
        return (shown + 1) % len(spec["options"])
    if kind == "multi":
        return [0] if shown != [0] else [1, 2]
    assert kind == "checkbox", kind
    return not shown


#: Values of the wrong JSON type for each kind, and what they raise.
WRONG = {"slider": ["0.5", None, True, [0.5], math.nan],
         "int-slider": [2.5, "2", None, False, math.inf],
         "menu": [1.0, "0", True, None, -1, 99],
         "toggle": [1.0, "0", True, None, -1, 99],
         "multi": [0, [0.0], [True], [-1], [99], [0, 0], "0", None],
         "checkbox": [0, 1, "true", None, [True]]}


@pytest.mark.parametrize(("fixture", "cls"), WIDGETS, ids=[name for name, _ in WIDGETS])
def test_every_kind_of_control_takes_its_json_value_from_the_page_and_refuses_others(
        request, fixture, cls):
    """A control message and a page-set ``values``, for every control of the
    figure: a good value is taken (the control and the page's values then
    show it); one of the wrong type or out of range is refused with a
    TypeError or ValueError and nothing changes; a readout takes nothing."""
    live = request.getfixturevalue(fixture)
    page = FakePage(live)
    specs = {spec["name"]: spec for spec in live.page.controls}
    kinds = set()
    for name, spec in specs.items():
        if spec["kind"] == "readout":
            before = snapshot(live)
            page.say({"type": "control", "name": name, "value": "<b>x</b>"})
            assert isinstance(live.last_error, ValueError) and same(snapshot(live), before)
            continue
        control = live.controls[name]
        if control.disabled:
            continue
        kinds.add(spec["kind"])
        for how in ("message", "values"):
            live.last_error = None
            spec = next(s for s in live.page.controls if s["name"] == name)  # ranges move
            value = _other_value(spec, control.json_value())
            if how == "message":
                page.say({"type": "control", "name": name, "value": value})
            else:
                live.page.set_state({"values": {**live.page.values, name: value}})
            if live.last_error is not None:  # a change the figure refuses (a kind, a count)
                assert isinstance(live.last_error, ValueError), (name, value, live.message)
                continue
            assert control.json_value() == pytest.approx(value), (name, how)
            assert live.page.values[name] == pytest.approx(value), (name, how)
        for wrong in WRONG[spec["kind"]]:
            before, shown = snapshot(live), dict(live.page.values)
            live.last_error = None
            if wrong is WRONG[spec["kind"]][0]:
                live.page.set_state({"values": {**live.page.values, name: wrong}})
                assert live.page.values == shown  # the page gets the kernel's back
            else:
                page.say({"type": "control", "name": name, "value": wrong})
            assert isinstance(live.last_error, (TypeError, ValueError)), (name, wrong)
            assert live.message and same(snapshot(live), before), (name, wrong)
    assert kinds  # the figure has controls the page can change
    if isinstance(live, widgets.CurveEditor):
        assert kinds == {"menu", "slider", "int-slider", "multi"}
    if isinstance(live, widgets.MotionCurveEditor):
        assert "checkbox" in kinds
    if isinstance(live, (widgets.CameraPath, widgets.ArcLengthExplorer)):
        assert "toggle" in kinds


@pytest.mark.parametrize(("fixture", "cls"), [w for w in WIDGETS if w[0] != "camera"],
                         ids=[name for name, _ in WIDGETS if name != "camera"])
def test_page_set_points_equal_to_the_state_are_nothing_and_others_a_release(
        request, fixture, cls):
    live = request.getfixturevalue(fixture)
    FakePage(live)
    name, ax, points = live._targets()[0]
    before = snapshot(live)
    live.page.set_state({"points": {name: np.asarray(points, dtype=float).tolist()}})
    assert live.message == "" and same(snapshot(live), before)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    moved = np.asarray(points, dtype=float).copy()
    index = len(moved) // 2
    moved[index] = [x0 + 0.52 * (x1 - x0), y0 + 0.47 * (y1 - y0)]
    live.page.set_state({"points": {name: moved.tolist()}})
    assert not live.last_error, live.message
    after = np.asarray(live._targets()[0][2], dtype=float)
    assert not np.array_equal(after[index], np.asarray(points, dtype=float)[index])  # it moved
    np.testing.assert_array_equal(live.page.points[name], after)  # the kernel's points back
    # refused: a point beyond reach, a count the page cannot change this way
    for bad in ([[1e308, 0.0]] * len(moved), moved.tolist()[:-1]):
        kept = snapshot(live)
        live.page.set_state({"points": {name: bad}})
        assert isinstance(live.last_error, ValueError) and same(snapshot(live), kept)
        np.testing.assert_array_equal(live.page.points[name], after)
