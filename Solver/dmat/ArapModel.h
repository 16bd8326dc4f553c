#pragma once
// The per-sequence constants of the energy E (Eq. 8) and its local and global
// steps (appendix Sec. 2-3).
//
// With the correspondences fixed, every per-vertex sum of the local and
// global steps factors through a few per-primitive moments:
//   S_j,ab = sum_{i in C_j} a_ia a_ib           (sequence constant)
//   T_j,ab = sum_{i in C_j} a_ia a_ib u_ij      (sequence constant)
//   p_j,a  = sum_{i in C_j} a_ia v_i            (per frame)
//   M_j,a  = sum_{i in C_j} a_ia v_i u_ij^T     (per frame)
// since R_j u_ij is the only per-iteration quantity and it is linear in u_ij.
// So an iteration costs O(primitives), not O(vertices); only the energy
// itself is evaluated per vertex (directly, without cancellation).
#include "dmat/Correspondence.h"
#include "dmat/MedialMesh.h"

#include <Eigen/SparseCholesky>

#include <array>
#include <vector>

namespace dmat
{
/// Slot pair (a, b) of a primitive's spheres, a, b in 0..2, as one index.
inline int slotPair(int a, int b) { return 3 * a + b; }

struct ArapModel
{
  int sphereCount = 0;
  double arapWeight = 1.0;
  std::vector<Primitive> primitives;
  std::vector<Correspondence> correspondences;       ///< one per surface vertex
  std::vector<std::vector<int>> verticesOfPrimitive; ///< C_j, ascending
  std::vector<std::array<Vec3, 3>> localReference;   ///< c^0_l - mean_{V_j} c^0 (Eq. 10)
  std::vector<std::array<double, 9>> pairWeight;     ///< S_j,ab
  std::vector<std::array<Vec3, 9>> pairNormal;       ///< T_j,ab
  std::vector<int> membership;                       ///< |N(l)|
  /// Some correspondence has a_il > 0: otherwise r_l is not an unknown of
  /// stage 2 (Eq. 26 remark) and keeps its value.
  std::vector<char> radiusTouched;
};

/// Builds the constants from the reference medial mesh, its primitives and
/// the reference-frame correspondences. Throws std::invalid_argument if a
/// correspondence names a primitive out of range or the weight is not > 0.
ArapModel buildArapModel(const MedialMesh& reference, std::vector<Primitive> primitives,
  std::vector<Correspondence> correspondences, double arapWeight);

/// The per-frame target moments p_j,a and M_j,a.
struct FrameMoments
{
  std::vector<std::array<Vec3, 3>> targetSum;
  std::vector<std::array<Mat3, 3>> targetNormal;
};
FrameMoments computeFrameMoments(const ArapModel& model, const std::vector<Vec3>& vertices);

/// (R_j, t_j) per primitive.
struct RigidMotions
{
  std::vector<Mat3> rotations;
  std::vector<Vec3> translations;
};
RigidMotions identityMotions(const ArapModel& model);

/// The rotation nearest to D in the Frobenius sense: D = U S V^T, R = U V^T,
/// with the last column of U flipped when det(U V^T) < 0 (Eq. 16-17). For a
/// well-conditioned D with det(D) > 0 (most primitives) U V^T is computed as
/// the polar factor by Newton's iteration (the same matrix to ~1e-15, several
/// times faster than the SVD); otherwise by the SVD.
Mat3 nearestRotation(const Mat3& D);

/// Local step (Sec. 2): t_j = mean of the primitive's centres (Eq. 11) and R_j
/// from the SVD of D_j (Eq. 15-17), for every primitive. A primitive whose D_j
/// vanishes (nothing constrains its rotation) keeps its previous rotation.
void localStep(const ArapModel& model, const FrameMoments& moments,
  const std::vector<Vec3>& centers, const std::vector<double>& radii, RigidMotions& motions);

/// E of Eq. (8), evaluated directly per vertex and per primitive sphere.
double arapEnergy(const ArapModel& model, const std::vector<Vec3>& vertices,
  const std::vector<Vec3>& centers, const std::vector<double>& radii,
  const RigidMotions& motions);

/// Global stage 1 (Eq. 20-23): the centres minimising E with rotations,
/// translations and radii fixed. The N x N matrix (the same for x, y and z)
/// depends only on the model, so it is factored once, here.
class CenterSolver
{
public:
  explicit CenterSolver(const ArapModel& model);
  std::vector<Vec3> solve(const ArapModel& model, const FrameMoments& moments,
    const std::vector<double>& radii, const RigidMotions& motions) const;

private:
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> cholesky_;
};

/// Global stage 2 (Eq. 24-26): centres and radii minimising E with rotations
/// and translations fixed. Radii marked fixed (untouched by correspondences,
/// or held at the positivity bound) are not unknowns and keep the given
/// values. The matrix pattern (every radius an unknown; a fixed one gets the
/// row r_m = its value) and its symbolic factorisation are made once per
/// model; every solve refactors numerically.
class CenterRadiusSolver
{
public:
  /// Returns false if the matrix could not be factored (not positive definite).
  bool solve(const ArapModel& model, const FrameMoments& moments, const RigidMotions& motions,
    const std::vector<char>& radiusFixed, std::vector<Vec3>& centers,
    std::vector<double>& radii);

  int symbolicFactorizations() const { return symbolicCount_; }
  /// Solves whose matrix was only semi-definite and got the regularisation.
  int regularizedSolves() const { return regularizedCount_; }

private:
  void buildPattern(const ArapModel& model);

  std::vector<int> centerIndex_, radiusIndex_; ///< each sphere's unknowns
  std::vector<int> radiusUnknown_; ///< per unknown: its sphere if a radius, else -1
  Eigen::SparseMatrix<double> matrix_;
  std::vector<double> staticValues_; ///< the R-independent part of the values
  /// Value offsets of the centre-radius coupling entries, per primitive and
  /// slot pair (a, b): (c_a[d], r_b) and (r_a, c_b[d]); -1 where not present.
  std::vector<std::array<std::array<int, 6>, 9>> couplingOffsets_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  int symbolicCount_ = 0;
  int regularizedCount_ = 0;
};
} // namespace dmat
