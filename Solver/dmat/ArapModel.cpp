#include "dmat/ArapModel.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
/// Frobenius inner product <A, B> = trace(A^T B).
double frobenius(const Mat3& a, const Mat3& b) { return a.cwiseProduct(b).sum(); }

/// Value offset of entry (row, col) in a compressed column-major matrix.
int valueOffset(const Eigen::SparseMatrix<double>& m, int row, int col)
{
  const int* inner = m.innerIndexPtr();
  const int* begin = inner + m.outerIndexPtr()[col];
  const int* end = inner + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row)
  {
    throw std::logic_error("CenterRadiusSolver: entry missing from the pattern");
  }
  return static_cast<int>(it - inner);
}
} // namespace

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

namespace
{
/// R = U V^T from the SVD of D, the last column of U flipped when
/// det(U V^T) < 0 (Eq. 16-17).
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

CenterSolver::CenterSolver(const ArapModel& model)
{
  // A_lm = sum_j S_j,ab (l = V_j[a], m = V_j[b]) + w |N(l)| delta_lm.
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      triplets.emplace_back(p.spheres[a], p.spheres[a], model.arapWeight);
      for (int b = 0; b < p.size; ++b)
      {
        const double s = model.pairWeight[j][slotPair(a, b)];
        if (s != 0.0)
        {
          triplets.emplace_back(p.spheres[a], p.spheres[b], s);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> a(model.sphereCount, model.sphereCount);
  a.setFromTriplets(triplets.begin(), triplets.end());
  cholesky_.compute(a);
  if (cholesky_.info() != Eigen::Success)
  {
    throw std::runtime_error("stage 1 matrix is not positive definite");
  }
}

std::vector<Vec3> CenterSolver::solve(const ArapModel& model, const FrameMoments& moments,
  const std::vector<double>& radii, const RigidMotions& motions) const
{
  // b_l = sum_j [ p_j,a - R_j sum_b T_j,ab r_b + w (R_j c^_a + t_j) ]  (Eq. 21-22)
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(model.sphereCount, 3);
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    const Mat3& rotation = motions.rotations[j];
    for (int a = 0; a < p.size; ++a)
    {
      Vec3 normalSum = Vec3::Zero();
      for (int b = 0; b < p.size; ++b)
      {
        normalSum += radii[p.spheres[b]] * model.pairNormal[j][slotPair(a, b)];
      }
      const Vec3 b = moments.targetSum[j][a] - rotation * normalSum +
        model.arapWeight * (rotation * model.localReference[j][a] + motions.translations[j]);
      rhs.row(p.spheres[a]) += b.transpose();
    }
  }
  const Eigen::MatrixX3d x = cholesky_.solve(rhs);
  std::vector<Vec3> centers(model.sphereCount);
  for (int l = 0; l < model.sphereCount; ++l)
  {
    centers[l] = x.row(l).transpose();
  }
  return centers;
}

void CenterRadiusSolver::buildPattern(const ArapModel& model)
{
  // Every radius is an unknown here; a fixed radius r_m becomes the row
  // r_m = (given value) in solve(). The pattern, and so the symbolic
  // factorisation, then never depends on which radii are fixed, which
  // changes from step to step while radii touch their positivity bound.
  centerIndex_.assign(model.sphereCount, -1);
  radiusIndex_.assign(model.sphereCount, -1);
  int unknowns = 0;
  for (int l = 0; l < model.sphereCount; ++l)
  {
    centerIndex_[l] = unknowns;
    unknowns += 3;
    radiusIndex_[l] = unknowns++;
  }
  // Static part: S_ab on the centre and radius blocks, w |N(l)| on the
  // centres; the coupling entries enter the pattern with value 0.
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      const int l = p.spheres[a];
      for (int d = 0; d < 3; ++d)
      {
        triplets.emplace_back(centerIndex_[l] + d, centerIndex_[l] + d, model.arapWeight);
      }
      for (int b = 0; b < p.size; ++b)
      {
        const int m = p.spheres[b];
        const double s = model.pairWeight[j][slotPair(a, b)];
        if (s == 0.0)
        {
          continue;
        }
        for (int d = 0; d < 3; ++d)
        {
          triplets.emplace_back(centerIndex_[l] + d, centerIndex_[m] + d, s);
          triplets.emplace_back(centerIndex_[l] + d, radiusIndex_[m], 0.0);
          triplets.emplace_back(radiusIndex_[m], centerIndex_[l] + d, 0.0);
        }
        triplets.emplace_back(radiusIndex_[l], radiusIndex_[m], s);
      }
    }
  }
  for (int l = 0; l < model.sphereCount; ++l)
  {
    // Every radius has a diagonal entry (its row when fixed), also one that
    // no correspondence touches.
    triplets.emplace_back(radiusIndex_[l], radiusIndex_[l], 0.0);
  }
  matrix_.resize(unknowns, unknowns);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  staticValues_.assign(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros());
  radiusUnknown_.assign(unknowns, -1);
  for (int l = 0; l < model.sphereCount; ++l)
  {
    radiusUnknown_[radiusIndex_[l]] = l;
  }

  couplingOffsets_.assign(model.primitives.size(), {});
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < 3; ++a)
    {
      for (int b = 0; b < 3; ++b)
      {
        auto& offsets = couplingOffsets_[j][slotPair(a, b)];
        offsets.fill(-1);
        if (a >= p.size || b >= p.size || model.pairWeight[j][slotPair(a, b)] == 0.0)
        {
          continue;
        }
        const int l = p.spheres[a];
        const int m = p.spheres[b];
        for (int d = 0; d < 3; ++d)
        {
          offsets[d] = valueOffset(matrix_, centerIndex_[l] + d, radiusIndex_[m]);
          offsets[3 + d] = valueOffset(matrix_, radiusIndex_[m], centerIndex_[l] + d);
        }
      }
    }
  }
  ldlt_.analyzePattern(matrix_);
  ++symbolicCount_;
}

