// Progress of `hfblocks decompose` on standard error: on a terminal, a live bar per stage
// (work done of the total, elapsed seconds), replaced by the stage's summary line when it
// ends; elsewhere (a pipe, a log file) only the summary lines.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "hfb/decompose.hpp"

namespace hfb::cli {

class ProgressDisplay {
 public:
  /// `live`: draw the bar (standard error is a terminal).
  explicit ProgressDisplay(bool live);
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;
  ~ProgressDisplay();

  /// The callback to give decompose(); it refers to this display.
  Progress callback();
  WorkCounter& counter() { return counter_; }

 private:
  void on_stage(const std::string& stage, const std::string& message, double seconds);
  void tick();
  void draw_bar();  // with mutex_ held

  bool live_;
  WorkCounter counter_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string stage_;  // running stage; empty between stages
  std::chrono::steady_clock::time_point started_;
  int frame_ = 0;
  bool stop_ = false;
  std::thread ticker_;
};

}  // namespace hfb::cli
