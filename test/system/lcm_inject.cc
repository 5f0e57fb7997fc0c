// hmpc_lcm_inject: publishes bad input into a running LCM system, for the fault tests (test/system/faults.sh).
//   hmpc_lcm_inject garbage       random bytes on every hmpc channel (seeded)
//   hmpc_lcm_inject bad-policy    a policy with a NaN gain and the newest sequence
//   hmpc_lcm_inject bad-state     a robot state with a NaN velocity
//   hmpc_lcm_inject bad-sensors   a humanoid's sensor reading with a NaN acceleration, then one of another robot
//   hmpc_lcm_inject delayed-policy  a good policy that arrives late: planned at time 0, with the newest sequence
//   hmpc_lcm_inject commands      operator commands: unknown cost, unknown term, weight out of range, a good one
//   hmpc_lcm_inject write-log F   an lcm-logger log: 3 states, 1 heartbeat, 1 undecodable control, 1 self-test
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/system/lcm_transport.h"

int main(int argc, char** argv) {
  using namespace hmpc;
  if (argc == 3 && std::string(argv[1]) == "write-log") {
    lcm::LogFile log(argv[2], "w");
    if (!log.good()) return 1;
    int64_t t = 1000000;
    auto write = [&](const std::string& channel, const std::vector<uint8_t>& bytes) {
      lcm::LogEvent e;
      e.timestamp = (t += 1000);
      e.channel = channel;
      e.datalen = static_cast<int32_t>(bytes.size());
      e.data = const_cast<uint8_t*>(bytes.data());
      log.writeEvent(&e);
    };
    for (int i = 0; i < 3; i++) {
      lcmt_robot_state s{};
      s.sequence = i + 1;
      s.time = 0.001 * (i + 1);
      s.nq = 2;
      s.qpos = {0.5, 1.5 + i};
      s.nv = 1;
      s.qvel = {-1};
      std::vector<uint8_t> bytes(s.getEncodedSize());
      s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      write(kStateChannel, bytes);
    }
    lcmt_heartbeat h{};
    h.process = "sim";
    h.status = "ok";
    std::vector<uint8_t> bytes(h.getEncodedSize());
    h.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    write(kHeartbeatChannel, bytes);
    write(kControlChannel, {1, 2, 3, 4, 5});
    write("LCM_SELF_TEST", {'l', 'c', 'm'});
    return 0;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: hmpc_lcm_inject garbage|bad-policy|bad-state|bad-sensors|commands | write-log FILE\n");
    return 2;
  }
  std::string error;
  std::unique_ptr<lcm::LCM> lcm = OpenLcm("", &error);
  if (!lcm) {
    std::fprintf(stderr, "hmpc_lcm_inject: %s\n", error.c_str());
    return 1;
  }
  const std::string what = argv[1];
  if (what == "garbage") {
    std::mt19937 random(5);
    for (const char* channel : {kStateChannel, kControlChannel, kPolicyChannel, kStatusChannel, kCommandChannel,
                                kHeartbeatChannel, kSensorsChannel}) {
      for (int i = 0; i < 5; i++) {
        std::vector<uint8_t> bytes(1 + random() % 300);
        for (uint8_t& b : bytes) b = static_cast<uint8_t>(random());
        lcm->publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
      }
    }
  } else if (what == "bad-policy" || what == "delayed-policy") {
    // A well-formed policy for the humanoid (2 knots, standing reference, zero gains).
    lcmt_policy p{};
    p.knots = 2;
    p.nq = p.plan_nq = 28;
    p.nv = p.plan_nv = 27;
    p.na = 0;
    p.nu = 21;
    p.ndx = 54;
    p.plan_qpos.assign(28, 0.0);
    p.plan_qvel.assign(27, 0.0);
    p.time = {0, 0.1};
    p.qpos_size = 56;
    p.qpos.assign(56, 0.0);
    p.qpos[3] = p.qpos[28 + 3] = 1;  // unit root quaternions
    p.qpos[2] = p.qpos[28 + 2] = 1.25;
    p.qvel_size = 54;
    p.qvel.assign(54, 0.0);
    p.act_size = 0;
    p.ctrl_size = 42;
    p.ctrl.assign(42, 0.0);
    p.feedback_size = 2 * 21 * 54;
    p.feedback.assign(p.feedback_size, 0.0);
    if (what == "bad-policy") {
      p.sequence = int64_t{1} << 62;  // newer than any planner's, so only its NaN can be the reason to refuse it
      p.feedback[7] = std::nan("");
    } else {
      p.sequence = NowMicros();  // the newest, but planned at time 0: it arrives stale
      p.plan_time = 0;
    }
    lcm->publish(kPolicyChannel, &p);
  } else if (what == "bad-state") {
    lcmt_robot_state s;
    s.sequence = 1;
    s.time = 1;
    s.nq = 28;
    s.nv = 27;
    s.na = 0;
    s.qpos.assign(28, 0.0);
    s.qvel.assign(27, 0.0);
    s.qvel[4] = INFINITY;
    lcm->publish(kStateChannel, &s);
  } else if (what == "bad-sensors") {
    // Newer than any reading of a run of under 1000 s; the humanoid's sizes (21 joints, 2 feet).
    lcmt_sensors s{};
    s.sequence = 1;
    s.time = 1000;
    s.quat_size = 4;
    s.imu_orientation = {1, 0, 0, 0};
    s.vector_size = 3;
    s.imu_angular_velocity = {0, 0, 0};
    s.imu_linear_acceleration = {0, NAN, 9.81};
    s.njoint_position = s.njoint_velocity = 21;
    s.joint_position.assign(21, 0.0);
    s.joint_velocity.assign(21, 0.0);
    s.nfoot = 2;
    s.foot_force = {300, 300};
    lcm->publish(kSensorsChannel, &s);
    s.imu_linear_acceleration = {0, 0, 9.81};
    s.nfoot = 1;
    s.foot_force = {300};
    lcm->publish(kSensorsChannel, &s);
  } else if (what == "commands") {
    auto send = [&](int64_t id, int8_t kind, const std::string& cost, const std::string& term, std::vector<double> v) {
      lcmt_operator_command c;
      c.utime = NowMicros();
      c.id = id;
      c.kind = kind;
      c.cost = cost;
      c.term = term;
      c.nvalues = static_cast<int32_t>(v.size());
      c.values = v;
      lcm->publish(kCommandChannel, &c);
    };
    send(101, lcmt_operator_command::SWITCH_COST, "fly", "", {});
    send(102, lcmt_operator_command::SET_WEIGHT, "", "jump_height", {1});
    send(103, lcmt_operator_command::SET_WEIGHT, "", "stand_height", {1e9});
    send(104, lcmt_operator_command::SET_WEIGHT, "", "stand_height", {90});
    send(105, 42, "", "", {});
  } else {
    std::fprintf(stderr, "hmpc_lcm_inject: unknown '%s'\n", what.c_str());
    return 2;
  }
  return 0;
}