bool CenterRadiusSolver::solve(const ArapModel& model, const FrameMoments& moments,
  const RigidMotions& motions, const std::vector<char>& radiusFixed,
  std::vector<Vec3>& centers, std::vector<double>& radii)
{
  if (radiusFixed.size() != static_cast<std::size_t>(model.sphereCount))
  {
    throw std::invalid_argument("CenterRadiusSolver: one fixed flag per sphere expected");
  }
  if (matrix_.rows() != 4 * model.sphereCount)
  {
    buildPattern(model);
  }
  std::copy(staticValues_.begin(), staticValues_.end(), matrix_.valuePtr());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(matrix_.rows());
  double* values = matrix_.valuePtr();
  // A fixed radius's row and column: 1 on the diagonal, 0 elsewhere (its
  // coupling to the other unknowns moves to their right-hand sides below).
  const auto isFixedRadius = [&](int unknown) {
    const int l = radiusUnknown_[unknown];
    return l >= 0 && radiusFixed[l];
  };
  for (int col = 0; col < matrix_.outerSize(); ++col)
  {
    const bool fixedCol = isFixedRadius(col);
    for (int k = matrix_.outerIndexPtr()[col]; k < matrix_.outerIndexPtr()[col + 1]; ++k)
    {
      const int row = matrix_.innerIndexPtr()[k];
      if (fixedCol || isFixedRadius(row))
      {
        values[k] = row == col ? 1.0 : 0.0;
      }
    }
  }
  const double w = model.arapWeight;
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    const Mat3& rotation = motions.rotations[j];
    for (int a = 0; a < p.size; ++a)
    {
      const int l = p.spheres[a];
      // Centre rows (Eq. 21-22): p_j,a + w (R_j c^_a + t_j), and the fixed
      // radii's coupling moved to the right-hand side.
      Vec3 bc = moments.targetSum[j][a] +
        w * (rotation * model.localReference[j][a] + motions.translations[j]);
      // Radius row (Eq. 25): <R_j, M_j,a>.
      double br = frobenius(rotation, moments.targetNormal[j][a]);
      for (int b = 0; b < p.size; ++b)
      {
        const int m = p.spheres[b];
        const double s = model.pairWeight[j][slotPair(a, b)];
        if (s == 0.0)
        {
          continue;
        }
        const Vec3 coupling = rotation * model.pairNormal[j][slotPair(a, b)]; // R_j T_j,ab
        if (!radiusFixed[m])
        {
          const auto& offsets = couplingOffsets_[j][slotPair(a, b)];
          for (int d = 0; d < 3; ++d)
          {
            values[offsets[d]] += coupling[d];
            values[offsets[3 + d]] += coupling[d];
          }
        }
        else
        {
          bc -= coupling * radii[m];
          br -= s * radii[m];
        }
      }
      for (int d = 0; d < 3; ++d)
      {
        rhs[centerIndex_[l] + d] += bc[d];
      }
      if (!radiusFixed[l])
      {
        rhs[radiusIndex_[l]] += br;
      }
    }
  }
  for (int l = 0; l < model.sphereCount; ++l)
  {
    if (radiusFixed[l])
    {
      rhs[radiusIndex_[l]] = radii[l];
    }
  }
  ldlt_.factorize(matrix_);
  if (ldlt_.info() != Eigen::Success)
  {
    // Only semi-definite: E does not determine some combination of the
    // unknowns (for instance a slab whose vertices all lie on one side, with
    // the whole mesh: moving every centre along its normal while shrinking
    // the radii leaves E unchanged). A pull of every unknown to its current
    // value, a billionth of the mean diagonal, picks the solution nearest the
    // current state and changes nothing measurable elsewhere.
    // (The mean over the free unknowns: a fixed radius's row is the identity.)
    double diagonal = 0.0;
    int freeUnknowns = 0;
    for (int k = 0; k < matrix_.rows(); ++k)
    {
      if (!isFixedRadius(k))
      {
        diagonal += std::abs(matrix_.coeff(k, k));
        ++freeUnknowns;
      }
    }
    const double mu = 1e-9 * std::max(diagonal / std::max(freeUnknowns, 1), 1e-300);
    for (int l = 0; l < model.sphereCount; ++l)
    {
      for (int d = 0; d < 3; ++d)
      {
        matrix_.coeffRef(centerIndex_[l] + d, centerIndex_[l] + d) += mu;
        rhs[centerIndex_[l] + d] += mu * centers[l][d];
      }
      matrix_.coeffRef(radiusIndex_[l], radiusIndex_[l]) += mu;
      rhs[radiusIndex_[l]] += mu * radii[l];
    }
    ldlt_.factorize(matrix_);
    ++regularizedCount_;
    if (ldlt_.info() != Eigen::Success)
    {
      return false;
    }
  }
  const Eigen::VectorXd x = ldlt_.solve(rhs);
  if (!x.allFinite())
  {
    return false;
  }
  for (int l = 0; l < model.sphereCount; ++l)
  {
    centers[l] = x.segment<3>(centerIndex_[l]);
    if (!radiusFixed[l])
    {
      radii[l] = x[radiusIndex_[l]];
    }
  }
  return true;
}
} // namespace dmat
