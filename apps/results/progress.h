#pragma once
// Progress of long work (`--progress auto|bar|jsonl|none`): a one-line bar redrawn in place on
// a terminal, one JSON object per line otherwise (for logs and other programs), or nothing.
#include <chrono>
#include <cstdio>
#include <string>

namespace copvk::results {

enum class ProgressMode { Auto, Bar, Jsonl, None };

// "auto", "bar", "jsonl" or "none"; anything else is a clear error.
ProgressMode parse_progress_mode(const std::string& text);

struct ProgressEvent {
  std::string stage;                      // "segment", "step", "done", ...
  std::size_t segment = 0, segments = 0;  // 1-based position, count
  std::string segment_type;
  std::size_t step = 0, steps = 0;
  std::size_t inits = 0;  // initialisations optimised together
  double energy = 0;      // best total energy so far
};

class Progress {
 public:
  // Auto is Bar when `stream` is a terminal, else Jsonl.
  explicit Progress(ProgressMode mode, std::FILE* stream = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  ProgressMode mode() const { return mode_; }
  // Bars redraw at most 10 times a second (and always on a segment's last step); JSON lines
  // are written for every event.
  void update(const ProgressEvent& event);
  // Ends the bar's line with `message`; in JSON mode, a {"event": "done"} line.
  void finish(const std::string& message);

 private:
  ProgressMode mode_;
  std::FILE* stream_;
  bool bar_open_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace copvk::results
