#!/usr/bin/env python3
"""The mutation run: does the test suite see a small bug in the solver, the model or the loader?

Each mutation of mutations.json (one exact text replacement in one source file) is applied in turn
to a scratch copy of the source tree, built, and tested with the whole ctest suite. A mutation is
caught when at least one simulation accuracy test (ctest label "accuracy": the simulations whose
oracle is tests/oracle/soft_finger_oracle.hpp) fails; a mutation that fails only unit tests or the
golden file, or nothing, survived. The report is a Markdown table on stdout; the exit code is 1 if
any mutation survived, or if the unmutated copy fails its own tests.

Run by hand or with `cmake --build build --target mutation-run` (not part of ctest: each mutation
rebuilds what it touches and runs the suite, 1.5 to 8.5 minutes each, measured on a shared 2-core machine).

    tests/mutation/run_mutations.py --source . --scratch /tmp/softfinger-mutation [--only NAME ...]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run(command, cwd, log):
    """Runs a command, its output appended to log; returns its exit code."""
    with open(log, "a") as out:
        out.write("\n$ " + " ".join(command) + "\n")
        out.flush()
        return subprocess.run(command, cwd=cwd, stdout=out, stderr=subprocess.STDOUT).returncode


def copy_sources(source: Path, scratch: Path):
    """The tracked and untracked (not ignored) files of the working tree, as they are now."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=source,
                            check=True, capture_output=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        src, dst = source / name, scratch / "src" / name
        if not src.is_file():
            continue  # deleted in the working tree
        dst.parent.mkdir(parents=True, exist_ok=True)
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            shutil.copy2(src, dst)


def stable_name(name):
    """The ctest name without GoogleTest's '  # GetParam() = ...' suffix, whose bytes of a struct's
    padding differ from one build to the next."""
    return name.split("  # GetParam", 1)[0].strip()


def failed_tests(build: Path):
    path = build / "Testing" / "Temporary" / "LastTestsFailed.log"
    if not path.exists():
        return []
    return [stable_name(line.split(":", 1)[1]) for line in path.read_text().splitlines() if ":" in line]


def accuracy_tests(build: Path):
    listed = subprocess.run(["ctest", "--test-dir", str(build), "-N", "-L", "accuracy"],
                            capture_output=True, text=True, check=True).stdout
    return {stable_name(line.split(":", 1)[1]) for line in listed.splitlines()
            if line.strip().startswith("Test") and ":" in line}


def build_and_test(build: Path, jobs: int, log: Path):
    """None if the build failed, else the list of failed tests."""
    if run(["cmake", "--build", str(build), f"-j{jobs}"], build, log) != 0:
        return None
    failed_log = build / "Testing" / "Temporary" / "LastTestsFailed.log"
    if failed_log.exists():
        failed_log.unlink()
    run(["ctest", "--test-dir", str(build), f"-j{jobs}", "--timeout", "600"], build, log)
    return failed_tests(build)


def test_group(name):
    """Suite.Test of a ctest name, without GoogleTest's instance prefix and parameter values."""
    parts = name.split("/")
    return parts[1] if len(parts) >= 3 else parts[-1] if len(parts) == 2 and "." in parts[-1] else parts[0]


def summary(names, limit=4):
    """'N: `A.b` (3), `C.d`, ...': the failed tests grouped by Suite.Test, with how many of each."""
    if not names:
        return "-"
    groups = {}
    for n in names:
        groups[test_group(n)] = groups.get(test_group(n), 0) + 1
    ordered = sorted(groups.items(), key=lambda g: (-g[1], g[0]))
    shown = ", ".join(f"`{g}`" + (f" ({c})" if c > 1 else "") for g, c in ordered[:limit])
    more = f" and {len(ordered) - limit} more" if len(ordered) > limit else ""
    return f"{len(names)}: {shown}{more}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=HERE.parent.parent)
    parser.add_argument("--scratch", type=Path, default=Path("/tmp/softfinger-mutation"))
    parser.add_argument("--mutations", type=Path, default=HERE / "mutations.json")
    parser.add_argument("--only", action="append", default=[], help="run only mutations whose name contains this")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()

    mutations = json.loads(args.mutations.read_text())
    if args.only:
        mutations = [m for m in mutations if any(o in m["name"] for o in args.only)]
    source = args.source.resolve()
    scratch = args.scratch.resolve()
    (scratch / "src").mkdir(parents=True, exist_ok=True)
    log = scratch / "mutation.log"
    copy_sources(source, scratch)
    for m in mutations:  # every mutation must name one exact place
        text = (scratch / "src" / m["file"]).read_text()
        if text.count(m["find"]) != 1:
            sys.exit(f"mutation '{m['name']}': its text occurs {text.count(m['find'])} times in {m['file']}")

    build = scratch / "build"
    if run(["cmake", "-S", str(scratch / "src"), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"], scratch, log):
        sys.exit(f"configure failed: see {log}")
    baseline = build_and_test(build, args.jobs, log)
    if baseline is None or baseline:
        sys.exit(f"the unmutated copy fails: {baseline}; see {log}")
    accuracy = accuracy_tests(build)

    rows, survived = [], 0
    for m in mutations:
        path = scratch / "src" / m["file"]
        original = path.read_text()
        path.write_text(original.replace(m["find"], m["replace"]))
        started = time.time()
        print(f"mutation: {m['name']} ...", file=sys.stderr, flush=True)
        failed = build_and_test(build, args.jobs, log)
        path.write_text(original)
        os.utime(path)  # the next build sees the restored file as changed
        if failed is None:
            rows.append((m["name"], "build failed", "-", "-"))
            survived += 1
            continue
        caught_by = [t for t in failed if t in accuracy]
        others = [t for t in failed if t not in accuracy]
        if not caught_by:
            survived += 1
        rows.append((m["name"], "caught" if caught_by else "SURVIVED", summary(caught_by), summary(others)))
        print(f"  {rows[-1][1]} in {time.time() - started:.0f} s", file=sys.stderr, flush=True)

    print("| mutation | simulation accuracy tests | failing accuracy tests | other failing tests |")
    print("| --- | --- | --- | --- |")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print(f"\n{len(rows) - survived} of {len(rows)} caught by a simulation accuracy test.")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
