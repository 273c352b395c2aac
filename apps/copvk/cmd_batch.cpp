// copvk batch: many bundles, one after another, as one task of many (docs/batch.md).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>

#include "batch/bundle_list.h"
#include "batch/shard.h"
#include "commands.h"
#include "copvk/engine/context.h"
#include "exit_codes.h"
#include "hit/bundle.h"
#include "interrupt.h"
#include "io/output_lock.h"
#include "results/run_files.h"
#include "run_bundle.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

struct BatchArgs {
  std::vector<std::string> bundles;
  std::string list, out, shard, device, progress = "auto";
  RunOptions run;
};

std::optional<std::string> environment(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  return value ? std::optional<std::string>(value) : std::nullopt;
}

// A finished output of this run of this bundle: DONE records the same identity and the
// bundle's files hash as they do now.
bool already_done(const fs::path& out, const fs::path& folder, const nlohmann::json& identity,
                  const hit::LoadOptions& load) {
  const nlohmann::json done = results::read_done(out);
  if (!done.is_object() || done.value("identity", nlohmann::json()) != identity) return false;
  const hit::Bundle bundle = hit::load_bundle(folder, load);
  return done.value("bundle_sha256", "") == hit::bundle_sha256(bundle, stop_if_interrupted);
}

enum class Outcome { Finished, Skipped, Failed, Busy };

Outcome run_one(const Context& context, const batch::BatchBundle& b, const fs::path& out,
                const BatchArgs& a, const nlohmann::json& identity, results::Progress& progress) {
  // Held while this task works on the bundle, released by the kernel if the task dies: a
  // second task (a requeued one, an overlapping array) passes the bundle by.
  std::optional<io::OutputLock> claim;
  try {
    claim.emplace(fs::path(a.out) / (b.name + ".claim"));
  } catch (const Error& e) {
    std::cerr << "copvk batch: " << b.name << ": busy, left to its owner: " << e.what() << "\n";
    return Outcome::Busy;
  }
  std::string message;
  int code = kExitInternal;
  try {
    if (already_done(out, b.folder, identity, a.run.load)) return Outcome::Skipped;
    run_bundle(context, b.folder, out, a.run, progress);
    return Outcome::Finished;
  } catch (const Interrupted&) {
    throw;
  } catch (const Error& e) {
    message = e.what();
    code = exit_code(e);
  } catch (const std::bad_alloc&) {
    message = "out of memory";
    code = kExitOutOfMemory;
  } catch (const std::exception& e) {
    message = std::string("internal error, please report it: ") + e.what();
  }
  std::cerr << "copvk batch: " << b.name << ": failed (exit code " << code << "): " << message
            << "\n";
  const nlohmann::json record = {{"error", message},
                                 {"exit_code", code},
                                 {"identity", identity},
                                 {"bundle", fs::absolute(b.folder).lexically_normal().string()}};
  if (!results::write_failed(out, record))
    std::cerr << "copvk batch: " << out.string()
              << ": not a run's output, so no FAILED file was written there\n";
  return Outcome::Failed;
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "batch",
      "Reconstruct many bundles into OUT/<name>/, resumably, as one task of a Slurm job array, "
      "a Kubernetes Indexed Job or --shard i/n (docs/batch.md)");
  auto a = std::make_shared<BatchArgs>();
  cmd->add_option("BUNDLE_DIR", a->bundles, "HIT bundles (docs/format.md)");
  cmd->add_option("--list", a->list,
                  "A file naming one bundle folder per line (relative to the file's folder)");
  cmd->add_option("-o,--output", a->out, "The batch's output directory: OUT/<bundle name>/")
      ->required();
  cmd->add_option("--shard", a->shard,
                  "This task's share, i/n: bundles i, i + n, ... of the sorted list (default: "
                  "from SLURM_ARRAY_TASK_* or JOB_COMPLETION_INDEX, else all)");
  add_run_options(*cmd, a->run);
  add_device_and_progress_options(*cmd, a->device, a->progress);
  cmd->callback([a] {
    std::vector<fs::path> folders(a->bundles.begin(), a->bundles.end());
    if (!a->list.empty())
      for (const fs::path& f : batch::read_bundle_list(a->list)) folders.push_back(f);
    const auto bundles = batch::batch_bundles(folders);
    const batch::Shard shard = a->shard.empty() ? batch::shard_from_environment(environment)
                                                : batch::parse_shard(a->shard);
    const auto positions = batch::shard_positions(shard, bundles.size());
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) fail_input(a->out + ": cannot create the batch's output directory: " + ec.message());
    std::cerr << "copvk batch: " << shard.source << ": " << positions.size() << " of "
              << bundles.size() << " bundles\n";

    results::Progress progress(results::parse_progress_mode(a->progress));
    ContextOptions context_options;
    context_options.device = a->device;
    const Context context(context_options);
    const nlohmann::json identity = run_identity(a->run);
    std::size_t finished = 0, skipped = 0, failed = 0, busy = 0;
    for (std::size_t k = 0; k < positions.size(); ++k) {
      const batch::BatchBundle& b = bundles[positions[k]];
      const fs::path out = fs::path(a->out) / b.name;
      std::cerr << "copvk batch: [" << k + 1 << "/" << positions.size() << "] " << b.name << "\n";
      switch (run_one(context, b, out, *a, identity, progress)) {
        case Outcome::Finished:
          ++finished;
          break;
        case Outcome::Skipped:
          std::cerr << "copvk batch: " << b.name << ": already done with these settings\n";
          ++skipped;
          break;
        case Outcome::Failed:
          ++failed;
          break;
        case Outcome::Busy:
          ++busy;
          break;
      }
    }
    const std::string summary = std::to_string(finished) + " finished, " + std::to_string(skipped) +
                                " already done, " + std::to_string(failed) + " failed, " +
                                std::to_string(busy) + " busy in another task";
    if (failed + busy > 0) throw BatchIncomplete("batch: " + summary + " (see OUT/<name>/FAILED)");
    std::cout << "copvk batch: " << summary << "\n";
  });
}

}  // namespace copvk::cli
