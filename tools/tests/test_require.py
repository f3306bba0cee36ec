"""conftest.require: a test whose input is missing skips with its reason, and fails under CI."""
import pytest

from tools.tests.conftest import require


def test_a_present_input_neither_skips_nor_fails(monkeypatch):
    monkeypatch.setenv("CI", "1")
    assert require(True, "unused") is None


def test_a_missing_input_skips_with_its_reason_outside_ci(monkeypatch):
    for value in (None, ""):
        if value is None:
            monkeypatch.delenv("CI", raising=False)
        else:
            monkeypatch.setenv("CI", value)
        with pytest.raises(pytest.skip.Exception, match="clips missing: put them in x/"):
            require(False, "clips missing: put them in x/")


def test_a_missing_input_fails_with_its_reason_under_ci(monkeypatch):
    monkeypatch.setenv("CI", "1")
    with pytest.raises(pytest.fail.Exception, match="clips missing: put them in x/.*CI is set"):
        require(False, "clips missing: put them in x/")
