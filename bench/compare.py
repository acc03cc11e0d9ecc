"""robodyn against Pinocchio, side by side in one run on this machine.

Runs robodyn_bench and pinocchio_bench (built here, against the `pin` wheel) on the same
URDF files with the same locked joints, input pools and timing: Panda (fingers locked,
7 dof), UR5 (6 dof) and seeded random chains. Prints one table of median ns/call with the
ratio robodyn / Pinocchio, then the Python side: a batch through
`robot.inverse_dynamics` against a Python loop over `pinocchio.rnea`. Writes
bench/results.json. See bench/README.md.

    python bench/compare.py [--robodyn-bench PATH] [--build-dir DIR] [--rounds 3] ...
"""

import argparse
import hashlib
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import time
import timeit
from pathlib import Path

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
sys.path.insert(0, str(BENCH))
from random_chain import random_urdf  # noqa: E402

ALGORITHMS = ["rnea", "gravity_torque", "nonlinear_effects", "crba", "aba", "forward_dynamics", "jacobian",
              "kinetic_energy", "rk4_step", "rnea_derivatives", "forward_dynamics_derivatives"]
PANDA_LOCKED = ["panda_finger_joint1", "panda_finger_joint2"]
CHAINS = [2, 7, 15, 30, 60]
# foundation target: these algorithms on these robots within TARGET_RATIO of Pinocchio
TARGET_ROBOTS, TARGET_ALGORITHMS, TARGET_RATIO = ("panda", "ur5"), ("rnea", "crba", "aba"), 1.5
PYTHON_TARGET = 1.2
CHECK_TOLERANCE = 1e-9


def cmeel_prefix(given):
    """<site-packages>/cmeel.prefix holding Pinocchio's headers and libraries."""
    candidates = [given, os.environ.get("ROBODYN_CMEEL_PREFIX")]
    candidates += [str(Path(entry) / "cmeel.prefix") for entry in sys.path if entry]
    for c in candidates:
        if c and (Path(c) / "include" / "pinocchio").is_dir():
            return Path(c)
    sys.exit("compare.py: no cmeel.prefix with Pinocchio headers found: pip install pin, or pass --cmeel-prefix")


def robodyn_bench(given):
    """The robodyn_bench executable: --robodyn-bench (a file or a build dir), else the installed one."""
    if given:
        path = Path(given)
        for candidate in (path, path / "bench" / "robodyn_bench", path / "robodyn_bench"):
            if candidate.is_file():
                return candidate.resolve()
        sys.exit(f"compare.py: no robodyn_bench at {given}")
    try:
        import robodyn
    except ImportError:
        sys.exit("compare.py: robodyn is not installed: pip install . or pass --robodyn-bench BUILD_DIR")
    # an editable install keeps the compiled parts apart from the sources: try every package dir
    for package in robodyn.__path__:
        installed = Path(package) / "bin" / "robodyn_bench"
        if installed.is_file():
            return installed
    sys.exit(f"compare.py: the installed robodyn has no bin/robodyn_bench in {list(robodyn.__path__)}")


# ---- building pinocchio_bench -------------------------------------------------------------

def pinocchio_definitions(prefix):
    """Compile definitions of Pinocchio's exported targets (headers, default, parsers)."""
    targets = (prefix / "lib" / "cmake" / "pinocchio" / "pinocchioTargets.cmake").read_text()
    definitions = []
    for target in ("pinocchio_headers", "pinocchio_default", "pinocchio_parsers"):
        block = re.search(rf"set_target_properties\(pinocchio::{target} PROPERTIES(.*?)\n\)", targets, re.S)
        found = re.search(r'INTERFACE_COMPILE_DEFINITIONS "([^"]*)"', block.group(1)) if block else None
        if found:
            definitions += [d for d in found.group(1).split(";") if d and "$<" not in d]
    # collision support needs coal and is not used here
    definitions = [d for d in definitions if d not in ("PINOCCHIO_WITH_COLLISION", "PINOCCHIO_WITH_HPP_FCL")]
    return list(dict.fromkeys(definitions))


