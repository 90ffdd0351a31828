"""Running the cases: their configs (with edits and overrides), the jobs on the CPUs, the
determinism check (each case twice, the same figures and output bytes), the machine and commit a
result was obtained on, and the regression check against validation/baseline.json."""
from concurrent.futures import ThreadPoolExecutor
import datetime
import glob
import hashlib
import json
import math
import os
import platform
import queue
import shutil
import signal
import subprocess
import time
from typing import Dict, List, Optional, Tuple

from .cases import ROOT, Case, RunContext
from .figures import Tolerance, evaluate, fmt
from . import toml_edit
from .exit_codes import CHECK_FAILED, SUCCESS

BASELINE = os.path.join(ROOT, "validation", "baseline.json")


# ---- configs ---------------------------------------------------------------------------------

def parse_overrides(specs: List[str]) -> List[Tuple[Optional[str], str, object]]:
    """--set [FILE:]table.key=VALUE -> (config name or None for every config, key, value)."""
    out = []
    for spec in specs:
        target, sep, value = spec.partition("=")
        if not sep or not target:
            raise SystemExit(f"validate_all: --set '{spec}': write [CONFIG:]table.key=VALUE, "
                             "e.g. --set solid.youngs_modulus=71e9 or "
                             "--set elastic_gate:case.end_time=0.05")
        config, _, key = target.rpartition(":")
        out.append((config or None, key, toml_edit.parse_value(value)))
    return out


def prepare_configs(case: Case, directory: str, overrides) -> None:
    """configs/*.toml copied into `directory`, with the case's own edits and the --set
    overrides applied. An override that matches no config is an error."""
    os.makedirs(directory, exist_ok=True)
    used = [False] * len(overrides)
    for path in sorted(glob.glob(os.path.join(ROOT, "configs", "*.toml"))):
        name = os.path.basename(path)[:-5]
        text = open(path).read()
        for key, value in case.config_edits.get(name, {}).items():
            text = toml_edit.set_key(text, key, value, f"configs/{name}.toml")
        for k, (config, key, value) in enumerate(overrides):
            if config not in (None, name):
                continue
            if config is None and not toml_edit.has_key(text, key):
                continue  # --set without a file: the configs that have the key
            text = toml_edit.set_key(text, key, value, f"configs/{name}.toml")
            used[k] = True
        with open(os.path.join(directory, name + ".toml"), "w") as f:
            f.write(text)
    for k, (config, key, value) in enumerate(overrides):
        if not used[k]:
            where = f"configs/{config}.toml" if config else "any file in configs/"
            raise SystemExit(f"validate_all: --set {key}: no such key in {where}")


# ---- jobs ------------------------------------------------------------------------------------

class Job:
    def __init__(self, case: Case, out: str, repeat: bool):
        self.case, self.out, self.repeat = case, out, repeat
        self.rc: Optional[int] = None
        self.wall_s = float("nan")
        self.log = os.path.join(out, "validate_all.log")


def run_jobs(jobs: List[Job], threads: int, slots: int, build: str, config_root: str,
             timeout_s: float, verbose: bool) -> None:
    """Runs the jobs, `slots` at a time, longest first. Each slot has a CPU of its own, which a
    coupled case's three processes share (run_coupled.sh --cpu): two stacks started at once
    would otherwise both take the idlest CPU."""
    cpus = sorted(os.sched_getaffinity(0))
    free = queue.Queue()
    for s in range(slots):
        free.put(s)

    def one(job: Job):
        slot = free.get()
        try:
            cpu = cpus[slot % len(cpus)] if threads == 1 and slots > 1 else None
            run_one(job, threads, cpu, build, config_root, timeout_s, verbose)
        finally:
            free.put(slot)

    order = sorted(jobs, key=lambda j: (-j.case.cost_s, j.repeat))
    with ThreadPoolExecutor(max_workers=slots) as pool:
        for f in [pool.submit(one, j) for j in order]:
            f.result()


def completed(rc: Optional[int]) -> bool:
    """A case script that ran to its end: every target met (0), or some missed (CHECK_FAILED,
    which the figures' verdicts then show); anything else is a failed run."""
    return rc in (SUCCESS, CHECK_FAILED)


def verdict(rc: Optional[int]) -> str:
    return ("ok" if rc == SUCCESS else "ok, target(s) missed" if rc == CHECK_FAILED
            else f"FAILED (exit {rc})")


def run_one(job: Job, threads: int, cpu: Optional[int], build: str, config_root: str,
            timeout_s: float, verbose: bool) -> None:
    if os.path.isdir(job.out):
        shutil.rmtree(job.out)  # a clean run directory: nothing of an earlier run is read
    os.makedirs(job.out)
    ctx = RunContext(out=job.out, config_dir=os.path.join(config_root, job.case.name),
                     threads=threads, cpu=cpu, build=build)
    env = dict(os.environ, FLUID_CONFIG_DIR=ctx.config_dir,
               FLUID_SPH=os.path.join(build, "fluid_sph", "fluid_sph"),
               PYTHONDONTWRITEBYTECODE="1", **job.case.env)
    cmd = job.case.command(ctx)
    tag = f"{job.case.id}{' (repeat)' if job.repeat else ''}"
    print(f"  start {tag}", flush=True)
    t0 = time.time()
    with open(job.log, "w") as log:
        log.write(" ".join(cmd) + "\n")
        log.flush()
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=ROOT,
                             start_new_session=True)
        try:
            job.rc = p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)  # the script and the processes it started
            p.wait()
            job.rc = 124
            log.write(f"\nvalidate_all: killed after {timeout_s:.0f} s\n")
    job.wall_s = time.time() - t0
    print(f"  done  {tag}: {verdict(job.rc)} in {job.wall_s:.0f} s", flush=True)
    if not completed(job.rc) or verbose:
        tail = open(job.log, errors="replace").read()[-3000:]
        print("\n".join("    | " + ln for ln in tail.splitlines()[-30:]), flush=True)


