"""The `pam` command line's answer to bad input, as every subcommand's tests check it:
exit status 2, one line on stderr that starts "pam: error: " and says what was wrong,
nothing on stdout, and nothing written."""

from pathlib import Path

import pytest

from pam.cli import main


def assert_refused(argv: list[str], message: str, tmp_path: Path,
                   capsys: pytest.CaptureFixture[str]) -> None:
    """Runs `pam ARGV --out TMP_PATH/out` in this process, tmp_path empty before."""
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("pam: error: ") and message in lines[0], lines[0]
    assert "Traceback" not in captured.err and captured.out == ""
    assert list(tmp_path.iterdir()) == []
