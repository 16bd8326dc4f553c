#include "dmat/CachedFrames.h"

#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace dmat
{
std::size_t surfaceBytes(const TriangleSurface& surface)
{
  return surface.vertices.size() * sizeof(Vec3) + surface.triangles.size() * sizeof(Triangle);
}

FrameSource cachedFrames(FrameSource source, std::size_t budgetBytes)
{
  struct Cache
  {
    std::function<TriangleSurface(int)> load;
    std::size_t budget = 0;
    std::size_t used = 0;
    std::vector<std::optional<TriangleSurface>> surfaces;
    std::mutex lock;
  };
  auto cache = std::make_shared<Cache>();
  cache->load = std::move(source.load);
  cache->budget = budgetBytes;
  cache->surfaces.resize(source.frameCount > 0 ? static_cast<std::size_t>(source.frameCount) : 0);
  source.load = [cache](int k) {
    const bool known = k >= 0 && static_cast<std::size_t>(k) < cache->surfaces.size();
    if (known)
    {
      const std::lock_guard<std::mutex> guard(cache->lock);
      if (cache->surfaces[k])
      {
        return *cache->surfaces[k];
      }
    }
    // Out of range: the source's own error, not the cache's.
    TriangleSurface surface = cache->load(k);
    if (known)
    {
      const std::size_t bytes = surfaceBytes(surface);
      const std::lock_guard<std::mutex> guard(cache->lock);
      if (!cache->surfaces[k] && bytes <= cache->budget - cache->used)
      {
        cache->surfaces[k] = surface;
        cache->used += bytes;
      }
    }
    return surface;
  };
  return source;
}
} // namespace dmat
