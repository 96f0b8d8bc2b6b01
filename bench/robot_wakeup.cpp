// How late a 400 Hz rate loop wakes on this machine, without the graph: a
// cyclictest-style loop that sleeps to absolute times computed from the
// period (as the graph's periodic executor does), at SCHED_FIFO or not, with
// the graph's SteadyClock::sleep_until or clock_nanosleep(TIMER_ABSTIME),
// optionally next to a busy thread that stands in for the simulator's
// renderer (at SCHED_FIFO 40, as robots/flypi-sim.yaml had it, or at a nice
// value). Counts a miss as the graph does: a whole period lost. What the
// bare loop misses, no change inside the graph can remove.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "aploop/core/stats.hpp"
#include "aploop/robot/clock.hpp"
#include "bench_cli.hpp"

namespace {

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

bool set_fifo(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (err != 0) std::fprintf(stderr, "no SCHED_FIFO %d: %s\n", priority, std::strerror(err));
  return err == 0;
}

void sleep_abs(double t_steady) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(t_steady));
  ts.tv_nsec = static_cast<long>((t_steady - std::floor(t_steady)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

double monotonic() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Wake-up lateness of a periodic rate loop (cyclictest-style)", "robot_wakeup"};
  double rate = 400, seconds = 20;
  int priority = 80, hog_priority = 0, hog_nice = 0;
  bool hog = false;
  std::string sleep = "steady";
  app.add_option("--rate", rate, "Loop rate [Hz]")->capture_default_str();
  app.add_option("--seconds", seconds, "How long")->capture_default_str();
  app.add_option("--priority", priority, "SCHED_FIFO priority of the loop (0: normal)")
      ->capture_default_str();
  app.add_option("--sleep", sleep, "steady (robot::SteadyClock, as the graph) or nanosleep")
      ->check(CLI::IsMember({"steady", "nanosleep"}))
      ->capture_default_str();
  app.add_flag("--hog", hog, "Also run a busy thread (the renderer's stand-in)");
  app.add_option("--hog-priority", hog_priority, "Its SCHED_FIFO priority (0: normal)");
  app.add_option("--hog-nice", hog_nice, "Its nice value (normal scheduler)");
  app.footer(
      "Example: build/bench/robot_wakeup --seconds 30\n"
      "         build/bench/robot_wakeup --seconds 30 --hog --hog-priority 40");
  if (auto code = aploop::bench::parse_command_line(app, argc, argv)) return *code;

  std::printf("load average at start: %s\n", load_average().c_str());
  std::atomic<bool> done{false};
  std::thread busy;
  if (hog) {
    busy = std::thread([&] {
      if (hog_priority > 0)
        set_fifo(hog_priority);
      else if (hog_nice != 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), hog_nice))
        std::fprintf(stderr, "nice %d: %s\n", hog_nice, std::strerror(errno));
      volatile double x = 1;
      while (!done.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  }
  if (priority > 0) set_fifo(priority);

  const double period = 1.0 / rate;
  const std::size_t n = static_cast<std::size_t>(seconds * rate);
  std::vector<double> late;
  late.reserve(n);
  std::vector<double> misses;
  misses.reserve(n);
  aploop::robot::SteadyClock clock;
  std::stop_source never;
  const double t0 = sleep == "steady" ? clock.now() : monotonic();
  double next = t0;
  for (std::size_t k = 0; k < n; ++k) {
    double now = 0;
    if (sleep == "steady") {
      clock.sleep_until(next, never.get_token());
      now = clock.now();
    } else {
      sleep_abs(next);
      now = monotonic();
    }
    late.push_back(now - next);
    next += period;
    if (now >= next + period) {  // the graph's rule: a whole period lost
      misses.push_back(now - t0);
      next = now;
    }
  }
  done = true;
  if (busy.joinable()) busy.join();

  std::printf("rate %.0f Hz, %zu wake-ups, loop %s, sleep %s, hog %s\n", rate, late.size(),
              priority > 0 ? ("SCHED_FIFO " + std::to_string(priority)).c_str() : "normal",
              sleep.c_str(),
              !hog               ? "none"
              : hog_priority > 0 ? ("SCHED_FIFO " + std::to_string(hog_priority)).c_str()
                                 : ("nice " + std::to_string(hog_nice)).c_str());
  const auto over = [&](double s) {
    return std::count_if(late.begin(), late.end(), [s](double l) { return l > s; });
  };
  std::printf("wake-up late p50 %.3f ms, p99 %.3f ms, p99.9 %.3f ms, max %.3f ms\n",
              1e3 * aploop::percentile(late, 50), 1e3 * aploop::percentile(late, 99),
              1e3 * aploop::percentile(late, 99.9),
              1e3 * *std::max_element(late.begin(), late.end()));
  std::printf("late > 0.5 ms: %ld, > 1.25 ms (half a period at 400 Hz): %ld, > 5 ms: %ld\n",
              over(0.0005), over(0.00125), over(0.005));
  std::printf("misses (a whole period lost): %zu", misses.size());
  for (std::size_t i = 0; i < misses.size() && i < 20; ++i)
    std::printf("%s%.3f", i == 0 ? " at " : ", ", misses[i]);
  std::printf("%s\n", misses.size() > 20 ? ", ... s" : misses.empty() ? "" : " s");
  std::printf("load average at end: %s\n", load_average().c_str());
  return 0;
}
