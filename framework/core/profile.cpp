// Profile counters and the process-wide active profile (see profile.h).
#include "framework/core/profile.h"

#include <string>

namespace tailor::core {

namespace {
std::atomic<Profile*> g_active{nullptr};
}  // namespace

void Profile::add_locked(std::string_view name, double amount) {
  auto it = counters_.find(name);
  if (it == counters_.end()) it = counters_.emplace(std::string(name), 0.0).first;
  it->second += amount;
}

void Profile::add(std::string_view name, double amount) {
  std::lock_guard<std::mutex> lock(mutex_);
  add_locked(name, amount);
}

void Profile::add_kernel_call(const KernelCall& call) {
  std::lock_guard<std::mutex> lock(mutex_);
  add_locked("kernel_calls", 1);
  add_locked("kernel_seconds", call.seconds);
  add_locked("kernel_nodes", static_cast<double>(call.nodes));
  add_locked("kernel_searches", static_cast<double>(call.searches));
  add_locked("kernel_settled", static_cast<double>(call.settled));
  if (record_calls_) calls_.push_back(call);
}

std::map<std::string, double> Profile::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {counters_.begin(), counters_.end()};
}

std::vector<KernelCall> Profile::kernel_calls() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return calls_;
}

Profile* active_profile() { return g_active.load(std::memory_order_relaxed); }

ProfileScope::ProfileScope(Profile* profile) : previous_(g_active.exchange(profile)) {}

ProfileScope::~ProfileScope() { g_active.store(previous_); }

ScopedTimer::~ScopedTimer() {
  if (!profile_) return;
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  std::string base(name_);
  profile_->add(base + "_seconds", s);
  profile_->add(base + "_calls", 1);
}

}  // namespace tailor::core
