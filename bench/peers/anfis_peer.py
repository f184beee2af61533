"""anfis-toolbox on Jang's Example 4 (Mackey-Glass prediction, 4 inputs, 2 generalized
bell functions each, 16 rules, hybrid learning, 500 epochs), the peer of kanesim's ANFIS
benchmark (`cargo bench -p sim --bench anfis`, group anfis_full_run).

The data are kanesim's (sim/src/anfis/jang.rs, `mackey_glass_pairs`), computed here by the
same steps in the same order: the series of tau = 17, x(0) = 1.2 by RK4 with step 0.1
and cubic Hermite delayed values; pairs x(t-18), x(t-12), x(t-6), x(t) -> x(t+6) for
t = 118..1117, the first 500 to train and the last 500 to check.

Usage: python anfis_peer.py [REPEATS]   (default 3; prints one JSON line)
Run it with OPENBLAS_NUM_THREADS=1 (bench/run_all.sh does): kanesim trains on one thread.
"""

import json
import statistics
import sys
import time

import anfis_toolbox
import numpy as np
from anfis_toolbox import ANFISRegressor


def mackey_glass(tau=17.0, x0=1.2, dt=0.1, t_end=1123):
    per_unit = round(1.0 / dt)
    lag = round(tau / dt)
    steps = t_end * per_unit

    def f(x, xd):
        return 0.2 * xd / (1.0 + xd**10) - 0.1 * x

    xs, slopes = [x0], [f(x0, 0.0)]
    for k in range(steps):
        x = xs[k]
        if k < lag:
            xd0 = xdh = xd1 = 0.0
        else:
            a, b = k - lag, k + 1 - lag
            sb = f(xs[b], 0.0) if b == lag else slopes[b]
            mid = 0.5 * (xs[a] + xs[b]) + dt / 8.0 * (slopes[a] - sb)
            xd0, xdh, xd1 = xs[a], mid, xs[b]
        k1 = f(x, xd0)
        k2 = f(x + 0.5 * dt * k1, xdh)
        k3 = f(x + 0.5 * dt * k2, xdh)
        k4 = f(x + dt * k3, xd1)
        nxt = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        xs.append(nxt)
        xdn = 0.0 if k + 2 <= lag else xs[k + 1 - lag]
        slopes.append(f(nxt, xdn))
    return xs[::per_unit]


def pairs(series, ts):
    x = np.array([[series[t - 18], series[t - 12], series[t - 6], series[t]] for t in ts])
    y = np.array([series[t + 6] for t in ts])
    return x, y


def rmse(a, b):
    return float(np.sqrt(np.mean((np.asarray(a).ravel() - np.asarray(b).ravel()) ** 2)))


def main(argv):
    repeats = int(argv[1]) if len(argv) > 1 else 3
    s = mackey_glass()
    xtr, ytr = pairs(s, range(118, 618))
    xch, ych = pairs(s, range(618, 1118))
    times, cpu, errs = [], [], None
    for _ in range(repeats):
        model = ANFISRegressor(n_mfs=2, mf_type="bell", optimizer="hybrid", epochs=500, verbose=False)
        t0, c0 = time.perf_counter(), time.process_time()
        model.fit(xtr, ytr)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        errs = (rmse(model.predict(xtr), ytr), rmse(model.predict(xch), ych))
    print(json.dumps({
        "anfis_toolbox": anfis_toolbox.__version__,
        "epochs": 500,
        "repeats": repeats,
        "fit_s_median": statistics.median(times),
        "fit_s_all": times,
        "fit_cpu_s_all": cpu,
        "train_rmse": errs[0],
        "check_rmse": errs[1],
        "data_checksum": float(sum(float(v) for a in (xtr, ytr, xch, ych) for v in a.ravel())),
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
