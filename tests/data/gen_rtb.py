#!/usr/bin/env python3
"""Generate PUMA 560 reference data from Peter Corke's Robotics Toolbox for Python.

Committed for provenance; the Rust tests read only the CSV files it writes and
never need Python.  See README.md beside this file for the exact environment.

Usage (from the repository root):

    python3 -m venv /tmp/rtb
    /tmp/rtb/bin/pip install roboticstoolbox-python==1.5.0
    /tmp/rtb/bin/python tests/data/gen_rtb.py

Writes, next to this script:
    puma560_rtb_rne.csv       rne with and without motor inertia/friction
    puma560_rtb_gravload.csv  gravload
    puma560_rtb_fkine.csv     fkine (position, rotation matrix, quaternion)
    puma560_rtb_ikine_a.csv   ikine_a for 8 configurations
    puma560_rtb_ikine_a_named.csv   ikine_a at the named poses qz, qn, qr, qs
and, in ../../benches/:
    puma560.urdf              URDF twin of the rigid-body model (no motor, no friction)

Options:
    --g0-check PATH   also write rigid-body rne at gravity 9.80665 m/s^2 for all
                      rne states (used to verify the URDF against dynibo, whose
                      gravity is fixed at 9.80665); not written by default.
    --no-urdf         do not (re)write benches/puma560.urdf

All floats are written with repr(), i.e. shortest round-trip representation
of the IEEE-754 double, so that parsing gives back the exact value.
"""

import argparse
import csv
import itertools
import math
import os
import sys

import numpy as np
import roboticstoolbox as rtb
import spatialmath
import spatialmath.base as smb

SEED = 560  # numpy.random.default_rng seed
N_RNE = 200
N_GRAVLOAD = 50
N_FKINE = 200
N_IKINE = 100
CONFIGS = ["".join(c) for c in itertools.product("lr", "ud", "nf")]
NAMED = ["qz", "qn", "qr", "qs"]  # order of the named poses in every file
G0 = 9.80665  # standard gravity, used by dynibo

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHES = os.path.normpath(os.path.join(HERE, "..", "..", "benches"))


def r(x):
    """Full-precision text of a float (shortest round trip)."""
    x = float(x)
    if x == 0.0:
        x = 0.0  # normalise -0.0
    return repr(x)


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for row in rows:
            w.writerow([v if isinstance(v, str) else r(v) for v in row])
    print(f"wrote {path} ({len(rows)} rows)")


def rigid_body_model(puma):
    """Copy of puma with B = 0, Tc = [0, 0] (nofriction) and Jm = 0 on every link."""
    nf = puma.nofriction(coulomb=True, viscous=True)
    for link in nf.links:
        link.Jm = 0.0
    # the C RNE state is rebuilt from the links on the next call
    nf.delete_rne()
    for link in nf.links:
        assert link.B == 0.0 and link.Jm == 0.0 and list(link.Tc) == [0.0, 0.0]
    return nf


