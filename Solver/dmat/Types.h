#pragma once
// Basic numeric types of the solver. Eigen's fixed-size 3-vectors are not
// vectorised-aligned types, so they live safely in std::vector.
#include <Eigen/Dense>

#include <array>
#include <vector>

namespace dmat
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Triangle = std::array<int, 3>;
using Edge = std::array<int, 2>;

/// A triangle surface: vertex positions and 0-based triangles.
struct TriangleSurface
{
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
};

/// Length of the diagonal of the axis-aligned bounding box of the points
/// (0 for an empty set).
double boundingBoxDiagonal(const std::vector<Vec3>& points);
} // namespace dmat
