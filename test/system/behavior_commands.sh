#!/usr/bin/env bash
# End-to-end test of `hmpc check`, `explain` and `compile` and of `run --behaviors`: output and exit status.
# Usage: behavior_commands.sh HMPC SOURCE_DIR
set -uo pipefail
hmpc=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/../fixtures/expect.sh"

expect 0 "stand.yaml: ok: 1 costs, 10 terms, 70 residual rows" -- "$hmpc" check "$src"/behaviors/stand.yaml
expect 0 '"errors":0,"warnings":0,"compiled":true' -- "$hmpc" check --format json "$src"/behaviors/stand.yaml
sed 's/norm: quadratic, weight: 0.1}/norm: quadratc, weight: 0.1}/' "$src"/behaviors/stand.yaml > "$work/broken.yaml"
line=$(grep -n "joint_torques:" "$work/broken.yaml" | cut -d: -f1)
expect 1 "broken.yaml:$line:45: error: term 'joint_torques': unknown norm 'quadratc' \(did you mean 'quadratic'\?\)" -- \
  "$hmpc" check "$work/broken.yaml"
expect 1 '"severity":"error"' -- "$hmpc" check --format json "$work/broken.yaml"
expect 2 "check: --format is text or json" -- "$hmpc" check --format xml "$src"/behaviors/stand.yaml
expect 2 "name one or more behavior files" -- "$hmpc" check
expect 1 "cannot open file" -- "$hmpc" check "$work/missing.yaml"
expect 0 "static_stability +standing +2 +smooth_abs\(a=0.1\) +0 \[0, 10000\] dormant" -- \
  "$hmpc" explain "$src"/behaviors/stand.yaml stand
expect 0 '"cost":"stand"' -- "$hmpc" explain --format json "$src"/behaviors/stand.yaml stand
expect 1 "has no cost 'stnd' \(did you mean 'stand'\?\)" -- "$hmpc" explain "$src"/behaviors/stand.yaml stnd
expect 0 "compiled library 'stand'" -- "$hmpc" compile "$src"/behaviors/stand.yaml -o "$work/stand.so"
expect 0 "behaviors stand \(.*stand.yaml, hash [0-9a-f]{16}\)" -- \
  "$hmpc" run stand --behaviors "$work/stand.so" --seconds 0.3 --no-push
expect 1 "cannot load behavior library" -- "$hmpc" run stand --behaviors "$work/nothing.so" --seconds 0.1
# Without a scenario, one's own library runs in the neutral one: standing, no pushes, nothing measured.
expect 0 "hmpc run free: behaviors stand \(.*stand.yaml, hash [0-9a-f]{16}\); scenario behaviors/scenarios/free.yaml" -- \
  "$hmpc" run --behaviors "$work/stand.so" --seconds 0.2
expect 2 "name a scenario" -- "$hmpc" run --seconds 0.2
# A residual that is not finite at run time (the root of a negative number at every standing state; `check`
# cannot prove it, as it can for constants): the planner names the cost, the term and the component, makes no
# policy of it, and the run says it diverged (exit 3), in its JSON too.
cat > "$work/nan.yaml" <<'YAML'
robot: humanoid/humanoid.xml
default_cost: stand
classes:
  stand:
    terms:
      height: {residual: pos(torso).z - 1.25, norm: quadratic, weight: 100}
      broken: {residual: sqrt(pos(torso).z - 5), norm: quadratic, weight: 1}
YAML
expect 0 "compiled library 'nan'" -- "$hmpc" compile "$work/nan.yaml" -o "$work/nan.so"
expect 3 "DIVERGED: [0-9]+ planning iterations met a value that is not finite .* the first: cost 'stand', term 'broken', residual component 0 at knot 0 \(t=0.000 s\) is NaN" -- \
  "$hmpc" run stand --behaviors "$work/nan.so" --seconds 0.1 --no-push
expect 3 '"diverged":true,"non_finite_iterations":[1-9][0-9]*,"non_finite":"cost .stand., term .broken.' -- \
  "$hmpc" run stand --behaviors "$work/nan.so" --seconds 0.1 --no-push --json
