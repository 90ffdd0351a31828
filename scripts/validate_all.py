#!/usr/bin/python3
"""Every validation case in one command, in two tiers, checked against the baseline.

  scripts/validate_all.sh [--tier quick|full] [--case NAME ...] [--threads N] [--jobs J]
                          [--out DIR] [--set [CONFIG:]table.key=VALUE ...] [--update-baseline]
                          [--no-check] [--determinism | --no-determinism] [--docs-only]
                          [--check-docs] [--require-targets]

quick (CI, a few minutes): the still tank, the dam break at Δp = 5 mm, the cantilever at 50 N,
the elastic and the breaking gate to 0.1 s, each run twice: the two runs must give the same
figures and the same frames bit for bit. full (the published cases, ~30 min on 2 cores): the
cantilever at three loads and to failure, the still tank, the dam break and its four variants,
the elastic gate at Δp = 2 and 1 mm and with LAMMPS as the solid, the breaking gate to 0.3 s.

Each case's script writes DIR/<case>/summary.json (and its plots); this writes DIR/results.json
and DIR/REPORT.md, compares every figure with validation/baseline.json and fails (exit 4) naming
case, figure, baseline, now and the tolerance. A target missed is shown in the table (and fails
the run with --require-targets); a case script exits 4 then, which is not a failed run. A full run also writes validation/results_full.json,
VALIDATION.md and the README's validation table. --update-baseline takes this run's figures as
the baseline (commit that on its own, saying why). --set perturbs a parameter in every config
that has it (or in CONFIG.toml only): such a run never updates the baseline or the documents.
Exit (README, "Exit codes"): 0 all identical and within tolerance, 1 a run failed, 2 a wrong
command line or another validate_all holds the directory, 4 a regression or non-determinism
(or, with --require-targets, a target missed).
"""
import argparse
import fcntl
import json
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation import cases as case_list  # noqa: E402
from validation import harness, report  # noqa: E402
from validation.cases import ROOT  # noqa: E402
from validation.exit_codes import CHECK_FAILED, INPUT_ERROR, RUN_FAILURE, SUCCESS  # noqa: E402


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="\n".join(__doc__.splitlines()[1:]))
    ap.add_argument("--tier", choices=("quick", "full"), default="quick")
    ap.add_argument("--case", action="append", default=[], metavar="NAME",
                    help="run only these cases of the tier (repeatable)")
    ap.add_argument("--threads", type=int, default=1, help="threads per run (default 1)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="runs at once (default: the CPU count)")
    ap.add_argument("--out", help="default runs/validation/<tier>")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--set", action="append", default=[], metavar="[CONFIG:]KEY=VALUE",
                    help="override a case-file key, e.g. solid.youngs_modulus=71e9")
    ap.add_argument("--update-baseline", action="store_true")
    ap.add_argument("--no-check", action="store_true", help="skip the regression check")
    ap.add_argument("--require-targets", action="store_true",
                    help="exit 4 also when a figure misses its target (by default a miss is "
                         "reported in the table, and only regressions and failures fail)")
    det = ap.add_mutually_exclusive_group()
    det.add_argument("--determinism", dest="determinism", action="store_true", default=None,
                     help="run each case twice and compare (default for the quick tier)")
    det.add_argument("--no-determinism", dest="determinism", action="store_false")
    ap.add_argument("--docs-only", action="store_true",
                    help="rewrite VALIDATION.md and the README table from "
                         "validation/results_full.json, run nothing")
    ap.add_argument("--check-docs", action="store_true",
                    help="exit 1 if VALIDATION.md or the README table differ from what "
                         "validation/results_full.json gives")
    ap.add_argument("--verbose", action="store_true", help="print each run's log tail")
    a = ap.parse_args(argv)
    if a.determinism is None:
        a.determinism = a.tier == "quick"
    if a.set and a.update_baseline:
        ap.error("--update-baseline with --set: a perturbed run is not a baseline")
    if a.threads < 1 or a.jobs < 1:
        ap.error("--threads and --jobs must be at least 1")
    return a


def write_docs(results: dict) -> None:
    with open(report.VALIDATION_MD, "w") as f:
        f.write(report.validation_md(results) + "\n")
    readme = open(report.README).read()
    with open(report.README, "w") as f:
        f.write(report.replace_readme_table(readme, report.readme_table(results)))


def die(message: str) -> None:
    """A wrong command line or setup: the message, and the input-error exit code."""
    print(message, file=sys.stderr)
    sys.exit(INPUT_ERROR)


