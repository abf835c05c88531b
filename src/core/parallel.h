#pragma once
// Work spread over threads: the one pattern every parallel step uses.

#include <cstddef>
#include <functional>

namespace dzbrief {

/// Runs work(0) … work(count - 1) on up to `jobs` threads, the calling thread
/// among them; each thread takes the next index as it frees up, so the order
/// in which indices finish is not fixed (results must go to slot i). Returns
/// when all are done, then rethrows the exception of the lowest index that
/// threw, if any.
void forEachIndex(size_t count, unsigned jobs, const std::function<void(size_t)>& work);

}  // namespace dzbrief
