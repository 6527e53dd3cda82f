// Fast DDS's flow-controller sender threads start below their real-time creator
// (scara/dds/sender_threads.hpp, docs/dds.md "Sender threads below the loop"). A real participant
// on its own domain (220, loopback profiles), created from a SCHED_FIFO thread and from a
// SCHED_OTHER one; the scheduling of every thread of this process is read back from /proc.
#include <dirent.h>
#include <pthread.h>
#include <sched.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "scara/dds/config.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/sender_threads.hpp"

namespace scara::dds {
namespace {

constexpr int kDomain = 220;
constexpr int kCreatorPriority = 20;

struct ThreadScheduling {
  int tid = 0;
  int policy = -1;
  int priority = -1;
};

// Fields 40 (rt_priority) and 41 (policy) of /proc/self/task/TID/stat, for every thread.
std::vector<ThreadScheduling> threads_of_this_process() {
  std::vector<ThreadScheduling> result;
  DIR* tasks = ::opendir("/proc/self/task");
  if (tasks == nullptr) return result;
  while (const dirent* entry = ::readdir(tasks)) {
    if (entry->d_name[0] == '.') continue;
    std::ifstream stat(std::string("/proc/self/task/") + entry->d_name + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));  // field 3 onwards
    std::vector<std::string> f{std::istream_iterator<std::string>(fields), std::istream_iterator<std::string>()};
    if (f.size() < 39) continue;
    result.push_back({std::atoi(entry->d_name), std::atoi(f[41 - 3].c_str()), std::atoi(f[40 - 3].c_str())});
  }
  ::closedir(tasks);
  return result;
}

DdsConfig loopback_config() {
  ::setenv(kProfilesEnvironment, SCARA_SOURCE_DIR "/deploy/dds/fastdds_profiles.xml", 1);
  return load_dds_config(SCARA_SOURCE_DIR "/deploy/dds/topics.yaml");
}

TEST(SenderThreads, AParticipantCreatedUnderFifoHasItsSenderThreadsOneBelowAndTheRestAtItsPriority) {
  const DdsConfig config = loopback_config();
  const int demoted_before = demoted_sender_threads();
  const int seen_before = seen_sender_threads();
  bool fifo = false;
  std::vector<ThreadScheduling> threads;
  std::thread creator([&] {
    sched_param parameter{};
    parameter.sched_priority = kCreatorPriority;
    fifo = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &parameter) == 0;
    if (!fifo) return;
    Participant participant(config, kDomain, "sender_threads_test");
    threads = threads_of_this_process();
  });
  creator.join();
  ASSERT_TRUE(fifo) << "SCHED_FIFO refused: this test needs root or CAP_SYS_NICE, as CI and the realtime tests have";
  const int demoted = demoted_sender_threads() - demoted_before;
  EXPECT_GE(demoted, 1) << "Fast DDS 2.9.1 starts at least one flow-controller thread per participant";
  EXPECT_EQ(seen_sender_threads() - seen_before, demoted) << "every sender thread of a FIFO creator is moved";
  int below = 0, at_creator = 0;
  for (const auto& t : threads) {
    if (t.policy == SCHED_FIFO && t.priority == sender_thread_priority(kCreatorPriority)) ++below;
    if (t.policy == SCHED_FIFO && t.priority == kCreatorPriority) ++at_creator;
  }
  EXPECT_EQ(below, demoted) << "the threads at FIFO 19 are exactly the sender threads";
  EXPECT_EQ(sender_thread_priority(kCreatorPriority), kCreatorPriority - 1);
  EXPECT_EQ(sender_thread_priority(1), 1);
  EXPECT_GE(at_creator, 3) << "the creator and the participant's other threads (receive, events) keep its priority";
}

TEST(SenderThreads, AParticipantCreatedUnderSchedOtherKeepsEveryThreadAsItIs) {
  const DdsConfig config = loopback_config();
  const int demoted_before = demoted_sender_threads();
  const int seen_before = seen_sender_threads();
  std::vector<ThreadScheduling> threads;
  std::thread creator([&] {
    Participant participant(config, kDomain, "sender_threads_test");
    threads = threads_of_this_process();
  });
  creator.join();
  EXPECT_GE(seen_sender_threads() - seen_before, 1);
  EXPECT_EQ(demoted_sender_threads(), demoted_before);
  for (const auto& t : threads) {
    EXPECT_FALSE(t.policy == SCHED_FIFO && t.priority == sender_thread_priority(kCreatorPriority)) << "thread " << t.tid;
  }
}

}  // namespace
}  // namespace scara::dds
