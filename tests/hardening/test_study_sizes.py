"""Studies too large for the memory are refused from their sizes, before
anything is allocated; one just inside the limit still runs.

Each case runs in a subprocess under an address-space limit (``RLIMIT_AS``,
``ulimit -v``) a little above what the interpreter has mapped after its
imports and a warm-up (thread pools, lazily imported libraries). An
allocation of the sizes asked for here would fail at once under it, with
NumPy's message ("Unable to allocate ..."), so the messages below (the size
in GB, the flags or arguments to reduce) show that the size was computed
and refused first.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

from casing._memory import check_fits, fewer_values, format_count, format_gb

SETUP = """
import contextlib, io, json, resource, sys, tempfile, time, warnings
import numpy as np
import casing
from casing.cli import main
from casing.design import Family, design_sweep, optimize_geometry
warnings.simplefilter("ignore")
G = casing.Geometry.default()
ARM = casing.ParallelDriveArm.table1()
FAMILY = Family(G, ["E.x"])
TMP = tempfile.mkdtemp()
TINY = ["--z", "0.8", "--roll", "-10:10:5", "--pitch", "0", "--yaw", "-15:15:5"]


def limit(extra):
    vm = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
    resource.setrlimit(resource.RLIMIT_AS, (vm + extra, resource.RLIM_INFINITY))


def cli(argv):
    err = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(argv)
    return {"rc": rc, "err": err.getvalue(), "s": time.perf_counter() - t0}


def call(f):
    t0 = time.perf_counter()
    try:
        f()
        out = "done"
    except MemoryError as exc:
        out = f"MemoryError {exc}"
    return {"out": out, "s": time.perf_counter() - t0}


