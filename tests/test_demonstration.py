"""Motion-code bits from demonstration data (section 4.4.1) on synthetic noisy trajectories.

Every trajectory is generated here from a seeded generator: positions in
metres at 100 frames per second, orientations as w-x-y-z quaternions of
the tool frame, with tracker noise of about a millimetre and a few tenths
of a degree.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from foonlogic.cli import main
from foonlogic.taxonomy.demonstration import (
    estimate_prismatic,
    estimate_recurrence,
    estimate_revolute,
    estimate_trajectory,
    rotation_matrices,
    rotation_vectors,
    velocity_axis_angles,
)

POS_NOISE = 0.001  # 1 mm
ROT_NOISE = np.radians(0.3)  # 0.3 degrees


@pytest.fixture
def rng():
    return np.random.default_rng(20200715)


# -- generators ------------------------------------------------------------------


def quat(axis, angle) -> np.ndarray:
    """Unit quaternions (w, x, y, z) for rotations by ``angle`` (array) about ``axis``."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    angle = np.atleast_1d(angle)
    return np.c_[np.cos(angle / 2), np.sin(angle / 2)[:, None] * axis]


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products of quaternion rows."""
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.c_[
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ]


def noisy_quats(rng, q: np.ndarray) -> np.ndarray:
    """``q`` times a small random rotation per frame (tracker noise)."""
    v = rng.normal(0, ROT_NOISE, (len(q), 3))
    angle = np.linalg.norm(v, axis=1)
    noise = np.c_[np.cos(angle / 2), np.sin(angle / 2)[:, None] * v / angle[:, None]]
    return qmul(q, noise)


def still(rng, n: int, where=(0.4, 0.1, 0.9)) -> np.ndarray:
    return np.asarray(where) + rng.normal(0, POS_NOISE, (n, 3))


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


def stirring(rng, cycles=5, per_cycle=80, radius=0.05):
    """Circles in a tilted plane (the bowl's), tool upright and not turning."""
    t = np.linspace(0, 2 * np.pi * cycles, cycles * per_cycle)
    plane = random_rotation(rng)[:, :2]
    pos = np.array([0.4, 0.1, 0.85]) + radius * (np.c_[np.cos(t), np.sin(t)] @ plane.T)
    pos += rng.normal(0, POS_NOISE, pos.shape)
    ori = noisy_quats(rng, np.tile([1.0, 0, 0, 0], (len(t), 1)))
    return pos, ori, plane


def chopping(rng, strokes=6, per_stroke=50, height=0.06):
    """A knife going straight up and down."""
    t = np.linspace(0, 2 * np.pi * strokes, strokes * per_stroke)
    z = 0.82 + height * (1 - np.cos(t)) / 2
    pos = np.c_[np.full_like(t, 0.5), np.full_like(t, 0.0), z] + rng.normal(
        0, POS_NOISE, (len(t), 3)
    )
    ori = noisy_quats(rng, np.tile(quat([0, 0, 1], 0.3)[0], (len(t), 1)))
    return pos, ori


def loosening_screw(rng, turns=3, frames=600):
    """A screwdriver turning about its own y axis (Fig. 4.3's frame), held in place."""
    start = quat([1, 1, 0], 0.7)
    phi = np.linspace(0, 2 * np.pi * turns, frames)
    ori = noisy_quats(rng, qmul(np.tile(start[0], (frames, 1)), quat([0, 1, 0], phi)))
    return still(rng, frames), ori


def pouring(rng):
    """A cup tilted about its x axis to 100 degrees, held, and set upright again."""
    tilt = np.r_[
        np.zeros(40),
        np.linspace(0, np.radians(100), 80),
        np.full(120, np.radians(100)),
        np.linspace(np.radians(100), 0, 80),
        np.zeros(40),
    ]
    ori = noisy_quats(rng, quat([1, 0, 0], tilt))
    return still(rng, len(tilt)), ori


# -- the four motions of the issue ----------------------------------------------------


def test_stirring_is_2d_prismatic_and_cyclical(rng):
    pos, ori, plane = stirring(rng)
    p = estimate_prismatic(pos)
    assert p.dof == 2
    assert sum(p.explained_variance[:2]) > 0.99  # Fig. 4.4: ~99%
    assert p.velocity_consistent
    normal = np.cross(plane[:, 0], plane[:, 1])
    assert abs(np.dot(p.axes[2], normal)) > 0.99  # the third PC is the plane's normal
    angles = velocity_axis_angles(pos, p.axes, step=5)
    assert abs(np.median(angles[:, 2]) - 90) < 10  # velocity normal to PC 3 (Fig. 4.4b)
    est = estimate_trajectory(pos, ori)
    assert est.recurrence.cyclical and est.recurrence.period == pytest.approx(80, abs=3)
    assert est.revolute.dof == 0
    assert est.bits() == "11000"
    assert {"stir", "mix", "beat"} <= {n.label for n in est.nearest(top=None) if n.distance == 0}


def test_chopping_is_1d_prismatic_vertical_and_cyclical(rng):
    pos, ori = chopping(rng)
    est = estimate_trajectory(pos, ori)
    assert est.prismatic.dof == 1
    assert abs(est.prismatic.axes[0][2]) > 0.99  # along z
    assert est.prismatic.velocity_consistent
    assert est.recurrence.cyclical and est.recurrence.period == pytest.approx(50, abs=3)
    assert est.revolute.dof == 0
    assert est.bits() == "10100"
    near = {n.label: n.distance for n in est.nearest(top=None)}
    assert near["chop"] == 1  # Table 4.2 codes chop acyclical


def test_loosening_a_screw_is_1d_revolute_about_y(rng):
    pos, ori = loosening_screw(rng)
    est = estimate_trajectory(pos, ori)
    assert est.prismatic.dof == 0
    r = est.revolute
    assert (r.dof, r.axes) == (1, ("y",))
    assert r.rotation_share[1] > 0.95
    assert r.axis_cosine[1] > 0.9 > max(r.axis_cosine[0], r.axis_cosine[2])  # Fig. 4.5b
    assert r.rotation_degrees[1] == pytest.approx(3 * 360, rel=0.05)  # Fig. 4.5a
    assert est.recurrence.cyclical
    assert est.bits() == "10001"
    exact = {n.label for n in est.nearest(top=None) if n.distance == 0}
    assert {"loosen (screw)", "fasten (screw)"} <= exact


def test_pouring_rotates_without_prismatic_motion(rng):
    pos, ori = pouring(rng)
    est = estimate_trajectory(pos, ori)
    assert est.prismatic.dof == 0
    assert (est.revolute.dof, est.revolute.axes) == (1, ("x",))
    assert est.revolute.max_rotation == pytest.approx(100, abs=3)
    assert not est.recurrence.cyclical
    assert est.bits() == "00001"
    assert "pour" in {n.label for n in est.nearest(top=None) if n.distance == 0}
    known = {"interaction": "non_contact", "descriptor": "hand_and_tool"}
    assert est.nearest(known=known)[0].label == "pour"


# -- the estimators one by one --------------------------------------------------------


def test_variance_threshold_is_configurable(rng):
    t = np.linspace(0, 1, 400)
    line = np.c_[0.3 * t, 0.01 * np.sin(12 * np.pi * t), np.zeros_like(t)]  # a wobbly line
    line += rng.normal(0, 0.0005, line.shape)
    assert estimate_prismatic(line).dof == 1
    assert estimate_prismatic(line, variance=0.999).dof == 2
    with pytest.raises(ValueError, match="variance"):
        estimate_prismatic(line, variance=0)


def test_a_still_tool_has_no_prismatic_dof(rng):
    assert estimate_prismatic(still(rng, 300)).dof == 0
    assert estimate_prismatic(still(rng, 300), min_extent=0.0).dof >= 2  # noise alone


def test_tumbling_is_3d_revolute(rng):
    # a tool swung about all three of its axes at once (rotation vector of
    # three sines of different frequencies, 50 degrees each)
    t = np.linspace(0, 4, 400)
    phase = rng.uniform(0, 2 * np.pi, 3)
    rv = np.radians(50) * np.sin(2 * np.pi * np.outer(t, [1.0, 1.3, 1.7]) + phase)
    angle = np.linalg.norm(rv, axis=1)
    q = np.c_[
        np.cos(angle / 2), np.sin(angle / 2)[:, None] * rv / np.maximum(angle, 1e-12)[:, None]
    ]
    r = estimate_revolute(noisy_quats(rng, q))
    assert r.dof == 3 and r.axes == ("x", "y", "z")


def test_quaternion_orders_and_matrices_agree(rng):
    _, ori = loosening_screw(rng, frames=200)
    a = estimate_revolute(ori)
    b = estimate_revolute(ori[:, [1, 2, 3, 0]], quaternion_order="xyzw")
    c = estimate_revolute(rotation_matrices(ori))
    assert a == b == c


def test_tool_axes_rename_the_rotation(rng):
    _, ori = loosening_screw(rng, frames=200)
    swap = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 1]], float)  # tool x is body y
    assert estimate_revolute(ori, tool_axes=swap).axes == ("x",)


