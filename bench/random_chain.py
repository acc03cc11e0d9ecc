"""Seeded random robots as URDF text, so that robodyn and Pinocchio load the same model.

`random_urdf(n, seed)` gives a fixed-base robot of n moving joints: revolute, or prismatic
with probability `prismatic_fraction`, about random unit axes, placed by random origins
(xyz and rpy). Every moving link is a solid box of random mass and size, turned by a random
rotation, about a random centre of mass, so its inertia is physical and full. A serial chain
hangs each link from the previous one; `branched=True` hangs it from any earlier link.

Only the standard library is used, so tests may import this file by its path. As a script:
    python bench/random_chain.py N SEED [--branched] > chain.urdf
"""

import argparse
import math
import random


def _f(x):
    return repr(float(x))


def _vec(values):
    return " ".join(_f(x) for x in values)


def _rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention, as nested lists."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def _angles(rng):
    return [rng.uniform(-math.pi, math.pi) for _ in range(3)]


def _origin(rng, scale):
    xyz = [rng.uniform(-scale, scale) for _ in range(3)]
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(_angles(rng))}"/>'


def _inertial(rng):
    """A solid box: I = Q diag(principal moments) Q^T about a random centre of mass."""
    m = rng.uniform(0.2, 5.0)
    a, b, c = (rng.uniform(0.05, 0.5) for _ in range(3))
    principal = [m / 12.0 * (b * b + c * c), m / 12.0 * (a * a + c * c), m / 12.0 * (a * a + b * b)]
    Q = _rotation(*_angles(rng))
    inertia = [[sum(Q[i][k] * principal[k] * Q[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
    return (
        f'<inertial>{_origin(rng, 0.2)}<mass value="{_f(m)}"/>'
        f'<inertia ixx="{_f(inertia[0][0])}" ixy="{_f(inertia[0][1])}" ixz="{_f(inertia[0][2])}" '
        f'iyy="{_f(inertia[1][1])}" iyz="{_f(inertia[1][2])}" izz="{_f(inertia[2][2])}"/></inertial>'
    )


def _axis(rng):
    """A direction drawn uniformly on the unit sphere."""
    z, phi = rng.uniform(-1.0, 1.0), rng.uniform(-math.pi, math.pi)
    s = math.sqrt(1.0 - z * z)
    return [s * math.cos(phi), s * math.sin(phi), z]


def _joint(rng, k, kind, parent):
    lower, upper = (-1.0, 1.0) if kind == "prismatic" else (-math.pi, math.pi)
    return (
        f'<joint name="joint{k}" type="{kind}"><parent link="{parent}"/><child link="link{k}"/>'
        f'{_origin(rng, 0.4)}<axis xyz="{_vec(_axis(rng))}"/>'
        f'<limit lower="{_f(lower)}" upper="{_f(upper)}" velocity="10.0" effort="100.0"/></joint>'
    )


def random_urdf(n, seed, branched=False, prismatic_fraction=0.3):
    """URDF text of a random fixed-base robot with n moving joints (see the module doc)."""
    rng = random.Random(f"random_chain:{n}:{seed}:{int(branched)}:{prismatic_fraction!r}")
    parts = ['<link name="base_link"/>']
    for k in range(n):
        links = ["base_link"] + [f"link{j}" for j in range(k)]
        parent = rng.choice(links) if branched else links[-1]
        kind = "prismatic" if rng.random() < prismatic_fraction else "revolute"
        parts.append(f'<link name="link{k}">{_inertial(rng)}</link>')
        parts.append(_joint(rng, k, kind, parent))
    name = f"random_{'tree' if branched else 'chain'}_{n}_{seed}"
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n' + "\n".join(parts) + "\n</robot>\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", type=int, help="number of moving joints")
    parser.add_argument("seed", type=int)
    parser.add_argument("--branched", action="store_true", help="a tree instead of a serial chain")
    parser.add_argument("--prismatic-fraction", type=float, default=0.3)
    args = parser.parse_args()
    print(random_urdf(args.n, args.seed, args.branched, args.prismatic_fraction), end="")


if __name__ == "__main__":
    main()
