"""splinekit: the curves of a keyframe-animation lecture, as a numpy library.

Points are the rows of an ``(n, dim)`` array; the lecture's 4x4 matrices are
used exactly as printed, so one cubic segment is ``u(t) @ M.T @ points``
(the slides' ``r(t) = P · M · u(t)`` with points as columns).

What it shows students (self-check answers, words in figures) is English or
German: ``sk.set_language("de")``, else the environment variable
``SPLINEKIT_LANGUAGE``, else a ``splinekit-language`` file in the working
directory (``lessons/de/`` has one), else English; see
:mod:`splinekit.language`.
"""

import importlib

from . import motion
from .arclength import ArcLengthTable, arc_length
from .basis import (
    M_B,
    M_CR,
    M_H,
    M_I,
    M_S,
    ExactMatrix,
    blending,
    derive_matrix,
    interpolation_matrix,
    power_basis,
)
from .bezier import Bezier, BezierSpline, bernstein, bernstein_matrix
from .bspline import BSpline, bspline_basis
from .continuity import continuity
from .curve import Curve
from .hermite import CatmullRom, Hermite, KochanekBartels
from .keyfile import load_keys, save_keys
from .keyframes import INTERPOLATIONS, KeyframeAnimation, direction_path, key_path
from .kinds import KINDS, kind_weights, make_curve
from .language import get_language, set_language
from .linear import LinearSpline
from .motion import MotionCurve
from .natural import NaturalSpline
from .polynomial import PiecewiseCubic, PolynomialCurve
from .rotation import (
    axis_angle,
    frame_from_points,
    look_at_frame,
    matrix_from_quaternion,
    quaternion_from_matrix,
    rotation_2d,
    rotation_angle,
    slerp,
    slerp_matrices,
)
from .sampling import sample
from .segments import PiecewisePolynomial
from .speed import ConstantSpeed
from .weights import curve_weights, linear_weights

__version__ = "0.1.0"


def __getattr__(name: str):
    # sk.plot and sk.widgets load on first use: matplotlib and ipywidgets stay
    # out of a plain ``import splinekit``
    if name in ("plot", "widgets"):
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'splinekit' has no attribute {name!r}")

__all__ = [
    "M_B",
    "M_CR",
    "M_H",
    "M_I",
    "M_S",
    "ArcLengthTable",
    "BSpline",
    "Bezier",
    "BezierSpline",
    "CatmullRom",
    "ConstantSpeed",
    "Curve",
    "ExactMatrix",
    "Hermite",
    "INTERPOLATIONS",
    "KINDS",
    "KeyframeAnimation",
    "KochanekBartels",
    "LinearSpline",
    "MotionCurve",
    "NaturalSpline",
    "PiecewiseCubic",
    "PiecewisePolynomial",
    "PolynomialCurve",
    "arc_length",
    "axis_angle",
    "bernstein",
    "bernstein_matrix",
    "blending",
    "bspline_basis",
    "continuity",
    "curve_weights",
    "derive_matrix",
    "direction_path",
    "frame_from_points",
    "get_language",
    "interpolation_matrix",
    "key_path",
    "kind_weights",
    "linear_weights",
    "load_keys",
    "look_at_frame",
    "make_curve",
    "matrix_from_quaternion",
    "motion",
    "power_basis",
    "quaternion_from_matrix",
    "rotation_2d",
    "rotation_angle",
    "sample",
    "save_keys",
    "set_language",
    "slerp",
    "slerp_matrices",
]
