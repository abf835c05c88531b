#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace dzbrief {

void forEachIndex(size_t count, unsigned jobs, const std::function<void(size_t)>& work) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next++) < count;) try {
        work(i);
      } catch (...) {  // rethrown on the calling thread, below
        errors[i] = std::current_exception();
      }
  };
  std::vector<std::thread> pool;
  for (size_t j = 1; j < std::min<size_t>(std::max(1u, jobs), count); ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace dzbrief
