"""The package off the GIL: one optimize against two in two Python threads, and Ctrl-C's latency.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads_bench.py

Each optimize is the pendular run at (0.7, 1.0) on N = 8, 16, 32 with jobs=1 (one core); with
the GIL released the two threads take about the time of one on 2 cores. Medians of 3.
"""
import _thread
import statistics
import threading
import time

import gaitopt


def solve():
    return gaitopt.optimize(0.7, 1.0, jobs=1)


def one():
    t0 = time.perf_counter()
    solve()
    return time.perf_counter() - t0


def two_threads():
    t0 = time.perf_counter()
    threads = [threading.Thread(target=solve) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - t0


def interrupt_latency(call, after=1.0):
    """Seconds from _thread.interrupt_main (sent `after` s into `call`) to its KeyboardInterrupt."""
    sent = {}
    threading.Timer(after, lambda: (sent.update(at=time.perf_counter()), _thread.interrupt_main())).start()
    try:
        call()
    except KeyboardInterrupt:
        return time.perf_counter() - sent["at"]
    raise RuntimeError("the call ended before the interrupt")


solve()  # warm-up
alone = statistics.median(one() for _ in range(3))
paired = statistics.median(two_threads() for _ in range(3))
print(f"one optimize: {alone:.2f} s; two in two threads: {paired:.2f} s (ratio {paired / alone:.2f})")
# Interrupts sent at staggered times, so that they fall anywhere in the 50 ms poll.
optimize_latency = [interrupt_latency(lambda: gaitopt.optimize(0.7, 1.0, knots=(8, 16, 32, 64), jobs=1),
                                      after=0.5 + 0.011 * k) for k in range(5)]
map_latency = [interrupt_latency(lambda: gaitopt.map("0.3:1.5:10", "0.5,1.0", jobs=2), after=1.0 + 0.011 * k)
               for k in range(5)]
print("Ctrl-C to KeyboardInterrupt, 5 interrupts each: optimize "
      f"{1000 * min(optimize_latency):.0f}-{1000 * max(optimize_latency):.0f} ms, map "
      f"{1000 * min(map_latency):.0f}-{1000 * max(map_latency):.0f} ms")
