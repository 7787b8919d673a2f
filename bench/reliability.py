"""Runs the fuzz harness (tests/test_fuzz_*.py) in tally mode and prints
the table of RELIABILITY.md: cases per family and outcome.

    python bench/reliability.py                      # the CI sizes (about 2,700 cases)
    ARMDUET_FUZZ_SCALE=10 python bench/reliability.py  # the large run
    python bench/reliability.py --pythonpath DIR     # run the cases against another armduet
                                                     # (DIR holds an armduet package, e.g. main's)

Every case runs in the harness's sandboxed worker; nothing fails, every
outcome is counted. The table goes to stdout, the examples of each
unacceptable outcome (three per family and outcome) to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COLUMNS = [
    ("clean_error", "clean error"),
    ("ok", "ok"),
    ("panic", "panic"),
    ("traceback", "traceback"),
    ("hang", "hang"),
    ("wrong_success", "wrong success"),
    ("refused_valid", "refused valid"),
    ("half_written", "half-written"),
    ("escape", "escape"),
]


def table(counts: dict[str, dict[str, int]]) -> str:
    head = "| family | cases | " + " | ".join(name for _, name in COLUMNS) + " |"
    rule = "|---|---:|" + "---:|" * len(COLUMNS)
    rows = [head, rule]
    total = {k: 0 for k, _ in COLUMNS}
    for family in sorted(counts, key=lambda f: int(f.split()[0])):
        c = counts[family]
        for k, _ in COLUMNS:
            total[k] += c.get(k, 0)
        rows.append(
            f"| {family} | {sum(c.values())} | " + " | ".join(str(c.get(k, 0)) for k, _ in COLUMNS) + " |"
        )
    rows.append(
        f"| **all** | {sum(total.values())} | " + " | ".join(str(total[k]) for k, _ in COLUMNS) + " |"
    )
    return "\n".join(rows)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pythonpath", help="run the cases against the armduet package in this folder")
    ap.add_argument("-k", help="pytest -k expression (a subset of the families)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tally = Path(tmp) / "tally.json"
        env = dict(os.environ, ARMDUET_FUZZ_TALLY=str(tally))
        if args.pythonpath:
            env["ARMDUET_FUZZ_PYTHONPATH"] = os.path.abspath(args.pythonpath)
        cmd = [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            *sorted(str(p) for p in (ROOT / "tests").glob("test_fuzz_*.py")),
        ]
        if args.k:
            cmd += ["-k", args.k]
        t0 = time.monotonic()
        subprocess.run(cmd, env=env, cwd=ROOT, check=False, stdout=sys.stderr)
        elapsed = time.monotonic() - t0
        data = json.loads(tally.read_text())
    print(table(data["counts"]))
    print(
        f"\n{sum(sum(c.values()) for c in data['counts'].values())} cases in {elapsed:.0f} s; "
        f"ARMDUET_FUZZ_SCALE={os.environ.get('ARMDUET_FUZZ_SCALE', '1')}"
        + (f"; against {args.pythonpath}" if args.pythonpath else "")
    )
    if data.get("net"):
        print(
            "clean errors given by the safety net (armduet.inputs.boundary), not an explicit check: "
            + ", ".join(f"{f}: {n}" for f, n in sorted(data["net"].items()))
        )
    for key, examples in sorted(data["examples"].items()):
        print(f"\n== {key}", file=sys.stderr)
        for e in examples[:3]:
            print(e, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
