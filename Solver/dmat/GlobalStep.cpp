#include "dmat/GlobalStep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

CenterSolver::CenterSolver(const ArapModel& model)
{
  // The pattern: every pair of spheres of a primitive (whatever the
  // correspondences), so it and its ordering depend on the primitives only.
  std::vector<Eigen::Triplet<double>> triplets;
  for (const Primitive& p : model.primitives)
  {
    for (int a = 0; a < p.size; ++a)
    {
      for (int b = 0; b < p.size; ++b)
      {
        triplets.emplace_back(p.spheres[a], p.spheres[b], 0.0);
      }
    }
  }
  for (int l = 0; l < model.sphereCount; ++l)
  {
    triplets.emplace_back(l, l, 0.0);
  }
  matrix_.resize(model.sphereCount, model.sphereCount);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  pairOffsets_.resize(model.primitives.size());
  for (std::size_t j = 0; j < model.primitives.size(); ++j)
  {
    const Primitive& p = model.primitives[j];
    pairOffsets_[j].fill(-1);
    for (int a = 0; a < p.size; ++a)
    {
      for (int b = 0; b < p.size; ++b)
      {
        pairOffsets_[j][slotPair(a, b)] = valueOffset(matrix_, p.spheres[a], p.spheres[b]);
      }
    }
  }
  cholesky_.analyzePattern(matrix_);
  factor(model);
}

void CenterSolver::factor(const ArapModel& model)
{
  if (model.primitives.size() != pairOffsets_.size() || matrix_.rows() != model.sphereCount)
  {
    throw std::logic_error("CenterSolver: the model has other primitives");
  }
  // A_lm = sum_j S_j,ab (l = V_j[a], m = V_j[b]) + w |N(l)| delta_lm  (Eq. (21)).
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  for (std::size_t j = 0; j < model.primitives.size(); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      values[pairOffsets_[j][slotPair(a, a)]] += model.arapWeight;
      for (int b = 0; b < p.size; ++b)
      {
        values[pairOffsets_[j][slotPair(a, b)]] += model.pairWeight[j][slotPair(a, b)];
      }
    }
  }
  cholesky_.factorize(matrix_);
  if (cholesky_.info() != Eigen::Success)
  {
    throw std::runtime_error("stage 1 matrix is not positive definite");
  }
}

std::vector<Vec3> CenterSolver::solve(const ArapModel& model, const FrameMoments& moments,
  const std::vector<double>& radii, const RigidMotions& motions) const
{
  // b_l = sum_j [ p_j,a - R_j sum_b T_j,ab r_b + w (R_j c^_a + t_j) ]  (Eq. (21), Eq. (22))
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
  // changes from step to step while radii touch their positivity bound; nor
  // on the correspondences (every pair of a primitive's spheres is in it).
  centerIndex_.assign(model.sphereCount, -1);
  radiusIndex_.assign(model.sphereCount, -1);
  int unknowns = 0;
  for (int l = 0; l < model.sphereCount; ++l)
  {
    centerIndex_[l] = unknowns;
    unknowns += 3;
    radiusIndex_[l] = unknowns++;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (const Primitive& p : model.primitives)
  {
    for (int a = 0; a < p.size; ++a)
    {
      const int l = p.spheres[a];
      for (int b = 0; b < p.size; ++b)
      {
        const int m = p.spheres[b];
        for (int d = 0; d < 3; ++d)
        {
          triplets.emplace_back(centerIndex_[l] + d, centerIndex_[m] + d, 0.0);
          triplets.emplace_back(centerIndex_[l] + d, radiusIndex_[m], 0.0);
          triplets.emplace_back(radiusIndex_[m], centerIndex_[l] + d, 0.0);
        }
        triplets.emplace_back(radiusIndex_[l], radiusIndex_[m], 0.0);
      }
    }
  }
  for (int k = 0; k < unknowns; ++k)
  {
    // Every unknown has a diagonal entry (a fixed radius's row; a sphere in
    // no primitive).
    triplets.emplace_back(k, k, 0.0);
  }
  matrix_.resize(unknowns, unknowns);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  radiusUnknown_.assign(unknowns, -1);
  for (int l = 0; l < model.sphereCount; ++l)
  {
    radiusUnknown_[radiusIndex_[l]] = l;
  }
  diagonalOffsets_.resize(unknowns);
  for (int k = 0; k < unknowns; ++k)
  {
    diagonalOffsets_[k] = valueOffset(matrix_, k, k);
  }
  primitiveCount_ = model.primitives.size();
  pairOffsets_.assign(model.primitives.size(), {});
  for (std::size_t j = 0; j < model.primitives.size(); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      for (int b = 0; b < p.size; ++b)
      {
        const int l = p.spheres[a];
        const int m = p.spheres[b];
        PairOffsets& offsets = pairOffsets_[j][slotPair(a, b)];
        for (int d = 0; d < 3; ++d)
        {
          offsets.centers[d] = valueOffset(matrix_, centerIndex_[l] + d, centerIndex_[m] + d);
          offsets.centerRadius[d] = valueOffset(matrix_, centerIndex_[l] + d, radiusIndex_[m]);
          offsets.radiusCenter[d] = valueOffset(matrix_, radiusIndex_[m], centerIndex_[l] + d);
        }
        offsets.radii = valueOffset(matrix_, radiusIndex_[l], radiusIndex_[m]);
      }
    }
  }
  ldlt_.analyzePattern(matrix_);
  ++symbolicCount_;
}

