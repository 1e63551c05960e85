#include "progress_display.hpp"

#include <algorithm>

namespace hfb::cli {
namespace {

constexpr int bar_width = 28;
constexpr auto redraw_interval = std::chrono::milliseconds(100);

}  // namespace

ProgressDisplay::ProgressDisplay(bool live) : live_(live) {
  if (live_) ticker_ = std::thread([this] { tick(); });
}

ProgressDisplay::~ProgressDisplay() {
  if (!live_) return;
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
    // A stage that did not end (an error follows) leaves its bar on the screen, on a line
    // of its own.
    if (!stage_.empty()) std::fputs("\n", stderr);
  }
  wake_.notify_all();
  ticker_.join();
}

Progress ProgressDisplay::callback() {
  return [this](const std::string& stage, const std::string& message, double seconds) {
    on_stage(stage, message, seconds);
  };
}

void ProgressDisplay::on_stage(const std::string& stage, const std::string& message,
                               double seconds) {
  const std::lock_guard lock(mutex_);
  if (message.empty()) {  // the stage starts
    stage_ = stage;
    started_ = std::chrono::steady_clock::now();
    if (live_) draw_bar();
    return;
  }
  stage_.clear();
  if (live_) std::fputs("\r\033[K", stderr);  // the bar gives way to the summary
  std::fprintf(stderr, "%-9s %7.2f s  %s\n", stage.c_str(), seconds, message.c_str());
  std::fflush(stderr);
}

void ProgressDisplay::tick() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, redraw_interval);
    if (!stop_ && !stage_.empty()) draw_bar();
  }
}

// "grow      [##########..................]  4120/11872 faces covered    3.4 s"; a stage that
// does not count (or has not started counting) shows a moving block instead.
void ProgressDisplay::draw_bar() {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const std::int64_t total = counter_.total();
  const std::int64_t done = std::min(counter_.done(), total);
  std::string bar(bar_width, '.');
  std::string count;
  if (total > 0) {
    std::fill_n(bar.begin(), done * bar_width / total, '#');
    count = std::to_string(done) + "/" + std::to_string(total) + " " + counter_.unit();
  } else {
    const int position = frame_++ % (2 * (bar_width - 3));
    const int at = position < bar_width - 3 ? position : 2 * (bar_width - 3) - position;
    bar.replace(at, 3, "###");
  }
  std::fprintf(stderr, "\r\033[K%-9s [%s] %s %7.1f s", stage_.c_str(), bar.c_str(), count.c_str(),
               elapsed);
  std::fflush(stderr);
}

}  // namespace hfb::cli
