#pragma once
/// The one reader listener of the Fast DDS nodes: it takes every sample the reader holds, one at a
/// time into a reused sample (taking allocates nothing), and hands each valid one to
/// `node.on_sample(sample)` on the transport's thread. A node declares an `on_sample` overload per
/// type it reads and befriends this template.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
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
      if (info.valid_data) node_.on_sample(sample_);
    }
  }

 private:
  Node& node_;
  Sample sample_;
};

}  // namespace scara::dds
