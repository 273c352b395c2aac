// copvk report: one self-contained HTML page over runs' outputs (docs/report.md).
#include <filesystem>
#include <iostream>

#include "batch_outputs.h"
#include "bundle_options.h"
#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "eval/metric_summary.h"
#include "eval/run_metrics.h"
#include "hit/bundle.h"
#include "interrupt.h"
#include "io/atomic_file.h"
#include "report/report_page.h"
#include "report/run_record.h"
#include "results/read_poses.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::vector<std::string> outputs, batches;
  std::string html, device, title = "copvk report";
  int thumbnails = 8;
  hit::LoadOptions load;
};

// The run's metrics against the bundle its DONE names, where that bundle is still there.
void add_metrics(const Context& context, report::RunRecord& run, const hit::LoadOptions& load) {
  if (!run.bundle || !fs::exists(*run.bundle / "hit.json")) {
    std::cerr << "copvk: warning: " << run.out.string() << ": "
              << (run.bundle ? "its bundle " + run.bundle->string() + " is gone"
                             : "DONE names no bundle")
              << ", so the report shows no metrics for it\n";
    return;
  }
  const hit::Bundle bundle = hit::load_bundle(*run.bundle, load);
  std::vector<std::string> warnings;
  const auto poses = results::read_poses_json(
      run.out / "poses.json", bundle, hit::bundle_sha256(bundle, stop_if_interrupted), warnings);
  for (const std::string& w : warnings) std::cerr << "copvk: warning: " << w << "\n";
  run.metrics = eval::evaluate_run(context, bundle, poses);
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report", "Write one self-contained HTML page over runs' outputs (docs/report.md)");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("OUT", a->outputs, "Runs' output directories");
  cmd->add_option("--batch", a->batches, "A batch's output directory: every finished output");
  cmd->add_option("-o,--output", a->html, "The page to write (report.html)")->required();
  cmd->add_option("--title", a->title, "The page's title");
  cmd->add_option("--thumbnails", a->thumbnails, "Overlays per run in the filmstrip")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--device", a->device, "Vulkan device for the IoU renders");
  add_bundle_options(*cmd, a->load);
  cmd->callback([a] {
    std::vector<fs::path> outputs(a->outputs.begin(), a->outputs.end());
    for (const std::string& b : a->batches)
      for (const auto& [out, bundle] : batch_outputs(b)) outputs.push_back(out);
    if (outputs.empty()) fail_input("report: expected run outputs (OUT...) or --batch DIR");
    ContextOptions options;
    options.device = a->device;
    const Context context(options);
    std::vector<report::RunRecord> runs;
    std::vector<eval::RunMetrics> metrics;
    for (const fs::path& out : outputs) {
      stop_if_interrupted();
      report::RunRecord run = report::read_run_record(out);
      add_metrics(context, run, a->load);
      if (run.metrics) metrics.push_back(*run.metrics);
      runs.push_back(std::move(run));
    }
    report::PageOptions page;
    page.title = a->title;
    page.generator = std::string("copvk ") + COPVK_VERSION;
    page.thumbnails = a->thumbnails;
    io::write_text_file_atomic(a->html,
                               report::report_html(runs, eval::summarise_runs(metrics), page));
    std::cout << "wrote " << a->html << " (" << runs.size() << (runs.size() == 1 ? " run" : " runs")
              << ")\n";
  });
}

}  // namespace copvk::cli
