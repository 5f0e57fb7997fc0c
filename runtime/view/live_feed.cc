#include "runtime/view/live_feed.h"

#include <algorithm>

#include "runtime/system/lcm_transport.h"

namespace hmpc {

std::unique_ptr<LiveFeed> LiveFeed::Open(const std::string& url, std::string* error) {
  std::unique_ptr<LiveFeed> feed(new LiveFeed());
  feed->url_ = ResolveLcmUrl(url);
  feed->endpoint_ = LcmEndpoint::Open(nullptr, url, error);
  if (!feed->endpoint_) return nullptr;
  feed->endpoint_->Subscribe(kStateChannel, &LiveFeed::OnState, feed.get());
  feed->endpoint_->Subscribe(kStatusChannel, &LiveFeed::OnStatus, feed.get());
  feed->endpoint_->Subscribe(kPolicyChannel, &LiveFeed::OnPolicy, feed.get());
  feed->endpoint_->Subscribe(kTruthChannel, &LiveFeed::OnTruth, feed.get());
  feed->endpoint_->StartHandling();
  return feed;
}

LiveFeed::~LiveFeed() { endpoint_.reset(); }  // joins the receiving thread

template <typename T>
void LiveFeed::Store(const lcm::ReceiveBuffer* rbuf, T LiveSnapshot::*newest, long LiveSnapshot::*count) {
  T message{};  // generated LCM types leave members unset
  if (!Decode(rbuf, &message)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  latest_.*newest = std::move(message);
  latest_.*count += 1;
}

void LiveFeed::OnState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  Store(rbuf, &LiveSnapshot::state, &LiveSnapshot::states);
}
void LiveFeed::OnStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  Store(rbuf, &LiveSnapshot::status, &LiveSnapshot::statuses);
}
void LiveFeed::OnPolicy(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  Store(rbuf, &LiveSnapshot::policy, &LiveSnapshot::policies);
}

void LiveFeed::OnTruth(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  lcmt_robot_state message{};
  if (!Decode(rbuf, &message)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  truths_[truth_count_++ % truths_.size()] = std::move(message);
  latest_.truths = truth_count_;
}

void LiveFeed::Read(LiveSnapshot* snapshot, bool with_policy) {
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot->state = latest_.state;
  snapshot->status = latest_.status;
  snapshot->states = latest_.states;
  snapshot->statuses = latest_.statuses;
  if (truth_count_ > 0) {
    // The truth of the state's time when it is among the newest, else the newest.
    const size_t newest = (truth_count_ - 1) % truths_.size();
    size_t chosen = newest;
    snapshot->truth_paired = false;
    for (size_t i = 0; i < truths_.size() && i < static_cast<size_t>(truth_count_); i++) {
      if (truths_[i].time == latest_.state.time && truths_[i].nq == latest_.state.nq) {
        chosen = i;
        snapshot->truth_paired = true;
        break;
      }
    }
    snapshot->truth = truths_[chosen];
    snapshot->truths = truth_count_;
  }
  if (with_policy && latest_.policies != snapshot->policies) {
    snapshot->policy = latest_.policy;
    snapshot->policies = latest_.policies;
  }
}

int64_t LiveFeed::Send(lcmt_operator_command command) {
  // Ids from the wall clock, as hmpc op's, and increasing even for two commands in one microsecond.
  const int64_t id = std::max(NowMicros(), last_id_ + 1);
  last_id_ = id;
  command.id = id;
  command.utime = NowMicros();
  command.nvalues = static_cast<int32_t>(command.values.size());
  endpoint_->lcm().publish(kCommandChannel, &command);
  return id;
}

}  // namespace hmpc