def test_rotation_vectors():
    r = rotation_matrices(
        np.r_[
            quat([1, 0, 0], np.pi / 2),
            quat([0, 1, 0], np.pi),
            quat([0, 0, 1], 1e-9),
            quat([1, 1, 1], 2.0),
        ]
    )
    v = rotation_vectors(r)
    assert v[0] == pytest.approx([np.pi / 2, 0, 0])
    assert np.abs(v[1]) == pytest.approx([0, np.pi, 0])
    assert v[2] == pytest.approx([0, 0, 1e-9], abs=1e-12)
    assert v[3] == pytest.approx(2.0 * np.ones(3) / np.sqrt(3))


def test_recurrence(rng):
    t = np.arange(600)
    sine = np.sin(2 * np.pi * t / 120) + rng.normal(0, 0.05, t.shape)
    rec = estimate_recurrence(sine)
    assert rec.cyclical and rec.period == pytest.approx(120, abs=3)
    assert not estimate_recurrence(t.astype(float)).cyclical  # a ramp
    bump = np.exp(-(((t - 300) / 60.0) ** 2))
    assert not estimate_recurrence(bump).cyclical  # once only
    assert not estimate_recurrence(rng.normal(size=600)).cyclical  # noise
    one_cycle = np.sin(2 * np.pi * t / 600)
    assert not estimate_recurrence(one_cycle).cyclical  # needs two cycles
    with pytest.raises(ValueError):
        estimate_recurrence([1.0, 2.0])


