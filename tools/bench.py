#!/usr/bin/env python3
"""`make bench`: every performance figure of Detune in one table and in out/bench/bench.json.

    .venv/bin/python -m detune_tools.bench [--build build] [--out out/bench] [--reps 5] [--smoke]
    .venv/bin/python -m detune_tools.bench --print out/bench/bench.json     (the table again)

Figures (medians over repetitions where a figure varies from run to run; instruction counts are
deterministic and measured once):
  plant        build/bin/bench_plant (tests/bench/bench_plant.cpp, Google Benchmark): one pressure
               -force evaluation of the default hull per wetted panel, its cos/exp floor, and the
               real-time factor of a 1000 s 6-DOF run (RK4, dt 0.05 s); medians of --reps.
  instructions valgrind --tool=callgrind, x86-64 -O2 host build: the whole bridge cycle
               dtn_bridge_step() per detuning law over a closed-loop stretch with the law active,
               median and max per cycle, with the observers' share (tools/callgrind_bridge.sh
               cycles); the NMPC solve, median and worst (callgrind_bridge.sh solves); one step of
               each observer (tools/callgrind_observers.sh); one NMEA sentence read, per sentence
               type, and one 61162-450 TAG-block line (tools/callgrind_nmea.sh).
  LCM          build/bin/bench_lcm (tests/bench/bench_lcm.cpp): plant and bridge roles in two
               processes on udpm loopback (ttl=0), lockstep round trip median and p99, steps per
               second, every message authenticated as the nodes do (HMAC-SHA-512-256 envelopes)
               and, for the cost of that, bare; medians of --reps runs. `bench_lcm mac`: seal +
               open of one message of each size the SIL sends, ns. Also the steps per second of a whole `detune sim`
               of the reduced-plant ch6-s3 scenario over udpm (its summary.json).
  target       instructions of the bridge cycle on the emulated Cortex-M7 (processor in the loop,
               qemu-system-arm -M mps2-an500 -icount: tools/target_counts.py), per detuning law on
               the scenarios callgrind_bridge.sh uses, median and max over the stretch from the
               law's activation, and the dearest NMPC cycle; with the share of the 100 ms bridge
               period each takes at 400 MHz, one instruction a clock cycle (an optimistic bound).
  demo         wall time of `make demo`'s recipe with the build up to date (one run: it takes
               20-60 s).
--smoke: tiny repetitions (for the ctest that keeps this script from rotting; < 30 s on a quiet
machine): the figures are produced but not meaningful, and demo_wall_s is a 5 s run of the demo
scenario, and the target figures are the first 20 cycles of 5 s runs of ramp and mpc. The standard
library is used, and for the target figures numpy and the LCM bindings (tools/detune_log.py).
"""
import argparse
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Keys bench.json must hold, each a finite positive number or an object of them (the smoke test
# checks them).
REQUIRED = ("plant_real_time_factor", "plant_ns_per_panel", "plant_floor_ns_per_panel",
            "bridge_cycle_instructions", "observer_step_instructions", "mpc_solve_instructions_max",
            "mpc_solve_instructions_median", "lcm_roundtrip_us_median", "lcm_roundtrip_us_p99",
            "lcm_roundtrip_us_median_plain", "mac_ns_per_message",
            "lockstep_steps_per_s", "demo_wall_s", "nmea_parse_instructions",
            "target_cycle_instructions", "target_mpc_solve_instructions_max")


def run(cmd, env=None, check=True):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run(cmd, cwd=TOP, env=e, capture_output=True, text=True)
    if check and p.returncode != 0:
        sys.stderr.write(p.stdout + p.stderr)
        raise SystemExit(f"bench: failed ({p.returncode}): {' '.join(cmd)}")
    return p


def read(path, default=""):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return default


def machine(build):
    cpu = re.search(r"^model name\s*:\s*(.+)$", read("/proc/cpuinfo"), re.M)
    mhz = re.search(r"^cpu MHz\s*:\s*([\d.]+)", read("/proc/cpuinfo"), re.M)
    mem = re.search(r"^MemTotal:\s*(\d+) kB", read("/proc/meminfo"), re.M)
    osr = re.search(r'^PRETTY_NAME="?([^"\n]+)', read("/etc/os-release"), re.M)
    cache = read(os.path.join(build, "CMakeCache.txt"))
    cxx = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.+)$", cache, re.M)
    btype = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", cache, re.M)
    compiler = ""
    if cxx:
        p = run([cxx.group(1), "--version"], check=False)
        compiler = p.stdout.splitlines()[0] if p.returncode == 0 and p.stdout else cxx.group(1)
    u = platform.uname()
    return {
        "cpu": (cpu.group(1).strip() if cpu else u.processor) + (f" at {float(mhz.group(1)) / 1000:.1f} GHz" if mhz else ""),
        "cores": os.cpu_count(),
        "ram_gib": round(int(mem.group(1)) / 2**20, 1) if mem else None,
        "os": f"{osr.group(1) if osr else u.system}, {u.system} {u.release} {u.machine}",
        "compiler": compiler,
        "build_type": (btype.group(1) if btype else "") or "RelWithDebInfo",
        "load_average_start": read("/proc/loadavg").split()[:3],
    }


