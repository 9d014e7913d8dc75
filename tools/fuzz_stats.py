"""Sum the runs of a long fuzz session (``FUZZ_STATS=path`` of tests/test_fuzz.py).

Usage: ``python tools/fuzz_stats.py /tmp/fuzz.jsonl``. One line per run:
inputs tried, refused (exit 2), accepted (exit 0 or 1), internal errors and
hangs (a run that raised, printed a traceback, or hit the time bound), and the
slowest run. Rows of tests/test_fuzz_models.py also carry ``rss_kb`` (the peak
RSS of the subprocess) and a ``family:kind`` mutation: the peak memory and the
runs by family are printed when present. Several files may be given (parallel
sessions): their rows are summed.
"""
import collections
import json
import sys


def main(*paths: str) -> None:
    rows = []
    for path in paths:
        with open(path) as fh:
            rows += [json.loads(line) for line in fh if line.strip()]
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
    rss = [r for r in rows if r.get("rss_kb")]
    if rss:
        peak = max(rss, key=lambda r: r["rss_kb"])
        print(f"peak memory {peak['rss_kb'] / 1024:.0f} MiB ({peak['base']}, {peak['kind']} at {peak['where']}, "
              f"{peak['command']}); median {sorted(r['rss_kb'] for r in rss)[len(rss) // 2] / 1024:.0f} MiB "
              f"over {len(rss)} subprocess runs")
    if any(":" in str(r["kind"]) for r in rows):
        print("by family:", dict(collections.Counter(str(r["kind"]).split(":")[0] for r in rows)))
    contract = [r for r in rows if r["error"] and str(r["error"]).startswith("contract")]
    if contract:
        print(f"other contract failures (leaks, refusal lines, MUJOCO_LOG.TXT) {len(contract)}")
    for r in (errors + hangs)[:20]:
        print("  ", r["base"], r["kind"], r["where"], r["command"], r["error"])


if __name__ == "__main__":
    main(*sys.argv[1:])
