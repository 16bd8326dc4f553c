#pragma once
// Minimal Wavefront OBJ reading for triangle surfaces: "v x y z" and
// "f a b c ..." lines (a, b, c may be "i", "i/t", "i//n" or "i/t/n", 1-based or
// negative = relative). Polygons with more than three vertices are split into
// a fan. Every other line (vn, vt, g, o, s, usemtl, comments) is ignored.
#include "dmat/Types.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace dmat
{
/// A malformed OBJ file: what() names the source and line.
class ObjFormatError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Throws ObjFormatError on unreadable file, malformed numbers, non-finite
/// coordinates, out-of-range indices, a face with fewer than 3 vertices, or a
/// file with no vertex or no face.
TriangleSurface readObjFile(const std::string& path);
TriangleSurface readObj(std::istream& in, const std::string& sourceName = "<stream>");

/// Writes "v" and "f" lines (1-based), 17 significant digits.
void writeObjFile(const std::string& path, const TriangleSurface& surface);

/// Sorts file paths by the integer formed by the digits of their file names
/// (so "frame2.obj" < "frame10.obj"); ties, and names without digits, fall
/// back to plain string order.
std::vector<std::string> sortedNumerically(std::vector<std::string> paths);
} // namespace dmat
