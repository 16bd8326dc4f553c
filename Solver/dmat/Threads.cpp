#include "dmat/Threads.h"

#include <algorithm>
#include <stdexcept>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dmat
{
int availableCores()
{
#ifdef _OPENMP
  // libgomp counts the CPUs of this process's affinity mask (taskset,
  // container limits), not every CPU of the machine.
  return std::max(1, omp_get_num_procs());
#else
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
#endif
}

int currentThreadCount()
{
#ifdef _OPENMP
  return std::max(1, omp_get_max_threads());
#else
  return 1;
#endif
}

int resolveThreadCount(int requested)
{
  if (requested < 0)
  {
    throw std::invalid_argument(
      "the thread count must be 0 (all cores) or positive, got " + std::to_string(requested));
  }
  const int cores = availableCores();
  return requested == 0 ? cores : std::min(requested, cores);
}

int defaultThreadCount()
{
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

ThreadChoice applyThreadCount(int requested)
{
  ThreadChoice choice;
  const bool fromEnvironment = requested == kThreadsFromEnvironment;
  choice.requested = fromEnvironment ? std::max(defaultThreadCount(), 1) : requested;
  choice.threads = resolveThreadCount(choice.requested);
#ifndef _OPENMP
  choice.threads = 1;
  choice.clamped = choice.requested > 1;
  if (choice.clamped)
  {
    choice.note = "built without OpenMP: using 1 thread";
  }
  return choice;
#else
  const int cores = availableCores();
  choice.clamped = choice.requested > choice.threads;
  if (choice.clamped)
  {
    const std::string asked = fromEnvironment
      ? "OMP_NUM_THREADS asks for " + std::to_string(choice.requested) + " threads"
      : std::to_string(choice.requested) + " threads were asked for";
    choice.note = asked + ", more than the " + std::to_string(cores) + " cores: using " +
      std::to_string(choice.threads);
  }
  omp_set_num_threads(choice.threads);
  return choice;
#endif
}

std::string threadCountError(const std::string& what, int requested)
{
  if (requested >= 0 || requested == kThreadsFromEnvironment)
  {
    return "";
  }
  return what + " must be " + std::to_string(kThreadsFromEnvironment) +
    " (OMP_NUM_THREADS, or all cores), 0 (all cores) or a positive count, got " +
    std::to_string(requested);
}

ScopedThreadCount::ScopedThreadCount(int requested)
  : previous_(defaultThreadCount())
  , choice_(applyThreadCount(requested))
{
}

ScopedThreadCount::~ScopedThreadCount()
{
#ifdef _OPENMP
  omp_set_num_threads(previous_);
#endif
}
} // namespace dmat
