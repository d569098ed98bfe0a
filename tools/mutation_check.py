#!/usr/bin/env python3
"""The mutation check: applies each mutant of a corpus (tests/mutation/mutants.json) one at a
time, rebuilds only the targets it names, runs only the tests it names, restores the file and
prints caught / missed and the score. Slow (one rebuild and a test run per mutant), so it is
not part of .ci/run; docs/testing.md says when and how to run it.

A mutant: {"id", "file", "find" (an exact string that occurs exactly once in the file),
"replace", "tests" (a ctest -R regex), "targets" (build targets), "why"}. A mutant is caught
when its build fails on purpose-free code (it never should: that is reported as an error) or
when one of its tests fails; it is missed when every test passes.

By default it works in a snapshot of the working tree (--snapshot DIR, default
build/mutation/src), so a run can go on while the tree is edited, and the build folder sits at
the same depth below the snapshot as build/release below the tree (ccache hits with
base_dir). The file is restored whatever happens (an exception, Ctrl-C, SIGTERM).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
FIELDS = ("id", "file", "find", "replace", "tests", "targets", "why")


class Restorer:
    """Holds the files under mutation and puts their bytes back on every exit path."""

    def __init__(self) -> None:
        self.originals: dict[Path, bytes] = {}

    def apply(self, path: Path, mutated: bytes) -> None:
        if path not in self.originals:
            self.originals[path] = path.read_bytes()
        path.write_bytes(mutated)

    def restore(self) -> None:
        for path, original in self.originals.items():
            path.write_bytes(original)
        self.originals = {}


def edits(m: dict) -> list[dict]:
    """The mutant's edits: its own file/find/replace, then any in "also" (the same bug made in
    two places, such as a shader and its C++ twin)."""
    return [{"file": m["file"], "find": m["find"], "replace": m["replace"]}, *m.get("also", [])]


def load_corpus(path: Path) -> list[dict]:
    corpus = json.loads(path.read_text())
    ids = set()
    for i, m in enumerate(corpus):
        missing = [f for f in FIELDS if f not in m]
        if missing:
            sys.exit(f"{path}: mutant {i} lacks {', '.join(missing)}")
        if m["id"] in ids:
            sys.exit(f"{path}: duplicate id {m['id']}")
        ids.add(m["id"])
        if any(e["find"] == e["replace"] for e in edits(m)):
            sys.exit(f"{path}: mutant {m['id']} changes nothing")
    return corpus


def check_finds(corpus: list[dict], root: Path) -> None:
    """Fails loudly, before anything is built, when a mutant's find is not there exactly once."""
    bad = []
    for m in corpus:
        for e in edits(m):
            f = root / e["file"]
            if not f.is_file():
                bad.append(f"{m['id']}: {e['file']} does not exist")
                continue
            n = f.read_text().count(e["find"])
            if n != 1:
                bad.append(f"{m['id']}: {e['file']}: find occurs {n} times (must be exactly once): {e['find']!r}")
    if bad:
        sys.exit("mutation corpus does not apply:\n  " + "\n  ".join(bad))


def make_snapshot(snapshot: Path) -> None:
    """Copies the tracked and untracked-but-not-ignored files of the tree into `snapshot`."""
    files = subprocess.run(["git", "-C", str(REPO), "ls-files", "-co", "--exclude-standard", "-z"],
                           check=True, capture_output=True).stdout.decode().split("\0")
    keep = {f for f in files if f and (REPO / f).is_file()}
    snapshot.mkdir(parents=True, exist_ok=True)
    for rel in sorted(keep):
        dst = snapshot / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        src = REPO / rel
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copy2(src, dst)
    # Files removed from the tree since the last snapshot go too (never under build/).
    for dst in list(snapshot.rglob("*")):
        rel = dst.relative_to(snapshot).as_posix()
        if dst.is_file() and not rel.startswith("build/") and rel not in keep:
            dst.unlink()
    pyenv = REPO / "build" / "pyenv"
    link = snapshot / "build" / "pyenv"
    if pyenv.exists() and not link.exists():
        link.parent.mkdir(parents=True, exist_ok=True)
        link.symlink_to(pyenv.resolve())


