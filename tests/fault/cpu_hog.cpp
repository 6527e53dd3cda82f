// scara_cpu_hog --cpu N --ms M --trigger FILE: a SCHED_FIFO 90 busy loop pinned to CPU N for M ms,
// for tests/fault/load_test.cpp's forced schedule slip. It arms first (affinity, FIFO 90, both
// checked: exit 3 naming what it did not get), says "armed" on stdout, waits (sleeping) until FILE
// exists, then spins M ms and exits 0. A small program, not python: an interpreter took seconds
// to start on the loaded test machine, so the spin fell after the run it was meant to stall.
#include <sched.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include <sys/stat.h>

int main(int argc, char** argv) {
  int cpu = -1;
  long ms = -1;
  std::string trigger;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--cpu") cpu = std::atoi(argv[i + 1]);
    else if (key == "--ms") ms = std::atol(argv[i + 1]);
    else if (key == "--trigger") trigger = argv[i + 1];
  }
  if (cpu < 0 || cpu >= CPU_SETSIZE || ms <= 0 || trigger.empty()) {
    std::fprintf(stderr, "usage: scara_cpu_hog --cpu N (>= 0) --ms M (> 0) --trigger FILE\n");
    return 2;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  sched_param parameter{};
  parameter.sched_priority = 90;
  if (sched_setaffinity(0, sizeof set, &set) != 0 || sched_setscheduler(0, SCHED_FIFO, &parameter) != 0) {
    std::fprintf(stderr, "scara_cpu_hog: CPU %d at SCHED_FIFO 90 refused: %s\n", cpu, std::strerror(errno));
    return 3;
  }
  cpu_set_t got;
  CPU_ZERO(&got);
  if (sched_getscheduler(0) != SCHED_FIFO || sched_getaffinity(0, sizeof got, &got) != 0 || !CPU_EQUAL(&got, &set)) {
    std::fprintf(stderr, "scara_cpu_hog: not SCHED_FIFO on CPU %d alone\n", cpu);
    return 3;
  }
  std::printf("armed\n");
  std::fflush(stdout);
  struct stat info{};
  while (stat(trigger.c_str(), &info) != 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
  }
  std::printf("spun %ld ms\n", ms);
  return 0;
}
