"""The grid's progress bar draws on a terminal's stderr only: piped (as in tests) it is off and
stdout carries only the log lines."""
import io
import sys

from weld_robot.studies.exhaustive import grid_bar as progress_bar


def test_the_bar_is_off_when_stderr_is_not_a_terminal(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with progress_bar(100, 10) as bar:
        bar.update(90)
        assert bar.disable                         # a disabled bar draws nothing
    assert err.getvalue() == ""


def test_the_bar_counts_on_a_terminal(monkeypatch):
    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True
    err = Tty()
    monkeypatch.setattr(sys, "stderr", err)
    with progress_bar(100, 10) as bar:
        bar.update(40)
        assert not bar.disable and bar.n == 50
    assert "grid" in err.getvalue()
