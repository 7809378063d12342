"""The comparison helper itself: one unit of the last printed digit, no more."""
import pytest

from paper_digits import assert_printed


def test_one_unit_of_last_digit():
    assert_printed(0.0895, "0.0894")
    assert_printed(427.46, "427.47")
    with pytest.raises(AssertionError):
        assert_printed(0.0896, "0.0894")
    with pytest.raises(AssertionError):
        assert_printed(12.20, "12.18")


def test_less_than():
    assert_printed(9.9e-5, "<0.0001")
    with pytest.raises(AssertionError):
        assert_printed(1.2e-4, "<0.0001")