def test_positions_only_and_orientations_only(rng):
    pos, _, _ = stirring(rng)
    est = estimate_trajectory(pos)
    assert est.revolute is None and est.bits() == "110??"
    assert est.code() == "???????110????????"
    _, ori = pouring(rng)
    est = estimate_trajectory(orientations=ori, role="passive")
    assert est.prismatic is None and est.code()[12:17] == "0??01"


def test_bad_input():
    with pytest.raises(ValueError, match="N x 3"):
        estimate_prismatic(np.zeros((10, 2)))
    with pytest.raises(ValueError, match="NaN"):
        estimate_prismatic(np.full((10, 3), np.nan))
    with pytest.raises(ValueError, match="quaternions"):
        estimate_revolute(np.zeros((10, 5)))
    with pytest.raises(ValueError, match="non-zero"):
        estimate_revolute(np.zeros((10, 4)))
    with pytest.raises(ValueError, match="positions, orientations or both"):
        estimate_trajectory()
    with pytest.raises(ValueError, match="role"):
        estimate_trajectory(np.zeros((10, 3)), role="both")


# -- the command line ----------------------------------------------------------------


def test_cli_estimate(rng, tmp_path, capsys):
    pos, ori = loosening_screw(rng)
    np.save(tmp_path / "pos.npy", pos)
    np.savetxt(tmp_path / "ori.csv", ori, delimiter=",")
    rc = main(
        [
            "motion",
            "estimate",
            "--positions",
            str(tmp_path / "pos.npy"),
            "--orientations",
            str(tmp_path / "ori.csv"),
            "--json",
        ]
    )
    out, _ = capsys.readouterr()
    d = json.loads(out)
    assert rc == 0 and d["bits"] == "10001" and d["revolute"]["axes"] == ["y"]
    assert d["nearest"][0]["distance"] == 0
    rc = main(["motion", "estimate", "--positions", str(tmp_path / "pos.npy")])
    out, _ = capsys.readouterr()
    assert rc == 0 and "prismatic   0 DOF" in out
    rc = main(["motion", "estimate", "--positions", str(tmp_path / "missing.npy")])
    _, err = capsys.readouterr()
    assert rc == 1 and "no such positions file" in err