def run(cmd: list[str], timeout: float, log) -> tuple[int, str]:
    log.write(f"$ {' '.join(cmd)}\n")
    log.flush()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout,
                           start_new_session=True)
        out = p.stdout.decode(errors="replace")
        code = p.returncode
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b"").decode(errors="replace") + f"\n[timed out after {timeout:.0f} s]\n"
        code = 124
    log.write(out)
    log.flush()
    return code, out


def configure(src: Path, build: Path, log) -> None:
    if (build / "build.ninja").exists():
        return
    env_launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DCMAKE_C_COMPILER_LAUNCHER=ccache"]
    code, out = run(["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja",
                     "-DCMAKE_BUILD_TYPE=RelWithDebInfo", "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1",
                     *env_launcher], 600, log)
    if code != 0:
        sys.exit(f"configure failed:\n{out[-3000:]}")


def build_targets(build: Path, targets: list[str], jobs: int, log) -> tuple[int, str]:
    return run(["cmake", "--build", str(build), "-j", str(jobs), "--target", *targets], 3600, log)


def run_tests(build: Path, regex: str, jobs: int, timeout: float, log) -> tuple[int, str]:
    return run(["ctest", "--test-dir", str(build), "-R", regex, "-j", str(jobs), "--timeout", str(int(timeout)),
                "--no-tests=error", "--output-on-failure"], timeout * 4 + 60, log)


def failed_tests(out: str) -> list[str]:
    return re.findall(r"^\s*\d+ - (\S+)", out, re.M)


