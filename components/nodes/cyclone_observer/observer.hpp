#pragma once
// scara_cyclone_observer: a Cyclone DDS participant that reads every topic the Fast DDS loop
// publishes (state, reference, command, controller status, metrics, monitor status) and checks
// what arrives (and, where the IDL has issue 4's hot-swap topics, promotion requests and the
// plant's arbitration status, listed in the summary):
//   values     every double finite, magnitudes below --max-abs, sim_time_s = seq T (state,
//              reference), state_seq T (command) or rows_recorded T (monitor status), send_time_ns positive and non-decreasing per
//              writer, controller id among the accepted ones, status/metrics enums in range;
//   sequence   per writer (a topic may have several: two controllers during a swap), seq must
//              go up by exactly one from the first sample seen: a jump is a gap (counted as the
//              number of missing samples), a repeat or a step back is out of order. Metrics carry
//              the period count in seq, not a counter, and are exempt. A state whose seq repeats
//              the newest is the lockstep plant's re-send (loop::LockstepResend), counted in
//              `repeats`, not a problem.
// At the end (stop signal, or --exit-after-final seconds after the plant's final Metrics) it writes
// a JSON summary (schema in docs/interop.md) that the interop tests read.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cyclone_dds.hpp"
#include "scara/dds/config.hpp"
#include "scara_msgs.h"

namespace scara::cyclone_observer {

struct Options {
  int domain = 0;
  double period_s = 0.0;     // > 0: check sim_time_s against seq T
  double max_abs = 1e6;      // plausibility bound on every position, velocity, torque
  std::size_t max_problems = 20;  // problems listed verbatim in the summary (all are counted)
};

struct StreamStats {
  std::uint64_t samples = 0;
  std::int64_t first_seq = -1, last_seq = -1;
  std::uint64_t gaps = 0;          // samples missing between consecutive seqs
  std::uint64_t out_of_order = 0;  // repeated or decreasing seq (but a state's re-send, below)
  std::uint64_t repeats = 0;       // state only: the newest seq again, the lockstep plant's re-send
  std::uint64_t non_finite = 0;
  std::uint64_t implausible = 0;
  std::int64_t last_send_ns = 0;
  // Commands only.
  std::int64_t first_state_seq = -1, last_state_seq = -1;
  std::vector<std::int32_t> controller_ids;
};

class Observer {
 public:
  Observer(const dds::DdsConfig& config, const cyclone::QosProfiles& profiles, Options options);  // throws
  ~Observer();
  Observer(const Observer&) = delete;
  Observer& operator=(const Observer&) = delete;

  // Creates the state reader once the plant's writers are known here (the metrics reader has
  // matched), or after timeout_s. False: created on the timeout.
  bool subscribe_to_state(double timeout_s);
  bool final_seen() const;
  nlohmann::json summary() const;

 private:
  void add_final_locked(nlohmann::json& out) const;  // summary(): the final Metrics part
  dds_entity_t metrics_reader_ = 0;
  dds_entity_t state_topic_ = 0;
  cyclone::EndpointQos state_qos_;
  template <typename Sample>
  static void available(dds_entity_t reader, void* self);

  void on_sample(const scara_msg_JointState& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_JointReference& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_TorqueCommand& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_ControllerStatus& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_Metrics& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_MonitorStatus& s, dds_instance_handle_t writer);
#ifdef SCARA_HAVE_ARBITRATION
  void on_sample(const scara_msg_PromotionRequest& s, dds_instance_handle_t writer);
  void on_sample(const scara_msg_ArbitrationStatus& s, dds_instance_handle_t writer);
  nlohmann::json arbitration_ = nlohmann::json::array();  // every ArbitrationStatus, in arrival order
  nlohmann::json promotions_ = nlohmann::json::array();   // every PromotionRequest
#endif

  StreamStats& stream_locked(const std::string& topic, dds_instance_handle_t writer);
  void sequence_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq);
  void send_time_locked(StreamStats& stream, const std::string& topic, std::int64_t send_ns, std::uint64_t seq);
  void problem_locked(StreamStats& stream, bool non_finite, const std::string& text);
  void values_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq, const double* values,
                     std::size_t count, const char* field);
  void sim_time_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq, double sim_time_s,
                       std::uint64_t period);

  dds::DdsConfig config_;
  Options options_;

  mutable std::mutex mutex_;
  // topic -> writer (Cyclone's publication handle) -> stats, in order of first sample.
  std::map<std::string, std::map<dds_instance_handle_t, StreamStats>> streams_;
  std::map<std::string, std::vector<dds_instance_handle_t>> writer_order_;
  std::vector<bool> answered_;  // by state_seq: some accepted controller answered it
  std::uint64_t problems_total_ = 0;
  std::vector<std::string> problems_;
  std::optional<scara_msg_Metrics> final_;
  std::optional<scara_msg_ControllerStatus> last_status_;

  std::unique_ptr<cyclone::Participant> participant_;
};

}  // namespace scara::cyclone_observer
