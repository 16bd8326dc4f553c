#pragma once
// How many threads the solver's parallel loops (OpenMP) use: one place that
// turns a request (a --threads option, a filter property, OMP_NUM_THREADS)
// into a count the machine can take. libgomp itself takes any
// OMP_NUM_THREADS and crashes creating 100000 threads; every entry point
// (the tools, the filters) calls applyThreadCount before its first parallel
// loop. The results do not depend on the count: the parallel loops write
// per-item results and reduce in a fixed order.
#include <string>

namespace dmat
{
/// The cores this process may run on (its CPU affinity where known), >= 1.
int availableCores();

/// "No request": applyThreadCount then takes OMP_NUM_THREADS (or all cores).
constexpr int kThreadsFromEnvironment = -1;

/// The thread count for a request >= 0: 0 means all cores; a request above
/// the cores is clamped to them. Throws std::invalid_argument below 0.
int resolveThreadCount(int requested);

/// The count OpenMP would use now without a request (OMP_NUM_THREADS or all
/// cores), before clamping; 1 without OpenMP.
int defaultThreadCount();

/// The threads this thread's next parallel loop would use (OpenMP's
/// omp_get_max_threads), 1 without OpenMP: what a step that runs serial work
/// side by side may take.
int currentThreadCount();

struct ThreadChoice
{
  int threads = 1;   ///< what the parallel loops use from now on
  int requested = 0; ///< what was asked for (0 = all cores), after the environment default
  bool clamped = false;
  /// Why the count differs from the request, for a note on stderr or a
  /// warning ("OMP_NUM_THREADS=100000 is more than the 2 cores: using 2"), or "".
  std::string note;
};

/// Sets the thread count of this thread's later parallel loops (OpenMP's
/// omp_set_num_threads): resolveThreadCount(requested), or for
/// kThreadsFromEnvironment the environment's OMP_NUM_THREADS clamped to the
/// cores. Without OpenMP everything runs on one thread.
ThreadChoice applyThreadCount(int requested);

/// A request a front end takes from its user (an option, a filter property):
/// kThreadsFromEnvironment, 0 (all cores) or positive; "" when it is one, else
/// a sentence that names `what` ("NumberOfThreads must be -1 (...), got -5").
std::string threadCountError(const std::string& what, int requested);

/// applyThreadCount(requested) for one scope: the count this thread's
/// parallel loops used before is restored when it ends. For a library inside
/// another program (ParaView's filters), whose OpenMP setting is not ours to
/// keep changed.
class ScopedThreadCount
{
public:
  explicit ScopedThreadCount(int requested);
  ~ScopedThreadCount();
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

  const ThreadChoice& choice() const { return choice_; }

private:
  int previous_;
  ThreadChoice choice_;
};
} // namespace dmat