def plant(build, reps, smoke):
    exe = os.path.join(build, "bin", "bench_plant")
    if not os.path.exists(exe):
        raise SystemExit(f"bench: {exe} not built (Google Benchmark: Debian libbenchmark-dev, tools/setup.sh)")
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "plant.json")
        cmd = [exe, f"--benchmark_repetitions={reps}", "--benchmark_report_aggregates_only=true",
               f"--benchmark_out={out}", "--benchmark_out_format=json"]
        if smoke:
            cmd.append("--benchmark_min_time=0.01")
        run(cmd)
        with open(out) as f:
            rows = json.load(f)["benchmarks"]
    for r in rows:
        if r.get("error_occurred"):
            raise SystemExit(f"bench: bench_plant {r['name']}: {r.get('error_message', 'failed')}")

    def figure(name, counter):
        vals = [r[counter] for r in rows if r.get("run_name", r["name"]).split("/")[0] == name
                and (r.get("aggregate_name") == "median" or (reps == 1 and r.get("run_type") != "aggregate"))]
        if not vals:
            raise SystemExit(f"bench: bench_plant gave no {name} {counter}")
        return vals[0]

    # Google Benchmark writes inverted rates (kIsRate | kInvert) in seconds per item.
    return {
        "plant_ns_per_panel": 1e9 * figure("PanelForce", "ns_per_wetted_panel"),
        "plant_floor_ns_per_panel": 1e9 * figure("Floor_kernel", "ns_per_wetted_panel"),
        "plant_libm_floor_ns_per_panel": 1e9 * figure("Floor_libm", "ns_per_wetted_panel"),
        "plant_wetted_panels": figure("PanelForce", "wetted_panels"),
        "plant_real_time_factor": figure("RealTime1000s", "real_time_factor"),
    }


def instructions(build, smoke):
    """Callgrind figures: tools/callgrind_bridge.sh (cycles, solves) and callgrind_observers.sh."""
    env = {"CYCLES": "30" if smoke else "2000", "MPC_STEPS": "400" if smoke else "10000"}
    out = run(["bash", "tools/callgrind_bridge.sh", build, "cycles", "solves"], env=env).stdout
    cycles, notes, solves = {}, [], {}
    for line in out.splitlines():
        f = line.split()
        if f[:1] == ["cycle"] and len(f) > 2 and f[2] == "absent:":
            notes.append(f"law {f[1]}: " + " ".join(f[3:]))
        elif f[:1] == ["cycle"] and len(f) == 10:
            med, mx, ekf, ara, rmed, rmax = (int(v) for v in f[4:10])
            cycles[f[1]] = {"median": med, "max": mx, "ekf_median": ekf, "aranovskii_median": ara,
                            "without_observers_median": rmed, "without_observers_max": rmax,
                            "cycles": int(f[3]), "_scenario": f[2]}
        m = re.match(r"dtn_mpc_nlp \(per solve, (median|worst)\)\s+(\d+)\s+(\d+)", line)
        if m:
            solves[m.group(1)] = int(m.group(3))
            solves["solves"] = int(m.group(2))
        if line.startswith("NMPC:"):
            solves["dims"] = line[len("NMPC:"):].strip()
    steps = "200" if smoke else "2000"
    obs_out = run(["bash", "tools/callgrind_observers.sh", steps]).stdout
    obs = {}
    for line in obs_out.splitlines():
        f = line.split()
        if len(f) == 4 and f[3].isdigit():
            obs[(f[0], f[1])] = int(f[3])
    nmea_out = run(["bash", "tools/callgrind_nmea.sh", steps, build]).stdout
    nmea = {}
    for line in nmea_out.splitlines():
        f = line.split()
        if len(f) == 4 and f[3].isdigit():
            nmea.setdefault(f[1], {})[f[0]] = int(f[3])
    # The bridge runs the EKF with its default phase model (the state: DTN_EKF_PHASE_STATE).
    return cycles, notes, solves, {
        "nmea_parse_instructions": nmea["double"],
        "nmea_parse_instructions_float": nmea["float"],
        "observer_step_instructions": {"ekf": obs[("ekf-state", "double")],
                                       "aranovskii": obs[("aranovskii", "double")]},
        "observer_step_instructions_float": {"ekf": obs[("ekf-state", "float")],
                                             "aranovskii": obs[("aranovskii", "float")]},
    }


