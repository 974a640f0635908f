# The comparison point of benchmarks/README.md: overlapping ADEV as AllanTools computes it (phase =
# cumsum, one vectorised second difference per octave m). Needs python3-numpy; not part of the build.
import numpy as np, time, statistics
def oadev(y, tau0, ms):
    x = np.concatenate(([0.0], np.cumsum(y))) * tau0
    out = []
    for m in ms:
        d = x[2*m:] - 2*x[m:-m] + x[:-2*m]
        out.append(np.sqrt(np.sum(d*d) / (2.0 * len(d) * (m*tau0)**2)))
    return out
def octave(n):
    return [2**k for k in range(64) if 2**k <= n // 2]
if __name__ == "__main__":
    for n in (100000, 1000000, 10000000):
        y = np.random.default_rng(42).random(n) - 0.5
        t = []
        for _ in range(3):
            t0 = time.perf_counter(); oadev(y, 1.0, octave(n)); t.append(time.perf_counter() - t0)
        print(n, "median %.1f ms" % (1e3 * statistics.median(t)))
