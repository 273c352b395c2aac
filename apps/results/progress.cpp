#include "results/progress.h"

#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"

namespace copvk::results {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// "42 s", "3 min 5 s", "1 h 2 min".
std::string duration_text(double s) {
  const long total = std::lround(std::max(0.0, s));
  if (total < 60) return std::to_string(total) + " s";
  if (total < 3600) return std::to_string(total / 60) + " min " + std::to_string(total % 60) + " s";
  return std::to_string(total / 3600) + " h " + std::to_string(total % 3600 / 60) + " min";
}

}  // namespace

ProgressMode parse_progress_mode(const std::string& text) {
  if (text == "auto") return ProgressMode::Auto;
  if (text == "bar") return ProgressMode::Bar;
  if (text == "lines") return ProgressMode::Lines;
  if (text == "jsonl") return ProgressMode::Jsonl;
  if (text == "none") return ProgressMode::None;
  fail_input("--progress: expected auto, bar, lines, jsonl or none, got '" + text + "'");
}

Progress::Progress(ProgressMode mode, std::FILE* stream)
    : mode_(mode), stream_(stream), start_(Clock::now()), visit_start_(start_) {
  if (mode_ == ProgressMode::Auto)
    mode_ = ::isatty(::fileno(stream_)) ? ProgressMode::Bar : ProgressMode::Lines;
}

Progress::~Progress() {
  if (bar_open_) std::fputc('\n', stream_);
}

double Progress::elapsed_s() const { return seconds(Clock::now() - start_); }

double Progress::left_s(const ProgressEvent& e) const {
  const std::size_t done = (e.visit - 1) * e.steps + e.step, total = e.visits * e.steps;
  return done == 0 || total <= done ? 0.0 : elapsed_s() * double(total - done) / double(done);
}

void Progress::update(const ProgressEvent& e) {
  if (mode_ == ProgressMode::None) return;
  const auto now = Clock::now();
  const bool last = e.steps > 0 && e.step == e.steps;
  if (mode_ == ProgressMode::Jsonl) {
    const nlohmann::json line = {{"event", "step"},        {"visit", e.visit},
                                 {"visits", e.visits},     {"segment", e.segment},
                                 {"type", e.segment_type}, {"step", e.step},
                                 {"steps", e.steps},       {"starts", e.starts},
                                 {"energy", e.energy},     {"elapsed_s", elapsed_s()}};
    std::fprintf(stream_, "%s\n", line.dump().c_str());
  } else if (mode_ == ProgressMode::Lines) {
    if (!last) return;
    const std::string left =
        e.visit == e.visits ? "the last visit" : "about " + duration_text(left_s(e)) + " left";
    std::fprintf(stream_,
                 "visit %zu/%zu: segment %zu (%s), %zu steps, %zu start%s, E %.4g, %.1f s; %s\n",
                 e.visit, e.visits, e.segment, e.segment_type.c_str(), e.steps, e.starts,
                 e.starts == 1 ? "" : "s", e.energy, seconds(now - visit_start_), left.c_str());
    visit_start_ = now;
  } else {
    if (bar_open_ && !last && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 20;
    const int filled = e.steps ? int(kWidth * e.step / e.steps) : 0;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(
        stream_,
        "\rvisit %zu/%zu segment %zu %-8s [%s] step %zu/%zu, %zu starts, E %.4g, %s left   ",
        e.visit, e.visits, e.segment, e.segment_type.c_str(), bar.c_str(), e.step, e.steps,
        e.starts, e.energy, duration_text(left_s(e)).c_str());
    // A visit's finished bar stays on its own line; the next visit draws below it.
    bar_open_ = !last;
    if (last) std::fputc('\n', stream_);
  }
  std::fflush(stream_);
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
