// The monitor's run-time decoding: fingerprints computed from the .lcm files equal lcm-gen's getHash() for every
// type; the generic decoder reads every field of our messages as the generated code wrote them; malformed bytes
// are undecodable with a reason, never a crash.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "hmpc/lcmt_control.hpp"
#include "hmpc/lcmt_estimator_status.hpp"
#include "hmpc/lcmt_heartbeat.hpp"
#include "hmpc/lcmt_operator_command.hpp"
#include "hmpc/lcmt_planner_status.hpp"
#include "hmpc/lcmt_policy.hpp"
#include "hmpc/lcmt_robot_state.hpp"
#include "hmpc/lcmt_sensors.hpp"
#include "runtime/spy/channel_stats.h"
#include "runtime/spy/estimate_comparison.h"
#include "runtime/spy/generic_decoder.h"
#include "runtime/spy/lcm_schema.h"

namespace hmpc {
namespace {

LcmSchema OurTypes() {
  LcmSchema schema;
  std::string error;
  INFO(error);
  REQUIRE(schema.Load(HMPC_LCMTYPES_DIR, &error));
  return schema;
}

template <typename T>
std::vector<uint8_t> Encode(const T& msg) {
  std::vector<uint8_t> bytes(msg.getEncodedSize());
  REQUIRE(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  return bytes;
}

const DecodedField& Field(const DecodedMessage& m, const std::string& path) {
  for (const DecodedField& f : m.fields) {
    if (f.path == path) return f;
  }
  FAIL("no field " << path);
  throw std::logic_error("unreachable");
}

TEST_CASE("spy: rate, jitter and bandwidth are over the recent window, totals over the session", "[spy]") {
  ChannelStats s(2.0);
  int64_t t = 0;
  // 10 Hz for 5 s, then 100 Hz for 3 s, 100-byte messages.
  for (int i = 0; i < 50; i++, t += 100000) s.Add(t, 100, true, "hmpc.lcmt_robot_state", "");
  for (int i = 0; i < 300; i++, t += 10000) s.Add(t, 100, true, "hmpc.lcmt_robot_state", "");
  const int64_t last = t - 10000;
  ChannelStats::Recent r = s.Over(last);
  CHECK(s.count() == 350);
  CHECK(s.type() == "hmpc.lcmt_robot_state");
  CHECK(r.messages == 201);  // 2 s at 100 Hz, both ends in
  CHECK(r.rate_hz == Approx(100).epsilon(1e-9));
  CHECK(r.jitter_ms == Approx(0).margin(1e-6));
  CHECK(r.bandwidth_bytes_s == Approx(100 * 100).epsilon(1e-9));
  // Silent for longer than the window: nothing recent, the totals stay.
  r = s.Over(last + 2500000);
  CHECK(r.messages == 0);
  CHECK(r.rate_hz == 0);
  CHECK(s.count() == 350);
  // Irregular arrivals: intervals of 10 and 30 ms alternate (mean 20, standard deviation 10).
  ChannelStats irregular(10.0);
  int64_t u = 0;
  for (int i = 0; i < 101; i++) {
    irregular.Add(u, 10, i % 7 != 0, "t", "bad");
    u += i % 2 ? 30000 : 10000;
  }
  r = irregular.Over(u);
  CHECK(r.rate_hz == Approx(50).epsilon(1e-9));
  CHECK(r.jitter_ms == Approx(10).epsilon(1e-9));
  CHECK(irregular.undecodable() == 15);
  CHECK(irregular.last_error() == "bad");
}

}  // namespace

TEST_CASE("spy: fingerprints from the .lcm files equal lcm-gen's getHash for every type", "[spy]") {
  const LcmSchema schema = OurTypes();
  CHECK(schema.structs().size() == 8);
  CHECK(schema.Fingerprint("hmpc.lcmt_robot_state") == lcmt_robot_state::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_control") == lcmt_control::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_policy") == lcmt_policy::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_planner_status") == lcmt_planner_status::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_operator_command") == lcmt_operator_command::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_heartbeat") == lcmt_heartbeat::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_sensors") == lcmt_sensors::getHash());
  CHECK(schema.Fingerprint("hmpc.lcmt_estimator_status") == lcmt_estimator_status::getHash());

  // Nested types: a struct's fingerprint depends on its members' types (lcm-gen's _computeHash).
  LcmSchema nested;
  std::string error;
  REQUIRE(nested.Parse("nested.lcm",
                       "package demo;\nstruct point_t { double x; double y; }\n"
                       "struct path_t { int32_t n; point_t points[n]; /* a comment */ string name; }\n",
                       &error));
  CHECK(nested.Fingerprint("demo.path_t") != 0);
  CHECK(nested.Fingerprint("demo.path_t") != nested.Fingerprint("demo.point_t"));
  CHECK_FALSE(nested.Parse("bad.lcm", "struct x { int32_t a }", &error));
  CHECK(error.find("bad.lcm:1: expected ';' after member a") != std::string::npos);
}