def compile_command(prefix, templates, output):
    """g++ with robodyn's Release flags (-O3 -DNDEBUG, C++17, no -march)."""
    definitions = pinocchio_definitions(prefix)
    if templates == "local":
        definitions.remove("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")
    include = prefix / "include"
    lib = prefix / "lib"
    return ([os.environ.get("CXX", "g++"), "-std=c++17", "-O3", "-DNDEBUG"]
            + [f"-D{d}" for d in definitions]
            + [f"-I{p}" for p in (include, include / "eigen3", include / "urdfdom_headers", include / "urdfdom",
                                  include / "pinocchio" / "deprecated")]
            + [str(BENCH / "pinocchio_bench.cpp"), "-o", str(output), f"-L{lib}", f"-Wl,-rpath,{lib}",
               "-lpinocchio_parsers", "-lpinocchio_default", "-lurdfdom_model"])


def timed_run(command):
    """Runs command; returns (wall seconds, peak resident memory of the largest process in MiB)."""
    start = time.perf_counter()
    process = subprocess.Popen(command)
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode:
        sys.exit(f"compare.py: the command failed ({process.returncode}): {' '.join(command)}")
    return time.perf_counter() - start, usage.ru_maxrss / 1024.0


def build_pinocchio_bench(prefix, build_dir, templates):
    """Builds pinocchio_bench once per source and command; returns (path, build record)."""
    build_dir.mkdir(parents=True, exist_ok=True)
    binary = build_dir / f"pinocchio_bench_{templates}"
    command = compile_command(prefix, templates, binary)
    sources = b"".join((BENCH / f).read_bytes() for f in ("pinocchio_bench.cpp", "harness.hpp"))
    key = hashlib.sha256(sources + " ".join(command).encode()).hexdigest()
    record_file = build_dir / f"pinocchio_bench_{templates}.json"
    if binary.is_file() and record_file.is_file():
        record = json.loads(record_file.read_text())
        if record.get("key") == key:
            return binary, dict(record, cached=True)
    print(f"building {binary.name} (Pinocchio templates: {templates}) ...", flush=True)
    seconds, peak_mib = timed_run(command)
    record = {"key": key, "templates": templates, "compile_s": round(seconds, 1), "peak_rss_mib": round(peak_mib),
              "command": " ".join(command)}
    record_file.write_text(json.dumps(record, indent=1))
    print(f"built in {seconds:.1f} s, peak memory {peak_mib:.0f} MiB", flush=True)
    return binary, dict(record, cached=False)


# ---- the C++ comparison --------------------------------------------------------------------

def robot_arguments(prefix, build_dir, seed):
    """The command-line robots shared by both executables (Panda, UR5, random chains), and
    Panda's URDF."""
    robots = prefix / "share" / "example-robot-data" / "robots"
    panda = robots / "panda_description" / "urdf" / "panda.urdf"
    ur5 = robots / "ur_description" / "urdf" / "ur5_robot.urdf"
    for path in (panda, ur5):
        if not path.is_file():
            sys.exit(f"compare.py: {path} is missing: pip install example-robot-data")
    args = ["--lock", ",".join(PANDA_LOCKED), f"panda={panda}", f"ur5={ur5}"]
    chains = build_dir / "chains"
    chains.mkdir(parents=True, exist_ok=True)
    for n in CHAINS:
        path = chains / f"chain{n}_seed{seed}.urdf"
        path.write_text(random_urdf(n, seed))
        args.append(f"chain{n}={path}")
    return args, panda


def run_json(executable, args):
    out = subprocess.run([str(executable), "--json", *args], check=True, capture_output=True, text=True).stdout
    return {(r["robot"], r["algorithm"]): r for r in json.loads(out)["results"]}


def compare_cpp(robodyn_exe, pinocchio_exe, robots, reps, rounds, seed):
    """Alternates the two executables `rounds` times; keeps each row's fastest median."""
    args = ["--reps", str(reps), "--seed", str(seed), *robots]
    best = {"robodyn": {}, "pinocchio": {}}
    for r in range(rounds):
        print(f"round {r + 1}/{rounds} ...", flush=True)
        for name, exe in (("robodyn", robodyn_exe), ("pinocchio", pinocchio_exe)):
            for key, row in run_json(exe, args).items():
                if key not in best[name] or row["ns"] < best[name][key]["ns"]:
                    best[name][key] = row
    rows = []
    for key, ours in best["robodyn"].items():
        theirs = best["pinocchio"][key]
        mismatch = abs(ours["check"] - theirs["check"]) > CHECK_TOLERANCE * max(abs(theirs["check"]), 1.0)
        rows.append({"robot": key[0], "dof": ours["dof"], "algorithm": key[1], "robodyn_ns": ours["ns"],
                     "pinocchio_ns": theirs["ns"], "ratio": ours["ns"] / theirs["ns"], "same_result": not mismatch})
    return rows


