"""Motion-code bits from demonstration data (section 4.4.1 of the dissertation).

Preferably motion codes come from recordings of the manipulation itself.
From the tracked pose of the active tool this module estimates the
*trajectory* bits of a version 2 code:

- **prismatic DOF** (:func:`estimate_prismatic`): principal component
  analysis of the positions; the number of DOF is the number of
  principal components needed to explain at least 90% of the variance
  (``variance``, configurable), or 0 when the tool hardly moves
  (``min_extent``).  The velocity check of Fig. 4.4b compares each
  frame's displacement with the principal axes by cosine similarity:
  along an axis that carries motion the angles gather near 0° and 180°,
  along one normal to the motion near 90°.
- **revolute DOF** (:func:`estimate_revolute`): from orientations
  (quaternions or rotation matrices), the axis–angle form of each
  frame's rotation, expressed about the tool's principal axes (Fig.
  4.5).  The number of DOF is the number of tool axes that carry at
  least ``variance`` of the rotation (measured as the squared rotation
  away from the first frame, which noise does not accumulate in), or 0
  when the tool never turns more than ``min_rotation`` degrees.
- **recurrence** (:func:`estimate_recurrence`): a motion is cyclical when
  its signal correlates with itself shifted by one period, i.e. the
  normalised autocorrelation, after first dropping below zero, climbs
  back above ``threshold`` within half the recording (so two cycles at
  least are needed).

:func:`estimate_trajectory` combines the three into the five trajectory
bits (recurrence, prismatic DOF, revolute DOF) of the active (or
passive) object, places them in a partial code whose other bits are
``?`` unless given, and :meth:`TrajectoryEstimate.nearest` ranks the
known motions by the bits that are known.

Units: positions in metres (``min_extent`` is 0.01 m by default);
quaternions as ``w, x, y, z`` unless ``quaternion_order="xyzw"``.

Examples
--------
>>> rng = np.random.default_rng(0)
>>> t = np.linspace(0, 8 * np.pi, 400)                       # four circles
>>> stir = np.c_[0.05 * np.cos(t), 0.05 * np.sin(t), np.zeros_like(t)]
>>> est = estimate_trajectory(stir + rng.normal(0, 0.001, stir.shape))
>>> est.prismatic.dof, est.recurrence.cyclical, est.bits()
(2, True, '110??')
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..engine.base import Engine
from .codes import encode
from .distance import Neighbour, nearest

__all__ = [
    "PrismaticEstimate",
    "RevoluteEstimate",
    "RecurrenceEstimate",
    "TrajectoryEstimate",
    "estimate_prismatic",
    "estimate_revolute",
    "estimate_recurrence",
    "estimate_trajectory",
    "rotation_matrices",
    "rotation_vectors",
    "velocity_axis_angles",
]

AXIS_NAMES = ("x", "y", "z")


@dataclass(frozen=True)
class PrismaticEstimate:
    """What PCA says about a position trajectory.

    Attributes
    ----------
    dof : int
        Prismatic degrees of freedom, 0 to 3.
    explained_variance : tuple of float
        The share of variance of each principal component, largest first.
    axes : tuple of tuple of float
        The principal axes (unit vectors in the data's frame), in that order.
    extent : float
        The RMS distance of the positions from their mean.
    velocity_cosine : tuple of float
        Mean absolute cosine between frame displacements and each axis:
        near 1 along the motion, near 0 normal to it.
    velocity_consistent : bool
        The displacements align better with every accepted axis than with
        any rejected one (Fig. 4.4b's check); True when nothing is rejected.
    """

    dof: int
    explained_variance: tuple[float, ...]
    axes: tuple[tuple[float, ...], ...]
    extent: float
    velocity_cosine: tuple[float, ...]
    velocity_consistent: bool


@dataclass(frozen=True)
class RevoluteEstimate:
    """What the axis–angle analysis says about an orientation trajectory.

    Attributes
    ----------
    dof : int
        Revolute degrees of freedom, 0 to 3.
    axes : tuple of str
        The tool axes (``"x"``, ``"y"``, ``"z"``) that carry the rotation.
    rotation_share : tuple of float
        Per tool axis, its share of the squared rotation away from the
        first frame.
    rotation_degrees : tuple of float
        Per tool axis, the summed absolute frame-to-frame rotation about
        it, in degrees (Fig. 4.5a).
    max_rotation : float
        The largest rotation away from the first frame, in degrees.
    axis_cosine : tuple of float
        Per tool axis, the rotation-weighted mean absolute cosine between
        each frame's rotation axis K and the tool axis (Fig. 4.5b).
    """

    dof: int
    axes: tuple[str, ...]
    rotation_share: tuple[float, ...]
    rotation_degrees: tuple[float, ...]
    max_rotation: float
    axis_cosine: tuple[float, ...]


@dataclass(frozen=True)
class RecurrenceEstimate:
    """Whether a trajectory repeats itself.

    Attributes
    ----------
    cyclical : bool
        The autocorrelation comes back above the threshold.
    period : int or None
        If cyclical, the first lag (in frames) whose autocorrelation
        comes within 10% of the best repetition's: one period, not a
        multiple of it.
    strength : float
        The autocorrelation at that lag (if not cyclical: the best one
        after the first drop below zero; 0 if it never drops).
    """

    cyclical: bool
    period: int | None
    strength: float


@dataclass(frozen=True)
class TrajectoryEstimate:
    """The trajectory attributes estimated from a demonstration.

    ``prismatic`` is None without positions, ``revolute`` None without
    orientations; the bits of what is missing stay unknown (``?``).
    """

    prismatic: PrismaticEstimate | None
    revolute: RevoluteEstimate | None
    recurrence: RecurrenceEstimate
    role: str = "active"
    engine: Engine | None = field(default=None, compare=False, repr=False)

    def attributes(self) -> dict:
        """The role's trajectory attributes (``None`` where unknown)."""
        r = self.role
        return {
            f"{r}_recurrence": "cyclical" if self.recurrence.cyclical else "acyclical",
            f"{r}_prismatic": None if self.prismatic is None else self.prismatic.dof,
            f"{r}_revolute": None if self.revolute is None else self.revolute.dof,
        }

    def code(self, known: Mapping | None = None) -> str:
        """A partial version 2 code: these trajectory bits, plus ``known`` attributes."""
        attrs = dict(known or {})
        attrs.update({k: v for k, v in self.attributes().items() if v is not None})
        return encode(attrs, 2, partial=True, engine=self.engine)

    def bits(self) -> str:
        """The five trajectory bits (recurrence, prismatic, revolute; ``?`` if unknown)."""
        c = self.code()
        start = 7 if self.role == "active" else 12
        return c[start : start + 5]

    def nearest(
        self, metric: str = "hamming", top: int | None = 5, known: Mapping | None = None
    ) -> list[Neighbour]:
        """The known motions nearest this estimate, by the bits that are known."""
        return nearest(self.code(known), metric, version=2, top=top, engine=self.engine)

    def to_json(self) -> dict:
        """A JSON-ready summary: attributes, bits, partial code and the estimates."""
        out = {
            "role": self.role,
            "bits": self.bits(),
            "code": self.code(),
            "attributes": self.attributes(),
            "recurrence": {
                "cyclical": self.recurrence.cyclical,
                "period": self.recurrence.period,
                "strength": round(self.recurrence.strength, 4),
            },
        }
        if self.prismatic is not None:
            p = self.prismatic
            out["prismatic"] = {
                "dof": p.dof,
                "explained_variance": _r(p.explained_variance),
                "extent": round(p.extent, 6),
                "velocity_cosine": _r(p.velocity_cosine),
                "velocity_consistent": p.velocity_consistent,
            }
        if self.revolute is not None:
            q = self.revolute
            out["revolute"] = {
                "dof": q.dof,
                "axes": list(q.axes),
                "rotation_share": _r(q.rotation_share),
                "rotation_degrees": _r(q.rotation_degrees),
                "max_rotation": round(q.max_rotation, 3),
                "axis_cosine": _r(q.axis_cosine),
            }
        return out


def _r(values, nd: int = 4) -> list[float]:
    return [round(float(v), nd) for v in values]


# ---------------------------------------------------------------------------
# prismatic


def _positions(positions) -> np.ndarray:
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions must be an N x 3 array, not shape {p.shape}")
    if len(p) < 3:
        raise ValueError("positions need at least 3 frames")
    if not np.isfinite(p).all():
        raise ValueError("positions hold NaN or infinite values")
    return p


def velocity_axis_angles(positions, axes, step: int = 1) -> np.ndarray:
    """Angles (degrees, 0-180) between each frame's displacement and each axis.

    Parameters
    ----------
    positions : array (N, 3)
    axes : array (k, 3)
        Unit vectors, one per row.
    step : int
        Frames between the two positions of a displacement.

    Returns
    -------
    array (M, k)
        One row per displacement that is not zero.
    """
    p = _positions(positions)
    a = np.asarray(axes, dtype=float).reshape(-1, 3)
    v = p[step:] - p[:-step]
    norms = np.linalg.norm(v, axis=1)
    v = v[norms > 0] / norms[norms > 0, None]
    return np.degrees(np.arccos(np.clip(v @ a.T, -1.0, 1.0)))


def estimate_prismatic(
    positions, *, variance: float = 0.9, min_extent: float = 0.01, step: int = 1
) -> PrismaticEstimate:
    """Prismatic DOF of a position trajectory by PCA.

    Parameters
    ----------
    positions : array (N, 3)
        The tool's positions, one row per frame.
    variance : float
        The share of variance the accepted components must explain (0.9).
    min_extent : float
        Below this RMS distance from the mean position the tool is taken
        not to move (0 DOF); in the positions' unit (0.01 for metres).
    step : int
        Frames between the two positions of a displacement (velocity check).

    Raises
    ------
    ValueError
        For a malformed array or a ``variance`` outside (0, 1].
    """
    if not 0 < variance <= 1:
        raise ValueError(f"variance must be in (0, 1], not {variance}")
    p = _positions(positions)
    c = p - p.mean(axis=0)
    extent = float(np.sqrt((c**2).sum(axis=1).mean()))
    _, s, vt = np.linalg.svd(c, full_matrices=False)
    var = s**2
    ratio = var / var.sum() if var.sum() > 0 else np.zeros_like(var)
    if extent < min_extent or var.sum() == 0:
        dof = 0
    else:
        dof = int(np.searchsorted(np.cumsum(ratio), variance - 1e-12) + 1)
        dof = min(dof, 3)
    cos = np.abs(np.cos(np.radians(velocity_axis_angles(p, vt, step))))
    mean_cos = cos.mean(axis=0) if len(cos) else np.zeros(3)
    accepted, rejected = mean_cos[:dof], mean_cos[dof:]
    consistent = bool(len(accepted) == 0 or len(rejected) == 0 or accepted.min() > rejected.max())
    return PrismaticEstimate(
        dof,
        tuple(float(r) for r in ratio),
        tuple(tuple(float(x) for x in row) for row in vt),
        extent,
        tuple(float(m) for m in mean_cos),
        consistent,
    )


# ---------------------------------------------------------------------------
# revolute


def rotation_matrices(orientations, quaternion_order: str = "wxyz") -> np.ndarray:
    """Rotation matrices (N, 3, 3) from quaternions (N, 4) or matrices (N, 3, 3).

    Quaternions are normalised; ``quaternion_order`` is ``"wxyz"`` or ``"xyzw"``.

    Raises
    ------
    ValueError
        For another shape, a zero quaternion or an unknown order.
    """
    o = np.asarray(orientations, dtype=float)
    if o.ndim == 3 and o.shape[1:] == (3, 3):
        if not np.isfinite(o).all():
            raise ValueError("orientations hold NaN or infinite values")
        return o
    if o.ndim != 2 or o.shape[1] != 4:
        raise ValueError(
            f"orientations must be N x 4 quaternions or N x 3 x 3 matrices, not shape {o.shape}"
        )
    if quaternion_order == "xyzw":
        o = o[:, [3, 0, 1, 2]]
    elif quaternion_order != "wxyz":
        raise ValueError(f"quaternion_order must be 'wxyz' or 'xyzw', not {quaternion_order!r}")
    n = np.linalg.norm(o, axis=1)
    if not np.isfinite(n).all() or (n == 0).any():
        raise ValueError("quaternions must be finite and non-zero")
    w, x, y, z = (o / n[:, None]).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def rotation_vectors(matrices) -> np.ndarray:
    """Axis–angle vectors θ·K (M, 3) of rotation matrices (M, 3, 3), θ in [0, π]."""
    r = np.asarray(matrices, dtype=float)
    cos = np.clip((np.trace(r, axis1=1, axis2=2) - 1) / 2, -1.0, 1.0)
    theta = np.arccos(cos)
    w = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], -1)
    s = np.sin(theta)
    out = np.zeros_like(w)
    general = s > 1e-6
    out[general] = w[general] * (theta[general] / (2 * s[general]))[:, None]
    small = ~general & (theta < np.pi / 2)
    out[small] = w[small] / 2
    for i in np.flatnonzero(~general & (theta >= np.pi / 2)):  # a half turn
        m = r[i]
        k = np.sqrt(np.clip((np.diag(m) + 1) / 2, 0, None))
        j = int(np.argmax(k))
        for a in range(3):
            if a != j and (m[j, a] + m[a, j]) < 0:
                k[a] = -k[a]
        out[i] = theta[i] * k / np.linalg.norm(k)
    return out


