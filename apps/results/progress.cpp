#include "results/progress.h"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"

namespace copvk::results {

ProgressMode parse_progress_mode(const std::string& text) {
  if (text == "auto") return ProgressMode::Auto;
  if (text == "bar") return ProgressMode::Bar;
  if (text == "jsonl") return ProgressMode::Jsonl;
  if (text == "none") return ProgressMode::None;
  fail_input("--progress: expected auto, bar, jsonl or none, got '" + text + "'");
}

Progress::Progress(ProgressMode mode, std::FILE* stream) : mode_(mode), stream_(stream) {
  if (mode_ == ProgressMode::Auto)
    mode_ = ::isatty(::fileno(stream_)) ? ProgressMode::Bar : ProgressMode::Jsonl;
}

Progress::~Progress() {
  if (bar_open_) std::fputc('\n', stream_);
}

void Progress::update(const ProgressEvent& e) {
  if (mode_ == ProgressMode::None) return;
  if (mode_ == ProgressMode::Jsonl) {
    const nlohmann::json line = {{"event", e.stage},       {"segment", e.segment},
                                 {"segments", e.segments}, {"type", e.segment_type},
                                 {"step", e.step},         {"steps", e.steps},
                                 {"inits", e.inits},       {"energy", e.energy}};
    std::fprintf(stream_, "%s\n", line.dump().c_str());
    std::fflush(stream_);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  const bool last = e.steps > 0 && e.step == e.steps;
  if (bar_open_ && !last && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 20;
  const int filled = e.steps ? int(kWidth * e.step / e.steps) : 0;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stream_, "\rsegment %zu/%zu %-8s [%s] step %zu/%zu, %zu inits, E %.4g   ", e.segment,
               e.segments, e.segment_type.c_str(), bar.c_str(), e.step, e.steps, e.inits, e.energy);
  std::fflush(stream_);
  bar_open_ = true;
}

void Progress::finish(const std::string& message) {
  if (mode_ == ProgressMode::None) return;
  if (mode_ == ProgressMode::Jsonl) {
    std::fprintf(stream_, "%s\n",
                 nlohmann::json{{"event", "done"}, {"message", message}}.dump().c_str());
  } else {
    std::fprintf(stream_, "%s%s\n", bar_open_ ? "\r" : "", message.c_str());
    bar_open_ = false;
  }
  std::fflush(stream_);
}

}  // namespace copvk::results