def print_cpp(rows):
    print(f"\n{'robot':<9}{'dof':>4}  {'algorithm':<29}{'robodyn ns':>11}{'Pinocchio ns':>14}{'ratio':>8}")
    for r in rows:
        flag = "" if r["same_result"] else "  results differ!"
        print(f"{r['robot']:<9}{r['dof']:>4}  {r['algorithm']:<29}{r['robodyn_ns']:>11.1f}{r['pinocchio_ns']:>14.1f}"
              f"{r['ratio']:>8.2f}{flag}")


def target_rows(rows):
    return [r for r in rows if r["robot"] in TARGET_ROBOTS and r["algorithm"] in TARGET_ALGORITHMS]


def print_markdown(rows):
    """The ratio table of bench/README.md: robots as rows, algorithms as columns."""
    robots = list(dict.fromkeys((r["robot"], r["dof"]) for r in rows))
    ratio = {(r["robot"], r["algorithm"]): r["ratio"] for r in rows}
    print("\n| robot | dof | " + " | ".join(ALGORITHMS) + " |")
    print("|---|---:|" + "---:|" * len(ALGORITHMS))
    for robot, dof in robots:
        print(f"| {robot} | {dof} | " + " | ".join(f"{ratio[(robot, a)]:.2f}" for a in ALGORITHMS) + " |")


# ---- the Python comparison -----------------------------------------------------------------

def median_seconds(function, repeat, number=1):
    return statistics.median(timeit.repeat(function, repeat=repeat, number=number)) / number


def compare_python(panda, batch, seed):
    """robot.inverse_dynamics on a (batch, 7) array against a Python loop over pinocchio.rnea."""
    import numpy as np
    import pinocchio as pin
    import robodyn

    robot = robodyn.Robot.from_urdf(str(panda), locked_joints=PANDA_LOCKED, friction=False)
    full = pin.buildModelFromUrdf(str(panda))
    model = pin.buildReducedModel(full, [full.getJointId(j) for j in PANDA_LOCKED], pin.neutral(full))
    data = model.createData()
    rng = np.random.default_rng(seed)
    Q = rng.uniform(-np.pi, np.pi, (batch, model.nv))
    QD = rng.uniform(-2.0, 2.0, (batch, model.nv))
    QDD = rng.uniform(-5.0, 5.0, (batch, model.nv))
    TAU = np.empty_like(Q)

    def loop():
        for k in range(batch):
            TAU[k] = pin.rnea(model, data, Q[k], QD[k], QDD[k])

    loop()
    error = float(np.max(np.abs(robot.inverse_dynamics(Q, QD, QDD) - TAU)))
    batch_s = median_seconds(lambda: robot.inverse_dynamics(Q, QD, QDD), repeat=15)
    loop_s = median_seconds(loop, repeat=5)
    q, qd, qdd = Q[0], QD[0], QDD[0]
    single_robodyn = median_seconds(lambda: robot.inverse_dynamics(q, qd, qdd), repeat=7, number=20000)
    single_pinocchio = median_seconds(lambda: pin.rnea(model, data, q, qd, qdd), repeat=7, number=20000)
    return {"robot": "panda", "dof": model.nv, "batch": batch, "max_abs_difference": error,
            "robodyn_batch_s": batch_s, "pinocchio_loop_s": loop_s, "speedup": loop_s / batch_s,
            "robodyn_single_us": single_robodyn * 1e6, "pinocchio_single_us": single_pinocchio * 1e6}


def print_python(p):
    print(f"\nPython, {p['robot']} ({p['dof']} dof), a batch of {p['batch']} samples:")
    print(f"  robot.inverse_dynamics(Q, QD, QDD)   {p['robodyn_batch_s'] * 1e3:9.2f} ms"
          f"  ({p['robodyn_batch_s'] / p['batch'] * 1e9:7.1f} ns/sample)")
    print(f"  loop over pinocchio.rnea             {p['pinocchio_loop_s'] * 1e3:9.2f} ms"
          f"  ({p['pinocchio_loop_s'] / p['batch'] * 1e9:7.1f} ns/sample)")
    verdict = "met" if p["speedup"] >= PYTHON_TARGET else "missed"
    print(f"  speed-up {p['speedup']:.2f}x (target >= {PYTHON_TARGET}x: {verdict}); "
          f"largest |difference| {p['max_abs_difference']:.1e}")
    print(f"  single call: robot.inverse_dynamics {p['robodyn_single_us']:.2f} us, "
          f"pinocchio.rnea {p['pinocchio_single_us']:.2f} us")