def estimate_revolute(
    orientations,
    *,
    variance: float = 0.9,
    min_rotation: float = 15.0,
    tool_axes=None,
    quaternion_order: str = "wxyz",
) -> RevoluteEstimate:
    """Revolute DOF of an orientation trajectory by axis–angle analysis.

    Parameters
    ----------
    orientations : array (N, 4) or (N, 3, 3)
        The tool's orientation per frame (tool frame to world).
    variance : float
        The share of rotation the accepted tool axes must carry (0.9).
    min_rotation : float
        Degrees the tool must turn away from its first orientation, at
        some frame, to have any revolute DOF.
    tool_axes : array (3, 3), optional
        The tool's principal axes as columns, in the orientation's body
        frame; the body axes themselves by default.
    quaternion_order : {"wxyz", "xyzw"}

    Raises
    ------
    ValueError
        For malformed input or a ``variance`` outside (0, 1].
    """
    if not 0 < variance <= 1:
        raise ValueError(f"variance must be in (0, 1], not {variance}")
    r = rotation_matrices(orientations, quaternion_order)
    if len(r) < 3:
        raise ValueError("orientations need at least 3 frames")
    t = np.eye(3) if tool_axes is None else np.asarray(tool_axes, dtype=float)
    if t.shape != (3, 3):
        raise ValueError("tool_axes must be a 3 x 3 matrix (axes as columns)")
    # rotation away from the first frame, about the first frame's tool axes
    excursion = rotation_vectors(np.einsum("ji,njk->nik", r[0], r)) @ t
    # frame-to-frame rotation, about the current tool axes (Fig. 4.5)
    step = rotation_vectors(np.einsum("nji,njk->nik", r[:-1], r[1:])) @ t
    energy = (excursion**2).sum(axis=0)
    share = energy / energy.sum() if energy.sum() > 0 else np.zeros(3)
    max_rotation = float(np.degrees(np.linalg.norm(excursion, axis=1).max()))
    angles = np.linalg.norm(step, axis=1)
    if angles.sum() > 0:
        k = np.abs(step[angles > 0] / angles[angles > 0, None])
        axis_cos = (k * angles[angles > 0, None]).sum(axis=0) / angles.sum()
    else:
        axis_cos = np.zeros(3)
    axes: tuple[str, ...]
    if max_rotation < min_rotation or energy.sum() == 0:
        dof, axes = 0, ()
    else:
        order = np.argsort(-share, kind="stable")
        dof = int(np.searchsorted(np.cumsum(share[order]), variance - 1e-12) + 1)
        dof = min(dof, 3)
        axes = tuple(AXIS_NAMES[i] for i in sorted(order[:dof]))
    return RevoluteEstimate(
        dof,
        axes,
        tuple(float(x) for x in share),
        tuple(float(x) for x in np.degrees(np.abs(step).sum(axis=0))),
        max_rotation,
        tuple(float(x) for x in axis_cos),
    )


