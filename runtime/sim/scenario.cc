#include "runtime/sim/scenario.h"

#include <cmath>
#include <cstdio>

#include "runtime/sim/closed_loop.h"
#include "runtime/sim/ground_contact.h"

namespace hmpc {
namespace {

// The stretch of a walk over which its sustained speed is measured: metres of progress toward the goal.
constexpr double kCruiseFrom = 0.5, kCruiseTo = 2.5;

AgentCommand SetWeight(const std::string& cost, const std::string& term, double weight) {
  AgentCommand c;
  c.kind = AgentCommand::Kind::kSetWeight;
  c.cost = cost;
  c.term = term;
  c.values = {weight};
  return c;
}

AgentCommand SetParameter(const std::string& parameter, std::vector<double> values) {
  AgentCommand c;
  c.kind = AgentCommand::Kind::kSetParameter;
  c.parameter = parameter;
  c.values = std::move(values);
  return c;
}

// The shuffle with a subtask term raised in both stances: the seed's combinations of the in-place shuffle.
Scenario ShuffleCombination(const Scenario& shuffle, const std::string& name, const std::string& description,
                            double seconds, Scenario::Measure measure, const std::vector<double>& target,
                            const std::string& target_parameter, const std::string& term, double weight) {
  Scenario s = shuffle;
  s.name = name;
  s.description = description;
  s.seconds = seconds;
  s.measure = measure;
  s.target = target;
  s.commands = {SetParameter(target_parameter, target), SetWeight("l_stance", term, weight),
                SetWeight("r_stance", term, weight)};
  return s;
}

std::vector<Scenario> MakeScenarios() {
  std::vector<Scenario> all;
  Scenario stand;
  stand.name = "stand";
  stand.description = "stand on both feet, pushed every 2 s";
  stand.library = "stand";
  stand.seconds = 10;
  stand.pushes = true;
  // 10 ms dynamics and every knot differentiated: with the defaults (a knot's step integrated at once, every
  // other knot's derivatives interpolated) 6 of seeds 1-20 fell under the default pushes on an AMD EPYC, with
  // either change alone 2, with both none, at about twice the defaults' time per iteration (BENCHMARKS.md,
  // eleventh round). Line-search steps two at a time: most iterations take one of the first two, so an
  // iteration costs 20 % less, which is what standing in real time needs here (twelfth round). The other
  // standing scenarios (turn, reach) plan the same way.
  stand.planner.max_substep = 0.01;
  stand.planner.fd_stride = 1;
  stand.planner.line_search_batch = 2;
  all.push_back(stand);

  Scenario shuffle;
  shuffle.name = "shuffle";
  shuffle.description = "in-place shuffle: left and right stance every 800 ms";
  shuffle.library = "humanoid";
  shuffle.start_cost = "l_stance";
  shuffle.seconds = 6;
  shuffle.measure = Scenario::Measure::kShuffle;
  // 10 ms substeps, every knot differentiated, up to 5 sweeps per iteration: 8 of 8 seeds held 6 s this way,
  // none with the defaults. About 3 times the defaults' time per iteration.
  shuffle.planner.max_substep = 0.01;
  shuffle.planner.fd_stride = 1;
  shuffle.planner.sweeps = 5;
  all.push_back(shuffle);

  // The seed's combination "shuffle + face look-at turns gradually": the stances' orientation term and the
  // face look-at both pull toward a target 90 degrees to the left.
  all.push_back(ShuffleCombination(
      shuffle, "shuffle-turn", "in-place shuffle with face look-at: turn gradually toward a target 90 degrees to the left",
      8, Scenario::Measure::kTurn, {0, 5, 1.4}, "look_target", "face_look_at", 1));
  // The seed's combination "shuffle + head reach induces slow walking (about 5 mm/s) forward": the head drawn
  // toward a target 1 m ahead, the stances' foot placement following the capture point's lead. Weight 10
  // creeps less; 30 falls (BENCHMARKS.md).
  all.push_back(ShuffleCombination(shuffle, "shuffle-creep",
                                   "in-place shuffle with head reach: creep toward a head target 1 m ahead", 12,
                                   Scenario::Measure::kCreep, {1, 0, 1.4}, "head_target", "head_reach", 20));

  Scenario walk;
  walk.name = "walk";
  walk.description = "walk to a goal 3 m ahead, then stand";
  walk.library = "humanoid";
  walk.start_cost = "walk";
  walk.seconds = 20;
  walk.measure = Scenario::Measure::kWalk;
  walk.target = {3, 0, 0};
  walk.commands = {SetParameter("goal", walk.target)};
  // Walking is single support too: the shuffle's dynamics and sweeps, and an iteration every 5 ms (with 10 ms
  // it fell after 14.5 s, with 20 ms after 6 s).
  walk.planner.max_substep = 0.01;
  walk.planner.fd_stride = 1;
  walk.planner.sweeps = 5;
  walk.planner.lockstep_plan_time = 0.005;
  all.push_back(walk);

  Scenario turn;
  turn.name = "turn";
  turn.description = "standing with face look-at: turn to a target 90 degrees to the left";
  turn.library = "humanoid";
  turn.start_cost = "stand";
  turn.seconds = 8;
  turn.measure = Scenario::Measure::kTurn;
  turn.planner = stand.planner;
  turn.target = {0, 5, 1.4};
  // The torso turns toward the target; face_forward (torso, pelvis and feet aligned) is lifted so that the body
  // may twist: with it at 0.5, one seed of three fell (BENCHMARKS.md).
  turn.commands = {SetParameter("look_target", turn.target), SetWeight("stand", "face_look_at", 1),
                   SetWeight("stand", "face_forward", 0)};
  all.push_back(turn);

  Scenario reach;
  reach.name = "reach";
  reach.description = "standing with right-hand reach: the hand to a target in front at chest height";
  reach.library = "humanoid";
  reach.start_cost = "stand";
  reach.seconds = 5;
  reach.measure = Scenario::Measure::kReach;
  reach.planner = stand.planner;
  reach.target = {0.45, -0.15, 1.2};
  reach.commands = {SetParameter("right_hand_target", reach.target), SetWeight("stand", "right_hand_reach", 10)};
  all.push_back(reach);

  // The seed's combination "stand + hand reach forces a step toward a target out of reach": `stand` hands over
  // to the walking cycle while the target is more than 0.65 m from the centre of mass, and the steps are single
  // support, so this plans as `walk` does.
  Scenario reach_far = reach;
  reach_far.name = "reach-far";
  reach_far.description = "standing with right-hand reach to a target 1 m ahead, out of reach: step toward it";
  reach_far.seconds = 6;
  reach_far.planner = walk.planner;
  reach_far.target = {1.0, -0.15, 1.2};
  reach_far.commands = {SetParameter("right_hand_target", reach_far.target),
                        SetWeight("stand", "right_hand_reach", 10)};
  all.push_back(reach_far);

  Scenario back;
  back.name = "getup-back";
  back.description = "get up from lying on the back: roll over, prone, push up, kneel, crouch, stand";
  back.library = "humanoid";
  back.start_cost = "lying";
  back.seconds = 10;
  back.start = Scenario::Start::kLyingOnBack;
  back.measure = Scenario::Measure::kGetUp;
  // An iteration every 5 ms of robot time: with 20 ms no seed of 1-3 from either side got past the bear stance
  // (BENCHMARKS.md, sixteenth round). Every knot differentiated and the line search two rollouts at a time, as
  // `stand` plans: from the front 8 of seeds 1-12 stand at 8 s with them, 3 with the defaults; with 10 ms
  // substeps as well, none (seventeenth round).
  back.planner.lockstep_plan_time = 0.005;
  back.planner.fd_stride = 1;
  back.planner.line_search_batch = 2;
  all.push_back(back);

  Scenario front = back;
  front.name = "getup-front";
  front.description = "get up from lying on the front: all fours, kneel, crouch, stand";
  front.start = Scenario::Start::kLyingOnFront;
  all.push_back(front);
  return all;
}

}  // namespace

const std::vector<Scenario>& Scenarios() {
  static const std::vector<Scenario> all = MakeScenarios();
  return all;
}

const Scenario* FindScenario(const std::string& name) {
  for (const Scenario& s : Scenarios()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void PrepareScenario(const Scenario& scenario, const std::string& start_cost, unsigned seed, ClosedLoopSystem* system) {
  MpcAgent& agent = *system->agent;
  const std::string cost = start_cost.empty() ? scenario.start_cost : start_cost;
  if (!cost.empty()) {
    AgentCommand command;
    command.kind = AgentCommand::Kind::kSwitchCost;
    command.cost = cost;
    agent.Submit(command);
  }
  for (const AgentCommand& c : scenario.commands) agent.Submit(c);
  if (scenario.start == Scenario::Start::kStanding) {
    system->robot->ResetStanding(seed);
  } else {
    system->robot->ResetLying(seed, scenario.start == Scenario::Start::kLyingOnBack);
  }
}

ScenarioObserver::ScenarioObserver(const Scenario& scenario, const mjModel* m, double fall_height)
    : scenario_(scenario), model_(m), fall_height_(fall_height) {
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
  const std::vector<double>& target = scenario_.target;
  switch (scenario_.measure) {
    case Scenario::Measure::kWalk:
      if (goal_time_ < 0 && std::hypot(com[0] - target[0], com[1] - target[1]) < 0.3 &&
          d->xpos[3 * torso_ + 2] >= fall_height_) {
        goal_time_ = elapsed;
      }
      if (d->xpos[3 * torso_ + 2] >= fall_height_) {
        const double progress = Progress();
        if (cruise_start_time_ < 0 && progress >= kCruiseFrom) cruise_start_time_ = elapsed;
        if (cruise_end_time_ < 0 && progress >= kCruiseTo) cruise_end_time_ = elapsed;
      }
      break;
    case Scenario::Measure::kTurn: {
      const double* R = d->xmat + 9 * torso_;
      const double heading = std::atan2(R[3], R[0]);
      const double wanted = std::atan2(target[1] - d->xpos[3 * torso_ + 1], target[0] - d->xpos[3 * torso_]);
      heading_error_deg_ = std::fabs(std::remainder(heading - wanted, 2 * M_PI)) * 180 / M_PI;
      break;
    }
    case Scenario::Measure::kReach:
      if (right_hand_ >= 0) {
        const double* h = d->xpos + 3 * right_hand_;
        hand_error_ = std::sqrt(std::pow(h[0] - target[0], 2) + std::pow(h[1] - target[1], 2) + std::pow(h[2] - target[2], 2));
      }
      break;
    case Scenario::Measure::kGetUp:
      if (stand_time_ < 0 && d->xpos[3 * torso_ + 2] > 1.15) stand_time_ = elapsed;
      standing_ = d->xpos[3 * torso_ + 2] > 1.1;
      break;
    case Scenario::Measure::kShuffle: {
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
    case Scenario::Measure::kCreep:  // reported from the start and last positions
    case Scenario::Measure::kNone:
      break;
  }
}

double ScenarioObserver::Progress() const {
  const std::vector<double>& target = scenario_.target;
  const double to[2] = {target[0] - start_xy_[0], target[1] - start_xy_[1]};
  const double length = std::hypot(to[0], to[1]);
  if (length == 0) return 0;
  return ((last_xy_[0] - start_xy_[0]) * to[0] + (last_xy_[1] - start_xy_[1]) * to[1]) / length;
}

JsonObject ScenarioObserver::Report() const {
  JsonObject o;
  switch (scenario_.measure) {
    case Scenario::Measure::kWalk: {
      const double distance = std::hypot(last_xy_[0] - start_xy_[0], last_xy_[1] - start_xy_[1]);
      o.Add("distance_m", distance).Add("reached_goal", goal_time_ >= 0);
      if (goal_time_ >= 0) o.Add("time_to_goal_s", goal_time_).Add("speed_m_s", std::hypot(scenario_.target[0] - start_xy_[0], scenario_.target[1] - start_xy_[1]) / goal_time_);
      if (cruise_start_time_ >= 0 && cruise_end_time_ > cruise_start_time_) {
        o.Add("sustained_speed_m_s", (kCruiseTo - kCruiseFrom) / (cruise_end_time_ - cruise_start_time_));
      }
      o.Add("goal_error_m", std::hypot(last_xy_[0] - scenario_.target[0], last_xy_[1] - scenario_.target[1]));
      break;
    }
    case Scenario::Measure::kTurn: o.Add("final_heading_error_deg", heading_error_deg_); break;
    case Scenario::Measure::kReach: o.Add("hand_error_m", hand_error_); break;
    case Scenario::Measure::kGetUp:
      o.Add("stood_up", stand_time_ >= 0);
      if (stand_time_ >= 0) o.Add("time_to_stand_s", stand_time_);
      o.Add("standing_at_end", standing_);
      break;
    case Scenario::Measure::kShuffle: o.Add("single_support_phases", phases_); break;
    case Scenario::Measure::kCreep: {
      const double elapsed = last_time_ - start_time_;
      o.Add("progress_m", Progress())
          .Add("distance_m", std::hypot(last_xy_[0] - start_xy_[0], last_xy_[1] - start_xy_[1]))
          .Add("speed_mm_s", elapsed > 0 ? 1000 * Progress() / elapsed : 0.0);
      break;
    }
    case Scenario::Measure::kNone: break;
  }
  return o;
}

std::string ScenarioObserver::Summary() const {
  char line[256] = "";
  switch (scenario_.measure) {
    case Scenario::Measure::kWalk:
      std::snprintf(line, sizeof(line), "walked %.2f m, %s", std::hypot(last_xy_[0] - start_xy_[0], last_xy_[1] - start_xy_[1]),
                    goal_time_ >= 0 ? ("reached the goal at t=" + std::to_string(goal_time_).substr(0, 5) + " s").c_str()
                                    : "did not reach the goal");
      break;
    case Scenario::Measure::kTurn: std::snprintf(line, sizeof(line), "final heading error %.1f deg", heading_error_deg_); break;
    case Scenario::Measure::kReach: std::snprintf(line, sizeof(line), "final hand error %.3f m", hand_error_); break;
    case Scenario::Measure::kGetUp:
      if (stand_time_ >= 0) {
        std::snprintf(line, sizeof(line), "stood up after %.2f s, %s at the end", stand_time_,
                      standing_ ? "standing" : "down again");
      } else {
        std::snprintf(line, sizeof(line), "did not stand up");
      }
      break;
    case Scenario::Measure::kShuffle: std::snprintf(line, sizeof(line), "%d alternating single-support phases", phases_); break;
    case Scenario::Measure::kCreep:
      std::snprintf(line, sizeof(line), "centre of mass %.3f m toward the target", Progress());
      break;
    case Scenario::Measure::kNone: break;
  }
  return line;
}

void ApplyScenarioPlanner(const Scenario& scenario, IlqgOptions* options) {
  if (scenario.planner.max_substep > 0) options->max_substep = scenario.planner.max_substep;
  if (scenario.planner.fd_stride > 0) options->fd_stride = scenario.planner.fd_stride;
  if (scenario.planner.sweeps > 0) options->sweeps = scenario.planner.sweeps;
  if (scenario.planner.line_search_batch > 0) options->line_search_batch = scenario.planner.line_search_batch;
}

double ScenarioLockstepPlanTime(const Scenario& scenario) {
  const double own = scenario.planner.lockstep_plan_time;
  return own > 0 ? own : ClosedLoopOptions().lockstep_plan_time;
}

}  // namespace hmpc