# ---- the machine and the report ------------------------------------------------------------

def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor()) if Path("/proc/cpuinfo").exists() else ""
    memory = next((int(line.split()[1]) / 2**20 for line in Path("/proc/meminfo").read_text().splitlines()
                   if line.startswith("MemTotal")), None) if Path("/proc/meminfo").exists() else None
    compiler = subprocess.run([os.environ.get("CXX", "g++"), "--version"], capture_output=True, text=True).stdout
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gib": round(memory, 1) if memory else None,
            "system": platform.platform(), "compiler": compiler.splitlines()[0] if compiler else "",
            "python": platform.python_version()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robodyn-bench", help="robodyn_bench, or the CMake build dir holding bench/robodyn_bench "
                                                "(default: the one installed in the robodyn package)")
    parser.add_argument("--build-dir", default=str(ROOT / "build" / "bench-pinocchio"),
                        help="where pinocchio_bench and the random URDFs are cached (default: %(default)s)")
    parser.add_argument("--cmeel-prefix", help="<site-packages>/cmeel.prefix of the pin wheel (default: found)")
    parser.add_argument("--pinocchio-templates", choices=("precompiled", "local"), default="precompiled",
                        help="precompiled: call the wheel's libpinocchio_default (about a minute to build); "
                             "local: instantiate Pinocchio's templates here with the same flags (minutes, GBs)")
    parser.add_argument("--reps", type=int, default=200, help="timed samples per row and run")
    parser.add_argument("--rounds", type=int, default=3, help="alternating runs of both; the fastest median wins")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--batch", type=int, default=10000, help="samples in the Python batch")
    parser.add_argument("--no-python", action="store_true", help="skip the Python comparison")
    parser.add_argument("--markdown", action="store_true", help="also print the ratio table as Markdown")
    parser.add_argument("--output", default=str(BENCH / "results.json"))
    args = parser.parse_args()

    prefix = cmeel_prefix(args.cmeel_prefix)
    build_dir = Path(args.build_dir).resolve()
    ours = robodyn_bench(args.robodyn_bench)
    theirs, build = build_pinocchio_bench(prefix, build_dir, args.pinocchio_templates)
    robots, panda = robot_arguments(prefix, build_dir, args.seed)
    rows = compare_cpp(ours, theirs, robots, args.reps, args.rounds, args.seed)

    print(f"\nmedian ns/call, fastest of {args.rounds} rounds; ratio = robodyn / Pinocchio (< 1: robodyn faster)")
    print_cpp(rows)
    worst = max(target_rows(rows), key=lambda r: r["ratio"])
    verdict = "met" if worst["ratio"] <= TARGET_RATIO else "missed"
    print(f"\ntarget: rnea, crba, aba on panda and ur5 within {TARGET_RATIO}x of Pinocchio: {verdict} "
          f"(worst {worst['algorithm']} on {worst['robot']}: {worst['ratio']:.2f}x)")
    if not all(r["same_result"] for r in rows):
        print("warning: some rows computed different results in the two libraries (fingerprints differ)")
    if args.markdown:
        print_markdown(rows)
    print(f"\npinocchio_bench ({build['templates']} templates): compiled in {build['compile_s']} s, "
          f"peak memory {build['peak_rss_mib']} MiB{' (cached build)' if build['cached'] else ''}")

    python = None
    if not args.no_python:
        try:
            import robodyn  # noqa: F401
        except ImportError:
            print("\nPython comparison skipped: robodyn is not importable")
        else:
            python = compare_python(panda, args.batch, args.seed)
            print_python(python)

    results = {"machine": machine(), "settings": {"reps": args.reps, "rounds": args.rounds, "seed": args.seed,
                                                   "robodyn_bench": str(ours), "pinocchio_bench": str(theirs)},
               "pinocchio_build": {k: v for k, v in build.items() if k != "key"}, "cpp": rows, "python": python}
    Path(args.output).write_text(json.dumps(results, indent=1) + "\n")
    print(f"\nwrote {args.output}")


if __name__ == "__main__":
    main()