def lcm_roundtrip(build, reps, smoke):
    exe = os.path.join(build, "bin", "bench_lcm")
    steps = "200" if smoke else "4000"
    url = "udpm://239.255.76.67:7693?ttl=0"
    runs = {"authenticated": [], "plain": []}
    for _ in range(reps):
        for mode in runs:  # interleaved, so that both meet the same load
            p = run([exe, steps, url, mode], check=False)
            if p.returncode != 0 and "ip route add" in p.stderr and os.geteuid() == 0:
                # LCM's udpm needs a multicast route; on loopback: (README "Command line", sil/nodes/transport.cpp)
                print("bench: no multicast route: ip route add 224.0.0.0/4 dev lo", file=sys.stderr)
                run(["ip", "route", "add", "224.0.0.0/4", "dev", "lo"], check=False)
                p = run([exe, steps, url, mode], check=False)
            if p.returncode != 0:
                sys.stderr.write(p.stderr)
                raise SystemExit("bench: bench_lcm failed")
            runs[mode].append(json.loads(p.stdout.strip().splitlines()[-1]))
    med = lambda mode, k: statistics.median(r[k] for r in runs[mode])
    mac = json.loads(run([exe, "mac"]).stdout.strip().splitlines()[-1])
    return {"lcm_roundtrip_us_median": med("authenticated", "roundtrip_us_median"),
            "lcm_roundtrip_us_p99": med("authenticated", "roundtrip_us_p99"),
            "lockstep_steps_per_s": med("authenticated", "steps_per_s"),
            "lcm_roundtrip_us_median_plain": med("plain", "roundtrip_us_median"),
            "lcm_roundtrip_us_p99_plain": med("plain", "roundtrip_us_p99"),
            "lockstep_steps_per_s_plain": med("plain", "steps_per_s"),
            "mac_ns_per_message": mac["mac_ns"], "_lcm_steps": int(steps), "_lcm_runs": reps}


def sim_steps(build, reps, smoke):
    """Steps per second of a whole lockstep `detune sim` (reduced plant, ch6-s3, udpm)."""
    exe = os.path.join(build, "bin", "detune")
    vals = []
    with tempfile.TemporaryDirectory() as d:
        for i in range(reps):
            cmd = [exe, "sim", "sil/scenarios/ch6-s3.toml", "--set", "run.transport=udpm",
                   "--set", "run.lcm_url=udpm://239.255.76.67:7694?ttl=0", "--out", os.path.join(d, str(i))]
            if smoke:
                cmd += ["--set", "run.duration=20"]
            run(cmd)
            with open(os.path.join(d, str(i), "summary.json")) as f:
                s = json.load(f)
            vals.append(s["steps"] / s["wall_time_s"])
    return {"sim_reduced_steps_per_s": statistics.median(vals)}


def target(build, smoke):
    """tools/target_counts.py: the bridge cycle counted on the emulated Cortex-M7."""
    from detune_tools import target_counts
    if smoke:
        return target_counts.figures(build, 20, ["ramp", "mpc"], duration=5.0, from_start=True)
    return target_counts.figures(build, 2000)


def demo(build, smoke):
    if smoke:
        with tempfile.TemporaryDirectory() as d:
            t0 = time.monotonic()
            run([os.path.join(build, "bin", "detune"), "sim", "sil/scenarios/default.toml",
                 "--set", "run.duration=5", "--out", d])
            return {"demo_wall_s": time.monotonic() - t0}
    # The Makefile's own recipe, with setup and the build taken as done (make bench built it).
    t0 = time.monotonic()
    run(["make", "--no-print-directory", "-o", "setup", "-o", "build", f"BUILD={build}", "demo"])
    return {"demo_wall_s": time.monotonic() - t0}


# Members that break a figure down into shares: one may be 0 (the EKF does not run in a cycle
# whose estimate source does not use it), so they are checked for >= 0, not > 0.
SHARES = ("ekf_median", "aranovskii_median", "without_observers_median", "without_observers_max")