expect 1 "division by the constant 0" -- sh -c "sed 's|sqrt(pos(torso).z - 5)|pos(torso).z / 0|' '$work/nan.yaml' > '$work/div.yaml' && '$hmpc' check '$work/div.yaml'"
expect 2 "has no cost 'walk' \(valid: stand\)" -- "$hmpc" run stand --cost walk --seconds 0.1
# --trace: a header, then a row every 10 ms of sim time: time, the active cost and 35 numbers (the last 18 the
# positions of the head, pelvis, hands and shins), then the humanoid's 21 hinge joints' angles.
expect 0 "did not fall" -- "$hmpc" run shuffle --seconds 0.3 --trace "$work/trace.csv"
expect 0 "^time,cost,torso_z,com_x,com_y,com_z,right_foot_x.*,pelvis_up_z,head_x,.*,left_shin_z,qpos_abdomen_z,.*,qpos_left_elbow$" -- cat "$work/trace.csv"
expect 0 "^0\.101,l_stance,1\.[0-9]{4}(,-?[0-9]+\.[0-9]{4}){55}$" -- cat "$work/trace.csv"
rows=$(($(wc -l < "$work/trace.csv") - 1))
if [ "$rows" -ne 30 ]; then echo "FAIL: the trace of 0.3 s has $rows rows, not 30"; failures=$((failures + 1)); fi
expect 2 "run: unknown argument '--tarce'" -- "$hmpc" run stand --tarce x.csv
# The estimator's own settings need an estimator, and their ranges are checked.
expect 2 "run: --contact-velocity-noise sets the state estimator: add --estimate or --shadow-estimate" -- \
  "$hmpc" run stand --contact-velocity-noise 0.1
expect 2 "run: --contact-velocity-noise expects a number in \[0.001, 1\], got '5'" -- \
  "$hmpc" run stand --estimate --contact-velocity-noise 5
expect 2 "run: unknown argument '--silence-ms'" -- "$hmpc" run stand --estimate --silence-ms 50
# --weight and --param that name nothing, or a value out of range, are usage errors before the run, with the
# valid choices (checked against the cost active when they apply: reach starts in stand).
expect 2 "run: --weight: cost 'stand' has no term 'stand_hieght' \(valid: joint_torques, .*stand_height" -- \
  "$hmpc" run stand --weight stand.stand_hieght=3
expect 2 "run: --weight: cost 'stand' has no term 'face_lookat' \(valid: .*face_look_at" -- \
  "$hmpc" run reach --weight face_lookat=1
expect 2 "run: --weight: unknown cost 'wlak' \(valid: stand\)" -- "$hmpc" run stand --weight wlak.joint_torques=1
expect 2 "run: --weight: weight -3.000000 of term 'stand_height' is outside \[0" -- "$hmpc" run stand --weight stand_height=-3
expect 2 "run: --param: unknown parameter 'look_targte' \(valid: stand_height\)" -- "$hmpc" run stand --param look_targte=1,2,3
expect 2 "run: --param: parameter 'right_hand_target' has 3 values, got 2" -- "$hmpc" run reach --param right_hand_target=1,2
# --push replaces the default pushes, --no-push drops them; both together is a usage error, not a silent drop.
expect 2 "run: --no-push drops the default pushes and --push replaces them; give one or the other" -- \
  "$hmpc" run stand --no-push --push 50@1 --seconds 0.1
expect 0 '"pushes":\[\{"force_n":50,"time_s":0.1,' -- "$hmpc" run stand --push 50@0.1 --seconds 0.2 --json
# The planner's flags: one parser for run, bench, plan and up, the same ranges and the same list in the error;
# plan applies them over the scenario's settings (the shuffle's substeps, fd stride and sweeps), and up hands
# them on to plan.
expect 2 "run: --knots expects an integer in \[3, 200\], got '1'" -- "$hmpc" run stand --knots 1
expect 2 "bench: --knots expects an integer in \[3, 200\], got '1'" -- "$hmpc" bench plan --knots 1
expect 2 "bench: unknown argument '--sweep' \(valid: --threads, --knots, --horizon, --fd-stride, --substep, --sweeps, --ls-batch, --no-predict, --no-plan-ahead, --planning-contacts, --robot-description, --passes, --json, --model, --scenario" -- \
  "$hmpc" bench plan --sweep 2
