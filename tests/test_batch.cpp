// Which bundles a batch task runs (apps/batch): the sorted, named list and the shard from
// --shard, a Slurm job array or a Kubernetes Indexed Job.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>

#include "batch/bundle_list.h"
#include "batch/shard.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;
using test::error_message;

namespace {

// An environment of the given variables only.
auto env(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    return it == vars.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
}

}  // namespace

TEST_CASE("batch: every bundle goes to exactly one task, whatever the task count", "[batch]") {
  for (std::size_t n = 1; n <= 7; ++n) {
    std::vector<int> runs(11, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t p : batch::shard_positions({i, n}, runs.size())) ++runs.at(p);
    CHECK(std::all_of(runs.begin(), runs.end(), [](int r) { return r == 1; }));
  }
  CHECK(batch::shard_positions({1, 3}, 8) == std::vector<std::size_t>{1, 4, 7});
  CHECK(batch::shard_positions({4, 5}, 3).empty());
}

TEST_CASE("batch: --shard i/n", "[batch]") {
  const auto s = batch::parse_shard("2/5");
  CHECK(s.index == 2);
  CHECK(s.count == 5);
  for (const char* bad : {"5/5", "1", "a/2", "1/0", "-1/3", "1/2/3", "/2", ""})
    CHECK_THAT(error_message([&] { batch::parse_shard(bad); }), Contains("--shard"));
}

TEST_CASE("batch: the task from Slurm's and the kubelet's variables", "[batch]") {
  CHECK(batch::shard_from_environment(env({})).count == 1);
  // sbatch --array=5-9:2 starts tasks 5, 7 and 9.
  const auto slurm = batch::shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "9"},
                                                        {"SLURM_ARRAY_TASK_MIN", "5"},
                                                        {"SLURM_ARRAY_TASK_STEP", "2"},
                                                        {"SLURM_ARRAY_TASK_COUNT", "3"}}));
  CHECK(slurm.index == 2);
  CHECK(slurm.count == 3);
  const auto plain = batch::shard_from_environment(
      env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  CHECK(plain.index == 1);
  CHECK(plain.count == 4);
  CHECK_THAT(error_message([] {
               batch::shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "1"}}));
             }),
             Contains("SLURM_ARRAY_TASK_COUNT is not set"));
  CHECK_THAT(error_message([] {
               batch::shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "6"},
                                                  {"SLURM_ARRAY_TASK_MIN", "5"},
                                                  {"SLURM_ARRAY_TASK_STEP", "2"},
                                                  {"SLURM_ARRAY_TASK_COUNT", "3"}}));
             }),
             Contains("is not in the array"));
  const auto k8s = batch::shard_from_environment(
      env({{"JOB_COMPLETION_INDEX", "2"}, {"COPVK_SHARD_COUNT", "3"}}));
  CHECK(k8s.index == 2);
  CHECK(k8s.count == 3);
  CHECK_THAT(error_message([] {
               batch::shard_from_environment(
                   env({{"JOB_COMPLETION_INDEX", "3"}, {"COPVK_SHARD_COUNT", "3"}}));
             }),
             Contains("task 3 of 3"));
  CHECK_THAT(error_message([] {
               batch::shard_from_environment(
                   env({{"JOB_COMPLETION_INDEX", "x"}, {"COPVK_SHARD_COUNT", "3"}}));
             }),
             Contains("JOB_COMPLETION_INDEX='x': expected a whole number"));
}

TEST_CASE("batch: the list is named and sorted, a list file read beside itself", "[batch]") {
  test::TempDir dir;
  std::ofstream(dir.path() / "list.txt") << "# bundles\n  z/p03  \n\nb/p01\r\n/abs/p02\n";
  const auto folders = batch::read_bundle_list(dir.path() / "list.txt");
  REQUIRE(folders.size() == 3);
  CHECK(folders[0] == dir.path() / "z/p03");
  CHECK(folders[2] == "/abs/p02");
  const auto bundles = batch::batch_bundles(folders);
  CHECK(bundles[0].name == "p01");
  CHECK(bundles[1].name == "p02");
  CHECK(bundles[2].name == "p03");
  CHECK(batch::batch_bundles({"x/trailing/"})[0].name == "trailing");
  CHECK_THAT(error_message([] {
               batch::batch_bundles({"a/p01", "b/p01"});
             }),
             Contains("are both named 'p01'"));
  CHECK_THAT(error_message([] { batch::batch_bundles({}); }), Contains("no bundles given"));
  CHECK_THAT(error_message([&] { batch::read_bundle_list(dir.path() / "none.txt"); }),
             Contains("none.txt: cannot read the bundle list"));
}