def leaves(v, shares=False):
    """The numbers of a figure: itself, or every member of an object (recursively; members whose
    names start with '_' are labels, not figures). shares: the breakdown members instead."""
    if isinstance(v, dict):
        out = []
        for k, m in v.items():
            if k.startswith("_"):
                continue
            if isinstance(m, dict):
                out += leaves(m, shares)
            elif (k in SHARES) == shares:
                out.append(m)
        return out or ([] if shares else [None])
    return [] if shares else [v]


def check(result):
    """Every required figure present, finite and positive (objects: every member)."""
    number = lambda x: isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
    return [k for k in REQUIRED
            if not all(number(x) and x > 0 for x in leaves(result.get(k)))
            or not all(number(x) and x >= 0 for x in leaves(result.get(k), shares=True))]


def table(r):
    m = r["machine"]
    rows = []
    add = lambda what, value, unit, how: rows.append((what, value, unit, how))
    reps = r["repetitions"]
    add("plant: pressure-force evaluation", f"{r['plant_ns_per_panel']:.1f}", "ns/panel",
        f"median of {reps}, {r['plant_wetted_panels']:.0f} wetted panels")
    add("plant: its cos/exp floor (kernels)", f"{r['plant_floor_ns_per_panel']:.1f}", "ns/panel",
        f"median of {reps}; libm's {r['plant_libm_floor_ns_per_panel']:.1f}")
    add("plant: 6-DOF 1000 s, RK4 dt 0.05 s", f"{r['plant_real_time_factor']:.0f}", "x real time",
        f"median of {reps}")
    for law, c in r["bridge_cycle_instructions"].items():
        add(f"bridge cycle, {law} ({c['_scenario']})", f"{c['median']:,} / {c['max']:,}", "instr",
            f"median / max of {c['cycles']} cycles")
        add("  of which EKF + Aranovskii", f"{c['ekf_median']:,} + {c['aranovskii_median']:,}", "instr",
            "medians")
        add("  the rest of the cycle", f"{c['without_observers_median']:,} / {c['without_observers_max']:,}",
            "instr", "median / max")
    for n in r["notes"]:
        add("bridge cycle", "-", "", n)
    no_mpc = {k: c for k, c in r["bridge_cycle_instructions"].items() if k != "mpc"}
    if no_mpc:
        whole = max(c["max"] for c in no_mpc.values())
        rest = max(c["without_observers_max"] for c in no_mpc.values())
        verdict = lambda v: "met" if v < 20000 else "NOT met"
        add("target: cycle without MPC < 20,000", f"{verdict(whole)} / {verdict(rest)}", "",
            f"whole cycle (max {whole:,}) / without the observers (max {rest:,})")
    o = r["observer_step_instructions"]
    add("observer step: EKF (state phase)", f"{o['ekf']:,}", "instr", "mean per step, double")
    add("observer step: Aranovskii", f"{o['aranovskii']:,}", "instr", "mean per step, double")
    nm = {k: v for k, v in r["nmea_parse_instructions"].items() if k != "TAG"}
    lo, hi = min(nm, key=nm.get), max(nm, key=nm.get)
    add("NMEA sentence read (parse + decode)", f"{nm[lo]:,} - {nm[hi]:,}", "instr",
        f"per sentence, {lo} - {hi}, {len(nm)} types, double; a 61162-450 TAG line "
        f"{r['nmea_parse_instructions']['TAG']:,}")
    s = r["mpc"]
    add("NMPC solve (dtn_mpc_nlp)", f"{r['mpc_solve_instructions_median']:,} / {r['mpc_solve_instructions_max']:,}",
        "instr", f"median / max of {s.get('solves', 0)} solves")
    clock = r["target_clock_hz"]
    for law, c in r["target_cycle_instructions"].items():
        add(f"target cycle, {law} ({c['_scenario']})", f"{c['median']:,} / {c['max']:,}", "instr",
            f"dtn_bridge_step, median / max of {c['cycles']} cycles; max = "
            f"{100 * c['max'] / (clock * 0.1):.2f} % of 100 ms at {clock / 1e6:.0f} MHz")
        add("  the whole cycle (lines in, step, lines out)", f"{c['cycle_median']:,} / {c['cycle_max']:,}", "instr",
            "median / max")
    add("target: NMPC's dearest cycle", f"{r['target_mpc_solve_instructions_max']:,}", "instr",
        "the solve and the rest of its cycle")
    add("LCM lockstep round trip", f"{r['lcm_roundtrip_us_median']:.0f} / {r['lcm_roundtrip_us_p99']:.0f}", "us",
        f"median / p99, medians of {r['_lcm_runs']} x {r['_lcm_steps']} steps")
    add("LCM lockstep, transport only", f"{r['lockstep_steps_per_s']:,.0f}", "steps/s", "two processes, udpm")
    add("  the same without authentication", f"{r['lcm_roundtrip_us_median_plain']:.0f} / "
        f"{r['lcm_roundtrip_us_p99_plain']:.0f}", "us", f"median / p99; {r['lockstep_steps_per_s_plain']:,.0f} steps/s")
    mac = r["mac_ns_per_message"]
    add("MAC seal + open per message", " / ".join(f"{v:,.0f}" for v in mac.values()), "ns",
        " / ".join(k.replace("_B", " B") for k in mac))
    add("detune sim ch6-s3 (reduced, udpm)", f"{r['sim_reduced_steps_per_s']:,.0f}", "steps/s",
        f"median of {reps}, whole run")
    add("make demo (two 6-DOF runs + figures)", f"{r['demo_wall_s']:.1f}", "s wall",
        "one run" if not r["smoke"] else "SMOKE: a 5 s run")
    w = [max(len(x[i]) for x in rows) for i in range(4)]
    lines = [f"Detune benchmarks{' (SMOKE: not figures)' if r['smoke'] else ''}, {r['date']}",
             f"machine: {m['cpu']}, {m['cores']} cores, {m['ram_gib']} GiB, {m['os']}, {m['compiler']}, "
             f"{m['build_type']}; load {' '.join(m['load_average_start'])} at the start",
             ""]
    lines += [f"{a:<{w[0]}}  {b:>{w[1]}}  {c:<{w[2]}}  {d}" for a, b, c, d in rows]
    lines.append("instructions: valgrind --tool=callgrind, host x86-64 build (deterministic, one run); "
                 "a cycle without MPC is targeted at < 20,000")
    lines.append("target: the PIL image on qemu-system-arm -M mps2-an500 -icount (Cortex-M7, FPv5-D16, gcc -Os; "
                 "deterministic, one run); shares at one instruction a clock cycle, an optimistic bound")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(TOP, "build"))
    ap.add_argument("--out", default=os.path.join(TOP, "out", "bench"))
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--no-demo", action="store_true", help="leave the demo out (demo_wall_s then missing)")
    ap.add_argument("--print", metavar="BENCH_JSON", help="print the table of an earlier bench.json and stop")
    a = ap.parse_args()
    if a.print:
        with open(a.print) as f:
            print(table(json.load(f)))
        return
    build = os.path.abspath(a.build)
    reps = 1 if a.smoke else a.reps
    if shutil.which("valgrind") is None:
        raise SystemExit("bench: valgrind not installed (tools/setup.sh installs it)")
    r = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "smoke": a.smoke, "repetitions": reps,
         "machine": machine(build)}
    r.update(plant(build, reps, a.smoke))
    cycles, notes, solves, obs = instructions(build, a.smoke)
    r["bridge_cycle_instructions"] = cycles
    r["notes"] = notes
    r["mpc"] = solves
    r["mpc_solve_instructions_median"] = solves.get("median")
    r["mpc_solve_instructions_max"] = solves.get("worst")
    r.update(obs)
    r.update(lcm_roundtrip(build, reps, a.smoke))
    r.update(sim_steps(build, reps, a.smoke))
    r.update(target(build, a.smoke))
    if not a.no_demo:
        r.update(demo(build, a.smoke))
    r["machine"]["load_average_end"] = read("/proc/loadavg").split()[:3]
    os.makedirs(a.out, exist_ok=True)
    text = table(r) if not a.no_demo else table({**r, "demo_wall_s": float("nan")})
    with open(os.path.join(a.out, "bench.json"), "w") as f:
        json.dump(r, f, indent=2)
        f.write("\n")
    with open(os.path.join(a.out, "bench.txt"), "w") as f:
        f.write(text + "\n")
    print(text)
    print(f"written: {os.path.relpath(os.path.join(a.out, 'bench.json'), TOP)}")
    bad = [k for k in check(r) if not (a.no_demo and k == "demo_wall_s")]
    if bad:
        raise SystemExit(f"bench: missing or not finite and positive: {', '.join(bad)}")


if __name__ == "__main__":
    main()
