#include "core/bake/bake_budget.h"

#include <unistd.h>

#include <fstream>
#include <string>

#include "core/util/errors.h"

namespace corrode {

std::size_t available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : 0;
}

void check_bake_budget(int width, int height, std::size_t planes) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw InvalidInput("bake resolution must be in [1, 16384] per side, got " + std::to_string(width) + " x " +
                       std::to_string(height));
  const std::size_t texels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t needed = texels * (16 + 4 * planes);
  const std::size_t available = available_memory_bytes();
  if (available > 0 && needed > available)
    throw InvalidInput("a " + std::to_string(width) + " x " + std::to_string(height) + " bake needs about " +
                       std::to_string(needed >> 20) + " MiB but only " + std::to_string(available >> 20) +
                       " MiB are available: choose a lower resolution");
}

}  // namespace corrode
