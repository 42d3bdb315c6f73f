#!/usr/bin/env python3
"""Resets the library scenarios' criteria from a suite report (scenarios/README.md,
"The library's criteria"): after a deliberate change of the tracker, run the suite,
then

    python3 ci/calibrate_criteria.py out/report/report.json scenarios/

rewrites, in every scenario file whose name the report has and that expects to pass,
the comment with the measured figures and the criteria block after it, by the rule:
tip_error_mm_mean <= 1.1 x measured + 0.5; pct_frames_tip_error_below_mm.20 >=
measured - 5 (left out below 5%); frames_lost <= measured + 2;
counters_per_frame_mean.gaussian_pairs <= 1.15 x measured; tracker_ms_p95 <=
max(20, 1.5 x measured), optional. Nothing else in the files changes. Python 3
standard library only."""
import datetime
import json
import math
import pathlib
import re
import sys


def criteria_block(metrics, date):
    tip = metrics["tip_error_mm_mean"]
    pct = metrics["pct_frames_tip_error_below_mm"]["20"]
    lost = metrics["frames_lost"]
    pairs = metrics["counters_per_frame_mean"]["gaussian_pairs"]
    p95 = metrics.get("tracker_ms_p95") or 0.0
    lines = [
        "# Set from what the default tracker (late fusion, 3 particles, 10 iterations)",
        f"# measured on {date} with a small margin, so a regression fails: tip error mean",
        f"# {tip:.2f} mm, {pct:.1f}% of frames under 20 mm, {lost:.0f} frames lost, "
        f"{pairs:.0f} pairs per frame.",
        "criteria:",
        f"  tip_error_mm_mean: {{max: {math.ceil((1.1 * tip + 0.5) * 10) / 10:.1f}}}",
    ]
    if pct >= 5.0:
        lines.append(f"  pct_frames_tip_error_below_mm.20: {{min: {math.floor((pct - 5) * 10) / 10:.1f}}}")
    lines.append(f"  frames_lost: {{max: {lost + 2:.0f}}}")
    lines.append(f"  counters_per_frame_mean.gaussian_pairs: {{max: {math.ceil(1.15 * pairs):.0f}}}")
    lines.append(f"  tracker_ms_p95: {{max: {max(20, math.ceil(1.5 * p95)):.0f}}}  # wall clock: reported, optional")
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: calibrate_criteria.py REPORT.json SCENARIO_DIR")
    report = json.loads(pathlib.Path(sys.argv[1]).read_text())
    if report.get("mode") != "deterministic":
        sys.exit(f"{sys.argv[1]}: a deterministic run is needed (mode {report.get('mode')})")
    by_name = {s["name"]: s for s in report["scenarios"]}
    date = datetime.date.today().isoformat()
    pattern = re.compile(r"# Set from what the (?:depth-only|default) tracker.*\n(?:#.*\n)*criteria:\n(?:  .*\n)*")
    changed = 0
    for path in sorted(pathlib.Path(sys.argv[2]).glob("*.yaml")):
        text = path.read_text()
        name = re.search(r"^name: (\S+)", text, re.M)
        if not name or name.group(1) not in by_name or "expect: fail" in text:
            continue
        if not pattern.search(text):
            sys.exit(f"{path}: no calibrated criteria block to replace")
        scenario = by_name[name.group(1)]
        new = pattern.sub(lambda _: criteria_block(scenario["metrics"], date), text, count=1)
        if new != text:
            path.write_text(new)
            changed += 1
    print(f"calibrate_criteria: {changed} scenario files rewritten")


if __name__ == "__main__":
    main()
