#include "dmat/MaFile.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>
#include <utility>
#include <vector>

namespace dmat
{
namespace
{
std::string formatMessage(const std::string& source, int line, const std::string& what)
{
  // Line 0 means "not tied to a line" (validation, unopenable file).
  if (line > 0)
  {
    return source + ":" + std::to_string(line) + ": " + what;
  }
  return source + ": " + what;
}

bool isBlank(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Splits `line` at blanks into `tokens` (views into `line`, which must stay
/// alive). The vector is reused across lines to avoid reallocating.
void tokenize(const std::string& line, std::vector<std::string_view>& tokens)
{
  tokens.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end)
  {
    while (p < end && isBlank(*p))
    {
      ++p;
    }
    const char* begin = p;
    while (p < end && !isBlank(*p))
    {
      ++p;
    }
    if (p > begin)
    {
      tokens.emplace_back(begin, static_cast<std::size_t>(p - begin));
    }
  }
}

std::string quoted(std::string_view token) { return "'" + std::string(token) + "'"; }

/// Line-by-line parser: holds the source name and the current line number so
/// every error can say where it happened.
class MaParser
{
public:
  MaParser(std::istream& in, const std::string& source) : in_(in), source_(source) {}

  MedialMesh parse()
  {
    readHeader();
    while (nextLine())
    {
      parseBodyLine();
    }
    checkCounts();
    try
    {
      validateMedialMesh(mesh_);
    }
    catch (const std::invalid_argument& e)
    {
      throw MaFormatError(source_, 0, e.what());
    }
    return std::move(mesh_);
  }

private:
  [[noreturn]] void fail(const std::string& what) const { throw MaFormatError(source_, line_, what); }

  /// Reads the next line that is neither blank nor a '#' comment into tokens_;
  /// false at end of input.
  bool nextLine()
  {
    while (std::getline(in_, text_))
    {
      ++line_;
      tokenize(text_, tokens_);
      if (!tokens_.empty() && tokens_[0][0] != '#')
      {
        return true;
      }
    }
    if (in_.bad())
    {
      fail("read error");
    }
    return false;
  }

  // Tokens are views into text_, which is NUL-terminated, and a token never
  // starts with a blank, so strtod/strtol cannot run into the next token; the
  // full-token check rejects trailing garbage such as "1.5abc".
  double toDouble(std::string_view token, const char* what) const
  {
    char* end = nullptr;
    const double value = std::strtod(token.data(), &end);
    if (end != token.data() + token.size())
    {
      fail(std::string(what) + " " + quoted(token) + " is not a number");
    }
    // ERANGE is deliberately ignored: underflow yields a finite (subnormal or
    // zero) value, overflow yields inf, which the check below reports.
    if (!std::isfinite(value))
    {
      fail(std::string(what) + " " + quoted(token) + " is not a finite number");
    }
    return value;
  }

  long toLong(std::string_view token, const char* what) const
  {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(token.data(), &end, 10);
    if (end != token.data() + token.size())
    {
      // Tell "2.0" (a number, but not an integer) apart from "abc".
      char* dend = nullptr;
      std::strtod(token.data(), &dend);
      const bool numeric = dend == token.data() + token.size();
      fail(std::string(what) + " " + quoted(token) +
        (numeric ? " is not an integer" : " is not a number"));
    }
    if (errno == ERANGE || value < INT_MIN || value > INT_MAX)
    {
      fail(std::string(what) + " " + quoted(token) + " is out of range");
    }
    return value;
  }

  int toIndex(std::string_view token) const
  {
    const long value = toLong(token, "sphere index");
    if (value < 0 || value >= counts_[0])
    {
      fail("sphere index " + std::string(token) + " is out of range (the header says nv = " +
        std::to_string(counts_[0]) + ")");
    }
    return static_cast<int>(value);
  }

  void readHeader()
  {
    if (!nextLine())
    {
      fail("missing header 'nv ne nf': the input has no data lines");
    }
    if (tokens_.size() != 3)
    {
      fail("the header must be 'nv ne nf' (three integers), got " +
        std::to_string(tokens_.size()) + " tokens");
    }
    static const char* const names[3] = {"header count nv", "header count ne", "header count nf"};
    for (int k = 0; k < 3; ++k)
    {
      const long count = toLong(tokens_[k], names[k]);
      if (count < 0)
      {
        fail(std::string(names[k]) + " is negative: " + std::string(tokens_[k]));
      }
      counts_[k] = static_cast<int>(count);
    }
    // The counts come from the file: cap the reservation so a bogus header
    // cannot trigger a huge allocation before the lines disprove it.
    const int cap = 1 << 20;
    mesh_.centers.reserve(static_cast<std::size_t>(std::min(counts_[0], cap)));
    mesh_.radii.reserve(static_cast<std::size_t>(std::min(counts_[0], cap)));
    mesh_.edges.reserve(static_cast<std::size_t>(std::min(counts_[1], cap)));
    mesh_.triangles.reserve(static_cast<std::size_t>(std::min(counts_[2], cap)));
  }

  void expectTokens(std::size_t a, std::size_t b, const char* form) const
  {
    const std::size_t n = tokens_.size();
    if (n != a && n != b)
    {
      fail(std::string("expected '") + form + "', got " + std::to_string(n) + " tokens");
    }
  }

  /// Counts one more line of kind k (0 = v, 1 = e, 2 = f), deleted or not.
  void countLine(int k, const char* tag)
  {
    if (++seen_[k] > counts_[k])
    {
      static const char* const names[3] = {"nv", "ne", "nf"};
      fail(std::string("more '") + tag + "' lines than the header's " + names[k] + " = " +
        std::to_string(counts_[k]));
    }
  }

  /// Q-MAT+'s optional "del" flag: a non-zero value marks a deleted entry.
  bool isDeleted(std::size_t delToken) const
  {
    return tokens_.size() > delToken && toLong(tokens_[delToken], "deletion flag") != 0;
  }

  void parseBodyLine()
  {
    const std::string_view tag = tokens_[0];
    if (tag == "v")
    {
      expectTokens(5, 5, "v x y z r");
      countLine(0, "v");
      mesh_.centers.emplace_back(toDouble(tokens_[1], "coordinate"),
        toDouble(tokens_[2], "coordinate"), toDouble(tokens_[3], "coordinate"));
      mesh_.radii.push_back(toDouble(tokens_[4], "radius"));
    }
    else if (tag == "e")
    {
      expectTokens(3, 5, "e i j' or 'e i j del feat");
      countLine(1, "e");
      const Edge edge{toIndex(tokens_[1]), toIndex(tokens_[2])};
      if (tokens_.size() == 5)
      {
        toLong(tokens_[4], "feature flag"); // checked for form, not used
      }
      if (!isDeleted(3))
      {
        mesh_.edges.push_back(edge);
      }
    }
    else if (tag == "f")
    {
      expectTokens(4, 5, "f i j k' or 'f i j k del");
      countLine(2, "f");
      const Triangle triangle{toIndex(tokens_[1]), toIndex(tokens_[2]), toIndex(tokens_[3])};
      if (!isDeleted(4))
      {
        mesh_.triangles.push_back(triangle);
      }
    }
    else
    {
      fail("unknown line tag " + quoted(tag) + " (expected 'v', 'e' or 'f')");
    }
  }

  /// Too few lines can only be seen at the end: report the last line read.
  void checkCounts() const
  {
    static const char* const tags[3] = {"v", "e", "f"};
    static const char* const names[3] = {"nv", "ne", "nf"};
    for (int k = 0; k < 3; ++k)
    {
      if (seen_[k] < counts_[k])
      {
        fail(std::string("end of file after ") + std::to_string(seen_[k]) + " '" + tags[k] +
          "' lines, but the header's " + names[k] + " = " + std::to_string(counts_[k]));
      }
    }
  }

  std::istream& in_;
  const std::string& source_;
  std::string text_;
  std::vector<std::string_view> tokens_;
  int line_ = 0;
  int counts_[3] = {0, 0, 0};
  int seen_[3] = {0, 0, 0};
  MedialMesh mesh_;
};
} // namespace

MaFormatError::MaFormatError(const std::string& source, int line, const std::string& what)
  : std::runtime_error(formatMessage(source, line, what)), line_(line)
{
}

MedialMesh readMa(std::istream& in, const std::string& sourceName)
{
  return MaParser(in, sourceName).parse();
}

MedialMesh readMaFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
  {
    throw MaFormatError(path, 0, "cannot open '" + path + "' for reading");
  }
  return readMa(in, path);
}

void writeMa(std::ostream& out, const MedialMesh& mesh)
{
  // Guard the one inconsistency that would make the loop below read out of
  // bounds; everything else is written as is.
  if (mesh.radii.size() != mesh.centers.size())
  {
    throw std::invalid_argument("writeMa: " + std::to_string(mesh.centers.size()) +
      " centres but " + std::to_string(mesh.radii.size()) + " radii");
  }
  const std::vector<Edge> edges = allEdges(mesh);
  out << mesh.centers.size() << ' ' << edges.size() << ' ' << mesh.triangles.size() << '\n';
  // %.17g: 17 significant digits make every double round-trip exactly.
  char buffer[128];
  for (std::size_t l = 0; l < mesh.centers.size(); ++l)
  {
    const Vec3& c = mesh.centers[l];
    std::snprintf(buffer, sizeof buffer, "v %.17g %.17g %.17g %.17g\n", c.x(), c.y(), c.z(),
      mesh.radii[l]);
    out << buffer;
  }
  for (const Edge& e : edges)
  {
    out << "e " << e[0] << ' ' << e[1] << '\n';
  }
  for (const Triangle& t : mesh.triangles)
  {
    out << "f " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
}

void writeMaFile(const std::string& path, const MedialMesh& mesh)
{
  std::ofstream out(path);
  if (!out)
  {
    throw std::runtime_error("cannot open '" + path + "' for writing");
  }
  writeMa(out, mesh);
  out.close();
  if (!out)
  {
    throw std::runtime_error("error while writing '" + path + "'");
  }
}
} // namespace dmat
