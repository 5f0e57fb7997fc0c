// What a scenario measures of a run (walked distance, heading error, hand error, time to stand, ...), the one
// table of the measure's fields, and the pass bounds a scenario file sets on them.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

#include "runtime/util/json_writer.h"

namespace hmpc {

/// The outcome of a run by its scenario's measure. A field is set when the measure's kind measures it and, for
/// the time of an event, when the event happened (time_to_goal_s stays unset when the goal was never reached).
struct ScenarioMeasure {
  enum class Kind { kNone, kShuffle, kWalk, kTurn, kReach, kGetUp, kCreep };
  Kind kind = Kind::kNone;
  // Every kind: whether the robot fell (its torso below the fall height after having been above it).
  std::optional<bool> fell;
  // walk and creep: how far the centre of mass moved in the ground plane.
  std::optional<double> distance_m;
  // walk: within 0.3 m of the goal on its feet; when; the mean speed to it; the speed between 0.5 and 2.5 m of
  // progress; the distance from the goal at the end.
  std::optional<bool> reached_goal;
  std::optional<double> time_to_goal_s, speed_m_s, sustained_speed_m_s, goal_error_m;
  // turn: the torso's heading against the direction to the target, at the end.
  std::optional<double> final_heading_error_deg;
  // reach: the right hand's distance from the target, at the end.
  std::optional<double> hand_error_m;
  // get-up: the torso rose above 1.15 m; when; it is above 1.1 m at the end.
  std::optional<bool> stood_up;
  std::optional<double> time_to_stand_s;
  std::optional<bool> standing_at_end;
  // shuffle: alternating phases in which one foot alone carried the robot for 100 ms.
  std::optional<double> single_support_phases;
  // creep: progress of the centre of mass toward the target, and its mean speed.
  std::optional<double> progress_m, speed_mm_s;
};

/// The measure's kinds by their names in scenario files: none, shuffle, walk, turn, reach, get_up, creep.
const char* MeasureKindName(ScenarioMeasure::Kind kind);
/// False when `name` is not one of them.
bool MeasureKindFromName(const std::string& name, ScenarioMeasure::Kind* kind);
/// Every kind's name, for messages.
std::vector<std::string> MeasureKindNames();

/// One field of ScenarioMeasure: its name (in JSON, pass bounds and messages) and which kinds measure it.
struct MeasureField {
  enum class Type { kNumber, kFlag };
  const char* name;
  Type type;
  std::optional<double> ScenarioMeasure::*number;  ///< kNumber
  std::optional<bool> ScenarioMeasure::*flag;      ///< kFlag
  bool measured_by_every_kind;                     ///< `fell`
  std::vector<ScenarioMeasure::Kind> kinds;        ///< the kinds that measure it, when not every one

  bool MeasuredBy(ScenarioMeasure::Kind kind) const;
};

/// The table of the measure's fields, in the order reports list them.
const std::vector<MeasureField>& MeasureFields();
/// The field named `name`, or null.
const MeasureField* FindMeasureField(const std::string& name);
/// The names of the fields `kind` measures, for messages.
std::vector<std::string> MeasureFieldNames(ScenarioMeasure::Kind kind);

/// A bound on one field of the measure: a number within [min, max] (either may be open), or a flag equal to
/// `equals`.
struct PassBound {
  std::string field;
  std::optional<double> min, max;
  std::optional<bool> equals;
};

/// Which pass bounds a measure missed, one line each ("hand_error_m 0.071 above 0.05"); empty when it passed.
std::vector<std::string> MissedBounds(const ScenarioMeasure& measure, const std::vector<PassBound>& bounds);

/// The measure's fields that are set, as JSON (`fell` left out: run reports carry it on their own).
JsonObject MeasureJson(const ScenarioMeasure& measure);
/// One line for people: "walked 3.02 m, reached the goal at t=6.53 s"; empty for kNone.
std::string MeasureSummary(const ScenarioMeasure& measure);

/// Observes a run step by step (at 1 kHz; no allocation after construction) and measures it.
class ScenarioObserver {
 public:
  /// `target`: the point the measure refers to (3 numbers, or 2 for walk's goal; unused by kNone, kShuffle and
  /// kGetUp). `fall_height`: the torso height below which the robot has fallen (ClosedLoopOptions::fall_height);
  /// a robot falling through the goal has not reached it.
  ScenarioObserver(ScenarioMeasure::Kind kind, std::vector<double> target, const mjModel* m, double fall_height);
  void Observe(const mjData* d);
  /// The measure so far (`fell` unset: the closed loop's result says it).
  ScenarioMeasure Measure() const;

 private:
  // The centre of mass's displacement from the start toward the target, in the ground plane.
  double Progress() const;

  const ScenarioMeasure::Kind kind_;
  const std::vector<double> target_;
  const mjModel* model_;
  const double fall_height_;
  int torso_, right_foot_, left_foot_, right_hand_;
  double start_time_ = -1;
  double start_xy_[2] = {0, 0};
  double last_xy_[2] = {0, 0};
  double last_time_ = 0;
  double goal_time_ = -1;
  // When the progress toward the goal first passed 0.5 and 2.5 m: the sustained speed is the walk's between
  // them, without the start from standing and the halt.
  double cruise_start_time_ = -1, cruise_end_time_ = -1;
  double heading_error_deg_ = 0;
  double hand_error_ = 0;
  double stand_time_ = -1;          // the first time the torso rose above 1.15 m
  bool standing_ = false;           // the torso above 1.1 m at the last state seen (it stands at 1.25 m)
  // Single-support phases: the foot alone on the ground now and for how long, and the last one counted.
  int support_ = 0;            // 0 none or both, 1 right only, 2 left only
  double support_since_ = 0;
  int last_counted_ = 0;
  int phases_ = 0;
};

}  // namespace hmpc
