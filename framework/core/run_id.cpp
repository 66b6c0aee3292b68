// This process's run id (see run_id.h).
#include "framework/core/run_id.h"

#include <chrono>
#include <ctime>
#include <mutex>
#include <random>

#include <fmt/format.h>

namespace tailor::core {

namespace {
std::mutex& id_mutex() {
  static std::mutex m;
  return m;
}
std::string& id_storage() {
  static std::string id;
  return id;
}
}  // namespace

std::string new_run_id() {
  std::random_device device;
  const std::uint64_t bits = (std::uint64_t{device()} << 32) ^ device();
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  return fmt::format("{:016x}-{}", bits, stamp);
}

const std::string& current_run_id() {
  std::lock_guard lock(id_mutex());
  return id_storage();
}

void set_current_run_id(const std::string& id) {
  std::lock_guard lock(id_mutex());
  id_storage() = id;
}

}  // namespace tailor::core
