"""Sum the runs of a long fuzz session (``FUZZ_STATS=path`` of tests/test_fuzz.py).

Usage: ``python tools/fuzz_stats.py /tmp/fuzz.jsonl``. One line per run:
inputs tried, refused (exit 2), accepted (exit 0 or 1), internal errors and
hangs (a run that raised, printed a traceback, or hit the time bound), and the
slowest run.
"""
import collections
import json
import sys


def main(path: str) -> None:
    rows = [json.loads(line) for line in open(path) if line.strip()]
    inputs = {r.get("input", (r["base"], r["kind"], r["where"])) for r in rows}
    by_rc = collections.Counter(r["rc"] for r in rows)
    per_input = collections.defaultdict(set)
    for r in rows:
        per_input[r.get("input")].add(r["rc"])
    refused_everywhere = sum(1 for v in per_input.values() if v == {2})
    accepted_somewhere = sum(1 for v in per_input.values() if v & {0, 1})
    errors = [r for r in rows if r["error"] and "hang" not in r["error"]]
    hangs = [r for r in rows if r["error"] and "hang" in r["error"]]
    print(f"distinct inputs {len(inputs)}: refused by every command {refused_everywhere}, "
          f"accepted by at least one {accepted_somewhere}; command runs {len(rows)}")
    print(f"refused (exit 2) {by_rc[2]}, accepted (exit 0) {by_rc[0]}, check mismatch (exit 1) {by_rc[1]}")
    print(f"internal errors {len(errors)}, hangs {len(hangs)}")
    print("by mutation:", dict(collections.Counter(r["kind"] for r in rows)))
    if rows:
        slow = max(rows, key=lambda r: r["seconds"])
        print(f"slowest run {slow['seconds']} s ({slow['base']}, {slow['kind']} at {slow['where']}, {slow['command']})")
    for r in (errors + hangs)[:20]:
        print("  ", r["base"], r["kind"], r["where"], r["command"], r["error"])


if __name__ == "__main__":
    main(sys.argv[1])
