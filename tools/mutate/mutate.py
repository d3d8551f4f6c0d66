#!/usr/bin/env python3
"""tools/esm mutate: plant each curated bug of mutations.py, one at a time, in a scratch copy of the
working tree, rebuild incrementally, run the suite, and say which tests caught it.

A mutation is *killed* when some test fails (or times out) with it in place, twice (a failing test
runs once more, alone), and *survives* when the whole suite passes. The suite runs in stages, fastest first (unit; paper and accuracy; the system
tests); the first stage that fails names the killers and ends that mutation's run. The
unmutated copy must pass every stage first, or nothing it says would mean anything."""
import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutations import MUTATIONS  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
# The viewer, install and multi-host (netns) tests are left out: none of the mutations is in their
# code, and they take half the suite's time.
STAGES = [("unit", ["-L", "^unit$"], 120), ("paper, accuracy", ["-L", "^(paper|accuracy)$"], 300),
          ("system", ["-L", "^system$", "-LE", "^(viewer|install|netns)$"], 300)]


def log(message):
    print(f"[mutate] {message}", flush=True)


def sync_sources(scratch):
    """Mirrors the working tree's tracked files into scratch/src, touching only those that differ, so
    that the scratch build stays incremental."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout.split(b"\0")
    src = scratch / "src"
    changed = 0
    for name in filter(None, (f.decode() for f in files)):
        origin, copy = ROOT / name, src / name
        if not origin.is_file():
            continue
        if copy.is_file() and copy.read_bytes() == origin.read_bytes():
            continue
        copy.parent.mkdir(parents=True, exist_ok=True)
        # A fresh mtime (not the origin's, which may be older than the scratch's objects), so that
        # ninja rebuilds what depends on it.
        shutil.copyfile(origin, copy)
        shutil.copymode(origin, copy)
        changed += 1
    # The external test data sit beside the sources (../shared/data), as they do for the real tree.
    shared = ROOT.parent / "shared"
    if shared.is_dir() and not (scratch / "shared").exists():
        (scratch / "shared").symlink_to(shared)
    return changed


def build(scratch, jobs):
    # As tools/esm does: ccache paths relative to the sources, so the scratch copy shares the cache.
    os.environ.update(CCACHE_BASEDIR=str(scratch / "src"), CCACHE_NOHASHDIR="1")
    build_dir = scratch / "build"
    if not (build_dir / "build.ninja").exists():
        launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DCMAKE_C_COMPILER_LAUNCHER=ccache"] \
            if shutil.which("ccache") else []
        subprocess.run(["cmake", "-S", str(scratch / "src"), "-B", str(build_dir), "-G", "Ninja",
                        "-DCMAKE_BUILD_TYPE=Release", *launcher], check=True, stdout=subprocess.DEVNULL)
    done = subprocess.run(["cmake", "--build", str(build_dir), "--parallel", str(jobs)], capture_output=True, text=True)
    return done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]


def failed_tests(output):
    block = output.split("The following tests FAILED:", 1)
    if len(block) < 2:
        return []
    return [m.group(1) for m in re.finditer(r"^\s*\d+ - (\S+)", block[1], re.M)]


def run_suite(scratch, jobs):
    """(None, []) when every stage passes, else (stage, the tests that failed in it). A test that fails
    is run once more, alone: only a second failure counts, so that a timing test upset by the
    machine's load does not pass for a kill."""
    for name, selection, timeout in STAGES:
        ctest = ["ctest", "--test-dir", str(scratch / "build"), "--timeout", str(timeout)]
        done = subprocess.run([*ctest, "-j", str(jobs), *selection], capture_output=True, text=True)
        if done.returncode != 0:
            again = subprocess.run([*ctest, "--rerun-failed"], capture_output=True, text=True)
            if again.returncode != 0:
                return name, failed_tests(again.stdout) or ["(ctest failed: " + again.stdout[-300:].strip() + ")"]
    return None, []


def apply(scratch, mutation):
    path = scratch / "src" / mutation["file"]
    text = path.read_text()
    if text.count(mutation["find"]) != 1:
        return None
    path.write_text(text.replace(mutation["find"], mutation["replace"]))
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--only", help="comma-separated mutation ids (default: all)")
    p.add_argument("--list", action="store_true", help="list the mutations and exit")
    # Beside the clone, not in it: a second copy of the sources inside the tree would be read by every
    # tool that walks the tree.
    p.add_argument("--scratch", type=Path, default=ROOT.parent / f"{ROOT.name}-mutate",
                   help="the scratch copy (default: ../<clone>-mutate, beside the clone)")
    p.add_argument("--jobs", type=int, default=2, help="build and test jobs (default 2)")
    p.add_argument("--report", type=Path, help="also write the result table (Markdown) to this file")
    a = p.parse_args()

    if a.list:
        for m in MUTATIONS:
            print(f"{m['id']:32} {m['file']:44} {m['why']}")
        return 0
    chosen = MUTATIONS
    if a.only:
        wanted = a.only.split(",")
        unknown = [w for w in wanted if w not in {m["id"] for m in MUTATIONS}]
        if unknown:
            sys.exit(f"mutate: unknown mutation ids: {', '.join(unknown)} (see --list)")
        chosen = [m for m in MUTATIONS if m["id"] in wanted]

    a.scratch.mkdir(parents=True, exist_ok=True)
    log(f"scratch copy {a.scratch}: {sync_sources(a.scratch)} files updated")
    started = time.monotonic()
    ok, output = build(a.scratch, a.jobs)
    if not ok:
        sys.exit("mutate: the unmutated copy does not build:\n" + output)
    stage, failures = run_suite(a.scratch, a.jobs)
    if stage:
        sys.exit(f"mutate: the unmutated copy fails its {stage} tests ({', '.join(failures)}): fix that first")
    log(f"baseline built and green in {time.monotonic() - started:.0f} s; {len(chosen)} mutations")

    rows = []
    for index, m in enumerate(chosen, 1):
        began = time.monotonic()
        original = apply(a.scratch, m)
        if original is None:
            verdict, killers = "not applicable", ["its text is not in the file exactly once: update mutations.py"]
        else:
            try:
                built, output = build(a.scratch, a.jobs)
                if not built:
                    verdict, killers = "does not build", [output.strip().splitlines()[-1] if output.strip() else "?"]
                else:
                    stage, killers = run_suite(a.scratch, a.jobs)
                    verdict = f"killed ({stage})" if stage else "SURVIVED"
            finally:
                (a.scratch / "src" / m["file"]).write_text(original)
        rows.append((m, verdict, killers))
        log(f"{index}/{len(chosen)} {m['id']}: {verdict} in {time.monotonic() - began:.0f} s"
            + (f" by {', '.join(killers[:3])}" + (f" and {len(killers) - 3} more" if len(killers) > 3 else "")
               if killers else ""))
    build(a.scratch, a.jobs)  # leave the scratch build unmutated

    killed = sum(1 for _, verdict, _ in rows if verdict.startswith("killed"))
    table = ["| mutation | file | the bug | verdict | caught by |", "|---|---|---|---|---|"]
    for m, verdict, killers in rows:
        shown = ", ".join(f"`{k}`" for k in killers[:3]) + (f" (+{len(killers) - 3})" if len(killers) > 3 else "")
        table.append(f"| `{m['id']}` | {m['file']} | {m['why']} | {verdict} | {shown} |")
    table.append("")
    table.append(f"{killed} of {len(rows)} mutations killed, in {(time.monotonic() - started) / 60:.0f} min.")
    print("\n".join(table))
    if a.report:
        a.report.write_text("\n".join(table) + "\n")
    return 0 if killed == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