def random_q(rng, qlim, n):
    return rng.uniform(qlim[0], qlim[1], size=(n, len(qlim[0])))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--g0-check", default=None)
    ap.add_argument("--no-urdf", action="store_true")
    args = ap.parse_args()

    print("python", sys.version.split()[0])
    print("roboticstoolbox", rtb.__version__)
    print("spatialmath", spatialmath.__version__ if hasattr(spatialmath, "__version__") else "?")
    print("numpy", np.__version__)

    puma = rtb.models.DH.Puma560()
    nf = rigid_body_model(puma)
    n = puma.n
    qlim = puma.qlim
    assert np.array_equal(puma.base.A, np.eye(4)) and np.array_equal(puma.tool.A, np.eye(4))
    assert list(puma.gravity) == [0.0, 0.0, -9.81]

    rng = np.random.default_rng(SEED)
    named = [(name, np.array(puma.configs[name], dtype=float)) for name in NAMED]
    z = np.zeros(n)
    o = np.ones(n)

    # ------------------------------------------------------------------ rne
    states = []
    for _, q in named:
        for qd, qdd in ((z, z), (z, o), (o, z), (o, o)):
            states.append((q, qd, qdd))
    Q = random_q(rng, qlim, N_RNE)
    QD = rng.uniform(-2.0, 2.0, size=(N_RNE, n))
    QDD = rng.uniform(-2.0, 2.0, size=(N_RNE, n))
    for k in range(N_RNE):
        states.append((Q[k], QD[k], QDD[k]))

    rows = []
    g0_rows = []
    for q, qd, qdd in states:
        tau = puma.rne(q, qd, qdd)
        tau_nf = nf.rne(q, qd, qdd)
        # cross-checks: C RNE vs pure-Python RNE, and the motor/friction term
        assert np.allclose(tau, puma.rne_python(q, qd, qdd), rtol=0, atol=1e-10)
        assert np.allclose(tau_nf, nf.rne_python(q, qd, qdd), rtol=0, atol=1e-10)
        extra = np.array(
            [
                L.G**2 * L.Jm * qdd[j]
                + L.G**2 * L.B * qd[j]
                + abs(L.G) * ((L.Tc[0] if qd[j] > 0 else 0.0) + (L.Tc[1] if qd[j] < 0 else 0.0))
                for j, L in enumerate(puma.links)
            ]
        )
        assert np.allclose(tau - tau_nf, extra, rtol=0, atol=1e-10)
        rows.append(list(q) + list(qd) + list(qdd) + list(tau) + list(tau_nf))
        if args.g0_check:
            g0_rows.append(list(q) + list(qd) + list(qdd) + list(nf.rne(q, qd, qdd, gravity=[0, 0, -G0])))
    hdr = (
        [f"q{i}" for i in range(1, 7)]
        + [f"q{i}_v" for i in range(1, 7)]
        + [f"q{i}_a" for i in range(1, 7)]
        + [f"tau{i}" for i in range(1, 7)]
        + [f"tau_nf{i}" for i in range(1, 7)]
    )
    write_csv(os.path.join(HERE, "puma560_rtb_rne.csv"), hdr, rows)
    if args.g0_check:
        hdr0 = hdr[:18] + [f"tau_nf_g0_{i}" for i in range(1, 7)]
        write_csv(args.g0_check, hdr0, g0_rows)

    # ------------------------------------------------------------- gravload
    gq = [q for name, q in named if name in ("qz", "qn", "qr")]
    gq += list(random_q(rng, qlim, N_GRAVLOAD))
    rows = []
    for q in gq:
        g = puma.gravload(q)
        assert np.allclose(g, nf.rne(q, z, z), rtol=0, atol=1e-12)
        rows.append(list(q) + list(g))
    write_csv(
        os.path.join(HERE, "puma560_rtb_gravload.csv"),
        [f"q{i}" for i in range(1, 7)] + [f"g{i}" for i in range(1, 7)],
        rows,
    )

    # ---------------------------------------------------------------- fkine
    fq = [q for _, q in named] + list(random_q(rng, qlim, N_FKINE))
    rows = []
    poses = []
    for q in fq:
        T = puma.fkine(q).A
        R = T[:3, :3]
        quat = smb.r2q(R, shortest=True)  # [w, x, y, z], w >= 0
        assert np.allclose(smb.q2r(quat), R, rtol=0, atol=1e-12)
        poses.append(T)
        rows.append(list(q) + list(T[:3, 3]) + list(R.flatten()) + list(quat))
    write_csv(
        os.path.join(HERE, "puma560_rtb_fkine.csv"),
        [f"q{i}" for i in range(1, 7)]
        + ["x", "y", "z"]
        + [f"r{i}{j}" for i in range(1, 4) for j in range(1, 4)]
        + ["qw", "qx", "qy", "qz"],
        rows,
    )

    # -------------------------------------------------------------- ikine_a
    # the first N_IKINE random poses of the fkine file (rows 4 .. 4+N_IKINE-1,
    # i.e. after the 4 named poses, which are wrist-singular)
    rows = []
    nfail = 0
    for idx in range(len(named), len(named) + N_IKINE):
        T = poses[idx]
        for cfg in CONFIGS:
            sol = puma.ikine_a(T, cfg)
            ok = bool(sol.success)
            nfail += not ok
            rows.append([str(idx), cfg] + list(sol.q) + ["1" if ok else "0", sol.residual])
    write_csv(
        os.path.join(HERE, "puma560_rtb_ikine_a.csv"),
        ["pose", "config"] + [f"q{i}" for i in range(1, 7)] + ["success", "residual"],
        rows,
    )
    print(f"ikine_a: {nfail} of {len(rows)} solutions unsuccessful")

    # ikine_a at the named poses (rows 0..3 of the fkine file: qz, qn, qr, qs); all but qn
    # are wrist-singular (q5 = 0), where only q4 + q6 is determined
    rows = []
    for idx in range(len(named)):
        T = poses[idx]
        for cfg in CONFIGS:
            sol = puma.ikine_a(T, cfg)
            rows.append([str(idx), cfg] + list(sol.q) + ["1" if sol.success else "0", sol.residual])
    write_csv(
        os.path.join(HERE, "puma560_rtb_ikine_a_named.csv"),
        ["pose", "config"] + [f"q{i}" for i in range(1, 7)] + ["success", "residual"],
        rows,
    )

    # ---------------------------------------------- checks against RTB tests
    np.set_printoptions(precision=6, suppress=True)
    print("gravload(qn)      =", repr(list(map(float, puma.gravload(puma.qn)))))
    print("rne(qn, 1, 1)     =", repr(list(map(float, puma.rne(puma.qn, o, o)))))
    print("rne(qn, 0, 1)     =", repr(list(map(float, puma.rne(puma.qn, z, o)))))
    print("rne(qn, 1, 0)     =", repr(list(map(float, puma.rne(puma.qn, o, z)))))
    print("rne(qn,1,1,g=0)   =", repr(list(map(float, puma.rne(puma.qn, o, o, gravity=[0, 0, 0])))))
    print("rne(qn,0,0,fext)  =", repr(list(map(float, puma.rne(puma.qn, z, z, fext=[1, 2, 3, 1, 2, 3])))))
    expect = {  # tests/test_DHRobot.py::test_rne (upstream repo, not shipped in the wheel)
        "tr0": (puma.rne(puma.qn, z, z), [-0.0000, 31.6399, 6.0351, 0.0000, 0.0283, 0]),
        "tr1": (puma.rne(puma.qn, z, o), [3.35311, 36.0025, 7.42596, 0.190043, 0.203441, 0.194133]),
        "tr2": (puma.rne(puma.qn, o, o), [32.4952, 60.867, 17.7436, 1.45452, 1.29911, 0.713781]),
        "tr3": (puma.rne(puma.qn, o, z), [29.1421, 56.5044, 16.3528, 1.26448, 1.12392, 0.519648]),
        "tr4": (puma.rne(puma.qn, o, o, gravity=[0, 0, 0]), [32.4952, 29.2271, 11.7085, 1.45452, 1.27086, 0.713781]),
        "tr5": (puma.rne(puma.qn, z, z, fext=[1, 2, 3, 1, 2, 3]), [0.642756, 29.0866, 4.70321, 2.82843, -1.97175, 3]),
        "gravload(qn)": (puma.gravload(puma.qn), [-0.0000, 31.6399, 6.0351, 0.0000, 0.0283, 0]),
    }
    for k, (got, exp) in expect.items():
        err = float(np.max(np.abs(np.asarray(got) - np.asarray(exp))))
        print(f"  {k:13s} max|got-expected| = {err:.3g}  (test uses decimal=4)")

    # ----------------------------------------------------------------- URDF
    if not args.no_urdf:
        write_urdf(puma, os.path.join(BENCHES, "puma560.urdf"))


