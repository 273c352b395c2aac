#pragma once
// Progress of a run (`--progress auto|bar|lines|jsonl|none`): on a terminal one bar per
// segment visit, redrawn in place with the steps, the energy and the time left; off one (a log, a
// pipe, a batch job) one plain line per segment visit; JSON lines, one per step, only when asked;
// or nothing.
#include <chrono>
#include <cstdio>
#include <string>

namespace copvk::results {

enum class ProgressMode { Auto, Bar, Lines, Jsonl, None };

// "auto", "bar", "lines", "jsonl" or "none"; anything else is a clear error.
ProgressMode parse_progress_mode(const std::string& text);

// One optimisation step of one segment visit.
struct ProgressEvent {
  std::size_t visit = 0, visits = 0;  // 1-based position in the visiting order, its length
  std::size_t segment = 0;            // 0-based segment index in the timeline
  std::string segment_type;
  std::size_t step = 0, steps = 0;  // 1-based step of this visit, steps per visit
  std::size_t starts = 0;           // initialisations optimised together
  double energy = 0;                // best total energy so far
};

class Progress {
 public:
  // Auto is Bar when `stream` is a terminal, else Lines.
  explicit Progress(ProgressMode mode, std::FILE* stream = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  ProgressMode mode() const { return mode_; }
  // Bars redraw at most 10 times a second (and always on a visit's last step); a plain line is
  // written when a visit's last step arrives; JSON lines are written for every event.
  void update(const ProgressEvent& event);
  // Ends the bar's line with `message`; in JSON mode, a {"event": "done"} line.
  void finish(const std::string& message);

 private:
  // Seconds since the start, and the estimate of those still to come (every visit is taken to
  // cost what the visits so far cost per step).
  double elapsed_s() const;
  double left_s(const ProgressEvent& e) const;

  ProgressMode mode_;
  std::FILE* stream_;
  bool bar_open_ = false;
  // The run's start, the end of the last visit a line was written for, the last bar drawn.
  std::chrono::steady_clock::time_point start_, visit_start_, last_draw_{};
};

}  // namespace copvk::results
