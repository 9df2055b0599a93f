"""The box's own timing floor: a bare Python loop that sleeps to each 1 ms deadline and
records how late it woke (no ROS, no work), like cyclictest (issue 11; docs/benchmarks_earlier.md,
"Realtime runs in a row"). A 1 kHz realtime loop in Python cannot be more punctual than
this on the same box.

    .venv/bin/python bench/timer_floor.py [--duration 60]

A wake-up more than a period late skips the deadlines it missed (as the plant's ticks do).
Last lines: ``late_p50_us``, ``late_p99_us``, ``late_max_us``, ``late_over_1ms`` and
``late_over_5ms`` (counts), ``periods``, and ``on_time_pct``: the share of periods a loop
that only waited would keep under the plant's accounting (a wake-up late by L > T costs the
sample before it and the ``int(L / T)`` periods it slept through, as ``plant_sim`` counts
its late ticks and caught-up periods), the ceiling of ``deadline_met_pct`` here.
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=60.0)
    args = ap.parse_args()
    T = 1e-3
    late = []
    nxt = time.monotonic() + T
    end = nxt + args.duration
    while nxt < end:
        d = nxt - time.monotonic()
        if d > 0:
            time.sleep(d)
        now = time.monotonic()
        late.append(now - nxt)
        nxt += T
        if now - nxt > T:  # more than a period late: on to the next deadline ahead
            nxt += T * int((now - nxt) / T)
    missed = sum(1 + int(v / T) for v in late if v > T)
    total = round(args.duration / T)
    late.sort()
    n = len(late)
    print(f"late_p50_us={late[n // 2] * 1e6:.0f}")
    print(f"late_p99_us={late[int(0.99 * n)] * 1e6:.0f}")
    print(f"late_max_us={late[-1] * 1e6:.0f}")
    print(f"late_over_1ms={sum(v > 1e-3 for v in late)}")
    print(f"late_over_5ms={sum(v > 5e-3 for v in late)}")
    print(f"periods={n}")
    print(f"on_time_pct={100.0 * (1.0 - missed / total):.2f}")


if __name__ == "__main__":
    main()