# ---------------------------------------------------------------------------
# URDF twin
#
# Standard DH:  T_i = T_{i-1} Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)   (offsets are 0)
# URDF link i frame:  U_i = T_{i-1} Rz(q_i), so  T_i = U_i S_i  with the constant
#   S_i = Tz(d_i) Tx(a_i) Rx(alpha_i):  translation (a_i, 0, d_i), rotation Rx(alpha_i).
# Joint 1 origin = RTB base (identity); joint i+1 origin = S_i; the fixed joint to
# link "ee" has origin S_6, so frame "ee" = DH frame 6 = fkine().
# Link i inertial (RTB gives r_i and I_i in DH frame i):
#   c_i = S_i r_i = (a_i, 0, d_i) + Rx(alpha_i) r_i,   I_U = Rx(alpha_i) I_i Rx(alpha_i)^T
# Every alpha of the Puma560 is 0 or +-pi/2, for which Rx(alpha) is a signed
# permutation; it is applied exactly (no cos(pi/2) = 6e-17 residue), so the URDF
# inertials have rpy = 0 and the values are RTB's numbers, permuted and negated.
# ---------------------------------------------------------------------------


def exact_rx(alpha):
    """Rx(alpha) for alpha in {0, +pi/2, -pi/2}, with exact 0/+-1 entries."""
    if alpha == 0.0:
        return np.eye(3)
    if alpha == math.pi / 2:
        return np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    if alpha == -math.pi / 2:
        return np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    raise ValueError(f"alpha {alpha} is not 0 or +-pi/2")