def done_before(results_path: Path) -> set[str]:
    if not results_path.exists():
        return set()
    return {r["id"] for r in json.loads(results_path.read_text()) if r["outcome"] != "error"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corpus", type=Path, default=REPO / "tests" / "mutation" / "mutants.json")
    ap.add_argument("--snapshot", type=Path, default=REPO / "build" / "mutation" / "src",
                    help="copy the tree here and mutate the copy (default %(default)s)")
    ap.add_argument("--in-place", action="store_true", help="mutate the tree itself, not a snapshot")
    ap.add_argument("--build", type=Path, help="build folder (default SNAPSHOT/build/release)")
    ap.add_argument("--only", help="regex of mutant ids to run")
    ap.add_argument("-j", "--jobs", type=int, default=2)
    ap.add_argument("--test-timeout", type=float, default=300, help="seconds per test")
    ap.add_argument("--threshold", type=float, default=90.0, help="exit 1 under this score (percent)")
    ap.add_argument("--skip-baseline", action="store_true",
                    help="do not first check that every mutant's tests pass on the clean tree")
    ap.add_argument("--results", type=Path, help="JSON results file (default BUILD/mutation_results.json)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the results file's outcomes and run only the mutants it lacks (or that erred)")
    ap.add_argument("--list", action="store_true", help="check the corpus applies and list it")
    args = ap.parse_args()

    corpus = load_corpus(args.corpus)
    every_id = {m["id"] for m in corpus}
    if args.only:
        corpus = [m for m in corpus if re.search(args.only, m["id"])]
    src = REPO if args.in_place else args.snapshot.resolve()
    if not args.in_place:
        make_snapshot(src)
    check_finds(corpus, src)
    if args.list:
        for m in corpus:
            print(f"{m['id']:40} {m['file']:50} -R {m['tests']}")
        print(f"{len(corpus)} mutants apply")
        return 0
    build = (args.build or src / "build" / "release").resolve()
    build.mkdir(parents=True, exist_ok=True)
    log = open(build / "mutation_check.log", "a")
    results_path = args.results or build / "mutation_results.json"

    restorer = Restorer()

    def on_signal(signum, _frame):
        restorer.restore()
        print(f"\nstopped by signal {signum}; the mutated file was restored", file=sys.stderr)
        sys.exit(130)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)

    configure(src, build, log)
    all_targets = sorted({t for m in corpus for t in m["targets"]})
    print(f"building {len(all_targets)} targets clean: {' '.join(all_targets)}", flush=True)
    code, out = build_targets(build, all_targets, args.jobs, log)
    if code != 0:
        sys.exit(f"the clean tree does not build:\n{out[-3000:]}")
    todo = [m for m in corpus if not (args.resume and m["id"] in done_before(results_path))]
    union = "|".join(f"(?:{m['tests']})" for m in todo)
    if not args.skip_baseline and union:
        print("baseline: every mutant's tests on the clean tree", flush=True)
        code, out = run_tests(build, union, args.jobs, args.test_timeout, log)
        if code != 0:
            sys.exit(f"tests fail on the clean tree, so a failure would not mean a caught mutant: "
                     f"{', '.join(failed_tests(out)) or out[-2000:]}")

    results = []
    if args.resume and results_path.exists():
        # Every earlier outcome of a mutant still in the corpus is kept, --only or not, so runs
        # over parts of the corpus add up to one table.
        results = [r for r in json.loads(results_path.read_text()) if r["id"] in every_id and r["outcome"] != "error"]
    done = {r["id"] for r in results}
    try:
        for n, m in enumerate(corpus, 1):
            if m["id"] in done:
                continue
            start = time.time()
            print(f"[{n}/{len(corpus)}] {m['id']} ... ", end="", flush=True)
            log.write(f"\n===== mutant {m['id']}: {m['file']}\n")
            try:
                for e in edits(m):
                    path = src / e["file"]
                    text = path.read_text()
                    if text.count(e["find"]) != 1:
                        raise SystemExit(f"{m['id']}: {e['file']}: find is no longer there exactly once")
                    restorer.apply(path, text.replace(e["find"], e["replace"], 1).encode())
                bcode, bout = build_targets(build, m["targets"], args.jobs, log)
                if bcode != 0:
                    outcome, detail = "error", "does not build: " + bout.strip().splitlines()[-1][:200]
                else:
                    tcode, tout = run_tests(build, m["tests"], args.jobs, args.test_timeout, log)
                    if "No tests were found" in tout:
                        outcome, detail = "error", f"no test matches {m['tests']}"
                    elif tcode == 0:
                        outcome, detail = "missed", ""
                    else:
                        outcome, detail = "caught", ", ".join(failed_tests(tout)[:4]) or f"ctest exit {tcode}"
            finally:
                restorer.restore()
            seconds = time.time() - start
            print(f"{outcome} ({seconds:.0f} s) {detail}", flush=True)
            results.append({"id": m["id"], "file": m["file"], "outcome": outcome, "detail": detail,
                            "seconds": round(seconds), "why": m["why"]})
            results_path.write_text(json.dumps(results, indent=1))
    finally:
        restorer.restore()
        # Leave the build matching the clean tree (its objects were rebuilt from mutated files).
        if results:
            build_targets(build, all_targets, args.jobs, log)

    caught = sum(r["outcome"] == "caught" for r in results)
    missed = [r for r in results if r["outcome"] == "missed"]
    errors = [r for r in results if r["outcome"] == "error"]
    scored = caught + len(missed)
    score = 100.0 * caught / scored if scored else 0.0
    print()
    print(f"{'mutant':40} {'outcome':8} {'s':>5}  detail")
    for r in results:
        print(f"{r['id']:40} {r['outcome']:8} {r['seconds']:5}  {r['detail']}")
    print()
    for r in missed:
        print(f"missed {r['id']} ({r['file']}): {r['why']}")
    for r in errors:
        print(f"error  {r['id']} ({r['file']}): {r['detail']}")
    print(f"caught {caught}, missed {len(missed)}, errors {len(errors)}: score {score:.1f}% "
          f"(threshold {args.threshold:.0f}%)")
    return 0 if score >= args.threshold and not errors else 1


if __name__ == "__main__":
    sys.exit(main())
