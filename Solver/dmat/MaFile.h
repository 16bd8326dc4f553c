#pragma once
// Q-MAT's medial mesh file format (.ma), 0-based:
//   nv ne nf
//   v x y z r        (nv lines)
//   e i j            (ne lines)
//   f i j k          (nf lines)
// Q-MAT+ writes tagged lines "e i j del feat" and "f i j k del"; entries whose
// `del` flag is non-zero are deleted and skipped. Blank lines and lines
// starting with '#' are ignored.
#include "dmat/MedialMesh.h"

#include <iosfwd>
#include <stdexcept>
#include <string>

namespace dmat
{
/// A malformed .ma file: what() names the source and line ("file.ma:12: ...").
class MaFormatError : public std::runtime_error
{
public:
  MaFormatError(const std::string& source, int line, const std::string& what);
  int line() const { return line_; }

private:
  int line_;
};

/// Parses a .ma stream; `sourceName` is used in error messages. The result is
/// validated (validateMedialMesh); a validation failure is also a
/// MaFormatError (line 0 when it is not tied to a line).
MedialMesh readMa(std::istream& in, const std::string& sourceName = "<stream>");
/// Reads a .ma file; throws MaFormatError, also when it cannot be opened.
MedialMesh readMaFile(const std::string& path);

/// Writes the mesh with every edge (allEdges: triangle edges included, as
/// Q-MAT does), coordinates with 17 significant digits (exact round trip).
void writeMa(std::ostream& out, const MedialMesh& mesh);
/// Throws std::runtime_error when the file cannot be written.
void writeMaFile(const std::string& path, const MedialMesh& mesh);
} // namespace dmat
