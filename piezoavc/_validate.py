"""Input checks shared by the parameter dataclasses and the numeric functions.

One set of rules for every public argument:

- a number must be a real number (``int``, ``float`` or a NumPy real scalar); strings,
  booleans, complex numbers and containers are refused, never converted;
- an array argument must hold real numbers (a list, a tuple or a real ndarray);
  strings and object arrays are refused;
- an object argument (a :class:`~piezoavc.Helicopter`, say) must be an instance of
  its class: a ``dict`` or a tuple with the same fields is refused;
- an option must be one of the listed strings.

A value of the wrong kind raises :class:`ParameterTypeError` (a subclass of both
``TypeError`` and ``ValueError``); a number out of its range raises ``ValueError``.
Messages name the parameter, the allowed range and the unit as a sentence, and print
numbers as plain Python numbers (``-1.0``, not ``np.float64(-1.0)``).
"""

from __future__ import annotations

import importlib
import math
from numbers import Real

import numpy as np


class ParameterTypeError(TypeError, ValueError):
    """An argument of the wrong kind (a string for a number, a dict for a Helicopter, ...)."""


def show(value) -> str:
    """``value`` as it should appear in a message: NumPy scalars as plain Python numbers."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, np.ndarray):
        if value.size <= 4:
            return repr(value.tolist())
        return f"an array of shape {value.shape}"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _unit(unit: str) -> str:
    return f", in {unit}" if unit else ""


_PLAIN_REALS = (float, int, np.float64)  # exact types: bool (a subclass of int) is not among them


def _real_scalar(name: str, value, requirement: str, unit: str) -> float:
    if type(value) in _PLAIN_REALS:  # the common case, without the slow ABC check below
        return float(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        raise ParameterTypeError(
            f"{name} must be {requirement}{_unit(unit)}; got {show(value)} of type {type(value).__name__}"
        )
    return float(value)


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number > 0, else raise."""
    requirement = "a finite real number > 0"
    number = _real_scalar(name, value, requirement, unit)
    if not math.isfinite(number) or number <= 0.0:
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; got {show(number)}")
    return number


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number >= 0, else raise."""
    requirement = "a finite real number >= 0"
    number = _real_scalar(name, value, requirement, unit)
    if not math.isfinite(number) or number < 0.0:
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; got {show(number)}")
    return number


def finite(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite real number, else raise."""
    requirement = "a finite real number"
    number = _real_scalar(name, value, requirement, unit)
    if not math.isfinite(number):
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; got {show(number)}")
    return number


def integer_at_least(name: str, value, minimum: int) -> int:
    """Return ``value`` if it is an integer >= ``minimum``, else raise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ParameterTypeError(
            f"{name} must be an integer >= {minimum}; got {show(value)} of type {type(value).__name__}"
        )
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {show(value)}")
    return int(value)


def choice(name: str, value, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``, else raise."""
    if not isinstance(value, str):
        raise ParameterTypeError(f"{name} must be one of {allowed!r}; got {show(value)} of type {type(value).__name__}")
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed!r}; got {value!r}")
    return value


def instance(name: str, value, cls):
    """Return ``value`` if it is an instance of ``cls``, else raise :class:`ParameterTypeError`."""
    if not isinstance(value, cls):
        raise ParameterTypeError(
            f"{name} must be a piezoavc.{cls.__name__}; got {show(value)} of type {type(value).__name__}"
            + (f" (build one with piezoavc.{cls.__name__}(**values))" if isinstance(value, dict) else "")
        )
    return value


def finite_array(
    name: str, value, *, positive_only: bool = False, nonnegative: bool = False, unit: str = ""
) -> np.ndarray:
    """Return ``value`` as a float ndarray if every entry is a finite real number (and > 0 / >= 0)."""
    requirement = "finite real numbers" + (" > 0" if positive_only else " >= 0" if nonnegative else "")
    if isinstance(value, (str, bytes, dict, set)):
        raise ParameterTypeError(
            f"{name} must be {requirement}{_unit(unit)}; got {show(value)} of type {type(value).__name__}"
        )
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):  # ragged nested sequences
        raise ParameterTypeError(f"{name} must be {requirement}{_unit(unit)}; got {show(value)}") from None
    if raw.dtype.kind not in "iuf":
        raise ParameterTypeError(
            f"{name} must be {requirement}{_unit(unit)}; got {show(value)} (array of dtype {raw.dtype})"
        )
    array = raw.astype(float, copy=False)
    bad = ~np.isfinite(array)
    if np.any(bad):
        raise ValueError(
            f"{name} must be {requirement}{_unit(unit)}; got {int(bad.sum())} non-finite "
            f"entr{'y' if bad.sum() == 1 else 'ies'} ({show(array[bad].flat[0])})"
        )
    if positive_only and np.any(array <= 0.0):
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; the smallest entry is {show(array.min())}")
    if nonnegative and np.any(array < 0.0):
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; the smallest entry is {show(array.min())}")
    return array


