#pragma once
// scara_cyclone_controller's node: the Cyclone DDS transport of the controller runner
// (scara/controller/controller_runner.hpp), the same core as the Fast DDS controller node
// (components/nodes/controller/), with the same topics, types and QoS profiles: every JointState k
// is answered with τ_k = update(t_k = k T, state_k, reference_k), with the same faults (--fault),
// join period (--join-at), tracking mode and status cadence. The command is computed and written
// inside the state listener (Cyclone's receive thread), guarded by one mutex shared with the
// reference listener.
//
// Hot swap by plant arbitration (issue 4 as built on the swap branch; docs/interop.md): every
// controller answers every state with its own --id and the plant applies the active id's answers;
// request_promotion() (--promote-after N) asks the plant to make this controller active.
//
// Roles for ownership-based arbitration (the Cyclone side of the EXCLUSIVE-ownership plan of
// docs/dds.md):
//   active   answers every state (like the Fast DDS controller);
//   standby  consumes every state and reference and runs update() on each, so its filters and
//            adaptive weights are those of the active controller at all times (a warm standby).
//            With SHARED ownership on the command topic (today's profile) a standby writes
//            nothing; with EXCLUSIVE ownership it writes at its (lower) ownership strength and the
//            readers keep the stronger writer's samples.
//   promote() turns a standby active: it writes from now on (SHARED), or raises its writer's
//            ownership strength to the promoted strength (EXCLUSIVE); if the newest state it
//            computed has not been answered by it yet, that command is written at once (so a
//            lockstep plant waiting for that period gets its answer).

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cyclone_dds.hpp"
#include "scara/controller/controller_runner.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::cyclone_controller {

enum class Role { kActive, kStandby };

struct Options : ControllerProcessOptions {
  Role role = Role::kActive;
  std::optional<int> ownership_strength;  // default: the command writer profile's
  std::optional<int> promoted_strength;   // EXCLUSIVE ownership: the strength after promote()
};

// Whether this build can ask the plant for promotion (issue 4's arbitration topics in the IDL).
bool promotion_requests_supported() noexcept;

class CycloneControllerNode : public dds::NodeBase<Options> {
 public:
  CycloneControllerNode(const Scenario& scenario, const dds::DdsConfig& config, const cyclone::QosProfiles& profiles,
                        Options options);  // throws
  ~CycloneControllerNode();

  // Waits until the plant and the monitor read our commands, then subscribes to the state.
  bool start();
  // Standby -> active (see above). Returns a line saying what it did. Throws CycloneError if
  // the ownership strength cannot be changed.
  std::string promote();
  void publish_status();
  std::uint64_t commands_sent() const;
  // Issue 4's hot swap by plant arbitration: publishes one PromotionRequest naming this
  // controller's id (the plant makes it active at the next period it can). Throws CycloneError
  // where promotion_requests_supported() is false.
  void request_promotion();
  bool exclusive_ownership() const noexcept { return command_qos_.exclusive; }
  // What this controller did, for --summary (tests read it).
  nlohmann::json summary() const;

 private:
  static void state_available(dds_entity_t reader, void* self);
  static void reference_available(dds_entity_t reader, void* self);

  void on_state(const scara_msg_JointState& state);
  void on_reference(const scara_msg_JointReference& reference);
  void write_locked(const ControllerRunner::Output& out);  // the runner's answers and status
  void write_command_locked(const ControllerAnswer& answer);
  void write_status_locked();

  cyclone::EndpointQos command_qos_;
  cyclone::EndpointQos state_qos_;
  std::unique_ptr<TrackingController> controller_;
  std::int32_t wire_kind_ = 0;  // ControllerStatus.kind (the registry's code for options_.kind)
  double period_s_;

  mutable std::mutex mutex_;  // guards everything below
  ControllerRunner runner_;           // the same core as the Fast DDS node
  ControllerAnswer last_answer_;      // the newest answer computed (promote() writes it if it went unwritten)
  std::int64_t last_written_ = -1;    // newest state whose command this controller wrote
  std::int64_t first_written_ = -1;
  bool writing_ = true;               // false: SHARED-ownership standby (computes, writes nothing)
  bool promoted_ = false;
  std::int64_t promoted_after_state_ = -1;
  std::uint64_t commands_sent_ = 0, status_seq_ = 0;  // commands written (TorqueCommand.seq)
  scara_msg_TorqueCommand command_msg_{};
  scara_msg_ControllerStatus status_msg_{};

  std::unique_ptr<cyclone::Participant> participant_;
  dds_entity_t state_topic_ = 0;
  dds_entity_t state_reader_ = 0;
  dds_entity_t reference_reader_ = 0;
  dds_entity_t command_writer_ = 0;
  dds_entity_t status_writer_ = 0;
  dds_entity_t promotion_writer_ = 0;     // 0 where the IDL has no PromotionRequest
  std::uint64_t promotion_seq_ = 0;
  std::int64_t promotion_requested_after_ = -1;
};

}  // namespace scara::cyclone_controller