def write_urdf(puma, path):
    L = puma.links
    lines = []
    add = lines.append
    add('<?xml version="1.0"?>')
    add("<!-- Generated by tests/data/gen_rtb.py from roboticstoolbox-python "
        f"{rtb.__version__} models/DH/Puma560.py. -->")
    add("<!-- Rigid-body twin of RTB's Puma560: masses, centres of mass, inertias only;"
        " no motor inertia (Jm), gear ratio, viscous (B) or Coulomb (Tc) friction. -->")
    add("<!-- Link i frame = T_{i-1} Rz(q_i) (DH frame i-1 rotated by q_i); joint i+1 origin ="
        " Tz(d_i) Tx(a_i) Rx(alpha_i); link ee = DH frame 6 (RTB fkine). -->")
    add("<!-- The pedestal height 0.67183 m (26.45 inch) is RTB's d1, so it is in joint_2's origin. -->")
    add('<robot name="puma560">')
    add('  <link name="base_link"/>')

    def fmt(v):
        return " ".join(r(x) for x in v)

    parent = "base_link"
    origin_xyz, origin_rpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)  # RTB base = identity
    for i, link in enumerate(L, start=1):
        R = exact_rx(link.alpha)
        assert np.allclose(R, smb.rotx(link.alpha), atol=1e-15)
        c = np.array([link.a, 0.0, link.d]) + R @ np.asarray(link.r)
        I = R @ np.asarray(link.I) @ R.T
        name = f"link{i}"
        add(f'  <joint name="joint_{i}" type="revolute">')
        add(f'    <parent link="{parent}"/>')
        add(f'    <child link="{name}"/>')
        add(f'    <origin xyz="{fmt(origin_xyz)}" rpy="{fmt(origin_rpy)}"/>')
        add('    <axis xyz="0 0 1"/>')
        add(f'    <limit lower="{r(link.qlim[0])}" upper="{r(link.qlim[1])}" effort="1000" velocity="10"/>')
        add("  </joint>")
        add(f'  <link name="{name}">')
        add("    <inertial>")
        add(f'      <origin xyz="{fmt(c)}" rpy="0 0 0"/>')
        add(f'      <mass value="{r(link.m)}"/>')
        add(f'      <inertia ixx="{r(I[0,0])}" ixy="{r(I[0,1])}" ixz="{r(I[0,2])}"'
            f' iyy="{r(I[1,1])}" iyz="{r(I[1,2])}" izz="{r(I[2,2])}"/>')
        add("    </inertial>")
        add("  </link>")
        parent = name
        origin_xyz, origin_rpy = (link.a, 0.0, link.d), (link.alpha, 0.0, 0.0)
    add('  <joint name="joint_ee" type="fixed">')
    add(f'    <parent link="{parent}"/>')
    add('    <child link="ee"/>')
    add(f'    <origin xyz="{fmt(origin_xyz)}" rpy="{fmt(origin_rpy)}"/>')
    add("  </joint>")
    add('  <link name="ee"/>')
    add("</robot>")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