def in_range(name: str, value, low: float, high: float, unit: str = "") -> float:
    """Return ``value`` as a float if it is a finite number in [low, high], else raise."""
    requirement = f"a number in [{low:g}, {high:g}]"
    number = _real_scalar(name, value, requirement, unit)
    if not math.isfinite(number) or not low <= number <= high:
        raise ValueError(f"{name} must be {requirement}{_unit(unit)}; got {show(number)}")
    return number


def require(module: str, extra: str, purpose: str):
    """Import the optional dependency ``module`` or say which extra installs it."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as error:
        if error.name != module.split(".")[0]:
            raise
        raise ModuleNotFoundError(
            f"{purpose} needs the optional dependency {module!r}, which is not installed; "
            f'install it with: pip install "piezoavc[{extra}]"',
            name=module,
        ) from None


# ------------------------------------------------------------------- warnings


class PiezoavcWarning(UserWarning):
    """Base class of the warnings piezoavc issues about its inputs."""


class ForcingWarning(PiezoavcWarning):
    """A verdict computed at a frequency the caller did not give (a helicopter without forcing)."""


class RadiansWarning(PiezoavcWarning):
    """A phase in degrees that looks like radians (``|eta| <= 2 pi`` and not a whole number of degrees)."""


class PhysicalRangeWarning(PiezoavcWarning):
    """A value far outside the physical range of its field (a unit slip, most likely)."""


#: Plausible ranges ``(low, high, unit)`` of the physical inputs; outside, a
#: :class:`PhysicalRangeWarning` names the range. Wide on purpose: only unit slips
#: (millimetres for metres, grams for kilograms) should trigger them.
PLAUSIBLE = {
    "M_H": (1.0, 2.0e4, "kg"),
    "M_F": (10.0, 2.0e5, "kg"),
    "K": (1.0e3, 1.0e11, "N/m"),
    "forcing": (0.1, 1.0e5, "rad/s"),
    "t_piezo": (1.0e-6, 10.0e-3, "m"),
    "t_metal": (0.0, 10.0e-3, "m"),
    "diameter": (1.0e-4, 0.5, "m"),
    "length": (1.0e-4, 1.0, "m"),
    "load_amplitude": (0.0, 1.0e6, "N"),
}


def plausible(name: str, value, unit: str = "", key: str | None = None, stacklevel: int = 3) -> None:
    """Warn (:class:`PhysicalRangeWarning`) if ``value`` lies outside :data:`PLAUSIBLE` for its field."""
    low, high, unit_ = PLAUSIBLE[key or name]
    if type(value) in _PLAIN_REALS and low <= float(value) <= high:  # a plain number in range: no array
        return
    array = np.asarray(value, dtype=float)
    if array.size and (np.any(array < low) or np.any(array > high)):
        import warnings

        bad = array[(array < low) | (array > high)].flat[0]
        warnings.warn(
            f"{name} = {show(float(bad))} {unit or unit_} is far outside the physical range "
            f"[{low:g}, {high:g}] {unit_} of its field; check the unit (SI: {unit_})",
            PhysicalRangeWarning,
            stacklevel=stacklevel,
        )


def phase_in_degrees(name: str, value, stacklevel: int = 3) -> None:
    """Warn (:class:`RadiansWarning`) where a phase in degrees looks like radians.

    That is ``1e-3 <= |eta| <= 2 pi`` and ``eta`` not a whole number of degrees (pi, pi/2,
    1.5 pi, ...); 0, 1, 2, ... 6 deg pass silently.
    """
    array = np.asarray(value, dtype=float)
    if not array.size:
        return
    magnitude = np.abs(array)
    suspicious = (magnitude >= 1.0e-3) & (magnitude <= 2.0 * math.pi) & (array != np.round(array))
    if np.any(suspicious):
        import warnings

        first = float(array[suspicious].flat[0])
        warnings.warn(
            f"{name} is in degrees, but {show(first)} looks like radians "
            f"({math.degrees(first):.4g} deg); pass degrees (e.g. 180 for pi)",
            RadiansWarning,
            stacklevel=stacklevel,
        )


def nonempty(name: str, array: np.ndarray) -> np.ndarray:
    """Refuse an empty array (ValueError naming the parameter)."""
    if array.size == 0:
        raise ValueError(f"{name} must hold at least one value; got an empty array")
    return array
