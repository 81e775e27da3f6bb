from __future__ import annotations

import numpy as np

from cosim.damage import ContactTracker, contact_kind, damage_points, penetration


def box(x, y, yaw=0.0, length=4.5, width=1.8):
    return (x, y, yaw, length, width)


def test_separating_axis_overlap_and_gap() -> None:
    assert penetration(box(0, 0), box(4.4, 0)) is not None  # 0.1 m overlap end to end
    assert penetration(box(0, 0), box(4.8, 0)) is None  # 0.3 m apart
    assert penetration(box(0, 0), box(0, 2.1)) is None  # side by side, 0.3 m apart
    assert penetration(box(0, 0), box(0, 1.7)) is not None  # side by side, overlapping
    # Rotated: a car at 45 degrees whose corner is clear of the other's side.
    assert penetration(box(0, 0), box(0, 3.5, yaw=np.pi / 4)) is None  # 0.37 m clear
    assert penetration(box(0, 0), box(0, 3.0, yaw=np.pi / 4)) is not None


def test_kind_from_the_least_penetration_axis() -> None:
    depth, axis = penetration(box(0, 0), box(4.3, 0.2))
    assert contact_kind(axis, 0.0, 0.0) == "rear"
    depth, axis = penetration(box(0, 0), box(0.5, 1.6))
    assert contact_kind(axis, 0.0, 0.0) == "side"
    depth, axis = penetration(box(0, 0), box(4.3, 0.0, yaw=np.pi))
    assert contact_kind(axis, 0.0, np.pi) == "frontal"


def test_one_contact_per_episode_with_separation() -> None:
    tracker = ContactTracker(step_s=0.1, separation_s=0.5)
    ids = ["a", "b"]
    speeds = np.array([10.0, 8.0])
    touching = np.array([box(0, 0), box(4.3, 0)])
    apart = np.array([box(0, 0), box(6.0, 0)])
    found = []
    for boxes in [touching, touching, apart, touching, touching]:  # a short gap: same episode
        found += tracker.update(0.0, ids, boxes, speeds)
    assert len(found) == 1 and found[0].kind == "rear" and found[0].source == "geometry"
    for _ in range(6):  # apart for 0.6 s: the episode ends
        found += tracker.update(0.0, ids, apart, speeds)
    found += tracker.update(1.0, ids, touching, speeds)
    assert len(found) == 2


def test_sumo_reports_merge_with_geometry() -> None:
    tracker = ContactTracker(step_s=0.1)
    boxes = np.array([box(0, 0), box(4.8, 0)])  # apart by geometry, SUMO says contact
    new = tracker.update(0.0, ["a", "b"], boxes, np.array([5.0, 0.0]), [("b", "a")])
    assert [(c.a, c.b, c.source) for c in new] == [("a", "b", "sumo")]
    assert tracker.update(0.1, ["a", "b"], boxes, np.array([5.0, 0.0]), [("a", "b")]) == []


def test_damage_points_scale_with_impact_speed() -> None:
    assert damage_points(0.0) == 1
    assert damage_points(10.0) == 36
