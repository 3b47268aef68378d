"""What `pam fit` refuses before anything runs: bad data (named by row or column), bad
--free items, and the files it then leaves behind (none)."""

from pathlib import Path

import numpy as np
import pytest

from pam import calibration as cal
from pam.cli import main

GOOD = "time,duty,p2\n0,0.5,98000\n0.001,0.5,98100\n0.002,0.5,98200\n"


def trace_file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "data.csv"
    path.write_text(text)
    return path


def rows(count: int, header: str = "time,p2", rate: float = 1e3) -> str:
    return header + "\n" + "".join(f"{k / rate:.6f},98000\n" for k in range(count))


@pytest.mark.parametrize(("text", "words"), [
    ("time,p2\n0,98000\n0.001,nan\n", ["row 2 (line 3)", "'p2'", "not a finite number"]),
    ("time,p2\n0,98000\n0.001,abc\n", ["row 2 (line 3)", "'p2'", "'abc' is not a number"]),
    ("time,p2\n0,98000\n0.001,98000\n0.001,98000\n",
     ["row 3 (line 4)", "'time'", "does not come after"]),
    ("time,p2\n0,98000\n0.002,98000\n0.001,98000\n", ["row 3 (line 4)", "'time'"]),
    ("time,p2,temperature\n0,98000,20\n", ["unknown column 'temperature'", "column 3"]),
    ("time,p2,p2\n0,1,1\n", ["column 'p2' appears twice"]),
    ("t,p2\n0,98000\n", ["unknown column 't'"]),
    ("p2\n98000\n", ["no 'time' column"]),
    ("time,duty\n0,0.5\n0.001,0.5\n", ["no measured channel"]),
    ("time,p2\n0,98000\n0.001\n", ["row 2 (line 3) has 1 values; the header names 2"]),
    ("time,duty,p2\n0,0.5,98000\n0.001,1.5,98000\n",
     ["row 2 (line 3)", "'duty'", "1.5 is not accepted: it must be in [0, 1]"]),
    ("time,p_supply,p2\n0,5e5,98000\n0.001,0,98000\n",
     ["row 2 (line 3)", "'p_supply'", "must be > 0"]),
    ("", ["empty file"]),
    ("time,p2\n0,98000\n", ["1 sample(s)"]),
    (rows(50, rate=50.0), ["sampled at 50 Hz (median)", "100 Hz to 20000 Hz"]),
    (rows(50, rate=5e4), ["sampled at 5e+04 Hz"]),
])
def test_bad_data_is_named_by_row_or_column(tmp_path, text, words):
    path = trace_file(tmp_path, text)
    with pytest.raises(cal.TraceError) as error:
        cal.read_trace(path)
    message = str(error.value)
    assert str(path) in message
    for w in words:
        assert w in message, message


def test_the_channels_decide_open_or_closed_loop(tmp_path):
    loop = trace_file(tmp_path, "time,p2,x\n0,98000,0\n0.001,98000,0\n")
    assert set(cal.read_trace(loop).channels) == {"p2", "x"}
    with pytest.raises(cal.TraceError, match="'x'.*closed loop only"):
        cal.read_trace(loop, loop=False)
    duty = trace_file(tmp_path, "time,duty,p2,x\n0,0.5,98000,0\n0.001,0.5,98000,0\n")
    with pytest.raises(cal.TraceError, match="'duty' is the controller's output"):
        cal.read_trace(duty)


def test_uneven_sampling_and_a_late_start_are_taken(tmp_path):
    path = trace_file(tmp_path, "time,p2\n5.0,1\n5.001,2\n5.0025,3\n5.003,4\n")
    trace = cal.read_trace(path)
    assert trace.start == 5.0 and np.allclose(trace.time, [0, 1e-3, 2.5e-3, 3e-3])
    assert trace.mask((5.001, 5.0025)).tolist() == [False, True, True, False]


def test_a_trace_shorter_than_one_pwm_period_is_refused(tmp_path):
    trace = cal.read_trace(trace_file(tmp_path, rows(20)))  # 19 ms
    with pytest.raises(cal.TraceError, match=r"0.019 s of samples is shorter than one PWM "
                                             r"period \(0.025 s at n = 40 Hz\)"):
        cal.check_length(trace, 1 / 40, None)
    with pytest.raises(cal.TraceError, match="in the window 0:0.01 s"):
        cal.check_length(cal.read_trace(trace_file(tmp_path, rows(100))), 1 / 40, (0, 0.01))


def free(items, channels=("p2",), starts=None):
    known = {"zeta": 25.0, "b_1": 0.0, "t_open": 0.0, **(starts or {})}
    limits = {"zeta": (0.0, np.inf, True), "b_1": (0.0, 0.99, False),
              "t_open": (0.0, np.inf, False)}

    def start(name):
        if name not in known:
            raise cal.FreeError(f"unknown parameter {name!r}")
        return known[name]

    return cal.resolve(items, (start, lambda name: limits[name]), channels)


def test_free_parameters_get_bounds_and_starts():
    zeta, offset, gain, shift, b = free(["zeta", "p2.offset", "p2.gain=0.9:1.1",
                                         "shift=-0.01:0.02", "b_1"])
    assert (zeta.lo, zeta.start, zeta.hi) == (0.25, 25.0, 2500.0)
    assert (offset.kind, offset.channel, offset.start) == ("offset", "p2", 0.0)
    assert (gain.lo, gain.hi, gain.start) == (0.9, 1.1, 1.0)
    assert (shift.kind, shift.lo, shift.hi) == ("shift", -0.01, 0.02)
    assert (b.lo, b.hi) == (0.0, 0.99)  # a start at the bound: the model's own range


@pytest.mark.parametrize(("items", "words"), [
    (["zeta", "zeta=1:2"], "--free zeta is given twice"),
    (["zeta=1"], "expected NAME=LO:HI"),
    (["zeta=a:b"], "LO and HI must be numbers"),
    (["zeta=5:1"], "need finite LO < HI"),
    (["zeta=30:40"], "the start value 25 (the default or --set) is outside 30:40"),
    (["zeta=-1:40"], "outside what zeta accepts (> 0, <= inf)"),
    (["x.offset"], "the data has no channel 'x'"),
    (["t_open"], "gives no range to search: give one, --free t_open=LO:HI"),
    (["lambda"], "unknown parameter 'lambda'"),
    ([], "nothing to fit"),
])
def test_bad_free_items_are_named(items, words):
    with pytest.raises(cal.FreeError) as error:
        free(items)
    assert words in str(error.value)


@pytest.mark.parametrize(("extra", "words"), [
    (["--free", "p_supply"], "p_supply is an input of pam.fmu"),
    (["--free", "zeta", "--set", "duty=0.4"], "--set duty: the data's column 'duty' gives it"),
    (["--free", "zeta", "--weight", "x=2"], "--weight 'x=2': expected CH=W"),
    (["--free", "zeta", "--window", "1:0"], "--window 1:0: need finite T0 < T1"),
    (["--free", "nonsense"], "unknown parameter 'nonsense'"),
])
def test_pam_fit_refuses_bad_input_with_exit_2_and_writes_nothing(tmp_path, capsys, extra,
                                                                  words):
    data = trace_file(tmp_path, rows(100, "time,duty,p2").replace(",98000", ",0.5,98000"))
    out = tmp_path / "out"
    assert main(["fit", str(data), *extra, "--out", str(out)]) == 2
    assert words in capsys.readouterr().err
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["data.csv"]
