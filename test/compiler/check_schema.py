#!/usr/bin/env python3
"""Checks spec/behavior.schema.json against the loader, one set of rules: every behavior file of the project
validates, and every fixture below gets the same verdict from the schema and from `hmpc check --no-compile`
(python3-jsonschema, python3-yaml). Usage: check_schema.py ROOT HMPC"""
import glob
import os
import subprocess
import sys
import tempfile

import jsonschema
import yaml

root, hmpc = sys.argv[1], sys.argv[2]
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
valid = {
    "every kind of declaration": HEADER + (
        "parameters: {g: 1, v: [1, 2], p: {value: [1, 2, 3], type: position, unit: m, min: -5, max: 5}}\n"
        "residuals: {r: pos(torso)}\n"
        "classes:\n  base:\n    abstract: true\n    terms:\n" + TERM +
        "  stand:\n    extends: base\n    override: {h: {weight: {value: 2, max: 10}}}\n    remove: []\n"
        "    transitions:\n      - to: stand\n        restart: true\n        when: {residual: r, norm: {type: smooth_abs, a: 0.1}, above: 1}\n"
        "        after: 0.5\n        alter: {g: '2', v: '[g, 2 * g]'}\n"),
    # A YAML number where an expression goes is an expression.
    "a literal number as an alteration's value": HEADER + "parameters: {g: 1}\nclasses:\n  stand:\n    terms:\n" + TERM +
        "    transitions:\n      - {to: stand, restart: true, after: 1, alter: {g: 2}}\n",
    "named transitions removed and overridden below": HEADER + (
        "classes:\n  base:\n    abstract: true\n    terms:\n" + TERM +
        "    transitions:\n      - {name: rest, to: crouch, after: 2}\n      - {name: fall, to: crouch, after: 5}\n"
        "  stand:\n    extends: base\n    remove_transitions: [fall]\n"
        "    override_transitions: {rest: {to: crouch, after: 3, predict: false}}\n"
        "  crouch:\n    extends: base\n    remove_transitions: [rest, fall]\n"
        "    transitions:\n      - {to: stand, after: 1}\n"),
    "a class extending one of an imported file": HEADER.replace("default_cost: stand", "default_cost: low") + (
        f"imports: [{os.path.abspath(os.path.join(root, 'behaviors', 'stand.yaml'))}]\n"
        "classes:\n  low:\n    extends: standing\n    override: {stand_height: {weight: 300}}\n"),
    "a class as another's mirror": HEADER.replace("default_cost: stand", "default_cost: l_up") + (
        "mirror: {swap: [[left_, right_], [l_, r_]], negate: [g]}\nparameters: {g: 1}\n"
        "classes:\n  l_up:\n    terms:\n      h: {residual: pos(left_foot).z - g, norm: quadratic, weight: 1}\n"
        "    transitions:\n      - {to: r_up, after: 1}\n  r_up:\n    mirror_of: l_up\n    description: the mirror\n"),
    "a literal number as a residual": HEADER + "classes:\n  stand:\n    terms:\n      h: {residual: 1, norm: quadratic, weight: 1}\n",
}
# Where a number goes, a quoted one is a string: a wrong type for both.
invalid["a quoted number as a weight"] = HEADER + "classes:\n  stand:\n    terms:\n      h: {residual: ctrl, norm: quadratic, weight: '150'}\n"
invalid["a quoted number as a norm's parameter"] = (HEADER + "classes:\n  stand:\n    terms:\n"
                                                   "      h: {residual: ctrl, norm: {type: smooth_abs, a: '0.1'}, weight: 1}\n")
invalid["a name inside override_transitions"] = (HEADER + "classes:\n  base:\n    abstract: true\n    terms:\n" + TERM +
                                                "    transitions:\n      - {name: rest, to: stand, restart: true, after: 2}\n"
                                                "  stand:\n    extends: base\n"
                                                "    override_transitions: {rest: {name: rest, to: stand, restart: true, after: 3}}\n")
invalid["remove_transitions not a list"] = (HEADER + "classes:\n  stand:\n    remove_transitions: rest\n    terms:\n" + TERM)
invalid["mirror without swap"] = HEADER + "mirror: {negate: [g]}\nclasses:\n  stand:\n    terms:\n" + TERM
invalid["imports not a list"] = HEADER + "imports: stand.yaml\nclasses:\n  stand:\n    terms:\n" + TERM
invalid["a quoted flag"] = HEADER + "classes:\n  stand:\n    abstract: 'false'\n    terms:\n" + TERM


def loader_accepts(text):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
        f.write(text)
        f.flush()
        result = subprocess.run([hmpc, "check", "--no-compile", f.name], capture_output=True, text=True)
    if result.returncode not in (0, 1):
        failures.append(f"hmpc check exited {result.returncode}: {result.stderr.strip()}")
    return result.returncode == 0, result.stderr.strip()


for fixtures, want in ((invalid, False), (valid, True)):
    for what, text in fixtures.items():
        schema_ok = validator.is_valid(yaml.safe_load(text))
        loader_ok, message = loader_accepts(text)
        if schema_ok != want:
            failures.append(f"the schema {'accepts' if schema_ok else 'rejects'} '{what}'")
        if loader_ok != want:
            failures.append(f"hmpc check {'accepts' if loader_ok else 'rejects'} '{what}': {message}")

for failure in failures:
    print(failure)
print(f"{len(files)} behavior files, {len(invalid)} invalid and {len(valid)} valid fixtures: {len(failures)} failures")
sys.exit(1 if failures else 0)
