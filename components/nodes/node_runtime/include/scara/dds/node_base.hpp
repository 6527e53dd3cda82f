#pragma once
/// The part every node shares, whatever its vendor: what it was configured with. A node is thin
/// wiring around cores (docs/architecture.md); this is the one place its configuration lives.

#include <utility>

#include "scara/dds/config.hpp"
#include "scara/scenario/scenario.hpp"

namespace scara::dds {

/// Holds, from construction on, the scenario, the deployment's topics and QoS
/// (deploy/dds/topics.yaml) and the node's own options. Not copyable: a node owns DDS entities.
/// Initialised before the node's own members, so they may be built from these.
template <class NodeOptions>
class NodeBase {
 public:
  NodeBase(const NodeBase&) = delete;
  NodeBase& operator=(const NodeBase&) = delete;

 protected:
  NodeBase(const Scenario& scenario, const DdsConfig& config, NodeOptions options)
      : scenario_(scenario), config_(config), options_(std::move(options)) {}
  ~NodeBase() = default;

  Scenario scenario_;
  DdsConfig config_;
  NodeOptions options_;
};

}  // namespace scara::dds
