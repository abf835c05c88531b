#include "core/progress.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace dzbrief {

namespace {
std::atomic<bool> quiet{false};
std::mutex line_mutex;
}  // namespace

void setProgressQuiet(bool q) { quiet = q; }

void progress(const std::string& line) {
  if (quiet) return;
  std::lock_guard<std::mutex> lock(line_mutex);
  std::fprintf(stderr, "dzbrief: %s\n", line.c_str());
}

}  // namespace dzbrief
