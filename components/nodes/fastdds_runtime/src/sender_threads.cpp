#include "scara/dds/sender_threads.hpp"

#include <unistd.h>

#include <dlfcn.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "scara/dds/realtime.hpp"

namespace scara::dds {
namespace {

std::atomic<int> demoted{0};
std::atomic<int> seen{0};

using CreateThread = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);

// libc's pthread_create, looked up once (a function-local static: thread-safe, and ready even for
// a library constructor that starts a thread). Without it no thread can start at all: say so.
CreateThread libc_pthread_create() {
  static const auto create = reinterpret_cast<CreateThread>(::dlsym(RTLD_NEXT, "pthread_create"));
  if (create == nullptr) {
    static constexpr char kMessage[] = "scara sender_threads: dlsym(RTLD_NEXT, \"pthread_create\") found nothing\n";
    [[maybe_unused]] const auto written = ::write(2, kMessage, sizeof kMessage - 1);
    std::abort();
  }
  return create;
}

// A std::thread starts in libstdc++ (execute_native_thread_routine) with a pointer to its
// polymorphic state as the argument; only then is the argument read, as an object with a vtable.
bool is_flow_controller_thread(void* (*start)(void*), void* argument) {
  Dl_info where{};
  if (argument == nullptr || ::dladdr(reinterpret_cast<void*>(start), &where) == 0 || where.dli_fname == nullptr ||
      std::strstr(where.dli_fname, "libstdc++") == nullptr) {
    return false;
  }
  void* const vtable_pointer = *static_cast<void**>(argument);
  Dl_info vtable{};
  return ::dladdr(vtable_pointer, &vtable) != 0 && vtable.dli_sname != nullptr &&
         std::strncmp(vtable.dli_sname, "_ZTVNSt6thread11_State_impl", 27) == 0 &&
         std::strstr(vtable.dli_sname, "FlowControllerImpl") != nullptr;
}

}  // namespace

int demoted_sender_threads() noexcept { return demoted.load(); }
int seen_sender_threads() noexcept { return seen.load(); }

}  // namespace scara::dds

extern "C" int pthread_create(pthread_t* thread, const pthread_attr_t* attributes, void* (*start)(void*),
                              void* argument) {
  const auto create = scara::dds::libc_pthread_create();
  const bool sender = scara::dds::is_flow_controller_thread(start, argument);
  const int error = create(thread, attributes, start, argument);
  if (error != 0 || !sender) return error;
  ++scara::dds::seen;
  if (const int creator = scara::dds::realtime_priority_of_this_thread(); creator > 0) {
    sched_param low{};
    low.sched_priority = scara::dds::sender_thread_priority(creator);
    if (::pthread_setschedparam(*thread, SCHED_FIFO, &low) == 0) ++scara::dds::demoted;
  }
  return error;
}
