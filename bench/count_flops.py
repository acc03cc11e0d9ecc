"""Counts the floating-point operations of one robodyn::rnea call on the Panda by stepping
through it, instruction by instruction, in gdb: the check of the count that compare.py derives
from the source (RNEA_FLOPS).

Builds a small driver against the installed robodyn (rd.cmake_prefix()), stops at the second
rnea call (the first warms up), single-steps to its return (sin and cos run at full speed, and
are reported apart), and adds up the arithmetic instructions: an SSE2 scalar add, sub, mul or
div is one flop, a packed one two, an FMA twice that. Sign flips (xor) are not flops.

    python bench/count_flops.py          # needs g++ and gdb; about a minute
"""

import collections
import re
import subprocess
import sys
import tempfile
from pathlib import Path

DRIVER = r"""
#include <robodyn/robodyn.hpp>
#include <cstdio>
int main(int, char** argv) {
  robodyn::urdf::Options options;
  options.locked_joints = {"panda_finger_joint1", "panda_finger_joint2"};
  options.friction = false;
  const robodyn::Model model = robodyn::urdf::load(argv[1], options);
  robodyn::Data data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model.dof(), 0.1, 0.7), qd = 0.5 * q, qdd = 2.0 * q;
  robodyn::rnea(model, data, q, qd, qdd);
  std::printf("%g\n", robodyn::rnea(model, data, q, qd, qdd).sum());
}
"""
FLOPS_PER_ELEMENT = {"sd": 1, "pd": 2}


def count_in_gdb(urdf):
    """Runs inside gdb: steps through the second rnea call; returns the instruction counts."""
    import gdb

    gdb.execute("set pagination off")
    gdb.execute("set confirm off")
    gdb.execute("break robodyn::rnea")
    gdb.execute(f"run {urdf} > /dev/null")
    gdb.execute("continue")
    arch = gdb.selected_frame().architecture()
    entry_sp = int(gdb.parse_and_eval("$sp"))
    counts, libm = collections.Counter(), collections.Counter()
    while True:
        pc = int(gdb.parse_and_eval("$pc"))
        if "libm" in (gdb.current_progspace().solib_name(pc) or ""):
            libm[gdb.selected_frame().name()] += 1
            gdb.execute("finish", to_string=True)
            continue
        mnemonic = arch.disassemble(pc)[0]["asm"].split()[0]
        counts[mnemonic] += 1
        if mnemonic.startswith("ret") and int(gdb.parse_and_eval("$sp")) >= entry_sp:
            break
        gdb.execute("stepi", to_string=True)
    return counts, libm


def flops(counts):
    """Flops and the arithmetic instructions behind them."""
    total, arithmetic = 0, {}
    for mnemonic, n in counts.items():
        plain = re.fullmatch(r"v?(add|sub|mul|div|sqrt)(sd|pd)", mnemonic)
        fused = re.fullmatch(r"v?fn?m(add|sub)\d+(sd|pd)", mnemonic)
        if plain or fused:
            arithmetic[mnemonic] = n
            total += n * FLOPS_PER_ELEMENT[mnemonic[-2:]] * (2 if fused else 1)
    return total, arithmetic


def main():
    import robodyn

    prefix = Path(robodyn.cmake_prefix())
    cmeel = next(Path(p) / "cmeel.prefix" for p in sys.path if (Path(p) / "cmeel.prefix").is_dir())
    urdf = cmeel / "share" / "example-robot-data" / "robots" / "panda_description" / "urdf" / "panda.urdf"
    with tempfile.TemporaryDirectory() as tmp:
        source, binary = Path(tmp) / "driver.cpp", Path(tmp) / "driver"
        source.write_text(DRIVER)
        subprocess.run(["g++", "-O2", "-std=c++17", f"-I{prefix / 'include'}", f"-I{cmeel / 'include' / 'eigen3'}",
                        str(source), "-o", str(binary), f"-L{prefix / 'lib'}", "-lrobodyn",
                        f"-Wl,-rpath,{prefix / 'lib'}", f"-Wl,-rpath,{cmeel / 'lib'}"], check=True)
        out = subprocess.run(["gdb", "-q", "-batch", "-ex", f"python import sys; sys.argv = ['{__file__}', '--gdb', "
                              f"'{urdf}']", "-x", __file__, str(binary)], capture_output=True, text=True, check=True)
    print(out.stdout.split("@@report@@")[-1].strip())


if __name__ == "__main__" and "--gdb" in sys.argv:
    counts, libm = count_in_gdb(sys.argv[-1])
    total, arithmetic = flops(counts)
    print("@@report@@")
    print(f"one robodyn::rnea call on the Panda (7 dof): {sum(counts.values())} instructions, {total} flops")
    print(f"  arithmetic instructions: {dict(sorted(arithmetic.items()))}")
    print(f"  in libm (not counted): {dict(libm)}")
    import gdb

    gdb.execute("kill", to_string=True)
elif __name__ == "__main__":
    main()
