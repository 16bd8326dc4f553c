#include "dmat/ObjFile.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>
#include <string_view>
#include <utility>

namespace dmat
{
namespace
{
bool isBlank(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Optional sign followed by at least one digit, nothing else.
bool isInteger(std::string_view s)
{
  std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  if (i == s.size())
  {
    return false;
  }
  for (; i < s.size(); ++i)
  {
    if (s[i] < '0' || s[i] > '9')
    {
      return false;
    }
  }
  return true;
}

/// What may follow the vertex index of a face token: "", "/t", "//n" or "/t/n".
bool isValidFaceSuffix(std::string_view rest)
{
  if (rest.empty())
  {
    return true;
  }
  if (rest[0] != '/')
  {
    return false;
  }
  rest.remove_prefix(1);
  const std::size_t slash = rest.find('/');
  if (slash == std::string_view::npos)
  {
    return isInteger(rest);
  }
  const std::string_view texture = rest.substr(0, slash);
  const std::string_view normal = rest.substr(slash + 1);
  return (texture.empty() || isInteger(texture)) && isInteger(normal);
}

/// Parses a whole OBJ text held in memory. Working on one NUL-terminated
/// buffer with strtod/strtol pointers keeps large meshes fast (no stream
/// extraction per token).
class ObjParser
{
public:
  ObjParser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  TriangleSurface parse()
  {
    const char* p = text_.c_str();
    const char* const end = p + text_.size();
    while (p < end)
    {
      const char* newline = static_cast<const char*>(std::memchr(p, '\n', end - p));
      const char* lineEnd = newline ? newline : end;
      ++line_;
      parseLine(p, lineEnd);
      p = newline ? newline + 1 : end;
    }
    finish();
    return std::move(surface_);
  }

private:
  [[noreturn]] void fail(const std::string& what) const
  {
    throw ObjFormatError(source_ + ":" + std::to_string(line_) + ": " + what);
  }

  [[noreturn]] void failFile(const std::string& what) const
  {
    throw ObjFormatError(source_ + ": " + what);
  }

  void tokenize(const char* p, const char* end)
  {
    tokens_.clear();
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
        tokens_.emplace_back(begin, static_cast<std::size_t>(p - begin));
      }
    }
  }

  void parseLine(const char* begin, const char* end)
  {
    tokenize(begin, end);
    if (tokens_.empty())
    {
      return;
    }
    if (tokens_[0] == "v")
    {
      parseVertex();
    }
    else if (tokens_[0] == "f")
    {
      parseFace();
    }
    // Anything else (comments, vn, vt, g, o, s, usemtl, ...) is not needed.
  }

  // A token never starts with a blank and the buffer is NUL-terminated, so
  // strtod cannot skip into the next line; the full-token check rejects
  // trailing garbage such as "1.5abc".
  double toDouble(std::string_view token) const
  {
    char* end = nullptr;
    const double value = std::strtod(token.data(), &end);
    if (end != token.data() + token.size())
    {
      fail("malformed number '" + std::string(token) + "'");
    }
    return value;
  }

  void parseVertex()
  {
    if (tokens_.size() < 4)
    {
      fail("a vertex needs three coordinates ('v x y z'), got " +
        std::to_string(tokens_.size() - 1));
    }
    const Vec3 v(toDouble(tokens_[1]), toDouble(tokens_[2]), toDouble(tokens_[3]));
    if (!v.allFinite())
    {
      fail("non-finite vertex coordinate");
    }
    // A 4th value (w) or vertex-colour extensions are ignored, but must be
    // numbers all the same.
    for (std::size_t k = 4; k < tokens_.size(); ++k)
    {
      toDouble(tokens_[k]);
    }
    surface_.vertices.push_back(v);
  }

  /// The 0-based vertex of a face token "i", "i/t", "i//n" or "i/t/n".
  int faceVertex(std::string_view token)
  {
    char* end = nullptr;
    errno = 0;
    const long index = std::strtol(token.data(), &end, 10);
    const char* const tokenEnd = token.data() + token.size();
    if (end == token.data() || end > tokenEnd ||
      !isValidFaceSuffix(std::string_view(end, static_cast<std::size_t>(tokenEnd - end))))
    {
      fail("malformed face vertex '" + std::string(token) + "'");
    }
    const long count = static_cast<long>(surface_.vertices.size());
    if (index == 0)
    {
      fail("face vertex index 0 (OBJ indices start at 1)");
    }
    if (index < 0)
    {
      // Relative to the vertices read so far: -1 is the last one.
      if (errno == ERANGE || -index > count)
      {
        fail("relative face vertex index " + std::to_string(index) + " is out of range (" +
          std::to_string(count) + " vertices so far)");
      }
      return static_cast<int>(count + index);
    }
    if (errno == ERANGE || index > INT_MAX)
    {
      fail("face vertex index " + std::string(token) + " is out of range");
    }
    // Positive indices may refer to vertices defined later in the file, so
    // the range is checked once all vertices are known (finish()).
    if (index > maxIndex_)
    {
      maxIndex_ = index;
      maxIndexLine_ = line_;
    }
    return static_cast<int>(index - 1);
  }

