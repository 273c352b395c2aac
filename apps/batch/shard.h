#pragma once
// One task's share of a batch: task i of n runs the bundles at positions i, i + n, i + 2n, ...
// of the sorted list. The task is named by --shard i/n, or by the scheduler that started it:
// a Slurm job array (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_STEP,
// SLURM_ARRAY_TASK_COUNT) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with the job's
// completions in COPVK_SHARD_COUNT, which the manifest sets); else it is the only task.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace copvk::batch {

struct Shard {
  std::size_t index = 0, count = 1;
  std::string source = "single task";  // where it came from, for the log
};

// "i/n" with 0 <= i < n. Throws copvk::Error (InvalidInput) naming --shard otherwise.
Shard parse_shard(const std::string& text);

// From the scheduler's variables; `getenv` returns a variable's value or nullopt.
Shard shard_from_environment(
    const std::function<std::optional<std::string>(const std::string&)>& getenv);

// The positions in a sorted list of `size` that the shard runs.
std::vector<std::size_t> shard_positions(const Shard& shard, std::size_t size);

}  // namespace copvk::batch