# ---- determinism -----------------------------------------------------------------------------

def output_digest(run_dir: str, outputs: List[str]) -> Dict[str, str]:
    """{file: sha256 of every dataset under /frames (name, dtype, shape, bytes)}: what two runs
    of the same case and thread count must write identically. Times of day, wall times and
    logs are not in the frames."""
    import h5py
    import numpy as np
    out = {}
    for rel in outputs:
        path = os.path.join(run_dir, rel)
        if not os.path.exists(path):
            out[rel] = "missing"
            continue
        h = hashlib.sha256()
        with h5py.File(path, "r") as f:
            if "frames" not in f:
                out[rel] = "no frames"
                continue
            names = []
            f["frames"].visititems(lambda n, o: names.append(n) if hasattr(o, "dtype") else None)
            for n in sorted(names):
                d = f["frames"][n]
                a = np.ascontiguousarray(d[()])
                h.update(f"{n}|{a.dtype.str}|{a.shape}|".encode())
                h.update(a.tobytes())
        out[rel] = h.hexdigest()[:16]
    return out


def same(a, b) -> bool:
    """Bit-for-bit equality of two JSON values (NaN equals NaN)."""
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a.hex() == b.hex()
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return type(a) is type(b) and a == b


def determinism(case_values: dict, repeat_values: dict, digest_a: dict, digest_b: dict) -> List[str]:
    """The differences between a case's two runs, as messages (empty: identical)."""
    diffs = []
    for key, v in case_values.items():
        w = repeat_values.get(key)
        if w is None or not same(v.value, w.value):
            diffs.append(f"{key}: {fmt(v.value, 17)} then {fmt(w.value if w else None, 17)}")
    for rel in digest_a:
        if digest_a[rel] != digest_b.get(rel):
            diffs.append(f"{rel}: frames differ (sha256 {digest_a[rel]} then "
                         f"{digest_b.get(rel)})")
    return diffs


# ---- baseline --------------------------------------------------------------------------------

def load_baseline(path: str = BASELINE) -> dict:
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def regressions(case: Case, values: dict, baseline: dict) -> Tuple[List[str], List[str]]:
    """(failures, notes) of a case's figures against the baseline: each failure names the case,
    the figure, the baseline's value, this run's and the tolerance."""
    entry = baseline.get(case.tier, {}).get(case.name)
    if entry is None:
        return [], [f"{case.id}: no baseline (validate_all.sh --tier {case.tier} "
                    "--update-baseline, then commit validation/baseline.json on its own)"]
    fails, notes = [], []
    for key, v in values.items():
        b = entry["figures"].get(key)
        if b is None:
            notes.append(f"{case.id} {key}: not in the baseline (new figure)")
            continue
        tol = Tolerance.from_json(b["tolerance"])
        if tol.as_json()["rule"] != v.figure.tol.as_json()["rule"]:
            notes.append(f"{case.id} {key}: cases.py says tolerance {v.figure.tol.describe()}, "
                         f"the baseline {tol.describe()} (the baseline's is used)")
        if not tol.allows(b["value"], v.value):
            fails.append(f"{case.id}: {key} ({v.figure.label}) baseline {fmt(b['value'], 7)} "
                         f"now {fmt(v.value, 7)} {v.figure.unit} — allowed {tol.describe()}"
                         f"{' (' + tol.why + ')' if tol.why else ''}")
    for key in entry["figures"]:
        if key not in values:
            notes.append(f"{case.id} {key}: in the baseline but no longer reported")
    return fails, notes


def baseline_entry(case: Case, values: dict, meta: dict) -> dict:
    return {"commit": meta["commit"], "date": meta["date"], "threads": meta["threads"],
            "figures": {k: {"value": v.value, "tolerance": v.figure.tol.as_json()}
                        for k, v in values.items()}}


# ---- where and when --------------------------------------------------------------------------

def git(*args) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine_meta(threads: int, slots: int, build: str, tier: str) -> dict:
    model = ""
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                model = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    build_type = ""
    cache = os.path.join(build, "CMakeCache.txt")
    if os.path.exists(cache):
        for ln in open(cache):
            if ln.startswith("CMAKE_BUILD_TYPE:"):
                build_type = ln.split("=", 1)[1].strip()
    commit = git("rev-parse", "--short=10", "HEAD") or "unknown"
    dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    return {"tier": tier, "commit": commit + ("-dirty" if dirty else ""),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "machine": f"{model or platform.processor() or platform.machine()}, "
                       f"{os.cpu_count()} cores, Linux {platform.release()}",
            "threads": threads, "jobs": slots, "build_type": build_type}


def evaluate_case(case: Case, run_dir: str) -> dict:
    with open(os.path.join(run_dir, "summary.json")) as f:
        return evaluate(case.figures, json.load(f))
