#include "dmat/ArapModel.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dmat
{
ArapModel buildArapModel(const MedialMesh& reference, std::vector<Primitive> primitives,
  std::vector<Correspondence> correspondences, double arapWeight)
{
  if (!(arapWeight > 0.0) || !std::isfinite(arapWeight))
  {
    throw std::invalid_argument("the ARAP weight must be positive and finite");
  }
  ArapModel model;
  model.sphereCount = reference.sphereCount();
  model.arapWeight = arapWeight;
  model.primitives = std::move(primitives);
  model.correspondences = std::move(correspondences);
  const int primitiveCount = static_cast<int>(model.primitives.size());

  model.verticesOfPrimitive.assign(primitiveCount, {});
  for (int i = 0; i < static_cast<int>(model.correspondences.size()); ++i)
  {
    const int j = model.correspondences[i].primitive;
    if (j < 0 || j >= primitiveCount)
    {
      throw std::invalid_argument(
        "correspondence of vertex " + std::to_string(i) + " names no primitive");
    }
    model.verticesOfPrimitive[j].push_back(i);
  }

  model.membership.assign(model.sphereCount, 0);
  model.radiusTouched.assign(model.sphereCount, 0);
  model.localReference.resize(primitiveCount);
  model.pairWeight.resize(primitiveCount);
  model.pairNormal.resize(primitiveCount);
  for (int j = 0; j < primitiveCount; ++j)
  {
    const Primitive& p = model.primitives[j];
    // Eq. (10): each primitive's reference spheres in a frame centred on it.
    Vec3 mean = Vec3::Zero();
    for (int a = 0; a < p.size; ++a)
    {
      mean += reference.centers[p.spheres[a]];
      ++model.membership[p.spheres[a]];
    }
    mean /= p.size;
    for (int a = 0; a < 3; ++a)
    {
      model.localReference[j][a] =
        a < p.size ? Vec3(reference.centers[p.spheres[a]] - mean) : Vec3::Zero();
    }
    model.pairWeight[j].fill(0.0);
    model.pairNormal[j].fill(Vec3::Zero());
    for (int i : model.verticesOfPrimitive[j])
    {
      const Correspondence& c = model.correspondences[i];
      for (int a = 0; a < p.size; ++a)
      {
        if (c.barycentric[a] > 0.0)
        {
          model.radiusTouched[p.spheres[a]] = 1;
        }
        for (int b = 0; b < p.size; ++b)
        {
          const double w = c.barycentric[a] * c.barycentric[b];
          model.pairWeight[j][slotPair(a, b)] += w;
          model.pairNormal[j][slotPair(a, b)] += w * c.normal;
        }
      }
    }
  }
  return model;
}

FrameMoments computeFrameMoments(const ArapModel& model, const std::vector<Vec3>& vertices)
{
  if (vertices.size() != model.correspondences.size())
  {
    throw std::invalid_argument("frame has " + std::to_string(vertices.size()) +
      " vertices, the correspondences " + std::to_string(model.correspondences.size()));
  }
  const int primitiveCount = static_cast<int>(model.primitives.size());
  FrameMoments moments;
  moments.targetSum.resize(primitiveCount);
  moments.targetNormal.resize(primitiveCount);
  for (int j = 0; j < primitiveCount; ++j)
  {
    std::array<Vec3, 3> sum{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    std::array<Mat3, 3> outer{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
    for (int i : model.verticesOfPrimitive[j])
    {
      const Correspondence& c = model.correspondences[i];
      const Mat3 vu = vertices[i] * c.normal.transpose();
      for (int a = 0; a < model.primitives[j].size; ++a)
      {
        sum[a] += c.barycentric[a] * vertices[i];
        outer[a] += c.barycentric[a] * vu;
      }
    }
    moments.targetSum[j] = sum;
    moments.targetNormal[j] = outer;
  }
  return moments;
}

RigidMotions identityMotions(const ArapModel& model)
{
  RigidMotions motions;
  motions.rotations.assign(model.primitives.size(), Mat3::Identity());
  motions.translations.assign(model.primitives.size(), Vec3::Zero());
  return motions;
}

double arapEnergy(const ArapModel& model, const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const RigidMotions& motions)
{
  double q = 0.0;
  for (int i = 0; i < static_cast<int>(model.correspondences.size()); ++i)
  {
    const Correspondence& c = model.correspondences[i];
    const Primitive& p = model.primitives[c.primitive];
    Vec3 center = Vec3::Zero();
    double radius = 0.0;
    for (int a = 0; a < p.size; ++a)
    {
      center += c.barycentric[a] * centers[p.spheres[a]];
      radius += c.barycentric[a] * radii[p.spheres[a]];
    }
    // Q_j: c_ij + R_j u_ij r_ij - v_i.
    q += (center + radius * (motions.rotations[c.primitive] * c.normal) - vertices[i])
           .squaredNorm();
  }
  double arap = 0.0;
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      // W_j: R_j c^_l + t_j - c_l.
      arap += (motions.rotations[j] * model.localReference[j][a] + motions.translations[j] -
        centers[p.spheres[a]])
                .squaredNorm();
    }
  }
  return q + model.arapWeight * arap;
}

} // namespace dmat
