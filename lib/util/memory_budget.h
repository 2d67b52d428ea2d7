#pragma once
// The one memory budget of a run (docs/DESIGN.md §errors-and-outputs): what one bccvol run may allocate,
// `--max-memory` or, by default, 80% of the smallest of physical memory, the cgroup limit
// (v2 memory.max, v1 memory.limit_in_bytes) and RLIMIT_AS. Every step that allocates in
// proportion to its input checks its planned peak here first, so the refusal comes before
// the allocation and names the cap: "needs 7.5 GiB ..., --max-memory is 3.2 GiB (...)".
#include <cstdint>
#include <string>

namespace bcc {

// The cap in bytes: LibraryOptions::max_memory (util/options.h, the CLI's --max-memory), or
// the default when that is 0.
std::uint64_t memory_budget();
bool memory_budget_is_default();
// 80% of the smallest limit the system reports (8 GiB when it reports none).
std::uint64_t default_memory_budget();

// The smallest memory limit on a cgroup and its ancestors, 0 if none: v2, a line "0::/path"
// in proc_cgroup (/proc/self/cgroup) and memory.max under sys_root/path (/sys/fs/cgroup);
// v1, "N:...memory...:/path" and memory.limit_in_bytes under sys_root/memory/path. In a
// container the path may not exist in its mount namespace (the mount is the cgroup
// itself), so the mount's own file counts too.
std::uint64_t cgroup_memory_limit(const std::string& proc_cgroup, const std::string& sys_root);

// "3.2G", "512M", "2GiB", "100k", "1e9" (bytes); binary units, case-insensitive.
// Throws bcc::UsageError naming the expected form, for anything not finite or below 1 MiB.
std::uint64_t parse_memory_size(const std::string& text);
// "7.5 GiB", "512 MiB", "900 KiB", "12 B".
std::string format_bytes(double bytes);
// "--max-memory is 3.2 GiB" or "--max-memory is 3.2 GiB (the default: 80% of the 4 GiB cgroup limit)".
std::string memory_budget_text();

// Throws bcc::Error "WHAT: needs 7.5 GiB (HOW), --max-memory is ..." when `bytes` (the
// step's planned peak, computed by the caller in floating point so that it cannot wrap)
// exceed the budget, or are not finite.
void require_memory(double bytes, const std::string& what, const std::string& how);

}  // namespace bcc
