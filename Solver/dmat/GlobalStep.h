#pragma once
// The global step of the fit (appendix Sec. 3): the spheres minimising E with
// the rigid motions fixed; stage 1 moves the centres (Eq. (20), Eq. (21),
// Eq. (22), Eq. (23)), stage 2 the centres and the radii (Eq. (24), Eq. (25),
// Eq. (26)).
#include "dmat/ArapModel.h"

#include <Eigen/SparseCholesky>

#include <array>
#include <vector>

namespace dmat
{
/// Global stage 1 (Eq. (20), Eq. (21), Eq. (22), Eq. (23)): the centres
/// minimising E with rotations,
/// translations and radii fixed. The N x N matrix (the same for x, y and z)
/// depends only on the model, so it is factored once per model; its pattern
/// (every pair of spheres of a primitive) and ordering depend only on the
/// primitives, so a model with new correspondences is only refactored.
class CenterSolver
{
public:
  explicit CenterSolver(const ArapModel& model);
  /// Factors the matrix of `model`, which has the primitives of the model
  /// this solver was made for (new correspondences).
  void factor(const ArapModel& model);
  std::vector<Vec3> solve(const ArapModel& model, const FrameMoments& moments,
    const std::vector<double>& radii, const RigidMotions& motions) const;

private:
  Eigen::SparseMatrix<double> matrix_;
  std::vector<std::array<int, 9>> pairOffsets_; ///< value offset of (V_j[a], V_j[b])
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> cholesky_;
};

/// Global stage 2 (Eq. (24), Eq. (25), Eq. (26)): centres and radii minimising E with
/// rotations and translations fixed. Radii marked fixed (untouched by
/// correspondences, or held at the positivity bound) are not unknowns and
/// keep the given values. The matrix pattern (every pair of spheres of a
/// primitive; every radius an unknown, a fixed one gets the row r_m = its
/// value) and its symbolic factorisation depend only on the primitives, so
/// they are made once; every solve refactors numerically.
class CenterRadiusSolver
{
public:
  /// Returns false if the matrix could not be factored (not positive definite).
  /// `centers` and `radii` hold the current state on entry (the fixed
  /// radii's values, and the point the damping pulls towards) and the
  /// solution on return. `damping` lambda >= 0 adds mu_k (x_k - current_k)^2
  /// for every free unknown, mu_k = lambda max(A_kk, the mean A_kk of its
  /// kind) (a Levenberg-Marquardt step with a floor): where E barely
  /// constrains a combination of unknowns (a slab's spheres inflating along
  /// its tangent planes) the step along it stays short, and E still cannot
  /// rise (E(new) + damping term <= E(current)).
  bool solve(const ArapModel& model, const FrameMoments& moments, const RigidMotions& motions,
    const std::vector<char>& radiusFixed, std::vector<Vec3>& centers,
    std::vector<double>& radii, double damping = 0.0);

  int symbolicFactorizations() const { return symbolicCount_; }
  /// Solves whose matrix was only semi-definite and got the regularisation.
  int regularizedSolves() const { return regularizedCount_; }

private:
  void buildPattern(const ArapModel& model);
  /// The matrix values of `model` (every R-independent entry, coupling 0).
  void fillStaticValues(const ArapModel& model);
  /// Unknown `unknown` is a radius held fixed.
  bool isFixedRadius(int unknown, const std::vector<char>& radiusFixed) const;
  /// A fixed radius's row and column become the identity's.
  void fixRadiusRows(const std::vector<char>& radiusFixed);
  /// The rotation-dependent entries (the centre-radius couplings R_j T_j,ab)
  /// and the right-hand side, Eq. (21), Eq. (22), Eq. (25); a fixed radius's
  /// coupling moves to the right-hand side, its own row reads r_l = radii[l].
  Eigen::VectorXd addCouplings(const ArapModel& model, const FrameMoments& moments,
    const RigidMotions& motions, const std::vector<char>& radiusFixed,
    const std::vector<double>& radii);
  /// The Levenberg-Marquardt damping of solve(): mu_k on the diagonal, mu_k
  /// times the current value on the right-hand side.
  void addDamping(int sphereCount, const std::vector<char>& radiusFixed,
    const std::vector<Vec3>& centers, const std::vector<double>& radii, double damping,
    Eigen::VectorXd& rhs);
  /// Factors the matrix; a semi-definite one gets a pull of every unknown to
  /// its current value (a billionth of the mean diagonal) first. False if
  /// even that cannot be factored.
  bool factorize(int sphereCount, const std::vector<char>& radiusFixed,
    const std::vector<Vec3>& centers, const std::vector<double>& radii, Eigen::VectorXd& rhs);

  /// Value offsets of one slot pair (a, b) of a primitive: centre-centre per
  /// coordinate, radius-radius, and the centre-radius couplings
  /// (c_a[d], r_b) and (r_a, c_b[d]).
  struct PairOffsets
  {
    std::array<int, 3> centers{};
    int radii = 0;
    std::array<int, 3> centerRadius{}, radiusCenter{};
  };
  std::size_t primitiveCount_ = 0;
  std::vector<int> centerIndex_, radiusIndex_; ///< each sphere's unknowns
  std::vector<int> radiusUnknown_; ///< per unknown: its sphere if a radius, else -1
  std::vector<int> diagonalOffsets_; ///< per unknown
  Eigen::SparseMatrix<double> matrix_;
  std::vector<std::array<PairOffsets, 9>> pairOffsets_; ///< per primitive and slot pair
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  int symbolicCount_ = 0;
  int regularizedCount_ = 0;
};
} // namespace dmat
