"""OpenSeesPy peer of `fdamp frame`: an N-storey shear building with an elastic-perfectly-plastic
damper (k_b in series with a slider capped at f_s) in every storey, the OpenSees users' way: a chain
of zeroLength elements (Elastic frame spring with Rayleigh damping + ElasticPP damper without),
Newmark average acceleration, Newton. Benchmark only: not part of the tests or CI.

usage: python3 shear_building.py RECORD.AT2 N T1 DT [--tau 0.05] [--gamma2 1] [--pga-g 0.36]
prints JSON: peak drift per storey (at the analysis steps), wall time of the analysis.
"""
import json, math, sys, time
import openseespy.opensees as ops

def read_at2(path):
    with open(path) as f:
        lines = f.read().splitlines()
    head = lines[3].replace(",", " ").split()
    npts = int(head[head.index("NPTS=") + 1]) if "NPTS=" in head else int(head[0])
    dt = float(head[head.index("DT=") + 1]) if "DT=" in head else float(head[1])
    vals = [float(x.replace("D", "E")) for l in lines[4:] for x in l.split()]
    return dt, vals[:npts]

def main():
    args = sys.argv[1:]
    rec, n, t1, dt = args[0], int(args[1]), float(args[2]), float(args[3])
    opt = {"--tau": 0.05, "--gamma2": 1.0, "--pga-g": 0.36, "--xi": 0.05}
    for k in opt:
        if k in args:
            opt[k] = float(args[args.index(k) + 1])
    g = 9.81
    m = 1.0
    # uniform building scaled to T1: omega_1 = 2 sqrt(k/m) sin(pi / (2 (2N + 1)))
    w1 = 2 * math.pi / t1
    k = m * (w1 / (2 * math.sin(math.pi / (2 * (2 * n + 1))))) ** 2
    w = [2 * math.sqrt(k / m) * math.sin((2 * j - 1) * math.pi / (2 * (2 * n + 1))) for j in (1, 2)]
    xi = opt["--xi"]
    a0, a1 = 2 * xi * w[0] * w[1] / (w[0] + w[1]), 2 * xi / (w[0] + w[1])
    kb = opt["--gamma2"] * k
    rdt, acc = read_at2(rec)
    scale = opt["--pga-g"] / max(abs(a) for a in acc) * g
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    for i in range(n + 1):
        ops.node(i, 0.0)
        if i > 0:
            ops.mass(i, m)
    ops.fix(0, 1)
    for i in range(1, n + 1):
        fs = opt["--tau"] * g * m * (n - i + 1)  # weight_above
        ops.uniaxialMaterial("Elastic", 2 * i, k)
        ops.uniaxialMaterial("ElasticPP", 2 * i + 1, kb, fs / kb)
        ops.element("zeroLength", 2 * i, i - 1, i, "-mat", 2 * i, "-dir", 1, "-doRayleigh", 1)
        ops.element("zeroLength", 2 * i + 1, i - 1, i, "-mat", 2 * i + 1, "-dir", 1)
    ops.rayleigh(a0, 0.0, a1, 0.0)
    ops.timeSeries("Path", 1, "-dt", rdt, "-values", *[a * scale for a in acc])
    ops.pattern("UniformExcitation", 1, 1, "-accel", 1)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    steps = int(round(len(acc) * rdt / dt))
    peak = [0.0] * n
    if "--recorder" in args:
        # one analyze call, displacements recorded to a file (what a script without a Python
        # loop does); peaks read from the file afterwards, outside the timing
        out = "/tmp/os/disp.out"
        ops.recorder("Node", "-file", out, "-precision", 16, "-node", *range(1, n + 1), "-dof", 1, "disp")
        t0 = time.perf_counter()
        if ops.analyze(steps, dt) != 0:
            raise SystemExit("analysis failed")
        ops.wipe()  # flushes the recorder
        wall = time.perf_counter() - t0
        for line in open(out):
            u = [0.0] + [float(x) for x in line.split()]
            for i in range(n):
                peak[i] = max(peak[i], abs(u[i + 1] - u[i]))
        print(json.dumps({"peak_drift_m": peak, "wall_s": wall, "steps": steps, "k_n_per_m": k}))
        return
    t0 = time.perf_counter()
    for _ in range(steps):
        if ops.analyze(1, dt) != 0:
            raise SystemExit("analysis failed")
        u = [0.0] + [ops.nodeDisp(i, 1) for i in range(1, n + 1)]
        for i in range(n):
            d = abs(u[i + 1] - u[i])
            if d > peak[i]:
                peak[i] = d
    wall = time.perf_counter() - t0
    print(json.dumps({"peak_drift_m": peak, "wall_s": wall, "steps": steps, "k_n_per_m": k}))

main()
