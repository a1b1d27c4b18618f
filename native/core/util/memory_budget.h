// Refusing work that cannot fit before it is allocated: an estimate of the bytes a request needs
// against the memory the machine has available, so a too-large bake, texel map or mesh ends with
// a clear message instead of the host process being killed for want of memory (issue: "refuse,
// before allocating, a request that would not fit").
#pragma once

#include <cstddef>
#include <string>

namespace corrode {

// Bytes free for new allocations: MemAvailable of /proc/meminfo (else the free physical pages),
// no more than what the process's cgroup (v2 memory.max) has left, nor than the environment
// variable CORRODE_MEMORY_LIMIT_MIB when it is set; 0 when unknown.
std::size_t available_memory_bytes();

// Throws InvalidInput "<request> needs about N MiB but only M MiB are available: <advice>" when
// `needed` exceeds the available memory (never when the available memory is unknown).
void check_memory_budget(std::size_t needed, const std::string& request, const std::string& advice);

// Estimates, from the peaks measured by the benchmark suite (docs/performance.md) with headroom.
inline constexpr std::size_t kFieldBytesPerVertex = 512;    // fields, tendencies, the seawater graph
inline constexpr std::size_t kFieldBytesPerTriangle = 256;  // connectivity and Embree's BVH
// The atmospheric run at 2048^2 peaks at about 71 B a texel over start-up (59 B once the 1 KB a
// vertex of its 50k-vertex mesh is set apart): the maps (44 B) and what the walk left for them.
inline constexpr std::size_t kAtmosphericBytesPerTexel = 80;
// The seawater maps: 14 channels (56 B), the texel surface (26 B) and the transfer's rows.
inline constexpr std::size_t kSeawaterMapBytesPerTexel = 120;

}  // namespace corrode
