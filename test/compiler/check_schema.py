#!/usr/bin/env python3
"""Checks spec/behavior.schema.json against the loader: every behavior file of the project validates, and specs
the loader rejects for their structure are rejected by the schema too (python3-jsonschema, python3-yaml)."""
import glob
import os
import sys

import jsonschema
import yaml

root = sys.argv[1]
with open(os.path.join(root, "spec", "behavior.schema.json")) as f:
    schema = yaml.safe_load(f)
jsonschema.Draft7Validator.check_schema(schema)
validator = jsonschema.Draft7Validator(schema)

failures = []
files = sorted(glob.glob(os.path.join(root, "behaviors", "*.yaml")))
if not files:
    failures.append("no behavior files found")
for path in files:
    with open(path) as f:
        document = yaml.safe_load(f)
    errors = list(validator.iter_errors(document))
    for e in errors:
        failures.append(f"{path}: valid for hmpc, rejected by the schema: {e.message} at {list(e.path)}")

HEADER = "robot: humanoid/humanoid.xml\ndefault_cost: stand\n"
TERM = "      h: {residual: ctrl, norm: quadratic, weight: 1}\n"
invalid = {
    "unknown top-level key": HEADER + "clases: {}\nclasses: {}\n",
    "missing robot": "default_cost: stand\nclasses: {}\n",
    "unknown norm": HEADER + "classes:\n  stand:\n    terms:\n      h: {residual: ctrl, norm: quadratc, weight: 1}\n",
    "norm parameter missing": HEADER + "classes:\n  stand:\n    terms:\n      h: {residual: ctrl, norm: {type: smooth_abs}, weight: 1}\n",
    "negative weight": HEADER + "classes:\n  stand:\n    terms:\n      h: {residual: ctrl, norm: quadratic, weight: -1}\n",
    "term without residual": HEADER + "classes:\n  stand:\n    terms:\n      h: {norm: quadratic, weight: 1}\n",
    "unknown class key": HEADER + "classes:\n  stand:\n    extend: base\n    terms:\n" + TERM,
    "override of the residual": HEADER + "classes:\n  stand:\n    override:\n      h: {residual: qvel}\n",
    "planning substep out of range": HEADER + "classes:\n  stand:\n    planning: {max_substep: 0.5}\n    terms:\n" + TERM,
    "planning without its substep": HEADER + "classes:\n  stand:\n    planning: {}\n    terms:\n" + TERM,
    "transition without condition": HEADER + "classes:\n  stand:\n    terms:\n" + TERM + "    transitions:\n      - {to: stand}\n",
    "both thresholds": HEADER + "classes:\n  stand:\n    terms:\n" + TERM +
        "    transitions:\n      - {to: stand, when: {residual: time, below: 1, above: 2}}\n",
    "bad name": HEADER + "classes:\n  2stand:\n    terms:\n" + TERM,
    "bad parameter type": HEADER + "parameters: {g: {value: 1, type: matrix}}\nclasses:\n  stand:\n    terms:\n" + TERM,
}
for what, text in invalid.items():
    if validator.is_valid(yaml.safe_load(text)):
        failures.append(f"schema accepts a spec the loader rejects: {what}")

valid = HEADER + ("parameters: {g: 1, v: [1, 2], p: {value: [1, 2, 3], type: position, unit: m, min: -5, max: 5}}\n"
                  "residuals: {r: pos(torso)}\n"
                  "classes:\n  base:\n    abstract: true\n    terms:\n" + TERM +
                  "  stand:\n    extends: base\n    override: {h: {weight: {value: 2, max: 10}}}\n    remove: []\n"
                  "    transitions:\n      - to: stand\n        when: {residual: r, norm: {type: smooth_abs, a: 0.1}, above: 1}\n"
                  "        after: 0.5\n        alter: {g: '2', 'mocap_pos(target)': r}\n")
for e in validator.iter_errors(yaml.safe_load(valid)):
    failures.append(f"schema rejects a valid spec: {e.message} at {list(e.path)}")

for failure in failures:
    print(failure)
print(f"{len(files)} behavior files, {len(invalid)} invalid and 1 valid example: {len(failures)} failures")
sys.exit(1 if failures else 0)
