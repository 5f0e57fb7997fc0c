#include "runtime/scenario/scenario_measure.h"

#include <cmath>
#include <cstdio>

#include "runtime/sim/ground_contact.h"

namespace hmpc {
namespace {

using Kind = ScenarioMeasure::Kind;

// The stretch of a walk over which its sustained speed is measured: metres of progress toward the goal.
constexpr double kCruiseFrom = 0.5, kCruiseTo = 2.5;
// Within this distance of the goal (m, in the ground plane) a walk has reached it.
constexpr double kGoalRadius = 0.3;
// A get-up has stood up once the torso rose above the first height, and stands while it is above the second.
constexpr double kStoodUpHeight = 1.15, kStandingHeight = 1.1;

struct KindName {
  Kind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {{Kind::kNone, "none"}, {Kind::kShuffle, "shuffle"}, {Kind::kWalk, "walk"},
                                   {Kind::kTurn, "turn"}, {Kind::kReach, "reach"},     {Kind::kGetUp, "get_up"},
                                   {Kind::kCreep, "creep"}};

MeasureField Number(const char* name, std::optional<double> ScenarioMeasure::*member, std::vector<Kind> kinds) {
  return {name, MeasureField::Type::kNumber, member, nullptr, false, std::move(kinds)};
}
MeasureField Flag(const char* name, std::optional<bool> ScenarioMeasure::*member, std::vector<Kind> kinds) {
  return {name, MeasureField::Type::kFlag, nullptr, member, false, std::move(kinds)};
}

std::string Format(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", v);
  return text;
}

}  // namespace

const char* MeasureKindName(Kind kind) {
  for (const KindName& k : kKindNames) {
    if (k.kind == kind) return k.name;
  }
  return "none";
}

bool MeasureKindFromName(const std::string& name, Kind* kind) {
  for (const KindName& k : kKindNames) {
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

std::vector<std::string> MeasureKindNames() {
  std::vector<std::string> names;
  for (const KindName& k : kKindNames) names.push_back(k.name);
  return names;
}

bool MeasureField::MeasuredBy(Kind kind) const {
  if (measured_by_every_kind) return true;
  for (Kind k : kinds) {
    if (k == kind) return true;
  }
  return false;
}

const std::vector<MeasureField>& MeasureFields() {
  static const std::vector<MeasureField> fields = [] {
    std::vector<MeasureField> f;
    MeasureField fell = Flag("fell", &ScenarioMeasure::fell, {});
    fell.measured_by_every_kind = true;
    f.push_back(fell);
    f.push_back(Number("distance_m", &ScenarioMeasure::distance_m, {Kind::kWalk, Kind::kCreep}));
    f.push_back(Flag("reached_goal", &ScenarioMeasure::reached_goal, {Kind::kWalk}));
    f.push_back(Number("time_to_goal_s", &ScenarioMeasure::time_to_goal_s, {Kind::kWalk}));
    f.push_back(Number("speed_m_s", &ScenarioMeasure::speed_m_s, {Kind::kWalk}));
    f.push_back(Number("sustained_speed_m_s", &ScenarioMeasure::sustained_speed_m_s, {Kind::kWalk}));
    f.push_back(Number("goal_error_m", &ScenarioMeasure::goal_error_m, {Kind::kWalk}));
    f.push_back(Number("final_heading_error_deg", &ScenarioMeasure::final_heading_error_deg, {Kind::kTurn}));
    f.push_back(Number("hand_error_m", &ScenarioMeasure::hand_error_m, {Kind::kReach}));
    f.push_back(Flag("stood_up", &ScenarioMeasure::stood_up, {Kind::kGetUp}));
    f.push_back(Number("time_to_stand_s", &ScenarioMeasure::time_to_stand_s, {Kind::kGetUp}));
    f.push_back(Flag("standing_at_end", &ScenarioMeasure::standing_at_end, {Kind::kGetUp}));
    f.push_back(Number("single_support_phases", &ScenarioMeasure::single_support_phases, {Kind::kShuffle}));
    f.push_back(Number("progress_m", &ScenarioMeasure::progress_m, {Kind::kCreep}));
    f.push_back(Number("speed_mm_s", &ScenarioMeasure::speed_mm_s, {Kind::kCreep}));
    return f;
  }();
  return fields;
}

const MeasureField* FindMeasureField(const std::string& name) {
  for (const MeasureField& f : MeasureFields()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

std::vector<std::string> MeasureFieldNames(Kind kind) {
  std::vector<std::string> names;
  for (const MeasureField& f : MeasureFields()) {
    if (f.MeasuredBy(kind)) names.push_back(f.name);
  }
  return names;
}

std::vector<std::string> MissedBounds(const ScenarioMeasure& measure, const std::vector<PassBound>& bounds) {
  std::vector<std::string> missed;
  for (const PassBound& b : bounds) {
    const MeasureField* f = FindMeasureField(b.field);
    if (!f) {
      missed.push_back(b.field + ": no such field of the measure");
      continue;
    }
    if (f->type == MeasureField::Type::kFlag) {
      const std::optional<bool>& v = measure.*(f->flag);
      if (!v) {
        missed.push_back(b.field + " not measured");
      } else if (b.equals && *v != *b.equals) {
        missed.push_back(b.field + " " + (*v ? "true" : "false") + ", wanted " + (*b.equals ? "true" : "false"));
      }
      continue;
    }
    const std::optional<double>& v = measure.*(f->number);
    if (!v) {
      missed.push_back(b.field + " not measured");
    } else if (b.min && !(*v >= *b.min)) {
      missed.push_back(b.field + " " + Format(*v) + " below " + Format(*b.min));
    } else if (b.max && !(*v <= *b.max)) {
      missed.push_back(b.field + " " + Format(*v) + " above " + Format(*b.max));
    }
  }
  return missed;
}

JsonObject MeasureJson(const ScenarioMeasure& measure) {
  JsonObject o;
  for (const MeasureField& f : MeasureFields()) {
    if (f.measured_by_every_kind) continue;
    if (f.type == MeasureField::Type::kFlag) {
      if (const std::optional<bool>& v = measure.*(f.flag)) o.Add(f.name, *v);
    } else if (const std::optional<double>& v = measure.*(f.number)) {
      o.Add(f.name, *v);
    }
  }
  return o;
}

std::string MeasureSummary(const ScenarioMeasure& m) {
  char line[256] = "";
  switch (m.kind) {
    case Kind::kWalk:
      if (m.time_to_goal_s) {
        std::snprintf(line, sizeof(line), "walked %.2f m, reached the goal at t=%.3f s", m.distance_m.value_or(0),
                      *m.time_to_goal_s);
      } else {
        std::snprintf(line, sizeof(line), "walked %.2f m, did not reach the goal", m.distance_m.value_or(0));
      }
      break;
    case Kind::kTurn:
      std::snprintf(line, sizeof(line), "final heading error %.1f deg", m.final_heading_error_deg.value_or(0));
      break;
    case Kind::kReach: std::snprintf(line, sizeof(line), "final hand error %.3f m", m.hand_error_m.value_or(0)); break;
    case Kind::kGetUp:
      if (m.time_to_stand_s) {
        std::snprintf(line, sizeof(line), "stood up after %.2f s, %s at the end", *m.time_to_stand_s,
                      m.standing_at_end.value_or(false) ? "standing" : "down again");
      } else {
        std::snprintf(line, sizeof(line), "did not stand up");
      }
      break;
    case Kind::kShuffle:
      std::snprintf(line, sizeof(line), "%.0f alternating single-support phases", m.single_support_phases.value_or(0));
      break;
    case Kind::kCreep:
      std::snprintf(line, sizeof(line), "centre of mass %.3f m toward the target", m.progress_m.value_or(0));
      break;
    case Kind::kNone: break;
  }
  return line;
}

ScenarioObserver::ScenarioObserver(Kind kind, std::vector<double> target, const mjModel* m, double fall_height)
    : kind_(kind), target_([&] {
        target.resize(3, 0.0);
        return target;
      }()),
      model_(m), fall_height_(fall_height) {
  torso_ = mj_name2id(m, mjOBJ_BODY, "torso");
  right_foot_ = mj_name2id(m, mjOBJ_BODY, "right_foot");
  left_foot_ = mj_name2id(m, mjOBJ_BODY, "left_foot");
  right_hand_ = mj_name2id(m, mjOBJ_BODY, "right_hand");
}

void ScenarioObserver::Observe(const mjData* d) {
  if (torso_ < 0) return;
  const double* com = d->subtree_com + 3 * torso_;
  if (start_time_ < 0) {
    start_time_ = d->time;
    start_xy_[0] = com[0];
    start_xy_[1] = com[1];
  }
  last_xy_[0] = com[0];
  last_xy_[1] = com[1];
  last_time_ = d->time;
  const double elapsed = d->time - start_time_;
  const double torso_z = d->xpos[3 * torso_ + 2];
  switch (kind_) {
    case Kind::kWalk:
      if (goal_time_ < 0 && std::hypot(com[0] - target_[0], com[1] - target_[1]) < kGoalRadius &&
          torso_z >= fall_height_) {
        goal_time_ = elapsed;
      }
      if (torso_z >= fall_height_) {
        const double progress = Progress();
        if (cruise_start_time_ < 0 && progress >= kCruiseFrom) cruise_start_time_ = elapsed;
        if (cruise_end_time_ < 0 && progress >= kCruiseTo) cruise_end_time_ = elapsed;
      }
      break;
    case Kind::kTurn: {
      const double* R = d->xmat + 9 * torso_;
      const double heading = std::atan2(R[3], R[0]);
      const double wanted = std::atan2(target_[1] - d->xpos[3 * torso_ + 1], target_[0] - d->xpos[3 * torso_]);
      heading_error_deg_ = std::fabs(std::remainder(heading - wanted, 2 * M_PI)) * 180 / M_PI;
      break;
    }
    case Kind::kReach:
      if (right_hand_ >= 0) {
        const double* h = d->xpos + 3 * right_hand_;
        hand_error_ = std::sqrt(std::pow(h[0] - target_[0], 2) + std::pow(h[1] - target_[1], 2) +
                                std::pow(h[2] - target_[2], 2));
      }
      break;
    case Kind::kGetUp:
      if (stand_time_ < 0 && torso_z > kStoodUpHeight) stand_time_ = elapsed;
      standing_ = torso_z > kStandingHeight;
      break;
    case Kind::kShuffle: {
      const bool right = TouchesGround(model_, d, right_foot_), left = TouchesGround(model_, d, left_foot_);
      const int support = right && !left ? 1 : left && !right ? 2 : 0;
      if (support != support_) {
        support_ = support;
        support_since_ = d->time;
      }
      // A phase counts when one foot alone has carried the robot for 100 ms, and it is not the foot that
      // carried the last counted phase.
      if (support_ != 0 && support_ != last_counted_ && d->time - support_since_ >= 0.1) {
        last_counted_ = support_;
        phases_++;
      }
      break;
    }
    case Kind::kCreep:  // measured from the start and last positions
    case Kind::kNone:
      break;
  }
}

double ScenarioObserver::Progress() const {
  const double to[2] = {target_[0] - start_xy_[0], target_[1] - start_xy_[1]};
  const double length = std::hypot(to[0], to[1]);
  if (length == 0) return 0;
  return ((last_xy_[0] - start_xy_[0]) * to[0] + (last_xy_[1] - start_xy_[1]) * to[1]) / length;
}

ScenarioMeasure ScenarioObserver::Measure() const {
  ScenarioMeasure m;
  m.kind = kind_;
  const double distance = std::hypot(last_xy_[0] - start_xy_[0], last_xy_[1] - start_xy_[1]);
  switch (kind_) {
    case Kind::kWalk:
      m.distance_m = distance;
      m.reached_goal = goal_time_ >= 0;
      if (goal_time_ >= 0) {
        m.time_to_goal_s = goal_time_;
        m.speed_m_s = std::hypot(target_[0] - start_xy_[0], target_[1] - start_xy_[1]) / goal_time_;
      }
      if (cruise_start_time_ >= 0 && cruise_end_time_ > cruise_start_time_) {
        m.sustained_speed_m_s = (kCruiseTo - kCruiseFrom) / (cruise_end_time_ - cruise_start_time_);
      }
      m.goal_error_m = std::hypot(last_xy_[0] - target_[0], last_xy_[1] - target_[1]);
      break;
    case Kind::kTurn: m.final_heading_error_deg = heading_error_deg_; break;
    case Kind::kReach: m.hand_error_m = hand_error_; break;
    case Kind::kGetUp:
      m.stood_up = stand_time_ >= 0;
      if (stand_time_ >= 0) m.time_to_stand_s = stand_time_;
      m.standing_at_end = standing_;
      break;
    case Kind::kShuffle: m.single_support_phases = phases_; break;
    case Kind::kCreep: {
      const double elapsed = last_time_ - start_time_;
      m.progress_m = Progress();
      m.distance_m = distance;
      m.speed_mm_s = elapsed > 0 ? 1000 * Progress() / elapsed : 0.0;
      break;
    }
    case Kind::kNone: break;
  }
  return m;
}

}  // namespace hmpc
