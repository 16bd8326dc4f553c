#include "dmat/LocalStep.h"

#include <Eigen/SVD>

#include <cmath>

namespace dmat
{
namespace
{
/// R = U V^T from the SVD of D, the last column of U flipped when
/// det(U V^T) < 0 (Eq. (16), Eq. (17)).
Mat3 nearestRotationBySvd(const Mat3& D)
{
  const Eigen::JacobiSVD<Mat3> svd(D, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3& v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0)
  {
    // Eq. (17): flip the direction of the smallest singular value (Eigen
    // orders them decreasingly, so it is the last column).
    u.col(2) = -u.col(2);
  }
  return u * v.transpose();
}

/// The orthogonal polar factor of D (which is U V^T) by Newton's iteration
/// X <- (g X + X^-T / g) / 2 with Higham's determinant scaling g, when D is
/// well conditioned with det(D) > 0 (then U V^T is a rotation and Eq. (17)
/// flips nothing). False when D is not, or the iteration does not settle.
bool polarRotation(const Mat3& D, Mat3& rotation)
{
  const double norm = D.norm();
  if (!(norm > 0.0) || !std::isfinite(norm))
  {
    return false;
  }
  Mat3 x = D / norm;
  // With |X|_F = 1, det X = s1 s2 s3 <= s3 / 2: det X > 1e-3 keeps the
  // condition number of D below 500, where a handful of steps converge.
  bool scaled = true;
  for (int k = 0; k < 30; ++k)
  {
    Mat3 cofactor; // det(X) X^-T
    cofactor.col(0) = x.col(1).cross(x.col(2));
    cofactor.col(1) = x.col(2).cross(x.col(0));
    cofactor.col(2) = x.col(0).cross(x.col(1));
    const double det = x.col(0).dot(cofactor.col(0));
    if (!(det > (k == 0 ? 1e-3 : 0.0)))
    {
      return false;
    }
    const double g = scaled ? std::cbrt(1.0 / det) : 1.0;
    const Mat3 next = 0.5 * (g * x + cofactor / (g * det));
    const double change = (next - x).norm();
    x = next;
    if (change < 1e-9)
    {
      if (!scaled)
      {
        // Quadratic convergence: this step took the error to ~1e-16; one
        // more symmetrises the rounding.
        cofactor.col(0) = x.col(1).cross(x.col(2));
        cofactor.col(1) = x.col(2).cross(x.col(0));
        cofactor.col(2) = x.col(0).cross(x.col(1));
        rotation = 0.5 * (x + cofactor / x.col(0).dot(cofactor.col(0)));
        return true;
      }
    }
    // Scaling speeds up the first steps; near the fixed point it would only
    // slow the quadratic convergence down.
    if (change < 1e-2)
    {
      scaled = false;
    }
  }
  return false;
}
} // namespace

Mat3 nearestRotation(const Mat3& D)
{
  Mat3 rotation;
  if (polarRotation(D, rotation))
  {
    return rotation;
  }
  return nearestRotationBySvd(D);
}

void localStep(const ArapModel& model, const FrameMoments& moments,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, RigidMotions& motions)
{
  const int primitiveCount = static_cast<int>(model.primitives.size());
  motions.rotations.resize(primitiveCount, Mat3::Identity());
  motions.translations.resize(primitiveCount, Vec3::Zero());
  const double w = model.arapWeight;
  // Serial on purpose, like arapEnergy and computeFrameMoments: run in
  // parallel (a few hundred primitives, several loops an iteration) they
  // made the horse's fit 0.86x as long alone but 4.4x as long with two fits
  // at once on the 2 cores (libgomp's barriers waiting on a descheduled
  // thread; measured with farm-bench, issue 14's speed work).
  for (int j = 0; j < primitiveCount; ++j)
  {
    const Primitive& p = model.primitives[j];
    Vec3 t = Vec3::Zero();
    for (int a = 0; a < p.size; ++a)
    {
      t += centers[p.spheres[a]];
    }
    t /= p.size; // Eq. (11)
    // Eq. (15) through the moments:
    //   sum_i (v_i - c_ij)(u_ij r_ij)^T
    //     = sum_b r_b M_j,b - sum_{a,b} r_b c_a T_j,ab^T.
    Mat3 D = Mat3::Zero();
    for (int a = 0; a < p.size; ++a)
    {
      const Vec3& ca = centers[p.spheres[a]];
      D += radii[p.spheres[a]] * moments.targetNormal[j][a];
      for (int b = 0; b < p.size; ++b)
      {
        D -= radii[p.spheres[b]] * ca * model.pairNormal[j][slotPair(a, b)].transpose();
      }
      D += w * (ca - t) * model.localReference[j][a].transpose();
    }
    motions.translations[j] = t;
    if (D.squaredNorm() > 0.0)
    {
      motions.rotations[j] = nearestRotation(D);
    }
  }
}

} // namespace dmat
