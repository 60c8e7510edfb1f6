"""What each graded sheet adds to its lesson's exercises: solutions, points,
hidden tests and one question answered in words.

The prompts themselves come from the lessons (``make_sheets.py`` copies
them), so a sheet asks exactly what the lesson asks. Here, per exercise:

- ``solution``: code that sets ``answer`` (the teacher's version; students
  see the lesson's ``answer = ...`` line instead);
- ``form``: the visible test, which only checks what the answer looks like;
- ``points``, and with ``split`` the parts credited on their own (see
  :func:`splinekit.grading.score`), with ``exact`` the exact answer they are
  compared with, from the library or the prompt's own numbers.

Points: 1 for a result that is one thing (a number, a point, a list);
one per part where an answer is made of separate results; 2 for the
question in words, graded by hand.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Exercise:
    """One exercise of a lesson, as graded."""

    number: int
    solution: str
    form: str
    points: float = 1
    exact: str | None = None
    split: int | None = None
    parts: tuple[str, ...] = ()


@dataclass(frozen=True)
class Explanation:
    """A question answered in words, graded by hand in the formgrader."""

    question: str
    model_answer: str
    points: float = 2


@dataclass(frozen=True)
class Sheet:
    """The graded sheet of one lesson."""

    lesson: str
    exercises: tuple[Exercise, ...]
    explanation: Explanation
    setup: str = ""

    @property
    def number(self) -> str:
        return self.lesson[:2]

    @property
    def name(self) -> str:
        """The assignment's name in nbgrader (its folder under source/)."""
        return f"sheet{self.number}"

    @property
    def notebook(self) -> str:
        """The sheet's notebook, without .ipynb."""
        return f"sheet{self.number}_{self.lesson.split('_', 1)[1]}"

    @property
    def points(self) -> float:
        return sum(e.points for e in self.exercises) + self.explanation.points


# -- the visible tests: the form of an answer, never its value -----------------------
_GIVEN = 'assert answer is not ..., "replace the ... with your answer and run its cell"\n'


def array(*shape: int) -> str:
    """An array of numbers of exactly this shape."""
    return (_GIVEN + "assert np.isfinite(np.asarray(answer, dtype=float)).all(), "
            '"the answer is made of numbers"\n'
            f'assert np.shape(answer) == {shape!r}, '
            f'f"the answer has the shape {shape!r}, not {{np.shape(answer)}}"\n')


def numbers(count: int) -> str:
    """``count`` numbers, nested any way."""
    return (_GIVEN + "assert np.isfinite(np.asarray(answer, dtype=float)).all(), "
            '"the answer is made of numbers"\n'
            f"assert np.size(answer) == {count}, "
            f'f"give {count} numbers, not {{np.size(answer)}}"\n')


def number() -> str:
    """One number."""
    return (_GIVEN + "assert np.isfinite(np.asarray(answer, dtype=float)).all(), "
            '"the answer is a number"\n'
            'assert np.size(answer) == 1, "the answer is one number"\n')


def integers() -> str:
    """A list of whole numbers."""
    return (_GIVEN + "assert all(float(v) == int(v) for v in np.ravel(answer)), "
            '"the answer is a list of whole numbers"\n')


def names() -> str:
    """A set of names (or one name)."""
    return (_GIVEN + "chosen = {answer} if isinstance(answer, str) else set(answer)\n"
            "assert all(isinstance(name, str) for name in chosen), "
            '"the answer is a set of names"\n')


