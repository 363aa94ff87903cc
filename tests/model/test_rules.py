"""Goal crossings and the referee's replacement spots (rep(), spec/rules.md)."""

from __future__ import annotations

import numpy as np
import pytest

from gsscli.configs.models import FieldConfig, RefereeConfig
from gsscli.model.rules import (
    GOAL_AGAINST,
    GOAL_FOR,
    IN_PLAY,
    LINE_END_MINUS,
    LINE_END_PLUS,
    LINE_NONE,
    LINE_SIDE,
    OUT,
    ball_path,
    first_crossing,
    replacement,
)
from gsscli.model.scoring import make_geometry

GEO = make_geometry(FieldConfig(), RefereeConfig())
# Default field: goal lines x = ±2.7, side lines y = ±1.8, posts y = ±0.4;
# throw-in lines y = ±1.4 running between x = ±1.7.


def path(b0: tuple[float, float], p: tuple[float, float]) -> tuple[int, list[float]]:
    out = ball_path(GEO, np.array(b0), np.array([p]))
    return int(out.code[0]), out.final[0].tolist()


def test_target_in_the_field_stays() -> None:
    assert path((0.0, 0.0), (1.0, 1.0)) == (IN_PLAY, [1.0, 1.0])


def test_crossing_the_attacked_goal_line_between_the_posts_scores() -> None:
    # (0, 0) → (3.0, 0.1) meets x = 2.7 at y = 0.09 < 0.4.
    assert path((0.0, 0.0), (3.0, 0.1))[0] == GOAL_FOR
    # The end point may be far beyond the goal: what counts is the crossing.
    assert path((2.0, 0.0), (6.0, 0.2))[0] == GOAL_FOR


def test_crossing_the_own_goal_line_between_the_posts_concedes() -> None:
    assert path((-2.0, 0.0), (-3.0, -0.3))[0] == GOAL_AGAINST


def test_out_over_the_attacked_end_line_goes_to_the_halfway_point() -> None:
    # (0, 0) → (3.0, 1.0) crosses x = 2.7 at y = 0.9, outside the posts: the own team
    # attacks that goal, so the ball goes to the halfway point of the throw-in line.
    assert path((0.0, 0.0), (3.0, 1.0)) == (OUT, pytest.approx([0.0, 1.4]))


def test_out_over_the_own_end_line_goes_to_the_corner_point() -> None:
    assert path((0.0, 0.0), (-3.0, -1.0)) == (OUT, pytest.approx([-1.7, -1.4]))


def test_out_over_a_side_line_goes_1m_towards_the_own_goal() -> None:
    # Crossing y = 1.8 at x = 0.5 → (0.5 − 1.0, 1.4).
    code, final = path((0.5, 1.0), (0.5, 2.0))
    assert code == OUT
    np.testing.assert_allclose(final, [-0.5, 1.4])


def test_side_line_replacement_is_clipped_to_the_end_margins() -> None:
    code, final = path((-1.5, -1.0), (-1.5, -2.5))
    assert code == OUT
    np.testing.assert_allclose(final, [-1.7, -1.4])  # −2.5 clipped to −1.7


def test_the_first_line_crossed_decides() -> None:
    # (2.0, 1.5) → (3.0, 2.5): meets y = 1.8 at t = 0.3 (x = 2.3) before x = 2.7 (t = 0.7).
    line, crossing = first_crossing(GEO, np.array([2.0, 1.5]), np.array([[3.0, 2.5]]))
    assert line[0] == LINE_SIDE
    np.testing.assert_allclose(crossing[0], [2.3, 1.8])
    assert path((2.0, 1.5), (3.0, 2.5)) == (OUT, pytest.approx([1.3, 1.4]))


@pytest.mark.parametrize(
    ("line", "crossing", "expected"),
    [
        (LINE_SIDE, (0.5, 1.8), (1.5, 1.4)),  # 1 m towards the toucher's own goal (+x)
        (LINE_END_PLUS, (2.7, 1.0), (1.7, 1.4)),  # its own end line: corner point
        (LINE_END_MINUS, (-2.7, -1.0), (0.0, -1.4)),  # the end line it attacks: halfway
    ],
)
def test_replacement_against_a_toucher_attacking_minus_x(
    line: int, crossing: tuple[float, float], expected: tuple[float, float]
) -> None:
    out = replacement(GEO, np.array([line], dtype=np.int8), np.array([crossing]), False)
    np.testing.assert_allclose(out[0], expected)


def test_ball_path_is_vectorised_over_targets() -> None:
    targets = np.array([[1.0, 1.0], [3.0, 0.1], [3.0, 1.0], [0.5, 2.5]])
    out = ball_path(GEO, np.array([0.5, 1.0]), targets)
    assert out.code.tolist() == [IN_PLAY, GOAL_FOR, OUT, OUT]


def test_ball_path_reports_line_crossing_and_final_for_every_outcome() -> None:
    # Integer input is fine: in play, a goal (final = the target), out over the
    # attacked end line (the halfway point), out over a side line.
    out = ball_path(GEO, (0, 0), [(1, 1), (3, 0), (3, 1), (1, 3)])
    assert out.code.dtype == np.int8 and out.line.dtype == np.int8
    assert out.code.tolist() == [IN_PLAY, GOAL_FOR, OUT, OUT]
    assert out.line.tolist() == [LINE_NONE, LINE_END_PLUS, LINE_END_PLUS, LINE_SIDE]
    np.testing.assert_allclose(out.crossing, [[1, 1], [2.7, 0], [2.7, 0.9], [0.6, 1.8]])
    np.testing.assert_allclose(out.final, [[1, 1], [3, 0], [0, 1.4], [-0.4, 1.4]])
    # All targets in the field: every row in play, on no line, where it was aimed.
    inside = ball_path(GEO, (0, 0), [(1, 1), (-2, -1)])
    assert inside.line.tolist() == [LINE_NONE, LINE_NONE]
    np.testing.assert_array_equal(inside.final, [[1, 1], [-2, -1]])


def test_first_crossing_of_a_target_in_the_field_is_none_at_the_target() -> None:
    line, crossing = first_crossing(GEO, np.array([0.0, 0.0]),
                                    np.array([[1.0, 1.0], [3.0, 1.0]]))
    assert line.tolist() == [LINE_NONE, LINE_END_PLUS]
    np.testing.assert_allclose(crossing, [[1.0, 1.0], [2.7, 0.9]])


def test_replacement_clips_at_both_ends_and_leaves_rows_in_play() -> None:
    # A toucher attacking −x: side-line replacement 1 m towards +x, clipped to +1.7.
    lines = np.array([LINE_SIDE, LINE_NONE], dtype=np.int8)
    out = replacement(GEO, lines, np.array([[1.5, -1.8], [0.3, 0.2]]), False)
    np.testing.assert_allclose(out, [[1.7, -1.4], [0.3, 0.2]])