def check_docs() -> int:
    if not os.path.exists(report.RESULTS_FULL):
        print(f"validate_all: {report.RESULTS_FULL} missing")
        return INPUT_ERROR
    results = json.load(open(report.RESULTS_FULL))
    bad = []
    if open(report.VALIDATION_MD).read() != report.validation_md(results) + "\n":
        bad.append("VALIDATION.md")
    readme = open(report.README).read()
    if report.replace_readme_table(readme, report.readme_table(results)) != readme:
        bad.append("README.md's validation table")
    for b in bad:
        print(f"validate_all: {b} is not what validation/results_full.json gives: run "
              "scripts/validate_all.sh --docs-only (figures are never typed by hand)")
    return CHECK_FAILED if bad else SUCCESS


def hold_lock(path: str, what: str):
    """An exclusive lock on `path` for the life of the process, or exit 2 naming the holder."""
    f = open(path, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        holder = f.read().strip() or "another process"
        print(f"validate_all: another validate_all is running {what} ({holder}); wait for it "
              "to finish, or give this run its own --out", file=sys.stderr)
        sys.exit(INPUT_ERROR)
    f.seek(0)
    f.truncate()
    f.write(f"pid {os.getpid()}, started {time.strftime('%H:%M:%S')}\n")
    f.flush()
    return f


def main(argv=None) -> int:
    a = parse_args(argv if argv is not None else sys.argv[1:])
    if a.check_docs:
        return check_docs()
    if a.docs_only:
        write_docs(json.load(open(report.RESULTS_FULL)))
        print("validate_all: VALIDATION.md and the README's table rewritten from "
              "validation/results_full.json")
        return 0
    for exe in ("coupler/coupler", "fluid_sph/fluid_sph", "solid_dem/solid_dem"):
        if not os.access(os.path.join(a.build, exe), os.X_OK):
            die(f"validate_all: {os.path.join(a.build, exe)} not built (scripts/build.sh)")
    try:
        chosen = case_list.cases(a.tier, a.case)
    except SystemExit as e:  # an unknown case name, with the known ones
        die(str(e))
    out = os.path.abspath(a.out or os.path.join(ROOT, "runs", "validation", a.tier))
    os.makedirs(out, exist_ok=True)
    # Two runs into one directory would delete and overwrite each other's runs; two runs that
    # both write the baseline or the documents would mix them. Each lock lasts the process.
    held = [hold_lock(os.path.join(out, ".validate_all.lock"), f"into {out}")]
    if a.update_baseline or (a.tier == "full" and not a.case and not a.set):
        os.makedirs(os.path.join(ROOT, "runs"), exist_ok=True)
        held.append(hold_lock(os.path.join(ROOT, "runs", ".validate_all_baseline.lock"),
                              "that writes the baseline or the documents"))
    overrides = harness.parse_overrides(a.set)
    config_root = os.path.join(out, "_configs")
    for c in chosen:
        try:
            harness.prepare_configs(c, os.path.join(config_root, c.name), overrides)
        except ValueError as e:
            die(f"validate_all: {e}")
    meta = harness.machine_meta(a.threads, a.jobs, a.build, a.tier)
    if a.set:
        meta["overrides"] = a.set
    print(f"validate_all: {a.tier} tier, {len(chosen)} case(s){' twice' if a.determinism else ''}"
          f", {a.threads} thread(s) a run, {a.jobs} at once, into {out}"
          + (f"; overrides {', '.join(a.set)}" if a.set else ""), flush=True)
    jobs = [harness.Job(c, os.path.join(out, c.name), False) for c in chosen]
    if a.determinism:
        jobs += [harness.Job(c, os.path.join(out, "_repeat", c.name), True) for c in chosen]
    t0 = time.time()
    timeout = 4 * max(c.cost_s for c in chosen) + 600
    harness.run_jobs(jobs, a.threads, a.jobs, a.build, config_root, timeout, a.verbose)
    meta["wall_s"] = time.time() - t0

    baseline = harness.load_baseline()
    results = {"meta": meta, "cases": []}
    failed, regress, nondet, notes = [], [], [], []
    for c in chosen:
        main_job = next(j for j in jobs if j.case is c and not j.repeat)
        rep = next((j for j in jobs if j.case is c and j.repeat), None)
        entry = {"id": c.id, "name": c.name, "tier": c.tier, "title": c.title,
                 "compared_with": c.compared_with, "wall_s": main_job.wall_s,
                 "status": "ok", "determinism": "not checked", "baseline": "not checked",
                 "figures": {}}
        results["cases"].append(entry)
        if not harness.completed(main_job.rc) or (rep and not harness.completed(rep.rc)):
            bad = main_job if not harness.completed(main_job.rc) else rep
            entry["status"] = f"run failed (exit {bad.rc}, {bad.log})"
            failed.append(f"{c.id}: the run failed (exit {bad.rc}); its log: {bad.log}")
            continue
        try:
            values = harness.evaluate_case(c, main_job.out)
        except (OSError, KeyError, IndexError, TypeError, ValueError) as e:
            entry["status"] = f"summary unreadable ({type(e).__name__}: {e})"
            failed.append(f"{c.id}: {main_job.out}/summary.json: {type(e).__name__}: {e}")
            continue
        entry["figures"] = {k: v.as_json() for k, v in values.items()}
        entry["outputs_sha256"] = harness.output_digest(main_job.out, c.outputs)
        if rep:
            diffs = harness.determinism(values, harness.evaluate_case(c, rep.out),
                                        entry["outputs_sha256"],
                                        harness.output_digest(rep.out, c.outputs))
            entry["determinism"] = ("identical figures and frames in two runs" if not diffs
                                    else "DIFFERS: " + "; ".join(diffs))
            nondet += [f"{c.id}: not deterministic: {d}" for d in diffs]
        if not a.no_check:
            fails, n = harness.regressions(c, values, baseline)
            regress += fails
            notes += n
            entry["baseline"] = (f"{len(fails)} figure(s) outside their tolerance" if fails
                                 else "no baseline" if c.name not in baseline.get(c.tier, {})
                                 else "within tolerance")
        if a.update_baseline:
            baseline.setdefault(c.tier, {})[c.name] = harness.baseline_entry(c, values, meta)
            entry["baseline"] = "this run (--update-baseline)"

    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    with open(os.path.join(out, "REPORT.md"), "w") as f:
        f.write(report.tier_report(results) + "\n")
    print_table(results)
    complete = not failed and not a.case and not a.set
    if a.update_baseline:
        if failed or nondet:
            print("validate_all: baseline NOT updated: " +
                  ("a run failed" if failed else "the runs were not repeatable"))
        else:
            baseline["about"] = ("Figures of each validation case and how far each may move; "
                                 "written by scripts/validate_all.sh --update-baseline. Change "
                                 "it in a commit of its own that says why.")
            with open(harness.BASELINE, "w") as f:
                json.dump(baseline, f, indent=1, sort_keys=True)
                f.write("\n")
            print(f"validate_all: baseline for {a.tier}/{', '.join(c.name for c in chosen)} "
                  f"written to {harness.BASELINE}")
    if a.tier == "full" and complete:
        shutil.copyfile(os.path.join(out, "results.json"), report.RESULTS_FULL)
        write_docs(results)
        print("validate_all: validation/results_full.json, VALIDATION.md and the README's "
              "table rewritten")
    for n in notes:
        print(f"note: {n}")
    for m in failed + nondet + regress:
        print(("FAILED " if m in failed else "NON-DETERMINISTIC " if m in nondet
               else "REGRESSION ") + m)
    print(f"validate_all: {len(chosen)} case(s) in {meta['wall_s']:.0f} s; "
          f"{len(failed)} failed, {len(nondet)} non-deterministic figure(s), "
          f"{len(regress)} regression(s); report {os.path.join(out, 'REPORT.md')}")
    missed = sum(1 for c in results["cases"] for f in c["figures"].values() if f["met"] is False)
    if missed:
        print(f"validate_all: {missed} figure(s) miss their target (table above; "
              f"{'this fails the run: --require-targets' if a.require_targets else 'reported, not a failure without --require-targets'})")
    return (RUN_FAILURE if failed else CHECK_FAILED if (regress or nondet)
            or (a.require_targets and missed) else SUCCESS)


def print_table(results: dict) -> None:
    from validation.figures import fmt
    print(f"\n{'case':<22} {'figure':<34} {'ours':>12} {'paper':>10} {'reference':>10} "
          f"{'target':<24} met")
    for c in results["cases"]:
        for k, f in c["figures"].items():
            print(f"{c['name'][:22]:<22} {k[:34]:<34} {fmt(f['value'], 5):>12} "
                  f"{fmt(f['paper'], 4):>10} {fmt(f['reference'], 4):>10} "
                  f"{(f['target'] or '—')[:24]:<24} "
                  f"{ {True: 'met', False: 'MISSED', None: '—'}[f['met']] }")
        if not c["figures"]:
            print(f"{c['name'][:22]:<22} {c['status']}")
    print()


if __name__ == "__main__":
    sys.exit(main())
