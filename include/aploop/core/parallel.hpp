#pragma once
// One parallel loop for the whole toolkit (EPF planes, renderer rows).

#include <cstddef>
#include <functional>

namespace aploop {

/// Number of workers for a `threads` option: the value itself when > 0, else
/// every hardware thread.
std::size_t resolve_threads(int threads);

/// Calls fn(i) for i in [0, n) on up to `threads` workers (0 = all hardware
/// threads), handing out indices dynamically so uneven items balance. The
/// calling thread works too; with one worker it runs inline. The first
/// exception thrown by fn is rethrown after all workers stopped.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

}  // namespace aploop
