// `hmpc bench estimate LOG`: the state estimator of this build on the sensor readings of a log (`hmpc up
// --estimate --log`), measured against the true state the robot logged beside them; and the log's own
// estimates (HMPC_STATE) against the same truth, so that an estimator change is judged on one stream of
// readings, in seconds, without running the planner again.
#include <chrono>
#include <memory>
#include <cstdio>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/cli/commands.h"
#include "runtime/cli/estimator_flags.h"
#include "runtime/cli/process_model.h"
#include "runtime/cli/usage_error.h"
#include "runtime/estimation/contact_slide_meter.h"
#include "runtime/estimation/estimation_report.h"
#include "runtime/lcm/sensor_message.h"
#include "runtime/lcm/state_message.h"
#include "runtime/model/model_search_path.h"
#include "runtime/system/lcm_transport.h"
#include "runtime/util/json_writer.h"
#include "runtime/util/statistics.h"

namespace hmpc {
namespace {

// The newest estimates by the sequence of the reading they answer, until the truth of that reading comes.
class EstimateRing {
 public:
  struct Entry {
    int64_t sequence = -1;
    bool confident = false, held = false;
    int contacts = 0;
    const char* fault = "";
    State state;
  };
  static constexpr int kSize = 64;
  void Allocate(const mjModel* m) {
    for (Entry& e : entries_) e.state.Allocate(m);
  }
  Entry* Put(int64_t sequence) {
    Entry& e = entries_[static_cast<size_t>(sequence % kSize)];
    e.sequence = sequence;
    return &e;
  }
  const Entry* Find(int64_t sequence) const {
    const Entry& e = entries_[static_cast<size_t>(sequence % kSize)];
    return e.sequence == sequence ? &e : nullptr;
  }

