#pragma once
/// The one reader listener of the Fast DDS nodes: it takes every sample the reader holds, one at a
/// time into a reused sample (taking allocates nothing), and hands each valid one to
/// `node.on_sample(sample)` on the transport's thread, or `node.on_sample(sample, writer)` with the
/// writer's instance handle when the node declares that overload. A node that declares
/// `on_writer_left(writer)` hears when a matched writer goes away (a clean exit unmatches at once).
/// A node declares an `on_sample` overload per type it reads and befriends this template.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/types/TypesBase.h>

namespace scara::dds {

template <typename Sample, typename Node>
class TakeListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit TakeListener(Node& node) : node_(node) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if constexpr (requires { node_.on_sample(sample_, info.publication_handle); }) {
        node_.on_sample(sample_, info.publication_handle);
      } else {
        node_.on_sample(sample_);
      }
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* /*reader*/,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    if constexpr (requires { node_.on_writer_left(status.last_publication_handle); }) {
      if (status.current_count_change < 0) node_.on_writer_left(status.last_publication_handle);
    }
  }

 private:
  Node& node_;
  Sample sample_;
};

}  // namespace scara::dds