# hmpc model: the robot's planning description, checked.
expect 0 "smooth contacts: 19 geoms, 35 contact spheres" -- "$hmpc" model
expect 2 "model: unknown robot 'nope' \(valid: humanoid, or a description file FILE.yaml\)" -- "$hmpc" model nope
printf 'model: humanoid/humanoid.xml\nsmooth_contacts: {geoms: [right_hnd]}\n' > "$work/robot.yaml"
expect 1 "robot.yaml:2:27: error: geoms: the model has no geom 'right_hnd' \(did you mean 'right_hand'\?\)" -- \
  "$hmpc" model "$work/robot.yaml"
expect 2 "--planning-contacts: unknown 'soft' \(valid: mujoco, smooth\)" -- "$hmpc" run stand --planning-contacts soft
expect 0 "planning contacts smooth" -- "$hmpc" run stand --planning-contacts smooth --seconds 0.2
expect 2 "up: --sweeps expects an integer in \[1, 20\], got '0'" -- "$hmpc" up --sweeps 0
expect 2 "plan: unknown argument '--sweep' \(valid: --threads, --knots, --horizon, --fd-stride, --substep, --sweeps, --ls-batch, --no-predict, --no-plan-ahead, --planning-contacts, --robot-description, --url" -- \
  "$hmpc" plan --sweep 2
expect 0 "hmpc plan: behaviors humanoid .*scenario shuffle, 2 threads, 16 knots over 0.5 s, substep 0.01 s, fd stride 1, sweeps 2, line-search batch 0, prediction on" -- \
  "$hmpc" up --in-process --lockstep --seconds 0.1 --scenario shuffle --sweeps 2
# run prints the planner settings it plans with: the scenario's, the flags over them.
expect 0 "hmpc run stand: planner substep 0.01 s, fd stride 1, sweeps 1, line-search batch 2, prediction on, plan ahead on; an iteration takes 30 ms of sim time" -- \
  "$hmpc" run stand --seconds 0.03
expect 0 "hmpc run walk: planner substep none, fd stride 2, sweeps 5, .*; an iteration takes 5 ms of sim time" -- \
  "$hmpc" run walk --seconds 0.01 --substep 0 --fd-stride 2
# A user's scenario file runs by its path and is judged by its pass bounds (exit 4 when one is missed); a broken
# one gets every error with its place (exit 1); --list names the built-in files.
cat > "$work/still.yaml" <<'YAML'
description: stand a moment
behavior: stand
start: {pose: standing}
seconds: 0.1
pass: {fell: false}
YAML
expect 0 "PASS: every bound of .*still.yaml holds" -- "$hmpc" run "$work/still.yaml"
cat > "$work/reach.yaml" <<'YAML'
description: reach far too well
behavior: humanoid
start: {pose: standing, cost: stand}
seconds: 0.1
commands:
  - {set: right_hand_target, value: [0.45, -0.15, 1.2]}
  - {weight: stand.right_hand_reach, value: 10}
measure: {kind: reach, target: right_hand_target}
pass: {hand_error_m: {max: 0.0001}}
YAML
expect 4 "MISSED: hand_error_m 0\\.[0-9]+ above 0\\.0001" -- "$hmpc" run "$work/reach.yaml"
expect 0 "bounds of .*reach.yaml not judged: they hold for its 0.1 s, this run lasted 0.05 s" -- \
  "$hmpc" run "$work/reach.yaml" --seconds 0.05
sed 's/stand.right_hand_reach/stand.right_hand_rech/' "$work/reach.yaml" > "$work/broken.yaml"
expect 1 "broken.yaml:7:14: error: commands\\[1\\]: weight: cost 'stand' has no term 'right_hand_rech'" -- \
  "$hmpc" run "$work/broken.yaml"
expect 0 "^walk +walk to a goal 3 m ahead, then stand  \\(behaviors/scenarios/walk.yaml\\)" -- "$hmpc" run --list
# hmpc help lists every scenario of hmpc run with its description, from the scenarios themselves.
expect 0 "^  shuffle-turn   in-place shuffle with face look-at" -- "$hmpc" help
expect 0 "^  getup-front    get up from lying on the front" -- "$hmpc" help
expect 0 "^  shuffle-creep  in-place shuffle with head reach" -- "$hmpc" help
echo "$failures failures"
exit $((failures > 0))
