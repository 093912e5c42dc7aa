// vpc_stall_probe: whether this machine gives a busy thread its CPU, which a step deadline
// needs (docs/campaigns.md, "The deadline"). One thread spins, reading the monotonic clock and
// its own CPU time; a gap longer than the threshold between two reads is a stall. Where the
// thread's CPU time advanced through the gap as the clock did, the kernel counted the thread as
// running while its code did not run: the virtual CPU was taken away (by the host or the
// firmware), or interrupts were served on its time; no priority inside the machine prevents the
// first. Otherwise the kernel ran another task, which a core of the controller's own or a
// real-time priority prevents.
//
// Usage: vpc_stall_probe [--seconds S] [--threshold MS]
// Spins S seconds in all (10, in (0, 3600]) in windows of 0.2 s, each followed by a 0.2 s pause
// (so that a real-time priority, `chrt -f`, is never throttled), and prints the stalls longer
// than MS milliseconds (1, in (0, 1000]) of each kind. Exit codes: 0, or 2 for a bad command line.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <time.h>

namespace {

constexpr double kWindowS = 0.2;  // spin this long, then pause as long

double seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The number `text` if all of it is one in (0, high].
std::optional<double> parse_in(const std::string& text, double high) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !(v > 0.0 && v <= high)) {
    return std::nullopt;
  }
  return v;
}

// What the spinning saw.
struct Stalls {
  long running = 0;        // gaps through which the thread's CPU time advanced too
  long other_task = 0;     // gaps through which it did not: the kernel ran something else
  double longest_s = 0.0;  // the longest gap of either kind
};

// Spins for `busy_s` in all, counting the gaps longer than `threshold_s`.
Stalls probe(double busy_s, double threshold_s) {
  Stalls s;
  for (double spun = 0.0; spun < busy_s; spun += kWindowS) {
    double wall = seconds(CLOCK_MONOTONIC), cpu = seconds(CLOCK_THREAD_CPUTIME_ID);
    const double end = wall + std::min(kWindowS, busy_s - spun);
    while (wall < end) {
      const double w = seconds(CLOCK_MONOTONIC), c = seconds(CLOCK_THREAD_CPUTIME_ID);
      const double gap = w - wall;
      if (gap > threshold_s) {
        ++(c - cpu >= 0.5 * gap ? s.running : s.other_task);
        s.longest_s = std::max(s.longest_s, gap);
      }
      wall = w;
      cpu = c;
    }
    const timespec pause{0, static_cast<long>(kWindowS * 1e9)};
    nanosleep(&pause, nullptr);
  }
  return s;
}

int fail(const std::string& why) {
  std::fprintf(stderr,
               "vpc_stall_probe: %s (usage: vpc_stall_probe [--seconds S] [--threshold MS])\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double busy_s = 10.0, threshold_ms = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a != "--seconds" && a != "--threshold") return fail("unknown option '" + a + "'");
    if (i + 1 >= argc) return fail(a + " needs a value");
    const std::string v = argv[++i];
    const std::optional<double> x = parse_in(v, a == "--seconds" ? 3600.0 : 1000.0);
    if (!x) {
      return fail(a == "--seconds"
                      ? "--seconds: expected seconds in (0, 3600], got '" + v + "'"
                      : "--threshold: expected milliseconds in (0, 1000], got '" + v + "'");
    }
    (a == "--seconds" ? busy_s : threshold_ms) = *x;
  }
  const Stalls s = probe(busy_s, 1e-3 * threshold_ms);
  std::printf(
      "vpc_stall_probe: %g s spun; %ld stall(s) > %g ms: %ld with the thread's CPU time running "
      "(the virtual CPU taken away), %ld without (another task ran); longest %.2f ms\n",
      busy_s, s.running + s.other_task, threshold_ms, s.running, s.other_task, 1e3 * s.longest_s);
  return 0;
}