{body}
"""


def run(body: str) -> dict:
    """Runs ``body`` after SETUP; it prints one JSON object, returned."""
    code = SETUP.replace("{body}", textwrap.dedent(body))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"status {proc.returncode}: {proc.stderr[-3000:]}"
    return json.loads(proc.stdout.strip().splitlines()[-1])


# ------------------------------------------------------------ the command line

#: ``casing`` command lines whose study is far too large, and what the
#: message must name.
CLI_TOO_LARGE = {
    "sweep designs": (
        ["design", "--param", "E.x=1:2:1000000000"],
        ["the sweep of 1,000,000,000 designs", "--param E.x (1,000,000,000)"],
    ),
    "sweep of two parameters": (
        ["design", "--param", "E.x=1:2:100000", "--param", "b14.y=0.5:1:100000"],
        ["10,000,000,000 designs", "--param E.x (100,000), --param b14.y (100,000)"],
    ),
    "sweep workspace": (
        ["design", "--param", "E.x=1:2:3", "--yaw", "-15:15:1000000000"],
        ["the sweep of 3 designs", "--yaw (1,000,000,000)"],
    ),
    "optimise population": (
        ["design", "--optimize", "--param", "E.x=1:2", "--population", "1000000000"],
        ["1,000,000,000 designs per generation", "--population (1,000,000,000 × 1 parameter"],
    ),
    "optimise generations": (
        ["design", "--optimize", "--param", "E.x=1:2", "--generations", "1000000000000"],
        ["--generations (1,000,000,000,000)"],
    ),
    "optimise workspace": (
        ["design", "--optimize", "--param", "E.x=1:2", "--roll", "-10:10:100000"],
        ["--roll (100,000)"],
    ),
    "counts of thousands of digits": (
        ["design", "--param", "E.x=1:2:1" + "0" * 3000, "--param", "b14.y=0:1:1" + "0" * 3000],
        ["the sweep of about 10^6000 designs", "--param E.x (about 10^3000)"],
    ),
    "report l5": (
        ["report", "--l5", "0.15:0.45:1000000000"],
        ["its report needs about", "--l5 (1,000,000,000)"],
    ),
}


@pytest.fixture(scope="module")
def cli_refusals(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    cases = {
        name: [*argv, "--out", str(out / name.replace(" ", "-"))]
        for name, (argv, _) in CLI_TOO_LARGE.items()
    }
    body = f"""
    limit(512 << 20)
    print(json.dumps({{name: cli(argv) for name, argv in {cases!r}.items()}}))
    """
    return run(body), out


@pytest.mark.parametrize("name", CLI_TOO_LARGE)
def test_commands_refuse_studies_that_do_not_fit_from_their_flags(cli_refusals, name):
    results, out = cli_refusals
    r = results[name]
    command = CLI_TOO_LARGE[name][0][0]
    assert r["rc"] == 2, r
    assert r["err"].startswith(f"casing {command}: error: "), r
    assert " GB" in r["err"] and "more than the" in r["err"], r
    assert "Unable to allocate" not in r["err"] and "Traceback" not in r["err"], r
    for text in CLI_TOO_LARGE[name][1]:
        assert text in r["err"], r
    # Measured well under 0.1 s; an allocation of these sizes takes seconds.
    assert r["s"] < 5, r
    assert not (out / name.replace(" ", "-")).exists()


def test_design_studies_just_inside_the_limit_run():
    # The estimate is the command's own check's; with exactly that much room
    # the study runs to the end (the estimate bounds what it holds), and with
    # 10 % less it is refused. One process: the libraries load once.
    body = """
    from casing.cli.size import check_design
    from casing.report.workspace import Workspace
    ws = Workspace.parse(z="0.8", roll="-10:10:5", pitch="0", yaw="-15:15:5")
    sweep = ["design", "--param", "E.x=1.3:1.7:2000", *TINY, "-q"]
    opt = ["design", "--optimize", "--param", "E.x=1.3:1.7", "--population", "6",
           "--generations", "2", *TINY, "-q"]
    out = {"warm": cli([*opt, "--out", TMP + "/warm"])}
    need = check_design(ws, [("E.x", 1.3, 1.7, 2000)], optimize=False, population=15,
                        generations=50, geometries=1, figures=True)
    opt_need = check_design(ws, [("E.x", 1.3, 1.7, 11)], optimize=True, population=6,
                            generations=2, geometries=1, figures=True)
    limit(int(0.9 * need))
    out["sweep short"] = cli([*sweep, "--out", TMP + "/short"])
    # Just inside: the estimate, plus 1 MB for what the interpreter itself
    # maps between setting the limit and the check (a clean CI run once
    # missed by 20 kB without it); refused above at 10 % less.
    limit(need + 1_000_000)
    out["sweep fits"] = cli([*sweep, "--out", TMP + "/fits"])
    limit(opt_need + 1_000_000)
    out["optimise fits"] = cli([*opt, "--out", TMP + "/opt"])
    out["need"] = need
    print(json.dumps(out))
    """
    r = run(body)
    assert r["warm"]["rc"] == 0, r["warm"]
    short = r["sweep short"]
    assert short["rc"] == 2 and "the sweep of 2,000 designs needs about" in short["err"], short
    assert r["sweep fits"]["rc"] == 0, r["sweep fits"]
    assert r["optimise fits"]["rc"] == 0, r["optimise fits"]
    # The figures' allowance (34 MB) and the records (about 6.6 kB a design).
    assert 0.04e9 < r["need"] < 0.06e9, r["need"]


def test_dynamics_refuses_from_its_flags_and_runs_just_inside_the_limit():
    body = """
    from casing.cli import dynamics
    from casing.cli.size import check_dynamics
    argv = ["dynamics", "--no-plot", "--controller", "pd"]
    # Warm up the thread pools (the check's batch functions, the simulation).
    ARM.mass_matrix(np.zeros((4, 3))); ARM.gravity(np.zeros((4, 3)))
    t = np.linspace(0, 1, 3)
    ARM.simulate(t, np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3)), kp=1.0, kd=1.0)
    need = check_dynamics(runs=3, samples=round(dynamics.DURATION / dynamics.STEP) + 1,
                          joints=3, check_poses=dynamics.CHECK_POSES, plot=False, controllers=1)
    limit(int(0.5 * need))
    short = cli(argv)
    limit(need + 1_000_000)  # as above: 1 MB for the interpreter
    fits = cli(argv)
    print(json.dumps({"need": need, "short": short, "fits": fits}))
    """
    r = run(body)
    short = r["short"]
    assert short["rc"] == 2, short
    assert short["err"].startswith(
        "casing dynamics: error: too large: the study of 3 trajectories of 2,001 steps and "
        "100,000 check poses needs about 0.0"
    ), short
    assert "GB (check poses 0.0448 GB, " in short["err"], short
    assert r["fits"]["rc"] == 0, r["fits"]


# ------------------------------------------------------------ the library

#: Library calls on broadcast views of 10^11-10^12 rows (a size, never an
#: allocation), and what the MemoryError must name.
LIBRARY_TOO_LARGE = {
    "design_sweep designs": (
        "design_sweep(FAMILY, np.broadcast_to(1.5, (10**12, 1)))",
        ["the sweep of 1,000,000,000,000 designs", "rows of values"],
    ),
    "design_sweep axis": (
        "design_sweep(FAMILY, [[1.5]], yaw=np.broadcast_to(0.0, (10**11,)))",
        ["the sweep of 1 design", "yaw (100,000,000,000)"],
    ),
    "design_sweep by_z": (
        "design_sweep(FAMILY, np.broadcast_to(1.5, (10**8, 1)), z=np.linspace(0.6, 1, 1000),"
        " by_z=True)",
        ["100,000,000 designs", "by_z=False or fewer z values; and give fewer designs"],
    ),
    "optimize_geometry popsize": (
        "optimize_geometry(FAMILY, [(1.3, 1.7)], popsize=10**10)",
        ["10,000,000,000 designs per generation", "popsize"],
    ),
    "simulate": (
        "ARM.simulate(np.linspace(0, 1, 101), np.broadcast_to(np.zeros(3), (10**10, 101, 3)),"
        " np.zeros(3), np.zeros(3), kp=1.0, kd=1.0)",
        ["10,000,000,000 trajectories of 101 samples", "fewer trajectories"],
    ),
}


@pytest.fixture(scope="module")
def library_refusals():
    calls = {name: call for name, (call, _) in LIBRARY_TOO_LARGE.items()}
    lines = "\n".join(f"    {name!r}: call(lambda: {c})," for name, c in calls.items())
    body = f"limit(512 << 20)\nprint(json.dumps({{\n{lines}\n}}))\n"
    return run(body)


@pytest.mark.parametrize("name", LIBRARY_TOO_LARGE)
def test_library_functions_refuse_inputs_that_do_not_fit(library_refusals, name):
    r = library_refusals[name]
    out = r["out"]
    assert out.startswith("MemoryError ") and " GB" in out and "more than the" in out, r
    for text in LIBRARY_TOO_LARGE[name][1]:
        assert text in out, r
    assert r["s"] < 5, r


def test_library_functions_just_inside_the_limit_run():
    # Each with exactly the room its own estimate asks for; with less, refused.
    body = """
    from casing.design.sweep import sweep_bytes
    from casing.parallel_drive.motion import simulation_bytes
    axes = dict(z=0.8, roll=0.0, pitch=0.0, yaw=np.linspace(-0.2, 0.2, 5))
    design_sweep(FAMILY, [[1.5]], **axes)
    designs = np.broadcast_to(1.5, (20_000, 1))
    need = sum(sweep_bytes(20_000, 1, {"z": 1, "roll": 1, "pitch": 1, "yaw": 5}).values())
    t = np.linspace(0, 0.5, 501)
    q = np.broadcast_to(np.zeros(3), (60, 501, 3))
    ARM.simulate(t[:3], q[0, :3], q[0, :3], q[0, :3], kp=1.0, kd=1.0)
    sim_need = sum(simulation_bytes(q.shape).values())
    out = {}
    limit(int(0.9 * need))
    out["sweep short"] = call(lambda: design_sweep(FAMILY, designs, **axes))
    # Just inside: the estimate, plus 1 MB for what the interpreter itself
    # maps between setting the limit and the check (a clean CI run once
    # missed by 20 kB without it); refused above at 10 % less.
    limit(need + 1_000_000)
    out["sweep fits"] = call(lambda: design_sweep(FAMILY, designs, **axes))
    limit(int(0.9 * sim_need))
    out["simulate short"] = call(lambda: ARM.simulate(t, q, q, q, kp=1.0, kd=1.0))
    limit(sim_need + 1_000_000)
    out["simulate fits"] = call(lambda: ARM.simulate(t, q, q, q, kp=1.0, kd=1.0))
    print(json.dumps(out))
    """
    r = run(body)
    assert r["sweep short"]["out"].startswith("MemoryError the sweep of 20,000 designs"), r
    assert r["sweep fits"]["out"] == "done", r
    assert r["simulate short"]["out"].startswith("MemoryError the simulation of 60"), r
    assert r["simulate fits"]["out"] == "done", r


# ------------------------------------------------------------ the helper


def test_check_fits_lists_the_parts_and_the_advice_that_matters():
    parts = {"a": 30 * 10**9, "b": 5 * 10**9, "c": 10**6}
    advice = {"a": "fewer a", "b": "fewer b", "c": "fewer c"}
    assert check_fits("x", parts, advice, limit=None) == 35_001_000_000
    assert check_fits("x", parts, advice, limit=35_001_000_000) == 35_001_000_000
    with pytest.raises(MemoryError) as exc:
        check_fits("x", parts, advice, limit=10 * 10**9)
    # c is below 1 % of the need: not listed; a alone left 5 GB, which fits.
    assert str(exc.value) == (
        "x needs about 35 GB (a 30 GB, b 5 GB), more than the 10 GB of memory available: fewer a"
    )
    with pytest.raises(MemoryError) as exc:
        check_fits("x", parts, advice, limit=2 * 10**9)
    assert str(exc.value).endswith("available: fewer a; and fewer b")
    with pytest.raises(MemoryError) as exc:
        check_fits("x", {"a": 51_812_345}, "fewer", limit=51_798_765)
    assert str(exc.value).startswith("x needs about 0.05181 GB, more than the 0.0518 GB ")
    with pytest.raises(MemoryError) as exc:
        check_fits("x", {"a": 10**12}, "one advice", limit=0)
    assert str(exc.value) == (
        "x needs about 1,000 GB, more than the 0 GB of memory available: one advice"
    )


def test_sizes_and_counts_read_in_messages():
    assert format_gb(7.45e6) == "0.00745 GB"
    assert format_gb(8 * 10**9) == "8 GB"
    assert format_gb(2_592_000 * 10**9) == "2,592,000 GB"
    assert format_gb(10**27) == "10^18 GB"
    assert format_gb(10**5000) == "10^4991 GB"  # more digits than str() may print
    assert format_count(999) == "999" and format_count(10**18) == "about 10^18"
    assert format_count(10**4400 + 1) == "about 10^4400"
    assert fewer_values([("--z", 3), ("--roll", 1), ("--yaw", 4000)]) == (
        "give fewer values to --yaw (4,000), --z (3)"
    )
