#!/usr/bin/env python3
"""Peer benchmark: the Housner block in tankrock (Rapier, the direct integration) and in MuJoCo.

One run on one machine prints, for each engine and setting: dt, the accuracy against the exact
rigid theory (computed by tankrock: `validate housner --json`, `validate onset --json`) and the
CPU time per simulated second.

Cases (the block of models/housner-block.toml: 1 x 4 x 1 m, 2000 kg/m^3, alpha = 0.245 rad):
- free rocking from theta0 = alpha / 2 on its right edge, 5 s, e = 0: the first impact time,
  and the worst settled ratio omega+ / omega- over five impacts against Housner's r;
- base-excited: A sin(2 pi t / 0.4 s) with A = 3 g tan(alpha), 4 s: the peak |theta| against
  the rigid theory.

Every engine's series goes through the same analyser: impacts are the zero crossings of
theta; the ratio at an impact is omega+/omega- read by energy from the peaks of |theta| on
either side of it (the measure of `validate housner`), so a soft contact's impact, spread over
a few milliseconds, is measured like an instantaneous one.

MuJoCo is run with two contact settings: the one the issue measured (solref 0.002 1, solimp
0.99 0.999 0.001) and the stiffest its documentation allows at the step (solref timeconst
2 dt, solimp 0.999 0.9999 0.001), which is the accurate one on the base-excited case. CPU time is measured on a separate run
without series output (tankrock: the child's user + system time; MuJoCo: process time of the
stepping loop).

Usage (from the repository root, after `cargo build --release`):
    pip install -r bench/peers/requirements.txt
    python3 bench/peers/housner_peers.py [--tankrock PATH]
"""
import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

MODEL = "models/housner-block.toml"
WIDTH, HEIGHT, DEPTH, DENSITY, G = 1.0, 4.0, 1.0, 2000.0, 9.81
ALPHA = math.atan(WIDTH / HEIGHT)
THETA0 = 0.5 * ALPHA
FREE_END = 5.0
BASE_A = 3.0 * G * WIDTH / HEIGHT
BASE_T = 0.4
BASE_END = 4.0


def run_child(cmd):
    """Runs cmd, returns (stdout, CPU seconds of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out.stdout, cpu


def peak_abs(ts, th, lo, hi):
    """Largest |theta| for lo < t < hi, refined by a parabola through the largest sample and
    its neighbours (exact for a smooth peak sampled every 1 ms or finer)."""
    idx = [i for i in range(1, len(ts) - 1) if lo < ts[i] < hi]
    if not idx:
        return float("nan")
    i = max(idx, key=lambda k: abs(th[k]))
    y0, y1, y2 = abs(th[i - 1]), abs(th[i]), abs(th[i + 1])
    den = y0 - 2.0 * y1 + y2
    return y1 - 0.125 * (y2 - y0) ** 2 / den if den < 0.0 else y1


def crossings(ts, th, count):
    """The first `count` zero crossings of theta (the impacts), a crossing within 50 ms of the
    previous one being chatter of the same impact."""
    out = []
    for i in range(1, len(ts)):
        if th[i - 1] == 0.0 or (th[i - 1] < 0.0) == (th[i] < 0.0):
            continue
        tc = ts[i - 1] + (ts[i] - ts[i - 1]) * th[i - 1] / (th[i - 1] - th[i])
        if out and tc - out[-1] < 0.05:
            continue
        out.append(tc)
        if len(out) == count:
            break
    return out


def omega_from_peak(peak):
    """|omega| as the block passes upright after (or before) swinging to |theta| = peak,
    by energy: I_O omega^2 / 2 = m g R (cos(alpha - peak) - cos(alpha)), I_O = 4/3 m R^2."""
    radius = 0.5 * math.hypot(WIDTH, HEIGHT)
    return math.sqrt(1.5 * G / radius * (math.cos(ALPHA - peak) - math.cos(ALPHA)))


def free_errors(series, theory, r):
    """(first-impact time error, worst settled-ratio error) as fractions. The ratio at impact
    k is omega+/omega- read from the peaks on either side of it by energy (the measure of
    `validate housner`), so a soft contact that spreads the impact over milliseconds is read
    like an instantaneous one."""
    ts, th, _ = series
    found = crossings(ts, th, len(theory) + 1)
    if len(found) < len(theory):
        return float("nan"), float("nan")
    first = abs(found[0] - theory[0]["t"]) / theory[0]["t"]
    bounds = [0.0] + found[:len(theory)] + [found[len(theory)] if len(found) > len(theory) else ts[-1]]
    peaks = [THETA0] + [peak_abs(ts, th, bounds[k], bounds[k + 1]) for k in range(1, len(bounds) - 1)]
    worst = 0.0
    for k in range(len(theory)):
        ratio = omega_from_peak(peaks[k + 1]) / omega_from_peak(peaks[k])
        worst = max(worst, abs(ratio - r) / r)
    return first, worst


def tankrock_series(exe, args):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.csv")
        run_child([exe, "simulate", MODEL] + args + ["--no-budget", "--csv", path])
        with open(path) as f:
            rows = list(csv.DictReader(f))
    ts = [float(r["t_s"]) for r in rows]
    th = [float(r["theta_rad"]) for r in rows]
    ws = [float(r["omega_radps"]) for r in rows]
    return ts, th, ws


def tankrock_cpu(exe, args, end):
    _, cpu = run_child([exe, "simulate", MODEL] + args + ["--no-budget", "--json"])
    return cpu / end


def dt_args(dt):
    return [] if dt is None else ["--dt", repr(dt)]


def free_args(engine, dt):
    return ["--theta0=-%r" % THETA0, "--amplitude", "0", "--period", "1", "--duration",
            str(FREE_END), "--engine", engine] + dt_args(dt)


def base_args(engine, dt):
    return ["--amplitude", repr(BASE_A), "--period", str(BASE_T), "--duration", str(BASE_END),
            "--engine", engine] + dt_args(dt)


def tankrock_default_dt(exe, engine):
    """The step tankrock uses when --dt is not given (its JSON settings)."""
    out, _ = run_child([exe, "simulate", MODEL, "--duration", "0.01", "--amplitude", "0",
                        "--period", "1", "--engine", engine, "--no-budget", "--json"])
    return json.loads(out)["settings"]["sim"]["dt"]


MJCF = """
<mujoco>
  <option timestep="{dt}" gravity="0 0 -{g}"/>
  <worldbody>
    <geom type="plane" size="20 20 0.1" solref="{tc} 1" solimp="{imp} 0.001 0.5 2"/>
    <body name="block">
      <joint name="x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="z" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <joint name="theta" type="hinge" axis="0 -1 0" damping="0" armature="0"/>
      <geom type="box" size="{hw} {hd} {hh}" pos="0 0 {hh}" density="{rho}"
            solref="{tc} 1" solimp="{imp} 0.001 0.5 2" friction="10 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
