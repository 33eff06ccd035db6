"""The phone on the platform (the simulator's virtual phone): a recording as rows."""

import pytest

COLUMNS = [
    "t_s", "measured_x_m_s2", "measured_y_m_s2", "measured_z_m_s2",
    "commanded_x_m_s2", "commanded_y_m_s2", "commanded_z_m_s2",
]


def test_a_recording_during_a_move_has_measured_and_commanded_rows(robot):
    rows = robot.platform.record(seconds=0.2, during=lambda: robot.move_by(0.08, 0, 0))
    assert len(rows) > 30
    assert list(rows[0]) == COLUMNS
    times = [row["t_s"] for row in rows]
    assert times[0] == 0 and times == sorted(times)
    # The planner commanded an acceleration along x, then a braking.
    xs = [row["commanded_x_m_s2"] for row in rows]
    assert max(xs) > 0.05 and min(xs) < -0.05
    assert all(row["commanded_y_m_s2"] == pytest.approx(0) for row in rows)


def test_align_puts_the_phones_samples_in_the_robots_axes(phone_robot):
    alignment = phone_robot.platform.align()
    assert alignment["pairs_used"] >= 20 and 0 <= alignment["rms_residual_m_s2"] < 0.2
    assert phone_robot.platform.hub["frame"] == "robot"
    assert phone_robot.platform.record(seconds=0.1)[0]["t_s"] == 0
