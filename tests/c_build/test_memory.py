"""10,000 instantiate/initialize/step/free cycles leave resident memory flat. Each
cycle (tests/c/driver.c) also takes, serializes, deserializes, sets and frees FMU
states, resets after a refused call, and frees the instance; the driver reads its own
resident set from /proc/self/statm after cycle 1,000 (allocator warmed up) and at the
end.

Bound: 64 kB over the last 9,000 cycles. glibc hands out chunks of at least 32 bytes,
so a leak of even one allocation per cycle grows the heap by >= 288 kB over 9,000
cycles, and a leaked solver by megabytes; 64 kB leaves 16 pages for allocator noise."""

import re

from support.c_driver import DRIVER, run

CYCLES = 10_000
BOUND_KB = 64


def test_ten_thousand_cycles_leave_resident_memory_flat():
    done = run(DRIVER, "memory", str(CYCLES))
    assert done.returncode == 0, done.stdout + done.stderr
    m = re.search(r"cycles (\d+) rss_kb_100 (-?\d+) rss_kb_1000 (-?\d+) rss_kb_end (-?\d+)",
                  done.stdout)
    assert m, done.stdout
    cycles, _, at_1000, at_end = map(int, m.groups())
    assert cycles == CYCLES and at_1000 > 0
    assert at_end - at_1000 <= BOUND_KB, f"resident memory grew {at_end - at_1000} kB"