TEST_CASE("spy: the generic decoder reads every field as the generated code wrote it", "[spy]") {
  const LcmSchema schema = OurTypes();
  lcmt_planner_status s{};
  s.utime = 123456789;
  s.plan_time = 1.25;
  s.policy_sequence = -4;
  s.paused = true;
  s.active_cost = "stand \"upright\"";
  s.cost = 0.1;
  s.nterms = 2;
  s.term_name = {"a", "b"};
  s.term_weight = {50, 0.5};
  s.term_cost = {1e-9, -2};
  s.switch_count = 3;
  s.command_accepted = false;
  s.command_message = "unknown cost 'fly'";
  const std::vector<uint8_t> bytes = Encode(s);
  DecodedMessage m;
  std::string why;
  REQUIRE(DecodeMessage(schema, bytes.data(), bytes.size(), &m, &why));
  CHECK(m.type->full_name() == "hmpc.lcmt_planner_status");
  CHECK(Field(m, "utime").values[0] == "123456789");
  CHECK(Field(m, "plan_time").values[0] == "1.25");
  CHECK(Field(m, "policy_sequence").values[0] == "-4");
  CHECK(Field(m, "paused").values[0] == "true");
  CHECK(Field(m, "active_cost").values[0] == "\"stand \\\"upright\\\"\"");
  CHECK(Field(m, "term_name").values == std::vector<std::string>{"\"a\"", "\"b\""});
  CHECK(Field(m, "term_weight").values == std::vector<std::string>{"50", "0.5"});
  CHECK(Field(m, "term_cost").values == std::vector<std::string>{"1e-09", "-2"});
  CHECK(FormatMessageJson(m).find("\"term_weight\":[50,0.5]") != std::string::npos);
  CHECK(FormatMessageText(m).find("  switch_count = 3\n") != std::string::npos);

  lcmt_robot_state r{};
  r.nq = 3;
  r.qpos = {0.1, -0.2, 3};
  r.nv = 2;
  r.qvel = {NAN, 1};
  r.na = 1;
  r.act = {9.81};
  const std::vector<uint8_t> state = Encode(r);
  REQUIRE(DecodeMessage(schema, state.data(), state.size(), &m, &why));
  CHECK(Field(m, "qpos").values == std::vector<std::string>{"0.1", "-0.2", "3"});
  CHECK(Field(m, "qvel").values[0] == "nan");
  CHECK(Field(m, "act").values[0] == "9.81");
  CHECK(FormatMessageJson(m).find("\"qvel\":[null,1]") != std::string::npos);
}