void CenterRadiusSolver::fillStaticValues(const ArapModel& model)
{
  // S_ab on the centre and radius blocks and w |N(l)| on the centres; the
  // couplings R_j T_j,ab are added per solve.
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  for (std::size_t j = 0; j < model.primitives.size(); ++j)
  {
    const Primitive& p = model.primitives[j];
    for (int a = 0; a < p.size; ++a)
    {
      const int l = p.spheres[a];
      for (int d = 0; d < 3; ++d)
      {
        values[diagonalOffsets_[centerIndex_[l] + d]] += model.arapWeight;
      }
      for (int b = 0; b < p.size; ++b)
      {
        const double s = model.pairWeight[j][slotPair(a, b)];
        const PairOffsets& offsets = pairOffsets_[j][slotPair(a, b)];
        for (int d = 0; d < 3; ++d)
        {
          values[offsets.centers[d]] += s;
        }
        values[offsets.radii] += s;
      }
    }
  }
}

bool CenterRadiusSolver::solve(const ArapModel& model, const FrameMoments& moments,
  const RigidMotions& motions, const std::vector<char>& radiusFixed,
  std::vector<Vec3>& centers, std::vector<double>& radii, double damping)
{
  if (radiusFixed.size() != static_cast<std::size_t>(model.sphereCount))
  {
    throw std::invalid_argument("CenterRadiusSolver: one fixed flag per sphere expected");
  }
  if (matrix_.rows() != 4 * model.sphereCount || primitiveCount_ != model.primitives.size())
  {
    buildPattern(model);
  }
  fillStaticValues(model);
  fixRadiusRows(radiusFixed);
  Eigen::VectorXd rhs = addCouplings(model, moments, motions, radiusFixed, radii);
  if (damping > 0.0)
  {
    addDamping(model.sphereCount, radiusFixed, centers, radii, damping, rhs);
  }
  if (!factorize(model.sphereCount, radiusFixed, centers, radii, rhs))
  {
    return false;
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

bool CenterRadiusSolver::isFixedRadius(int unknown, const std::vector<char>& radiusFixed) const
{
  const int l = radiusUnknown_[unknown];
  return l >= 0 && radiusFixed[l];
}

void CenterRadiusSolver::fixRadiusRows(const std::vector<char>& radiusFixed)
{
  // A fixed radius's row and column: 1 on the diagonal, 0 elsewhere (its
  // coupling to the other unknowns moves to their right-hand sides).
  double* values = matrix_.valuePtr();
  for (int col = 0; col < matrix_.outerSize(); ++col)
  {
    const bool fixedCol = isFixedRadius(col, radiusFixed);
    for (int k = matrix_.outerIndexPtr()[col]; k < matrix_.outerIndexPtr()[col + 1]; ++k)
    {
      const int row = matrix_.innerIndexPtr()[k];
      if (fixedCol || isFixedRadius(row, radiusFixed))
      {
        values[k] = row == col ? 1.0 : 0.0;
      }
    }
  }
}

Eigen::VectorXd CenterRadiusSolver::addCouplings(const ArapModel& model,
  const FrameMoments& moments, const RigidMotions& motions, const std::vector<char>& radiusFixed,
  const std::vector<double>& radii)
{
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(matrix_.rows());
  double* values = matrix_.valuePtr();
  const double w = model.arapWeight;
  for (int j = 0; j < static_cast<int>(model.primitives.size()); ++j)
  {
    const Primitive& p = model.primitives[j];
    const Mat3& rotation = motions.rotations[j];
    for (int a = 0; a < p.size; ++a)
    {
      const int l = p.spheres[a];
      // Centre rows (Eq. (21), Eq. (22)): p_j,a + w (R_j c^_a + t_j), and the fixed
      // radii's coupling moved to the right-hand side.
      Vec3 bc = moments.targetSum[j][a] +
        w * (rotation * model.localReference[j][a] + motions.translations[j]);
      // Radius row (Eq. (25)): <R_j, M_j,a>.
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
          const PairOffsets& offsets = pairOffsets_[j][slotPair(a, b)];
          for (int d = 0; d < 3; ++d)
          {
            values[offsets.centerRadius[d]] += coupling[d];
            values[offsets.radiusCenter[d]] += coupling[d];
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
  return rhs;
}

void CenterRadiusSolver::addDamping(int sphereCount, const std::vector<char>& radiusFixed,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, double damping,
  Eigen::VectorXd& rhs)
{
  double* values = matrix_.valuePtr();
  // Marquardt's scaling by the diagonal, with the mean diagonal of the
  // centres and of the free radii as floors: an unknown that E hardly sees
  // has a tiny diagonal and would otherwise get no damping at all.
  double centerMean = 0.0, radiusMean = 0.0;
  int freeRadii = 0;
  for (int l = 0; l < sphereCount; ++l)
  {
    for (int d = 0; d < 3; ++d)
    {
      centerMean += values[diagonalOffsets_[centerIndex_[l] + d]];
    }
    if (!radiusFixed[l])
    {
      radiusMean += values[diagonalOffsets_[radiusIndex_[l]]];
      ++freeRadii;
    }
  }
  centerMean /= 3.0 * std::max(sphereCount, 1);
  radiusMean /= std::max(freeRadii, 1);
  for (int l = 0; l < sphereCount; ++l)
  {
    for (int d = 0; d < 3; ++d)
    {
      double& a = values[diagonalOffsets_[centerIndex_[l] + d]];
      const double mu = damping * std::max(a, centerMean);
      rhs[centerIndex_[l] + d] += mu * centers[l][d];
      a += mu;
    }
    if (!radiusFixed[l])
    {
      double& a = values[diagonalOffsets_[radiusIndex_[l]]];
      const double mu = damping * std::max(a, radiusMean);
      rhs[radiusIndex_[l]] += mu * radii[l];
      a += mu;
    }
  }
}

bool CenterRadiusSolver::factorize(int sphereCount, const std::vector<char>& radiusFixed,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, Eigen::VectorXd& rhs)
{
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
      if (!isFixedRadius(k, radiusFixed))
      {
        diagonal += std::abs(matrix_.coeff(k, k));
        ++freeUnknowns;
      }
    }
    const double mu = 1e-9 * std::max(diagonal / std::max(freeUnknowns, 1), 1e-300);
    for (int l = 0; l < sphereCount; ++l)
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
  return true;
}
} // namespace dmat
