"""robodyn against Pinocchio, side by side in one run on this machine.

Runs robodyn_bench and pinocchio_bench (built here, against the `pin` wheel) on the same
URDF files with the same locked joints, input pools and timing: Panda (fingers locked,
7 dof), UR5 (6 dof) and seeded random chains up to 120 joints. Prints one table of median
ns/call with the ratio robodyn / Pinocchio, the scaling of RNEA, ABA and CRBA with N (ns per
joint, a PNG plot when matplotlib is installed), the flops of one RNEA call and the GFLOP/s
reached, then the Python side: single calls of `robot.inverse_dynamics` and `pinocchio.rnea`,
and a batch through `robot.inverse_dynamics` in one and two threads against a Python loop over
`pinocchio.rnea`. Writes bench/results.json and bench/scaling.png. See bench/README.md.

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
              "kinetic_energy", "coriolis_matrix", "centroidal_momentum_matrix", "rk4_step", "rnea_derivatives",
              "forward_dynamics_derivatives"]
PANDA_LOCKED = ["panda_finger_joint1", "panda_finger_joint2"]
# issue 21: floating-base robots (a free-flyer at the root in both libraries) and their targets
FLOATING = {"talos_reduced": ("talos_data", "robots", "talos_reduced.urdf"),
            "go2": ("go2_description", "urdf", "go2.urdf")}
FLOATING_TARGETS = {"rnea": 0.7, "crba": 0.7, "aba": 0.7}
CHAINS = [2, 7, 15, 30, 60, 90, 120]
SCALING_ALGORITHMS = ("rnea", "aba", "crba")
# foundation target: these algorithms on these robots within TARGET_RATIO of Pinocchio
TARGET_ROBOTS, TARGET_ALGORITHMS, TARGET_RATIO = ("panda", "ur5"), ("rnea", "crba", "aba"), 1.5
# issue 9: the largest ratio of each C++ call on these robots (forward_dynamics: CRBA + Cholesky)
SPEED_TARGETS = {"rnea": 0.7, "gravity_torque": 0.7, "crba": 0.7, "aba": 0.7, "forward_dynamics": 0.7,
                 "rnea_derivatives": 1.0, "coriolis_matrix": 1.0}
# issue 9: a Python batch (100,000 Panda samples) against a Python loop over pinocchio.rnea, by threads
PYTHON_BATCH_TARGETS = {1: 2.0, 2: 3.5}
PYTHON_THREADS = (1, 2)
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

def robot_files(prefix, build_dir, seed):
    """{name: URDF file} of the robots both executables run: Panda, UR5, the random chains
    (written into build_dir)."""
    robots = prefix / "share" / "example-robot-data" / "robots"
    files = {"panda": robots / "panda_description" / "urdf" / "panda.urdf",
             "ur5": robots / "ur_description" / "urdf" / "ur5_robot.urdf"}
    files |= {name: robots.joinpath(*parts) for name, parts in FLOATING.items()}
    for path in files.values():
        if not path.is_file():
            sys.exit(f"compare.py: {path} is missing: pip install example-robot-data")
    chains = build_dir / "chains"
    chains.mkdir(parents=True, exist_ok=True)
    for n in CHAINS:
        files[f"chain{n}"] = chains / f"chain{n}_seed{seed}.urdf"
        files[f"chain{n}"].write_text(random_urdf(n, seed))
    return files


def robot_arguments(files):
    """The command line of both executables for these robots (Panda's fingers locked), each
    robot's Jacobian taken at robodyn's default end effector, named to both."""
    import robodyn

    args = []
    for name, path in files.items():
        locked = PANDA_LOCKED if name == "panda" else []
        floating = name in FLOATING
        frame = robodyn.Robot.from_urdf(path, locked_joints=locked, friction=False, floating_base=floating).end_effector
        args += (["--lock", ",".join(locked)] if locked else []) + (["--floating"] if floating else [])
        args += ["--frame", frame, f"{name}={path}"]
    return args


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


def print_speed_targets(rows):
    """Each SPEED_TARGETS call on TARGET_ROBOTS and each FLOATING_TARGETS call on the FLOATING
    robots: its worst ratio against its target."""
    for what, robots, targets in (("speed targets", TARGET_ROBOTS, SPEED_TARGETS),
                                  ("floating-base targets", tuple(FLOATING), FLOATING_TARGETS)):
        print(f"\n{what} on {' and '.join(robots)} (worst ratio):")
        for algorithm, target in targets.items():
            worst = max((r for r in rows if r["robot"] in robots and r["algorithm"] == algorithm),
                        key=lambda r: r["ratio"])
            verdict = "met" if worst["ratio"] <= target else "missed"
            print(f"  {algorithm:<20} {worst['ratio']:5.2f} on {worst['robot']:<13} (target <= {target}: {verdict})")


def print_markdown(rows):
    """The ratio table of bench/README.md: robots as rows, algorithms as columns."""
    robots = list(dict.fromkeys((r["robot"], r["dof"]) for r in rows))
    ratio = {(r["robot"], r["algorithm"]): r["ratio"] for r in rows}
    print("\n| robot | dof | " + " | ".join(ALGORITHMS) + " |")
    print("|---|---:|" + "---:|" * len(ALGORITHMS))
    for robot, dof in robots:
        cells = (f"{ratio[(robot, a)]:.2f}" if (robot, a) in ratio else "-" for a in ALGORITHMS)  # rk4: fixed bases
        print(f"| {robot} | {dof} | " + " | ".join(cells) + " |")


# ---- scaling with N on the random chains ----------------------------------------------------

def scaling_rows(rows):
    """The rows of SCALING_ALGORITHMS on the chains, by N, with the cost per joint (per N^2 =
    N x depth for CRBA, whose cost grows with the depth of a serial chain)."""
    out = []
    for algorithm in SCALING_ALGORITHMS:
        for r in sorted((r for r in rows if r["robot"].startswith("chain") and r["algorithm"] == algorithm),
                        key=lambda r: r["dof"]):
            unit = r["dof"] ** 2 if algorithm == "crba" else r["dof"]
            out.append({"algorithm": algorithm, "dof": r["dof"], "robodyn_ns": r["robodyn_ns"],
                        "pinocchio_ns": r["pinocchio_ns"], "ratio": r["ratio"], "unit": "N^2" if algorithm == "crba"
                        else "N", "robodyn_ns_per_unit": r["robodyn_ns"] / unit,
                        "pinocchio_ns_per_unit": r["pinocchio_ns"] / unit})
    return out


def linear_fit(x, y):
    """Least-squares y = a + b x: (a, b)."""
    mx, my = statistics.fmean(x), statistics.fmean(y)
    b = sum((xi - mx) * (yi - my) for xi, yi in zip(x, y)) / sum((xi - mx) ** 2 for xi in x)
    return my - b * mx, b


def print_scaling(scaling):
    print("\nscaling on the random chains (ns/call, cost per joint or per N^2, ratio robodyn / Pinocchio)")
    print(f"{'algorithm':<10}{'N':>5}{'robodyn ns':>12}{'per unit':>10}{'Pinocchio ns':>14}{'per unit':>10}"
          f"{'ratio':>8}")
    for r in scaling:
        print(f"{r['algorithm']:<10}{r['dof']:>5}{r['robodyn_ns']:>12.1f}{r['robodyn_ns_per_unit']:>10.2f}"
              f"{r['pinocchio_ns']:>14.1f}{r['pinocchio_ns_per_unit']:>10.2f}{r['ratio']:>8.2f}  ns/{r['unit']}")
    for algorithm in SCALING_ALGORITHMS:
        chain = [r for r in scaling if r["algorithm"] == algorithm]
        if algorithm != "crba" and len(chain) > 1:
            fits = [linear_fit([r["dof"] for r in chain], [r[f"{lib}_ns"] for r in chain])
                    for lib in ("robodyn", "pinocchio")]
            print(f"  {algorithm}: ns = a + b N fitted over N = {chain[0]['dof']}..{chain[-1]['dof']}: robodyn "
                  f"b = {fits[0][1]:.1f} ns/joint (a = {fits[0][0]:.0f}), Pinocchio b = {fits[1][1]:.1f} ns/joint "
                  f"(a = {fits[1][0]:.0f})")


def plot_scaling(scaling, path):
    """ns/call against N for both libraries, one panel per algorithm, as a PNG; None without matplotlib."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        return None
    figure = Figure(figsize=(4.2 * len(SCALING_ALGORITHMS), 3.6))
    for ax, algorithm in zip(figure.subplots(1, len(SCALING_ALGORITHMS)), SCALING_ALGORITHMS):
        chain = [r for r in scaling if r["algorithm"] == algorithm]
        N = [r["dof"] for r in chain]
        ax.plot(N, [r["robodyn_ns"] / 1e3 for r in chain], "o-", label="robodyn")
        ax.plot(N, [r["pinocchio_ns"] / 1e3 for r in chain], "s--", label="Pinocchio")
        ax.set(title=f"{algorithm}, random chains", xlabel="N (joints)", ylabel="us / call")
        ax.grid(alpha=0.3)
        ax.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    return path


# ---- flops of one RNEA call -----------------------------------------------------------------

# Floating-point operations (one per multiplication or addition; sin and cos not counted) that
# robodyn's rnea executes per body of a tree without coordinate map, motors or friction, operation
# by operation as written in cpp/src/rnea.cpp (newton_euler), joint.hpp and spatial.hpp; see
# bench/README.md. Update it when those change.
RNEA_FLOPS = {
    "joint_transform": {"revolute": 18, "prismatic": 6},  # rows c E0 + s E1, c E1 - s E0 | r + q E2
    "cross_joint": {"revolute": 10, "prismatic": 8},      # v x S qd (4 | 2 products), a += it (6)
    "joint_terms": 2,                                     # v[k] += qd, a[k] += qdd
    "apply": 42,                                          # X m: E w 15, r x w 9, vo - (r x w) 3, E (.) 15
    "inertia_times": 42,                                  # I m: I w + h x vo 27, m vo - h x w 15
    "cross_force": 30,                                    # v x* f: w x n + vo x f 21, w x f 9
    "vector_add": 6,
}


def rnea_flops(parents, joint_types):
    """Flops of one rnea call: per body, the joint transform, a = X a_parent (a = X a0 at a root),
    v = X v_parent below a root, the joint terms, f = I a + v x* (I v); backward, below a root,
    f_parent += X^T f (X^T costs as X)."""
    F = RNEA_FLOPS
    total = 0
    for parent, kind in zip(parents, joint_types):
        total += (F["joint_transform"][kind] + F["apply"] + F["cross_joint"][kind] + F["joint_terms"]
                  + 2 * F["inertia_times"] + F["cross_force"] + F["vector_add"])
        if parent >= 0:
            total += 2 * F["apply"] + F["vector_add"]  # v = X v_parent; f_parent += X^T f
    return total


def flop_rows(rows, files, clock_ghz):
    """Flops per rnea call of each robot, and the GFLOP/s (and flops per cycle) its median time reaches."""
    import robodyn

    out = []
    for r in (r for r in rows if r["algorithm"] == "rnea"):
        locked = PANDA_LOCKED if r["robot"] == "panda" else ()
        robot = robodyn.Robot.from_urdf(files[r["robot"]], locked_joints=locked, friction=False)
        parents = robot.model.parents
        types = [t.name.lower() for t in robot.model.joint_types]
        flops = rnea_flops(parents, types)
        gflops = flops / r["robodyn_ns"]
        out.append({"robot": r["robot"], "dof": r["dof"], "flops": flops, "flops_per_joint": flops / r["dof"],
                    "sincos": types.count("revolute"), "robodyn_ns": r["robodyn_ns"], "gflops": gflops,
                    "flops_per_cycle": gflops / clock_ghz if clock_ghz else None})
    return out


def print_flops(flops, clock_ghz):
    print(f"\nflops of one rnea call (multiplications and additions as executed; sin/cos apart), "
          f"clock {clock_ghz or float('nan'):.2f} GHz")
    print(f"{'robot':<9}{'dof':>4}{'flops':>8}{'per joint':>11}{'sin+cos':>9}{'ns':>9}{'GFLOP/s':>9}"
          f"{'flops/cycle':>13}")
    for f in flops:
        per_cycle = f"{f['flops_per_cycle']:.2f}" if f["flops_per_cycle"] else "-"
        print(f"{f['robot']:<9}{f['dof']:>4}{f['flops']:>8}{f['flops_per_joint']:>11.0f}{f['sincos']:>9}"
              f"{f['robodyn_ns']:>9.1f}{f['gflops']:>9.2f}{per_cycle:>13}")


# ---- the Python comparison -----------------------------------------------------------------

def medians_in_turns(functions, repeat, number=1):
    """{name: median seconds per call} of `repeat` timings of each function, taken in turns (one
    timing of each per round), so that all meet the same load and clock of the machine."""
    times = {name: [] for name in functions}
    for _ in range(repeat):
        for name, f in functions.items():
            times[name].append(timeit.timeit(f, number=number) / number)
    return {name: statistics.median(t) for name, t in times.items()}


def compare_python(panda, batch, seed):
    """Single calls of robot.inverse_dynamics and pinocchio.rnea; robot.inverse_dynamics on a
    (batch, 7) array in PYTHON_THREADS threads against a Python loop over pinocchio.rnea."""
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
    one_thread = robot.inverse_dynamics(Q, QD, QDD, threads=1)
    error = float(np.max(np.abs(one_thread - TAU)))
    identical = all(np.array_equal(robot.inverse_dynamics(Q, QD, QDD, threads=n), one_thread) for n in PYTHON_THREADS)
    batches = {n: (lambda n=n: robot.inverse_dynamics(Q, QD, QDD, threads=n)) for n in PYTHON_THREADS}
    timed = medians_in_turns({"loop": loop, **batches}, repeat=7)
    batch_s, loop_s = {n: timed[n] for n in PYTHON_THREADS}, timed["loop"]
    q, qd, qdd = Q[0], QD[0], QDD[0]
    single = medians_in_turns({"robodyn": lambda: robot.inverse_dynamics(q, qd, qdd),
                               "pinocchio": lambda: pin.rnea(model, data, q, qd, qdd)}, 15, 20000)
    single_robodyn, single_pinocchio = single["robodyn"], single["pinocchio"]
    return {"robot": "panda", "dof": model.nv, "batch": batch, "max_abs_difference": error,
            "threads_identical": identical, "pinocchio_loop_s": loop_s,
            "robodyn_batch_s": batch_s[1], "speedup": loop_s / batch_s[1],
            "threads": {str(n): {"robodyn_batch_s": batch_s[n], "speedup": loop_s / batch_s[n],
                                 "target": PYTHON_BATCH_TARGETS[n]} for n in PYTHON_THREADS},
            "robodyn_single_us": single_robodyn * 1e6, "pinocchio_single_us": single_pinocchio * 1e6,
            "single_ratio": single_robodyn / single_pinocchio}


def print_python(p):
    verdict = "met" if p["single_ratio"] <= 1.0 else "missed"
    print(f"\nPython, {p['robot']} ({p['dof']} dof), a single call (median of 15 x 20000, in turns):")
    print(f"  robot.inverse_dynamics(q, qd, qdd)  {p['robodyn_single_us']:6.3f} us")
    print(f"  pinocchio.rnea(model, data, ...)    {p['pinocchio_single_us']:6.3f} us")
    print(f"  ratio {p['single_ratio']:.2f} (target <= 1: {verdict})")
    print(f"\nPython, {p['robot']}, a batch of {p['batch']} samples (medians of 7, in turns):")
    print(f"  loop over pinocchio.rnea                        {p['pinocchio_loop_s'] * 1e3:9.2f} ms"
          f"  ({p['pinocchio_loop_s'] / p['batch'] * 1e9:7.1f} ns/sample)")
    for n, t in p["threads"].items():
        verdict = "met" if t["speedup"] >= t["target"] else "missed"
        print(f"  robot.inverse_dynamics(Q, QD, QDD, threads={n})  {t['robodyn_batch_s'] * 1e3:9.2f} ms"
              f"  ({t['robodyn_batch_s'] / p['batch'] * 1e9:7.1f} ns/sample)  speed-up {t['speedup']:.2f}x "
              f"(target >= {t['target']}x: {verdict})")
    print(f"  largest |difference| to Pinocchio {p['max_abs_difference']:.1e}; threads give identical bits: "
          f"{p['threads_identical']}")


# ---- the machine and the report ------------------------------------------------------------

def machine():
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor()) if Path("/proc/cpuinfo").exists() else ""
    memory = next((int(line.split()[1]) / 2**20 for line in Path("/proc/meminfo").read_text().splitlines()
                   if line.startswith("MemTotal")), None) if Path("/proc/meminfo").exists() else None
    compiler = subprocess.run([os.environ.get("CXX", "g++"), "--version"], capture_output=True, text=True).stdout
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gib": round(memory, 1) if memory else None,
            "clock_ghz": clock_ghz(), "system": platform.platform(),
            "compiler": compiler.splitlines()[0] if compiler else "", "python": platform.python_version()}