# ---------------------------------------------------------------------------
# recurrence


def estimate_recurrence(
    signal, *, threshold: float = 0.5, min_cycles: int = 2
) -> RecurrenceEstimate:
    """Whether a (multichannel) signal is cyclical, by its autocorrelation.

    Parameters
    ----------
    signal : array (N,) or (N, c)
        One row per frame (positions, orientation matrix entries, ...).
    threshold : float
        The autocorrelation a repetition must reach (0.5).
    min_cycles : int
        Lags up to ``N // min_cycles`` are tried, so this many cycles at
        least must be recorded.

    Raises
    ------
    ValueError
        For fewer than 4 frames.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    x = x.reshape(len(x), -1)
    n = len(x)
    if n < 4:
        raise ValueError("a recurrence check needs at least 4 frames")
    x = x - x.mean(axis=0)
    if not np.any(x):
        return RecurrenceEstimate(False, None, 0.0)
    lags = np.arange(1, max(2, n // max(1, min_cycles)) + 1)
    r = np.empty(len(lags))
    for i, lag in enumerate(lags):
        a, b = x[:-lag], x[lag:]
        den = np.sqrt((a * a).sum() * (b * b).sum())
        r[i] = (a * b).sum() / den if den > 0 else 0.0
    below = np.flatnonzero(r < 0)
    if len(below) == 0:
        return RecurrenceEstimate(False, None, 0.0)
    after = np.arange(below[0], len(r))
    peak = float(r[after].max())
    if peak < threshold:
        return RecurrenceEstimate(False, None, max(peak, 0.0))
    # the period is the first lag that comes close to the best repetition
    # (its multiples correlate about as well)
    first = after[np.flatnonzero(r[after] >= 0.9 * peak)[0]]
    while first + 1 < len(r) and r[first + 1] > r[first]:
        first += 1
    return RecurrenceEstimate(True, int(lags[first]), float(r[first]))


# ---------------------------------------------------------------------------
# everything together


def estimate_trajectory(
    positions=None,
    orientations=None,
    *,
    role: str = "active",
    variance: float = 0.9,
    rotation_variance: float | None = None,
    min_extent: float = 0.01,
    min_rotation: float = 15.0,
    recurrence_threshold: float = 0.5,
    tool_axes=None,
    quaternion_order: str = "wxyz",
    engine: Engine | None = None,
) -> TrajectoryEstimate:
    """The trajectory bits of a version 2 code from a demonstration.

    Parameters
    ----------
    positions : array (N, 3), optional
        The tool's positions (needed for the prismatic DOF).
    orientations : array (N, 4) or (N, 3, 3), optional
        The tool's orientations (needed for the revolute DOF).
    role : {"active", "passive"}
        Whose trajectory bits these are.
    variance, rotation_variance : float
        Shares of variance (positions) and rotation (orientations) to
        explain; ``rotation_variance`` defaults to ``variance``.
    min_extent, min_rotation, recurrence_threshold, tool_axes, quaternion_order
        As in :func:`estimate_prismatic`, :func:`estimate_revolute` and
        :func:`estimate_recurrence`.

    The recurrence is taken from the moving parts: the principal
    component scores of the accepted prismatic axes and the entries of
    the rotation away from the first frame, when there is rotation; the
    motion is cyclical if either repeats.

    Raises
    ------
    ValueError
        If neither positions nor orientations are given, or for bad input.
    """
    if role not in ("active", "passive"):
        raise ValueError(f"role must be 'active' or 'passive', not {role!r}")
    if positions is None and orientations is None:
        raise ValueError("give positions, orientations or both")
    pris = rev = None
    signals = []
    if positions is not None:
        p = _positions(positions)
        pris = estimate_prismatic(p, variance=variance, min_extent=min_extent)
        if pris.dof:
            axes = np.asarray(pris.axes[: pris.dof])
            signals.append((p - p.mean(axis=0)) @ axes.T)
    if orientations is not None:
        r = rotation_matrices(orientations, quaternion_order)
        rev = estimate_revolute(
            r,
            variance=rotation_variance or variance,
            min_rotation=min_rotation,
            tool_axes=tool_axes,
        )
        if rev.dof:
            signals.append(np.einsum("ji,njk->nik", r[0], r).reshape(len(r), 9))
    recs = [estimate_recurrence(s, threshold=recurrence_threshold) for s in signals]
    if recs:
        rec = max(recs, key=lambda e: (e.cyclical, e.strength))
    else:
        rec = RecurrenceEstimate(False, None, 0.0)
    return TrajectoryEstimate(pris, rev, rec, role, engine)
