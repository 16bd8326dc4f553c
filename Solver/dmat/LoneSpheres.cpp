#include "dmat/LoneSpheres.h"

#include "dmat/EnvelopeQuery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
/// Per sphere: 1 when an edge or a triangle uses it.
std::vector<char> connectedSpheres(const MedialMesh& mesh)
{
  std::vector<char> connected(mesh.centers.size(), 0);
  for (const Edge& e : mesh.edges)
  {
    connected[e[0]] = connected[e[1]] = 1;
  }
  for (const Triangle& t : mesh.triangles)
  {
    connected[t[0]] = connected[t[1]] = connected[t[2]] = 1;
  }
  return connected;
}
} // namespace

std::vector<int> loneSpheres(const MedialMesh& mesh)
{
  const std::vector<char> connected = connectedSpheres(mesh);
  std::vector<int> lone;
  for (int l = 0; l < mesh.sphereCount(); ++l)
  {
    if (!connected[l])
    {
      lone.push_back(l);
    }
  }
  return lone;
}

std::vector<double> loneSphereGains(const std::vector<Vec3>& vertices, const MedialMesh& mesh,
  const std::vector<int>& lone)
{
  std::vector<double> gains(lone.size(), 0.0);
  if (lone.empty())
  {
    return gains;
  }
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  std::vector<int> slot(mesh.centers.size(), -1); // sphere -> index into lone
  for (std::size_t k = 0; k < lone.size(); ++k)
  {
    slot.at(lone[k]) = static_cast<int>(k);
  }
  std::vector<Primitive> others;
  for (const Primitive& p : primitives)
  {
    if (p.size != 1 || slot[p.spheres[0]] < 0)
    {
      others.push_back(p);
    }
  }
  if (others.empty())
  {
    // Nothing would be left: every sphere of `lone` is all there is.
    std::fill(gains.begin(), gains.end(), std::numeric_limits<double>::infinity());
    return gains;
  }
  const EnvelopeQuery all(mesh.centers, mesh.radii, primitives);
  const EnvelopeQuery rest(mesh.centers, mesh.radii, others);
  const int n = static_cast<int>(vertices.size());
  std::vector<int> owner(n, -1);
  std::vector<double> rise(n, 0.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i)
  {
    const PrimitiveHit hit = all.minSignedDistance(vertices[i]);
    const Primitive& p = primitives[hit.primitive];
    if (p.size == 1 && slot[p.spheres[0]] >= 0)
    {
      owner[i] = slot[p.spheres[0]];
      rise[i] = std::abs(rest.minSignedDistance(vertices[i]).footprint.signedDistance) -
        std::abs(hit.footprint.signedDistance);
    }
  }
  for (int i = 0; i < n; ++i) // in vertex order: the same sums on any thread count
  {
    if (owner[i] >= 0)
    {
      gains[owner[i]] += rise[i];
    }
  }
  return gains;
}

MedialMesh withoutLoneSpheres(const MedialMesh& mesh, const std::vector<int>& drop)
{
  const std::vector<char> connected = connectedSpheres(mesh);
  std::vector<char> dropped(mesh.centers.size(), 0);
  for (int l : drop)
  {
    if (l < 0 || l >= mesh.sphereCount() || connected[l])
    {
      throw std::invalid_argument(
        "withoutLoneSpheres: sphere " + std::to_string(l) + " is not a lone sphere of the mesh");
    }
    dropped[l] = 1;
  }
  MedialMesh out;
  std::vector<int> index(mesh.centers.size(), -1);
  for (int l = 0; l < mesh.sphereCount(); ++l)
  {
    if (!dropped[l])
    {
      index[l] = out.sphereCount();
      out.centers.push_back(mesh.centers[l]);
      out.radii.push_back(mesh.radii[l]);
    }
  }
  for (const Edge& e : mesh.edges)
  {
    out.edges.push_back(Edge{index[e[0]], index[e[1]]});
  }
  for (const Triangle& t : mesh.triangles)
  {
    out.triangles.push_back(Triangle{index[t[0]], index[t[1]], index[t[2]]});
  }
  return out;
}
} // namespace dmat
