#pragma once
// A loop over independent items on the solver's threads (OpenMP), for items
// that are whole jobs (a frame's fit) rather than a few operations: the
// callbacks of the caller (a VTK filter's progress and abort test, which are
// not thread-safe) run on the calling thread only, and an exception thrown
// by an item leaves the loop and is rethrown on the calling thread.
#include <cstddef>
#include <functional>

namespace dmat
{
/// The threads a loop over `count` items runs on: currentThreadCount() (see
/// Threads.h), at most `count`, at least 1.
int parallelLoopThreads(std::size_t count);

/// Calls item(thread, n, stop) once for every n in [0, count), in no fixed
/// order, on parallelLoopThreads(count) threads; `thread` is the running
/// thread's number in [0, parallelLoopThreads(count)), so an item can use
/// that thread's own state (one fitter per thread). On one thread the items
/// run in order, on the calling thread, and their own parallel loops keep
/// every thread; on more, those loops run serial inside each item.
///
/// `stop`, to poll within a long item, turns true once `cancelled` returned
/// true or an item threw: the other items then end early (by throwing
/// FitCancelled, say) and those not started are skipped. `cancelled` is
/// polled on the calling thread only (before each of its items and when its
/// item polls `stop`), and `done(k)` is called there only, with the count of
/// items finished so far, after each item that thread finishes.
///
/// Afterwards, on the calling thread: the exception of the item of smallest
/// n that threw something other than FitCancelled is rethrown; else
/// FitCancelled when the loop was cancelled or an item threw it.
void parallelLoop(std::size_t count,
  const std::function<void(int thread, std::size_t n, const std::function<bool()>& stop)>& item,
  const std::function<void(std::size_t done)>& done = {},
  const std::function<bool()>& cancelled = {});
} // namespace dmat
