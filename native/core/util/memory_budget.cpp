#include "core/util/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "core/util/errors.h"

namespace corrode {

namespace {

std::size_t system_available_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : 0;
}

// A number of bytes from a one-line file ("max" or unreadable: none).
std::optional<std::size_t> read_bytes(const char* path) {
  std::ifstream file(path);
  std::string text;
  if (!(file >> text) || text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return static_cast<std::size_t>(std::stoull(text));
}

}  // namespace

std::size_t available_memory_bytes() {
  std::size_t available = system_available_bytes();
  const auto cap = [&](std::size_t limit) { available = available ? std::min(available, limit) : limit; };
  // A container's own limit (cgroup v2), which /proc/meminfo does not show: what is left of it.
  if (const auto max = read_bytes("/sys/fs/cgroup/memory.max")) {
    const std::size_t used = read_bytes("/sys/fs/cgroup/memory.current").value_or(0);
    cap(*max > used ? *max - used : 0);
  }
  // CORRODE_MEMORY_LIMIT_MIB: a farm's per-job share of the machine (or a test's small machine).
  if (const char* limit = std::getenv("CORRODE_MEMORY_LIMIT_MIB")) {
    char* end = nullptr;
    const unsigned long long mib = std::strtoull(limit, &end, 10);
    if (end != limit && *end == '\0' && mib > 0) cap(static_cast<std::size_t>(mib) << 20);
  }
  return available;
}

void check_memory_budget(std::size_t needed, const std::string& request, const std::string& advice) {
  const std::size_t available = available_memory_bytes();
  if (available > 0 && needed > available)
    throw InvalidInput(request + " needs about " + std::to_string(needed >> 20) + " MiB but only " +
                       std::to_string(available >> 20) + " MiB are available: " + advice);
}

}  // namespace corrode