  void parseFace()
  {
    const std::size_t n = tokens_.size() - 1;
    if (n < 3)
    {
      fail("a face needs at least 3 vertices, got " + std::to_string(n));
    }
    polygon_.clear();
    for (std::size_t k = 1; k <= n; ++k)
    {
      polygon_.push_back(faceVertex(tokens_[k]));
    }
    // Fan triangulation: (v0, v1, v2), (v0, v2, v3), ...
    for (std::size_t k = 1; k + 1 < n; ++k)
    {
      surface_.triangles.push_back(Triangle{polygon_[0], polygon_[k], polygon_[k + 1]});
    }
  }

  void finish()
  {
    if (surface_.vertices.empty())
    {
      failFile("no vertices ('v' lines)");
    }
    if (surface_.triangles.empty())
    {
      failFile("no faces ('f' lines)");
    }
    const long count = static_cast<long>(surface_.vertices.size());
    if (maxIndex_ > count)
    {
      line_ = maxIndexLine_;
      fail("face vertex index " + std::to_string(maxIndex_) + " is out of range (the file has " +
        std::to_string(count) + " vertices)");
    }
  }

  const std::string& text_;
  const std::string& source_;
  std::vector<std::string_view> tokens_;
  std::vector<int> polygon_;
  int line_ = 0;
  long maxIndex_ = 0;
  int maxIndexLine_ = 0;
  TriangleSurface surface_;
};

/// The digits of the file name (not the directory), leading zeros stripped,
/// plus whether there were any digits at all.
std::pair<bool, std::string> numericKey(const std::string& path)
{
  const std::string name = std::filesystem::path(path).filename().string();
  std::string digits;
  for (char c : name)
  {
    if (c >= '0' && c <= '9' && !(digits.empty() && c == '0'))
    {
      digits.push_back(c);
    }
  }
  const bool hasDigits = name.find_first_of("0123456789") != std::string::npos;
  return {hasDigits, digits};
}

/// Compares two digit strings without leading zeros as (arbitrarily large)
/// integers: a shorter one is smaller, equal lengths compare lexically.
int compareDigits(const std::string& a, const std::string& b)
{
  if (a.size() != b.size())
  {
    return a.size() < b.size() ? -1 : 1;
  }
  return a.compare(b);
}
} // namespace

TriangleSurface readObj(std::istream& in, const std::string& sourceName)
{
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad())
  {
    throw ObjFormatError(sourceName + ": read error");
  }
  const std::string text = buffer.str();
  return ObjParser(text, sourceName).parse();
}

TriangleSurface readObjFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw ObjFormatError(path + ": cannot open '" + path + "' for reading");
  }
  return readObj(in, path);
}

void writeObjFile(const std::string& path, const TriangleSurface& surface)
{
  std::ofstream out(path);
  if (!out)
  {
    throw std::runtime_error("cannot open '" + path + "' for writing");
  }
  // %.17g: 17 significant digits make every double round-trip exactly.
  char buffer[96];
  for (const Vec3& v : surface.vertices)
  {
    std::snprintf(buffer, sizeof buffer, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    out << buffer;
  }
  for (const Triangle& t : surface.triangles)
  {
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  out.close();
  if (!out)
  {
    throw std::runtime_error("error while writing '" + path + "'");
  }
}

std::vector<std::string> sortedNumerically(std::vector<std::string> paths)
{
  // Keys are computed once, not in every comparison.
  std::vector<std::pair<std::pair<bool, std::string>, std::string>> keyed;
  keyed.reserve(paths.size());
  for (std::string& path : paths)
  {
    std::pair<bool, std::string> key = numericKey(path);
    keyed.emplace_back(std::move(key), std::move(path));
  }
  // Names without digits come first (among themselves in string order), then
  // numbered names by value; equal values fall back to string order.
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    if (a.first.first != b.first.first)
    {
      return !a.first.first;
    }
    const int c = compareDigits(a.first.second, b.first.second);
    if (c != 0)
    {
      return c < 0;
    }
    return a.second < b.second;
  });
  paths.clear();
  for (auto& entry : keyed)
  {
    paths.push_back(std::move(entry.second));
  }
  return paths;
}
} // namespace dmat