TEST_CASE("spy: malformed bytes are undecodable with a reason, never a crash", "[spy]") {
  const LcmSchema schema = OurTypes();
  lcmt_heartbeat h{};
  h.process = "plan";
  h.status = "ok";
  const std::vector<uint8_t> good = Encode(h);
  DecodedMessage m;
  std::string why;
  REQUIRE(DecodeMessage(schema, good.data(), good.size(), &m, &why));

  std::vector<uint8_t> longer = good;
  longer.push_back(0);
  CHECK_FALSE(DecodeMessage(schema, longer.data(), longer.size(), &m, &why));
  CHECK(why.find("1 bytes left over") != std::string::npos);
  CHECK_FALSE(DecodeMessage(schema, good.data(), good.size() - 1, &m, &why));
  CHECK(why.find("ends early") != std::string::npos);
  CHECK_FALSE(DecodeMessage(schema, good.data(), 3, &m, &why));
  std::vector<uint8_t> unknown = good;
  unknown[0] ^= 0xff;
  CHECK_FALSE(DecodeMessage(schema, unknown.data(), unknown.size(), &m, &why));
  CHECK(why.find("unknown fingerprint") != std::string::npos);

  // A huge array size is refused before anything is allocated.
  lcmt_control c{};
  c.nu = 2;
  c.ctrl = {1, 2};
  std::vector<uint8_t> control = Encode(c);
  const size_t nu_at = 8 + 8 + 8 + 8 + 8 + 1;  // fingerprint, utime, state_time, state_sequence, policy_sequence, mode
  control[nu_at] = 0x7f;
  CHECK_FALSE(DecodeMessage(schema, control.data(), control.size(), &m, &why));
  CHECK(why.find("larger than the message") != std::string::npos);

  // Random mutations of valid messages of every type: each decodes or is refused.
  std::mt19937 random(11);
  lcmt_policy p{};  // value-initialized: generated LCM types leave their members uninitialized otherwise
  p.knots = 2;
  p.time = {0, 1};
  p.qpos_size = 2;
  p.qpos = {1, 2};
  lcmt_planner_status status{};
  status.nterms = 1;
  status.term_name = {"t"};
  status.term_weight = {1};
  status.term_cost = {2};
  lcmt_operator_command command{};
  command.nvalues = 1;
  command.values = {3};
  const std::vector<std::vector<uint8_t>> seeds = {good, Encode(c), Encode(p), Encode(status), Encode(command)};
  int refused = 0;
  for (int i = 0; i < 5000; i++) {
    std::vector<uint8_t> bytes = seeds[i % seeds.size()];
    const int flips = 1 + static_cast<int>(random() % 4);
    for (int k = 0; k < flips; k++) bytes[8 + random() % (bytes.size() - 8)] = static_cast<uint8_t>(random());
    if (random() % 4 == 0) bytes.resize(random() % bytes.size());
    refused += !DecodeMessage(schema, bytes.data(), bytes.size(), &m, &why);
  }
  CHECK(refused > 0);
}

}  // namespace hmpc

namespace hmpc {
namespace {

lcmt_robot_state RootState(int64_t sequence, double x, double vx) {
  lcmt_robot_state s{};
  s.sequence = sequence;
  s.nq = 7;
  s.nv = 6;
  s.na = 0;
  s.qpos = {x, 0, 1.3, 1, 0, 0, 0};
  s.qvel = {vx, 0, 0, 0, 0, 0};
  return s;
}

}  // namespace

TEST_CASE("spy: the estimate beside the truth, paired by sequence, over the window", "[spy]") {
  EstimateComparison comparison(2);
  CHECK(comparison.Line(0).empty());
  // Three truths and two estimates of them (0.1 m/s and 0.3 m/s off, 2 cm and 1 cm off); one estimate alone.
  comparison.Add(RootState(1, 0.00, 1.0), true, 1000000);
  comparison.Add(RootState(1, 0.02, 1.1), false, 1000100);
  comparison.Add(RootState(2, 0.00, 1.0), true, 1001000);
  comparison.Add(RootState(3, 0.00, 1.0), true, 1002000);
  comparison.Add(RootState(3, 0.01, 0.7), false, 1002100);
  comparison.Add(RootState(9, 0.50, 9.0), false, 1003000);
  const EstimateComparison::Figures f = comparison.Over(1003000);
  CHECK(f.pairs == 2);
  CHECK(f.velocity_rms == Approx(std::sqrt((0.01 + 0.09) / 2)));
  CHECK(f.position_max == Approx(0.02));
  CHECK(f.height_rms == 0);
  CHECK(comparison.Line(1003000).find("estimate vs truth (HMPC_STATE against HMPC_TRUTH, last 2 s, 2 pairs): root "
                                      "velocity error 0.224 m/s RMS, position error 2.0 cm max") == 0);
  // 3 s later the pairs have left the window.
  CHECK(comparison.Over(4003000).pairs == 0);
}

}  // namespace hmpc