def clock_ghz():
    """The nominal clock of the first CPU (/proc/cpuinfo "cpu MHz"), None when unknown."""
    cpuinfo = Path("/proc/cpuinfo")
    lines = cpuinfo.read_text().splitlines() if cpuinfo.exists() else []
    return next((float(line.split(":", 1)[1]) / 1e3 for line in lines if line.startswith("cpu MHz")), None)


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
    parser.add_argument("--batch", type=int, default=100000, help="samples in the Python batch")
    parser.add_argument("--no-python", action="store_true", help="skip the Python comparison")
    parser.add_argument("--markdown", action="store_true", help="also print the ratio table as Markdown")
    parser.add_argument("--output", default=str(BENCH / "results.json"))
    args = parser.parse_args()

    prefix = cmeel_prefix(args.cmeel_prefix)
    build_dir = Path(args.build_dir).resolve()
    ours = robodyn_bench(args.robodyn_bench)
    theirs, build = build_pinocchio_bench(prefix, build_dir, args.pinocchio_templates)
    files = robot_files(prefix, build_dir, args.seed)
    rows = compare_cpp(ours, theirs, robot_arguments(files), args.reps, args.rounds, args.seed)

    print(f"\nmedian ns/call, fastest of {args.rounds} rounds; ratio = robodyn / Pinocchio (< 1: robodyn faster)")
    print_cpp(rows)
    worst = max(target_rows(rows), key=lambda r: r["ratio"])
    verdict = "met" if worst["ratio"] <= TARGET_RATIO else "missed"
    print(f"\ntarget: rnea, crba, aba on panda and ur5 within {TARGET_RATIO}x of Pinocchio: {verdict} "
          f"(worst {worst['algorithm']} on {worst['robot']}: {worst['ratio']:.2f}x)")
    print_speed_targets(rows)
    if not all(r["same_result"] for r in rows):
        print("warning: some rows computed different results in the two libraries (fingerprints differ)")
    if args.markdown:
        print_markdown(rows)
    print(f"\npinocchio_bench ({build['templates']} templates): compiled in {build['compile_s']} s, "
          f"peak memory {build['peak_rss_mib']} MiB{' (cached build)' if build['cached'] else ''}")
    scaling = scaling_rows(rows)
    print_scaling(scaling)
    plot = plot_scaling(scaling, Path(args.output).with_name("scaling.png"))
    print(f"\nwrote {plot}" if plot else "\nno scaling plot: matplotlib is not installed")

    python = flops = None
    try:
        import robodyn  # noqa: F401
    except ImportError:
        print("\nflops and Python comparison skipped: robodyn is not importable")
    else:
        flops = flop_rows(rows, files, clock_ghz())
        print_flops(flops, clock_ghz())
        if not args.no_python:
            python = compare_python(files["panda"], args.batch, args.seed)
            print_python(python)

    results = {"machine": machine(), "settings": {"reps": args.reps, "rounds": args.rounds, "seed": args.seed,
                                                   "robodyn_bench": str(ours), "pinocchio_bench": str(theirs)},
               "pinocchio_build": {k: v for k, v in build.items() if k != "key"}, "cpp": rows, "scaling": scaling,
               "rnea_flops": flops, "python": python}
    Path(args.output).write_text(json.dumps(results, indent=1) + "\n")
    print(f"\nwrote {args.output}")


if __name__ == "__main__":
    main()
