#pragma once
// Vertices that no triangle uses (a stray `v` line in an OBJ, a point left in
// a VTK data set) are not surface: counted, they would inflate the bounding
// box the errors are relative to and become samples of the medial axis
// transform. The fit and the transform drop them here and report how many.
#include "dmat/Types.h"

#include <vector>

namespace dmat
{
/// The indices of the vertices some triangle uses, in increasing order
/// (every index of a triangle must be below `vertexCount`).
std::vector<int> referencedVertices(const std::vector<Triangle>& triangles, std::size_t vertexCount);

/// The points at `indices`, in that order.
std::vector<Vec3> selectedPoints(const std::vector<Vec3>& points, const std::vector<int>& indices);

/// The surface with only its referenced vertices (in their order) and the
/// triangles renumbered to them: the same triangles in space.
TriangleSurface withoutUnreferencedVertices(const TriangleSurface& surface);
} // namespace dmat