 private:
  Entry entries_[kSize];
};

}  // namespace

int BenchEstimateCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "bench estimate");
  std::string log_path, model_file = kDefaultRobotModel;
  EstimatorFlagValues flags;
  bool json = false;
  std::string trace_path;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--json") {
      json = true;
    } else if (a == "--model") {
      model_file = cursor.Value(a);
    } else if (a == "--trace") {
      trace_path = cursor.Value(a);
    } else if (flags.ParseModel(a, cursor)) {  // silence means nothing in a log
      continue;
    } else if (log_path.empty() && !a.empty() && a[0] != '-') {
      log_path = a;
    } else {
      std::vector<std::string> valid = {"LOG", "--json", "--model", "--trace"};
      const std::vector<std::string> estimator = EstimatorModelFlags();
      valid.insert(valid.end(), estimator.begin(), estimator.end());
      cursor.Unknown(a, valid);
    }
  }
  if (log_path.empty()) {
    throw UsageError("bench estimate: usage: hmpc bench estimate LOG [--json] [--trace FILE.csv] [--model FILE] "
                     "[--calibration-seconds S] [--contact-velocity-noise M] (LOG: from hmpc up --estimate --log)");
  }
  // Every estimate of this build's estimator beside its truth, a row each (the root's position and velocity).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  if (!trace_path.empty()) {
    trace.reset(std::fopen(trace_path.c_str(), "w"));
    if (!trace) {
      std::fprintf(stderr, "hmpc bench estimate: error: cannot write the trace '%s'\n", trace_path.c_str());
      return 1;
    }
    std::fprintf(trace.get(), "time,held,confident,contacts,x,y,z,vx,vy,vz,true_x,true_y,true_z,true_vx,true_vy,"
                 "true_vz,fault\n");
  }
  std::string path;
  UniqueModel model = LoadProcessModel("bench estimate", model_file, &path);
  if (!model) return 1;
  const mjModel* m = model.get();
  const SensorSpec sensors = SensorsOfRobot(model_file);
  StateEstimator estimator(m, sensors, flags.options);
  if (!estimator.ok()) {
    std::fprintf(stderr, "hmpc bench estimate: error: %s\n", estimator.why().c_str());
    return 1;
  }

  // The robot's start mark (where a real robot is put down) is where its truth first has it: the log's first
  // true state.
  lcmt_robot_state truth_msg{};  // generated LCM types leave members unset
  lcmt_sensors sensor_msg{};     // generated LCM types leave members unset
  State truth;
  truth.Allocate(m);
  std::string why;
  {
    lcm::LogFile log(log_path, "r");
    if (!log.good()) {
      std::fprintf(stderr, "hmpc bench estimate: error: cannot read the log '%s'\n", log_path.c_str());
      return 1;
    }
    bool found = false;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
      if (e->channel != kTruthChannel || truth_msg.decode(e->data, 0, e->datalen) != e->datalen) continue;
      if (!StateFromMessage(truth_msg, m, &truth, &why)) {
        std::fprintf(stderr, "hmpc bench estimate: error: %s: a true state (HMPC_TRUTH) not of this robot: %s\n",
                     log_path.c_str(), why.c_str());
        return 1;
      }
      found = true;
      break;
    }
    if (!found) {
      std::fprintf(stderr, "hmpc bench estimate: error: %s has no true state (HMPC_TRUTH): record one of hmpc up "
                   "--estimate --log\n", log_path.c_str());
      return 1;
    }
    estimator.SetStartMark(truth.qpos[0], truth.qpos[1]);
  }

  lcm::LogFile log(log_path, "r");
  EstimateRing replayed;
  replayed.Allocate(m);
  EstimateErrorMeter replayed_meter, logged_meter;
  // What the contacts the estimator believed still truly moved: measured on a truth that follows the reading
  // the estimator took last (a truth logged before its reading, or after a later one, breaks the sum).
  ContactSlideMeter slide(m);
  int64_t last_taken = -1;
  SensorReading reading;
  lcmt_robot_state logged_msg{};  // generated LCM types leave members unset
  long sensor_messages = 0, held = 0, undecodable = 0, truths = 0, logged_states = 0;
  std::vector<double> update_us;
  int64_t first_free = -1;
  const int feet = static_cast<int>(sensors.feet.size());
  // The log's own estimates beside their truths, each pair measured when its second message comes (a state
  // and its reading's truth come from two processes, in either order).
  EstimateRing truths_ring, states_ring;
  truths_ring.Allocate(m);
  states_ring.Allocate(m);
  const auto pair_logged = [&](bool is_truth, const lcmt_robot_state& msg) {
    if (first_free < 0 || msg.sequence < first_free) return;
    EstimateRing::Entry* entry = (is_truth ? truths_ring : states_ring).Put(msg.sequence);
    if (!StateFromMessage(msg, m, &entry->state, &why)) {
      entry->sequence = -1;
      return;
    }
    const EstimateRing::Entry* other = (is_truth ? states_ring : truths_ring).Find(msg.sequence);
    if (other == nullptr) return;
    const State& estimate = is_truth ? other->state : entry->state;
    const State& true_state = is_truth ? entry->state : other->state;
    logged_meter.Add(estimate.qpos.data(), estimate.qvel.data(), true_state.qpos.data(), true_state.qvel.data(),
                     true_state.time, true);
  };
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == kSensorsChannel) {
      if (sensor_msg.decode(e->data, 0, e->datalen) != e->datalen ||
          !SensorReadingFromMessage(sensor_msg, m->nq - 7, m->nv - 6, feet, &reading, &why)) {
        undecodable++;
        continue;
      }
      sensor_messages++;
      held += sensor_msg.held;
      if (!sensor_msg.held && first_free < 0) first_free = sensor_msg.sequence;
      const auto start = std::chrono::steady_clock::now();
      const bool taken = estimator.Update(reading);
      update_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
      if (!taken || !estimator.status().calibrated) continue;
      last_taken = sensor_msg.sequence;
      EstimateRing::Entry* entry = replayed.Put(sensor_msg.sequence);
      const EstimateStatus& status = estimator.status();
      entry->confident = status.confident;
      entry->held = sensor_msg.held;
      entry->contacts = status.contacts;
      entry->fault = status.fault_time == reading.time ? status.fault : "";
      estimator.Estimate(&entry->state);
    } else if (e->channel == kStateChannel) {
      if (logged_msg.decode(e->data, 0, e->datalen) != e->datalen) {
        undecodable++;
        continue;
      }
      logged_states++;
      pair_logged(false, logged_msg);
    } else if (e->channel == kTruthChannel) {
      if (truth_msg.decode(e->data, 0, e->datalen) != e->datalen || !StateFromMessage(truth_msg, m, &truth, &why)) {
        undecodable++;
        continue;
      }
      truths++;
      pair_logged(true, truth_msg);
      const EstimateRing::Entry* entry = replayed.Find(truth_msg.sequence);
      if (entry == nullptr) continue;
      const State& s = entry->state;
      if (trace) {
        std::fprintf(trace.get(), "%.4f,%d,%d,%d", truth.time, entry->held, entry->confident, entry->contacts);
        for (const double* v : {s.qpos.data(), s.qvel.data(), static_cast<const State&>(truth).qpos.data(),
                                static_cast<const State&>(truth).qvel.data()}) {
          std::fprintf(trace.get(), ",%.6f,%.6f,%.6f", v[0], v[1], v[2]);
        }
        std::fprintf(trace.get(), ",%s\n", entry->fault);
      }
      // The harness's readings are not measured, as in hmpc run.
      if (!entry->held) {
        replayed_meter.Add(s.qpos.data(), s.qvel.data(), truth.qpos.data(), truth.qvel.data(), truth.time,
                           entry->confident);
      }
      if (!entry->held && truth_msg.sequence == last_taken) {
        slide.Add(m, estimator, truth.qpos.data());
      } else {
        slide.Break();
      }
    }
  }
  EstimationReport replayed_report, logged_report;
  replayed_meter.Fill(&replayed_report);
  slide.Fill(&replayed_report);
  logged_meter.Fill(&logged_report);
  replayed_report.status = estimator.status();
  replayed_report.calibrated = estimator.status().calibrated;
  replayed_report.update_median_us = Median(update_us);
  replayed_report.update_p99_us = Quantile(update_us, 0.99);
  logged_report.calibrated = logged_states > 0;
  if (json) {
    JsonObject o;
    o.Add("log", log_path)
        .Add("sensor_readings", static_cast<int>(sensor_messages))
        .Add("held_readings", static_cast<int>(held))
        .Add("true_states", static_cast<int>(truths))
        .Add("logged_estimates", static_cast<int>(logged_states))
        .Add("undecodable", static_cast<int>(undecodable))
        .Add("estimation", EstimationJson(replayed_report))
        .Add("logged_estimation", EstimationJson(logged_report));
    std::printf("%s\n", o.str().c_str());
  } else {
    std::printf("hmpc bench estimate: %s: %ld sensor readings (%ld in the harness), %ld true states, %ld logged "
                "estimates, %ld messages undecodable or of another robot\n", log_path.c_str(), sensor_messages, held,
                truths, logged_states, undecodable);
    std::printf("this build's estimator against the truth: %s\n", DescribeEstimation(replayed_report).c_str());
    std::printf("the log's estimates against the truth: root velocity error %.3f m/s RMS (max %.3f), drift %.1f cm "
                "(%.1f cm per 10 s), %ld paired\n", logged_report.velocity_rms, logged_report.velocity_max,
                100 * logged_report.horizontal_final, 100 * logged_report.drift_per_10s, logged_report.samples);
  }
  if (replayed_report.samples == 0) {
    std::fprintf(stderr, "hmpc bench estimate: error: no estimate after the harness could be set beside its truth "
                 "(the log's robot was never released, or its estimator never calibrated)\n");
    return 1;
  }
  return 0;
}

}  // namespace hmpc
