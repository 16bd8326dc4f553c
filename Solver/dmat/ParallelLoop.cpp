#include "dmat/ParallelLoop.h"

#include "dmat/Cancellation.h"
#include "dmat/Threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dmat
{
int parallelLoopThreads(std::size_t count)
{
#ifdef _OPENMP
  // Inside a loop that already uses the threads a nested one gets one.
  if (omp_get_active_level() >= omp_get_max_active_levels())
  {
    return 1;
  }
#endif
  return static_cast<int>(
    std::max<std::size_t>(1, std::min<std::size_t>(currentThreadCount(), count)));
}

void parallelLoop(std::size_t count,
  const std::function<void(int thread, std::size_t n, const std::function<bool()>& stop)>& item,
  const std::function<void(std::size_t done)>& done, const std::function<bool()>& cancelled)
{
  const int threads = parallelLoopThreads(count);
  std::atomic<bool> stopped{false};
  std::atomic<std::size_t> finished{0};
  // Per item: what it threw, if anything (FitCancelled apart).
  std::vector<std::exception_ptr> failures(count);
  std::atomic<bool> cancelledByItem{false};
  const auto run = [&](int thread, bool caller, std::size_t n) {
    // The calling thread polls the caller's test; the others see its answer.
    const std::function<bool()> stop = [&, caller]() {
      if (caller && !stopped.load() && cancelled && cancelled())
      {
        stopped.store(true);
      }
      return stopped.load();
    };
    try
    {
      // Inside the try: the caller's test may throw too, and nothing may
      // leave a parallel region.
      if (stop())
      {
        return;
      }
      item(thread, n, stop);
    }
    catch (const FitCancelled&)
    {
      cancelledByItem.store(true);
      stopped.store(true);
      return;
    }
    catch (...)
    {
      failures[n] = std::current_exception();
      stopped.store(true);
      return;
    }
    const std::size_t k = ++finished;
    if (caller && done)
    {
      done(k);
    }
  };
  if (threads == 1)
  {
    for (std::size_t n = 0; n < count && !stopped.load(); ++n)
    {
      run(0, true, n);
    }
  }
  else
  {
#ifdef _OPENMP
    const long long items = static_cast<long long>(count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long n = 0; n < items; ++n)
    {
      const int thread = omp_get_thread_num();
      run(thread, thread == 0, static_cast<std::size_t>(n));
    }
#endif
  }
  for (const std::exception_ptr& failure : failures)
  {
    if (failure)
    {
      std::rethrow_exception(failure);
    }
  }
  if (stopped.load() || cancelledByItem.load())
  {
    throw FitCancelled();
  }
}
} // namespace dmat
