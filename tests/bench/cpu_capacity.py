#!/usr/bin/env python3
"""How many cores this machine gives right now: a benchmark's context.

A virtual machine's cores are not always its own. On the development VM (2 vCPUs) two
busy processes sometimes run each at full speed and sometimes each at half, for minutes
at a time: then a plan on 2 workers is no faster than on 1 (measured: 68 ms on 1 worker,
78 ms on 2, where the same binary gave 61 and 32 twenty minutes before), and every
two-thread figure (the plan's, wrk's, the cold path's segmentation beside its planning
structures) reads slower with nothing changed in the code. Run this before and after a
benchmark and record it with the figures.

Times a loop of dependent floating-point additions (latency-bound: a core's other
hardware thread hardly slows it, the hypervisor's time-slicing does) alone, then one
copy per core at once, and prints the capacity: cores x (time alone) / (time together),
the core count when every core is there, about 1 when they take turns on one. A core's
own speed swings too (a new-pads plan on 1 worker took 39 ms in one hour and 53-66 ms
in another, with both cores there), and much of the planner waits on memory: so it
also prints a dependent load's latency over 64 MiB (a random cycle, one process alone)
as the memory side's reference. C, compiled here with cc.

  tests/bench/cpu_capacity.py [SECONDS]   (the loop's length alone, default 0.5)
"""
import os
import subprocess
import sys
import tempfile
import time

LOOP = r"""
#include <stdlib.h>
#include <stdio.h>
#include <time.h>
int main(int argc, char** argv) {
  long n = atol(argv[1]);
  if (argc > 2) {  /* the memory probe: n dependent loads over a random cycle of 64 MiB */
    const long k = (64L << 20) / sizeof(long);
    long* next = malloc(k * sizeof(long));
    long* order = malloc(k * sizeof(long));
    unsigned long r = 88172645463325252UL;
    for (long i = 0; i < k; ++i) order[i] = i;
    for (long i = k - 1; i > 0; --i) {
      r ^= r << 13, r ^= r >> 7, r ^= r << 17;
      long j = (long)(r % (unsigned long)(i + 1)), t = order[i];
      order[i] = order[j], order[j] = t;
    }
    for (long i = 0; i < k; ++i) next[order[i]] = order[(i + 1) % k];
    struct timespec a, b;
    long p = 0;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long i = 0; i < n; ++i) p = next[p];
    clock_gettime(CLOCK_MONOTONIC, &b);
    volatile long sink = p; /* the chase must happen */
    (void)sink;
    printf("%.1f\n", ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / n);
    return 0;
  }
  volatile double x = 0;
  for (long i = 0; i < n; ++i) x += 1e-9 * (double)i;
  return x < 0;
}
"""


def timed(program, iterations, copies):
    start = time.monotonic()
    running = [subprocess.Popen([program, str(iterations)]) for _ in range(copies)]
    for p in running:
        p.wait()
    return time.monotonic() - start


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 0.5
    cores = len(os.sched_getaffinity(0))
    with tempfile.TemporaryDirectory() as work:
        source, program = os.path.join(work, "loop.c"), os.path.join(work, "loop")
        with open(source, "w") as f:
            f.write(LOOP)
        try:
            subprocess.run(["cc", "-O2", "-o", program, source], check=True)
        except (OSError, subprocess.CalledProcessError) as e:
            print("cpu capacity: not measured (cannot compile the loop with cc: %s)" % e)
            return
        iterations = 1_000_000
        while True:  # size the loop to about `seconds` alone
            t = timed(program, iterations, 1)
            if t >= seconds / 8:
                iterations = int(iterations * seconds / t)
                break
            iterations *= 4
        alone = min(timed(program, iterations, 1) for _ in range(2))
        together = min(timed(program, iterations, cores) for _ in range(2))
        latency = min(
            float(subprocess.run([program, "5000000", "memory"], check=True,
                                 capture_output=True, text=True).stdout)
            for _ in range(3))
    print("cpu capacity: %.2f of %d cores (the loop %.2f s alone, %.2f s with %d at once);"
          " memory latency %.0f ns a load" % (cores * alone / together, cores, alone, together,
                                               cores, latency))


if __name__ == "__main__":
    main()