SHEETS: tuple[Sheet, ...] = (
    Sheet(
        "01_keyframes",
        (
            Exercise(1, "s = (2.5 - key_times[1]) / (key_times[2] - key_times[1])\n"
                        "answer = (1 - s) * key_positions[1] + s * key_positions[2]",
                     array(2)),
            Exercise(2, "z = (c - o) / np.linalg.norm(c - o)\n"
                        "w = a - o\n"
                        "x = w - (w @ z) * z\n"
                        "x = x / np.linalg.norm(x)\n"
                        "answer = np.column_stack([x, np.cross(z, x), z])",
                     array(3, 3), points=3, split=1, parts=("x", "y", "z"),
                     exact="frame_from_points([1.0, 2.0, 0.0], [1.9, 2.3, 0.1], [1.1, 1.8, 0.95])"),
            Exercise(3, "camera = (np.array([0.0, 0.0, 0.0]) + np.array([4.0, 0.0, 0.0])) / 2\n"
                        "view = np.array([1.0, 0.0, 3.0]) - camera\n"
                        "answer = view / np.linalg.norm(view)",
                     array(3)),
        ),
        Explanation(
            "Linear interpolation passes through the same keys at the same times as a smooth "
            "curve. What does a viewer notice at the keys with linear interpolation, and why?",
            "The path has corners at the keys and, worse, the velocity jumps there: the object "
            "moves straight at constant speed, then snaps to a new direction and speed at every "
            "key. A smooth interpolating curve (Catmull-Rom) has a continuous velocity, so the "
            "object turns gradually.",
        ),
    ),
    Sheet(
        "02_polynomial_interpolation",
        (
            Exercise(1, "t = np.array([0.0, 0.25, 0.5, 1.0])\n"
                        "answer = np.array([t**0, t, t**2, t**3])",
                     array(4, 4), points=2, split=1,
                     parts=("t = 0", "t = 1/4", "t = 1/2", "t = 1"),
                     exact="sk.power_basis([0.0, 0.25, 0.5, 1.0]).T"),
            Exercise(2, "u = np.array([1.0, 0.5, 0.5**2, 0.5**3])\n"
                        "answer = u @ sk.M_I.T @ points",
                     array(2)),
            Exercise(3, "moved = points.copy()\n"
                        "moved[3, 1] += 1\n"
                        "new, old = sk.PolynomialCurve(moved), sk.PolynomialCurve(points)\n"
                        "answer = new(0.05) - old(0.05)",
                     array(2)),
            Exercise(4, "answer = 0.002 * (400 / 100) ** 3", number()),
        ),
        Explanation(
            "Why is one polynomial through many keys a poor choice for an animation? "
            "Give two of the lesson's three reasons.",
            "(1) The cost grows like m^3: the system of m+1 conditions is solved by Gaussian "
            "elimination. (2) The curve oscillates: a high-degree polynomial swings wildly "
            "between the outer keys. (3) No local control: every coefficient depends on every "
            "key, so moving one key moves the whole curve.",
        ),
    ),
    Sheet(
        "03_piecewise_and_blending",
        (
            Exercise(1, "i = int(np.floor(2.75))\n"
                        "answer = [3 * i, 3 * i + 1, 3 * i + 2, 3 * i + 3]",
                     integers()),
            Exercise(2, "answer = [1, 2]", integers()),
            Exercise(3, "u = np.array([1.0, 0.5, 0.5**2, 0.5**3])\n"
                        "answer = sk.M_I @ u",
                     array(4)),
            Exercise(4, "points = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 0.0]]\n"
                        "curve = sk.PolynomialCurve(points)\n"
                        "answer = curve(np.linspace(0.0, 1.0, 100001))[:, 1].min()",
                     number()),
        ),
        Explanation(
            "The piecewise cubic through groups of four points is only C0 at its joints. "
            "Why does it have a corner there, and what would it take to make it smooth?",
            "Each segment is fixed by its own four points; neighbouring segments share only the "
            "joint point, and nothing ties the tangent arriving from one segment to the tangent "
            "leaving into the next, so the two differ and the curve has a corner. To be C1, the "
            "segments must also agree on the tangent at the joint: conditions on tangents "
            "(Hermite, Bézier pieces with collinear handles) or curves built for it (B-splines, "
            "Catmull-Rom).",
        ),
    ),
    Sheet(
        "04_bezier",
        (
            Exercise(1, "P = np.array([[0.0, 0.0], [1.0, 3.0], [4.0, 3.0], [5.0, 0.0]])\n"
                        "answer = np.array([3 * (P[1] - P[0]), 3 * (P[3] - P[2])])",
                     array(2, 2), points=2, split=0, parts=("r'(0)", "r'(1)"),
                     exact="[[3.0, 9.0], [3.0, -9.0]]"),
            Exercise(2, "t = 1 / 3\n"
                        "s = 1 - t\n"
                        "answer = np.array([s**3, 3 * t * s**2, 3 * t**2 * s, t**3])",
                     array(4)),
            Exercise(3, "P = np.array([[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, 0.0]])\n"
                        "while len(P) > 1:\n"
                        "    P = (P[:-1] + P[1:]) / 2\n"
                        "answer = P[0]",
                     array(2)),
            Exercise(4, "p2, p3 = np.array([3.0, 3.0]), np.array([4.0, 2.0])\n"
                        "answer = 2 * p3 - p2",
                     array(2)),
        ),
        Explanation(
            "Why is the end tangent of a cubic Bézier curve 3 (p1 - p0) and not p1 - p0?",
            "Seen one coordinate at a time, r_x(t) is a cubic function whose control values sit "
            "at t = 0, 1/3, 2/3, 1, evenly spaced. The slope at t = 0 is the rise from p0 to p1 "
            "over a run of 1/3: (p1 - p0) / (1/3) = 3 (p1 - p0); likewise at t = 1.",
        ),
    ),
    Sheet(
        "05_bspline",
        (
            Exercise(1, "a, b, c = np.array([[0.0, 0.0], [3.0, 6.0], [6.0, 0.0]])\n"
                        "answer = np.array([(a + 4 * b + c) / 6, (c - a) / 2])",
                     array(2, 2), points=2, split=0, parts=("the point", "the tangent"),
                     exact="[[3.0, 4.0], [3.0, 0.0]]"),
            Exercise(2, "t = 3.25\n"
                        "i = int(np.floor(t))\n"
                        "answer = (i, t - i)",
                     array(2), points=2, split=0, parts=("i", "t'"),
                     exact="[3.0, 0.25]"),
            Exercise(3, "answer = [j for j in range(10 - 3) if j <= 5 <= j + 3]", integers()),
            Exercise(4, "answer = sk.BSpline(np.zeros((6, 2)), repeat_ends=True).domain",
                     array(2)),
        ),
        Explanation(
            "Sampled at equal parameter steps, a B-spline with tripled ends crowds its samples "
            "near the first and the last point. Why?",
            "With the end point repeated three times, the first segment is "
            "p0 + b3(t') (p1 - p0) and starts with the tangent (p0 - p0)/2 = 0: the speed is "
            "zero at both ends and small near them, so equal steps of the parameter move the "
            "point very little there and the samples bunch up.",
        ),
    ),
    Sheet(
        "06_physical_spline",
        (
            Exercise(1, "p1, p3 = np.array([1.0, 2.0]), np.array([6.0, 2.0])\n"
                        "answer = (p3 - p1) / 2",
                     array(2)),
            Exercise(2, "p1, p2, p3 = np.array([[1.0, 2.0], [3.0, 3.0], [6.0, 2.0]])\n"
                        "bias = 0.5\n"
                        "answer = (1 + bias) / 2 * (p2 - p1) + (1 - bias) / 2 * (p3 - p2)",
                     array(2)),
            Exercise(3, "answer = [j for j in range(6) if j - 1 <= 3 <= j + 2]", integers()),
            Exercise(4, 'answer = {"natural"}', names()),
        ),
        Explanation(
            "Moving one key of a natural spline changes the whole curve, while a Catmull-Rom "
            "spline changes only the segments near the key. Why?",
            "The natural spline comes from one global system: C2 at every key ties all the "
            "tangents together, so every key enters every segment (the change dies away by "
            "about 0.27 per segment but never becomes zero). A Catmull-Rom segment reads only "
            "its four neighbouring keys p_{j-1} .. p_{j+2}, so exactly four segments change.",
        ),
    ),
    Sheet(
        "07_arc_length",
        (
            Exercise(1, "# p(u) = (3u^2, 4u^2) as a polynomial through three points\n"
                        "curve = sk.PolynomialCurve([[0.0, 0.0], [0.75, 1.0], [3.0, 4.0]])\n"
                        "s_half = sk.arc_length(curve, end=0.5)\n"
                        "answer = (s_half, sk.ConstantSpeed(curve).parameter(0.5))",
                     numbers(2), points=2, split=0, parts=("s(0.5)", "u"),
                     exact="[1.25, 0.5 ** 0.5]"),
            Exercise(2, "# rows u = 0.25 (s = 18.53) and u = 0.375 (s = 22.05) of segment 1\n"
                        "answer = (1, 0.25 + 0.125 * (20 - 18.53) / (22.05 - 18.53))",
                     numbers(2), points=2, split=0, parts=("the segment", "u"),
                     exact="[1.0, 0.25 + 0.125 * (20 - 18.53) / (22.05 - 18.53)]"),
            Exercise(3, "answer = 8 * np.sqrt(100)  # the error falls like 1 / steps^2",
                     number()),
        ),
        Explanation(
            "Why do equal steps of the curve parameter u not give constant speed, and what "
            "does the arc-length table do about it?",
            "One step du moves the point by about |p'(u)| du: the speed decides the spacing, and "
            "a spline spends one unit of u per segment whatever its length and slows down in "
            "sharp turns. The table stores the accumulated arc length s at small u steps; a "
            "wanted distance is looked up by binary search and linear interpolation, which "
            "gives the u where the point is at that distance (u = s^-1(d L)).",
        ),
        setup="from splinekit.exercises import lesson07\n"
              "table = lesson07.lesson_table()  # the arc-length table of lesson 07\n"
              "print(table)",
    ),
    Sheet(
        "08_motion_curves",
        (
            Exercise(1, "# the speed 6t(1 - t) equals the average speed 1\n"
                        "answer = ((1 - np.sqrt(1 / 3)) / 2, (1 + np.sqrt(1 / 3)) / 2)",
                     numbers(2)),
            Exercise(2, "t1, t2 = 0.2, 0.6\n"
                        "v0 = 2 / (1 + t2 - t1)\n"
                        "answer = (v0, v0 * 0.1**2 / (2 * t1))",
                     numbers(2), points=2, split=0, parts=("v0", "d(0.1)"),
                     exact="[sk.motion.constant_acceleration(0.2, 0.6)(0.4, 1), "
                           "sk.motion.constant_acceleration(0.2, 0.6)(0.1)]"),
            Exercise(3, "answer = 12 * sk.motion.smoothstep(0.4)", number()),
        ),
        Explanation(
            "Ease in / ease out changes only the timing, not the path. Why does an object "
            "moved with smoothstep timing seem to have weight, and linear timing not?",
            "With smoothstep the object leaves the first key slowly, speeds up and brakes into "
            "the last (d'(0) = d'(1) = 0): it accelerates and decelerates like something with "
            "mass. Linear timing starts and stops at full speed at once, which no heavy object "
            "can do.",
        ),
    ),
    Sheet(
        "09_camera_and_orientation",
        (
            Exercise(1, "o, a, c = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 2.0]])\n"
                        "z = (c - o) / np.linalg.norm(c - o)\n"
                        "w = a - o\n"
                        "x = w - (w @ z) * z\n"
                        "x = x / np.linalg.norm(x)\n"
                        "answer = np.column_stack([x, np.cross(z, x), z])",
                     array(3, 3), points=3, split=1, parts=("x", "y", "z"),
                     exact="frame_from_points([0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 2.0])"),
            Exercise(2, "answer = np.cos(np.radians(120) / 2)", number()),
            Exercise(3, "answer = 0.25 * (260 - 360)  # the short way round is -100 degrees",
                     number()),
        ),
        Explanation(
            "Why not interpolate the key view directions z_i of a camera as vectors? "
            "Give the lesson's two reasons.",
            "The direction changes length: interpolated unit vectors are not unit vectors "
            "(cos(alpha/2) half way, zero for opposite directions). And the direction swings: "
            "it knows nothing about where the camera is between the keys, so it does not point "
            "at what the camera should look at; interpolating the look-at point does.",
        ),
    ),
)
