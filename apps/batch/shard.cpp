#include "batch/shard.h"

#include <charconv>

#include "copvk/engine/error.h"

namespace copvk::batch {
namespace {

std::optional<std::size_t> whole_number(const std::string& text) {
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::size_t variable(const std::function<std::optional<std::string>(const std::string&)>& getenv,
                     const std::string& name, std::optional<std::size_t> fallback = {}) {
  const auto text = getenv(name);
  if (!text) {
    if (fallback) return *fallback;
    fail_input("batch: " + name + " is not set (expected a whole number)");
  }
  const auto value = whole_number(*text);
  if (!value) fail_input("batch: " + name + "='" + *text + "': expected a whole number");
  return *value;
}

Shard checked(Shard shard, const std::string& what) {
  if (shard.count == 0 || shard.index >= shard.count)
    fail_input("batch: " + what + ": task " + std::to_string(shard.index) + " of " +
               std::to_string(shard.count) + " (expected 0 <= task < tasks)");
  return shard;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto index = whole_number(text.substr(0, slash));
  const auto count =
      slash == std::string::npos ? std::nullopt : whole_number(text.substr(slash + 1));
  if (!index || !count)
    fail_input("--shard '" + text + "': expected i/n, task i (from 0) of n tasks");
  return checked({*index, *count, "--shard " + text}, "--shard " + text);
}

Shard shard_from_environment(
    const std::function<std::optional<std::string>(const std::string&)>& getenv) {
  if (getenv("SLURM_ARRAY_TASK_ID")) {
    const std::size_t id = variable(getenv, "SLURM_ARRAY_TASK_ID"),
                      min = variable(getenv, "SLURM_ARRAY_TASK_MIN", 0),
                      step = variable(getenv, "SLURM_ARRAY_TASK_STEP", 1),
                      count = variable(getenv, "SLURM_ARRAY_TASK_COUNT");
    if (step == 0 || id < min || (id - min) % step != 0)
      fail_input("batch: SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                 " is not in the array from SLURM_ARRAY_TASK_MIN=" + std::to_string(min) +
                 " by SLURM_ARRAY_TASK_STEP=" + std::to_string(step));
    return checked({(id - min) / step, count, "Slurm array task " + std::to_string(id)},
                   "the Slurm job array");
  }
  if (getenv("JOB_COMPLETION_INDEX")) {
    const std::size_t index = variable(getenv, "JOB_COMPLETION_INDEX"),
                      count = variable(getenv, "COPVK_SHARD_COUNT");
    return checked({index, count, "Indexed Job completion " + std::to_string(index)},
                   "the Kubernetes Indexed Job");
  }
  return {};
}

std::vector<std::size_t> shard_positions(const Shard& shard, std::size_t size) {
  std::vector<std::size_t> positions;
  for (std::size_t p = shard.index; p < size; p += shard.count) positions.push_back(p);
  return positions;
}

}  // namespace copvk::batch
