#pragma once
// The median the benchmarks print (the mean of the two middle values for an
// even count; 0 for none).
#include <algorithm>
#include <vector>

namespace dmat_bench
{
inline double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}
} // namespace dmat_bench
