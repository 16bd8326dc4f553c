#include "dmat/Delaunay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

// Qhull's headers define short macros (True, False, qh_...): include them last.
extern "C"
{
#include <libqhull_r/qhull_ra.h>
}

namespace dmat
{
namespace
{
/// Qhull writes diagnostics to a FILE*; this one collects them in memory so
/// that they end up in an exception message and nowhere else.
class MessageStream
{
public:
  MessageStream()
    : file_(open_memstream(&buffer_, &size_))
  {
    if (!file_)
    {
      throw std::runtime_error("delaunayTetrahedralization: cannot open a memory stream");
    }
  }
  ~MessageStream()
  {
    std::fclose(file_);
    std::free(buffer_);
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;

  FILE* file() const { return file_; }
  std::string text() const
  {
    std::fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

/// Frees everything Qhull allocated, on every path out.
struct QhullSession
{
  qhT qh;
  explicit QhullSession(FILE* errors) { qh_zero(&qh, errors); }
  ~QhullSession()
  {
    qh_freeqhull(&qh, !qh_ALL);
    int currentLong = 0;
    int totalLong = 0;
    qh_memfreeshort(&qh, &currentLong, &totalLong);
  }
  QhullSession(const QhullSession&) = delete;
  QhullSession& operator=(const QhullSession&) = delete;
};

/// qh_triangulate reports errors by longjmp to qh->errexit, which must be set
/// in a live frame: this one, which holds no C++ objects.
int triangulateFacets(qhT* qh)
{
  if (qh->hasTriangulation)
  {
    return 0;
  }
  const int exitCode = setjmp(qh->errexit);
  if (exitCode == 0)
  {
    qh->NOerrexit = False;
    qh_triangulate(qh);
  }
  qh->NOerrexit = True;
  return exitCode;
}

[[noreturn]] void qhullFailure(const char* stage, int exitCode, const MessageStream& messages)
{
  std::string text = messages.text();
  constexpr std::size_t kMaxMessage = 4000;
  if (text.size() > kMaxMessage)
  {
    text = text.substr(0, kMaxMessage) + "...";
  }
  throw std::runtime_error("the Delaunay tetrahedralization (Qhull) failed in " + std::string(stage) +
    " (exit code " + std::to_string(exitCode) + "): " + text);
}

/// Indices of the distinct points, in input order, with the first occurrence
/// of each point standing for its copies.
std::vector<int> distinctPoints(const std::vector<Vec3>& points)
{
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    const Vec3& p = points[a];
    const Vec3& q = points[b];
    if (p.x() != q.x())
      return p.x() < q.x();
    if (p.y() != q.y())
      return p.y() < q.y();
    if (p.z() != q.z())
      return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<char> keep(points.size(), 0);
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    keep[order[i]] = (i == 0 || points[order[i]] != points[order[i - 1]]) ? 1 : 0;
  }
  std::vector<int> distinct;
  distinct.reserve(points.size());
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
  {
    if (keep[i])
    {
      distinct.push_back(i);
    }
  }
  return distinct;
}
} // namespace

double orientedVolume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
  return (b - a).dot((c - a).cross(d - a));
}

Tetrahedralization delaunayTetrahedralization(const std::vector<Vec3>& points)
{
  for (const Vec3& p : points)
  {
    if (!p.allFinite())
    {
      throw std::invalid_argument("the Delaunay tetrahedralization got a point with a NaN or infinite coordinate");
    }
  }
  const std::vector<int> distinct = distinctPoints(points);
  if (distinct.size() < 4)
  {
    throw std::invalid_argument(
      "delaunayTetrahedralization: needs at least 4 distinct points, got " +
      std::to_string(distinct.size()));
  }
  const int count = static_cast<int>(distinct.size());
  std::vector<coordT> coordinates(3 * distinct.size());
  for (int i = 0; i < count; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      coordinates[3 * i + k] = points[distinct[i]][k];
    }
  }

  MessageStream messages;
  auto session = std::make_unique<QhullSession>(messages.file());
  qhT* qh = &session->qh;
  // d: Delaunay by the lifted lower hull; Qbb: scale the lifted coordinate
  // (precision); Qt: triangulate merged (cospherical) facets into simplices;
  // Qz: a point at infinity, so cospherical input does not make the lifted
  // points coplanar; Q5, Q8: skip the final outer-plane correction and the
  // near-inside points, which only serve output we do not use (about 8%
  // fewer instructions). Not QJ: joggling makes the tetrahedra Delaunay
  // only up to the joggle and scatters the coinciding circumcentres of
  // cospherical samples.
  char options[] = "qhull d Qbb Qt Qz Q5 Q8";
  int exitCode = qh_new_qhull(
    qh, 3, count, coordinates.data(), False, options, nullptr, messages.file());
  if (exitCode != 0)
  {
    qhullFailure("qh_new_qhull", exitCode, messages);
  }
  exitCode = triangulateFacets(qh);
  if (exitCode != 0)
  {
    qhullFailure("qh_triangulate", exitCode, messages);
  }

  // Lower-Delaunay facets are the tetrahedra; the point at infinity (Qz) and
  // the upper hull are not part of the triangulation. (A lower facet with the
  // point at infinity should not exist; one would be left out, its neighbours
  // seeing the hull there.)
  std::vector<int> tetOfFacet(qh->facet_id, -1);
  std::vector<facetT*> lowerFacets;
  facetT* facet = nullptr;
  FORALLfacets
  {
    if (facet->upperdelaunay)
    {
      continue;
    }
    if (!facet->simplicial || qh_setsize(qh, facet->vertices) != 4)
    {
      qhullFailure("the triangulation (a non-simplicial lower facet)", -1, messages);
    }
    bool finite = true;
    vertexT* vertex = nullptr;
    vertexT** vertexp = nullptr;
    FOREACHvertex_(facet->vertices)
    {
      const int id = qh_pointid(qh, vertex->point);
      finite = finite && id >= 0 && id < count;
    }
    if (!finite)
    {
      continue;
    }
    tetOfFacet[facet->id] = static_cast<int>(lowerFacets.size());
    lowerFacets.push_back(facet);
  }

  Tetrahedralization result;
  result.tetrahedra.resize(lowerFacets.size());
  result.neighbors.resize(lowerFacets.size());
  for (std::size_t t = 0; t < lowerFacets.size(); ++t)
  {
    facetT* f = lowerFacets[t];
    vertexT* local[4];
    for (int k = 0; k < 4; ++k)
    {
      local[k] = static_cast<vertexT*>(f->vertices->e[k].p);
    }
    // The neighbour across the face opposite local vertex k is the one
    // without that vertex (computed, not taken from Qhull's ordering).
    std::array<int, 4> adjacent{-1, -1, -1, -1};
    facetT* neighbor = nullptr;
    facetT** neighborp = nullptr;
    FOREACHneighbor_(f)
    {
      for (int k = 0; k < 4; ++k)
      {
        if (!qh_setin(neighbor->vertices, local[k]))
        {
          adjacent[k] = tetOfFacet[neighbor->id];
          break;
        }
      }
    }
    std::array<int, 4> tet;
    for (int k = 0; k < 4; ++k)
    {
      tet[k] = distinct[qh_pointid(qh, local[k]->point)];
    }
    if (orientedVolume6(points[tet[0]], points[tet[1]], points[tet[2]], points[tet[3]]) < 0.0)
    {
      std::swap(tet[0], tet[1]);
      std::swap(adjacent[0], adjacent[1]);
    }
    result.tetrahedra[t] = tet;
    result.neighbors[t] = adjacent;
  }
  return result;
}
} // namespace dmat