"""


MUJOCO_CONTACTS = {
    # name: (solref time constant as a function of dt, solimp d0 d_width)
    "solref 0.002": (lambda dt: 0.002, "0.99 0.999"),
    "solref 2dt": (lambda dt: 2.0 * dt, "0.999 0.9999"),
}


def mujoco_run(dt, contact, case, sample):
    """Runs the block in MuJoCo with the contact setting `contact` (a key of
    MUJOCO_CONTACTS); returns ((t, theta, omega) sampled every `sample` steps or
    None, CPU seconds of the stepping)."""
    import mujoco
    tc, imp = MUJOCO_CONTACTS[contact]
    m = mujoco.MjModel.from_xml_string(MJCF.format(dt=dt, g=G, hw=WIDTH / 2, hd=DEPTH / 2,
                                                   hh=HEIGHT / 2, rho=DENSITY, tc=tc(dt),
                                                   imp=imp))
    d = mujoco.MjData(m)
    mass = m.body_mass[1]
    chunk = 10  # steps between samples and force updates (1 ms at dt 1e-4)
    if case == "free":
        # Tilt by theta0 about the left bottom edge (x = -b, z = 0). The hinge axis is -y, so
        # a positive angle lifts the right edge, as tankrock's positive theta does; the body
        # frame sits at the base centre, which rotates about the left edge.
        phi = THETA0
        b = WIDTH / 2
        d.qpos[0] = b - b * math.cos(phi)
        d.qpos[1] = b * math.sin(phi)  # the base centre rises by b sin(phi)
        d.qpos[2] = phi
        end = FREE_END
    else:
        end = BASE_END
    mujoco.mj_forward(m, d)
    n = int(round(end / dt))
    ts, th, ws = [], [], []
    t0 = time.process_time()
    k = 0
    while k < n:
        steps = min(chunk, n - k)
        if case == "base":
            # Ground acceleration as a pseudo-force -m a(t) at the block's centre of mass
            # (xfrc_applied acts there), at the chunk's midpoint (second order in the chunk).
            tm = (k + 0.5 * steps) * dt
            a = BASE_A * math.sin(2.0 * math.pi * tm / BASE_T) if tm < BASE_END else 0.0
            d.xfrc_applied[1, 0] = -mass * a
        mujoco.mj_step(m, d, nstep=steps)
        k += steps
        if sample:
            ts.append(d.time)
            th.append(d.qpos[2])
            ws.append(d.qvel[2])
    cpu = time.process_time() - t0
    return ((ts, th, ws) if sample else None), cpu / end


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_exe = os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release", "tankrock")
    ap.add_argument("--tankrock", default=default_exe,
                    help="the tankrock binary (default: $CARGO_TARGET_DIR/release/tankrock, "
                         "else target/release/tankrock)")
    args = ap.parse_args()
    exe = args.tankrock
    if not os.path.exists(exe):
        sys.exit(f"{exe}: not found; build it (cargo build --release) or pass --tankrock PATH")
    hv, _ = run_child([exe, "validate", "housner", "--json"])
    h = json.loads(hv)["details"]
    theory, r = h["theory"], h["r"]
    ov, _ = run_child([exe, "validate", "onset", "--json"])
    peak_theory = [c for c in json.loads(ov)["details"]["cases"] if c["ratio"] == 3.0][0]["theory_peak_theta"]

    rows = []
    for engine, dts in [("rapier", [None, 5e-5, 1e-4, 2e-4]), ("ode", [None])]:
        for dt in dts:
            s = tankrock_series(exe, free_args(engine, dt))
            first, worst = free_errors(s, theory, r)
            _, th, _ = tankrock_series(exe, base_args(engine, dt))
            peak = max(abs(x) for x in th)
            rows.append(dict(
                name=f"tankrock {engine}" + (" (default)" if dt is None else ""),
                dt=dt if dt is not None else tankrock_default_dt(exe, engine),
                first=first, worst=worst, base=abs(peak - peak_theory) / peak_theory,
                cpu_free=tankrock_cpu(exe, free_args(engine, dt), FREE_END),
                cpu_base=tankrock_cpu(exe, base_args(engine, dt), BASE_END)))
    try:
        import mujoco  # noqa: F401
        for contact, dt in [("solref 0.002", 1e-4), ("solref 0.002", 2e-4),
                            ("solref 2dt", 5e-5), ("solref 2dt", 1e-4), ("solref 2dt", 2e-4)]:
            s, _ = mujoco_run(dt, contact, "free", True)
            first, worst = free_errors(s, theory, r)
            sb, _ = mujoco_run(dt, contact, "base", True)
            peak = max(abs(x) for x in sb[1])
            rows.append(dict(
                name=f"mujoco {contact}", dt=dt, first=first, worst=worst,
                base=abs(peak - peak_theory) / peak_theory,
                cpu_free=mujoco_run(dt, contact, "free", False)[1],
                cpu_base=mujoco_run(dt, contact, "base", False)[1]))
    except ImportError:
        print("mujoco not installed: pip install -r bench/peers/requirements.txt", file=sys.stderr)

    print(f"Housner block {WIDTH} x {HEIGHT} x {DEPTH} m, {DENSITY} kg/m^3; free rocking from alpha/2 "
          f"({FREE_END} s, e = 0) and A = 3 g tan(alpha), T = {BASE_T} s ({BASE_END} s)")
    print(f"theory: first impact {theory[0]['t']:.7f} s, r = {r:.7f}, base-excited peak |theta| "
          f"{peak_theory:.7f} rad; errors are relative, CPU in ms per simulated second")
    print(f"{'engine':<26} {'dt s':>8} {'1st impact':>11} {'worst ratio':>12} {'CPU free':>9}"
          f" {'base peak':>10} {'CPU base':>9}")
    for w in rows:
        print(f"{w['name']:<26} {w['dt']:>8.0e} {100 * w['first']:>10.4f}% {100 * w['worst']:>11.4f}%"
              f" {1e3 * w['cpu_free']:>9.1f} {100 * w['base']:>9.4f}% {1e3 * w['cpu_base']:>9.1f}")
    peers = [w for w in rows if w["name"].startswith("mujoco")]
    for w in rows:
        if not w["name"].startswith("tankrock") or not peers:
            continue
        errors = ("first", "worst", "base")
        # The cheapest MuJoCo setting at least as accurate on every measure; failing that,
        # the most accurate one (MuJoCo then pays its cost for a worse answer).
        as_good = [p for p in peers if all(p[k] <= w[k] for k in errors)]
        if as_good:
            p = min(as_good, key=lambda p: p["cpu_free"] + p["cpu_base"])
            how = "the cheapest MuJoCo setting as accurate on all three measures"
        else:
            p = min(peers, key=lambda p: max(p[k] / max(w[k], 1e-12) for k in errors))
            how = "no MuJoCo setting above is as accurate; against its most accurate"
        print(f"{w['name']} dt {w['dt']:.0e}: CPU ratio {(w['cpu_free'] + w['cpu_base']) / (p['cpu_free'] + p['cpu_base']):.2f} "
              f"(free {w['cpu_free'] / p['cpu_free']:.2f}, base {w['cpu_base'] / p['cpu_base']:.2f}) "
              f"against {p['name']} dt {p['dt']:.0e}: {how}")

if __name__ == "__main__":
    main()
