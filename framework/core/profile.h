// Run profiling: named counters and wall times that the library's hot spots
// add to (kernel calls, cycle traces, cuts, refinement, moves, log writing),
// and, on request, one record per kernel call (its graph size, searches,
// settled nodes, route and seconds) for distributions.
//
// One Profile is active per process at a time (ProfileScope): a run of the CLI
// is one process, so the library's functions need no extra parameter. With no
// profile active, every hook is one atomic load and nothing else. Counters are
// thread-safe; times summed over TBB tasks are CPU-side sums, so a phase run
// on two threads can add up to more than its wall time (the docs say so).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace tailor::core {

/// One call of the across-the-cut kernel.
struct KernelCall {
  std::int64_t nodes = 0;  // nodes of the sliced graph
  std::int32_t cut_points = 0;
  std::int64_t searches = 0;  // shortest-path searches started
  std::int64_t settled = 0;   // nodes settled over all searches
  std::int32_t route = 0;     // pd::FastRoute as an integer (0 for the reference kernel)
  double seconds = 0;
};

class Profile {
 public:
  /// `record_calls`: keep every kernel call (for `--profile`); the counters
  /// are kept either way.
  explicit Profile(bool record_calls = false) : record_calls_(record_calls) {}

  /// Adds `amount` to counter `name` (created at 0).
  void add(std::string_view name, double amount);
  /// Counts a kernel call (kernel_calls, kernel_seconds, kernel_nodes,
  /// kernel_searches, kernel_settled) and records it when asked to.
  void add_kernel_call(const KernelCall& call);

  std::map<std::string, double> counters() const;
  std::vector<KernelCall> kernel_calls() const;
  bool records_calls() const { return record_calls_; }

 private:
  void add_locked(std::string_view name, double amount);  // mutex_ held
  mutable std::mutex mutex_;
  std::map<std::string, double, std::less<>> counters_;
  std::vector<KernelCall> calls_;
  bool record_calls_;
};

/// The active profile, or null.
Profile* active_profile();

/// Makes `profile` the active one for its lifetime (restoring the previous).
class ProfileScope {
 public:
  explicit ProfileScope(Profile* profile);
  ~ProfileScope();
  ProfileScope(const ProfileScope&) = delete;
  ProfileScope& operator=(const ProfileScope&) = delete;

 private:
  Profile* previous_;
};

/// Adds its lifetime to `<name>_seconds` and 1 to `<name>_calls` of the
/// profile active when it was created (nothing when none was).
class ScopedTimer {
 public:
  explicit ScopedTimer(std::string_view name)
      : profile_(active_profile()),
        name_(name),
        start_(profile_ ? Clock::now() : Clock::time_point()) {}
  ~ScopedTimer();
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  Profile* profile_;
  std::string_view name_;
  Clock::time_point start_;
};

/// Adds `amount` to counter `name` of the active profile, if any.
inline void profile_count(std::string_view name, double amount = 1) {
  if (Profile* p = active_profile()) p->add(name, amount);
}

}  // namespace tailor::core
