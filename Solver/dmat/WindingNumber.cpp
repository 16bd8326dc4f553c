#include "dmat/WindingNumber.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dmat
{
namespace
{
constexpr int kLeafSize = 8;
/// From this depth on the tree splits at the median, so its depth stays below
/// kMidpointDepth + 31 + 1 for any int count of triangles, and a query's stack
/// (at most depth + 1 entries) fits in kStackSize.
constexpr int kMidpointDepth = 48;
constexpr int kStackSize = 128;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInvFourPi = 1.0 / (4.0 * kPi);

void validate(const TriangleSurface& s, const char* who)
{
  if (s.triangles.empty() || s.vertices.empty())
  {
    throw std::invalid_argument(std::string(who) + ": the surface has no triangles");
  }
  const long long vertexCount = static_cast<long long>(s.vertices.size());
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int v = s.triangles[t][k];
      if (v < 0 || v >= vertexCount)
      {
        throw std::invalid_argument(std::string(who) + ": triangle " + std::to_string(t) +
          " has vertex index " + std::to_string(v) + ", out of range [0, " +
          std::to_string(vertexCount) + ")");
      }
    }
  }
}

/// Area-weighted normal 0.5 (b - a) x (c - a): the triangle's dipole moment.
Vec3 areaNormal(const Vec3& a, const Vec3& b, const Vec3& c)
{
  return 0.5 * (b - a).cross(c - a);
}

// The far field of a node. With G(y) = -1 / (4 pi |y|), a triangle set's
// winding number at p is sum_t int_t grad G(x - p) . n dA. Expanding grad G
// about the node centre c (d = x - c, r = c - p) gives the multipole series
//   w(p) = sum_k 1/k! D^(k+1) G(r) [T_k],   T_k = int n (x) d^(x)k dA,
// where only the symmetric part of T_k matters. Written as the polynomial
// p_m(s) = int (n . s)(d . s)^(m-1) dA (m = k + 1), Maxwell's formula
// D^m (1/|r|) [T] = (-1)^m (2m-1)!! H(p_m)(r) / |r|^(2m+1), H the harmonic
// projection, turns each term into a harmonic polynomial of r/|r| over
// |r|^(m+1); those polynomials' coefficients are what a node stores.
// Degree m = 1 is the dipole (Barill et al.'s 1st order), m = 3 their 2nd
// order. At beta = 2 the worst error against brute force on the horse-gallop
// frames (random points and points 1e-3 of the diagonal off the surface) is
// 9e-3 up to m = 3, 2e-3 to m = 4, 1e-3 to m = 5 and 3e-4 to m = 6: kDegree = 6
// is the lowest with a safe margin below 1e-3.
constexpr int kDegree = 6;

constexpr int monomialCount(int m) { return (m + 1) * (m + 2) / 2; }

/// Index of x^a y^b z^c (a + b + c = m) among the degree-m monomials: by
/// falling a, then falling b.
constexpr int monomialIndex(int m, int a, int c)
{
  return (m - a) * (m - a + 1) / 2 + c;
}

/// Where degree m's coefficients start in a node's block (degrees 1..kDegree).
constexpr int degreeOffset(int m) { return m <= 1 ? 0 : degreeOffset(m - 1) + monomialCount(m - 1); }
constexpr int kCoefficients = degreeOffset(kDegree + 1);

double doubleFactorial(int n) { return n <= 1 ? 1.0 : n * doubleFactorial(n - 2); }
double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

/// A homogeneous polynomial in (x, y, z), used only while building.
struct Poly
{
  int degree = 0;
  std::array<double, monomialCount(kDegree)> c{};
};

/// Calls f(a, b, c, index) for every monomial of degree m.
template <class F>
void forMonomials(int m, F f)
{
  for (int i = 0; i <= m; ++i)
  {
    for (int c = 0; c <= i; ++c)
    {
      f(m - i, i - c, c, i * (i + 1) / 2 + c);
    }
  }
}

/// Sets p to the zero polynomial of the given degree.
void reset(Poly& p, int degree)
{
  p.degree = degree;
  std::fill(p.c.begin(), p.c.begin() + monomialCount(degree), 0.0);
}

/// out += scale (v . s) p, out of degree p.degree + 1. In the monomial order,
/// multiplying by x keeps an index, by y or z moves the entry of row i
/// (i = m - a) down by i + 1 or i + 2.
void addTimesLinear(const Poly& p, const Vec3& v, double scale, Poly& out)
{
  const Vec3 w = scale * v;
  for (int i = 0, j = 0; i <= p.degree; ++i)
  {
    for (int c = 0; c <= i; ++c, ++j)
    {
      out.c[j] += w.x() * p.c[j];
      out.c[j + i + 1] += w.y() * p.c[j];
      out.c[j + i + 2] += w.z() * p.c[j];
    }
  }
}

void addScaled(Poly& into, const Poly& p, double scale)
{
  for (int i = 0; i < monomialCount(p.degree); ++i)
  {
    into.c[i] += scale * p.c[i];
  }
}

Poly laplacian(const Poly& p)
{
  Poly r;
  r.degree = p.degree - 2;
  const int m = p.degree;
  forMonomials(r.degree, [&](int a, int b, int c, int i) {
    r.c[i] = (a + 2) * (a + 1) * p.c[monomialIndex(m, a + 2, c)] +
      (b + 2) * (b + 1) * p.c[monomialIndex(m, a, c)] +
      (c + 2) * (c + 1) * p.c[monomialIndex(m, a, c + 2)];
  });
  return r;
}

Poly timesSquaredNorm(const Poly& p)
{
  Poly r;
  r.degree = p.degree + 2;
  forMonomials(p.degree, [&](int a, int, int c, int i) {
    r.c[monomialIndex(r.degree, a + 2, c)] += p.c[i];
    r.c[monomialIndex(r.degree, a, c)] += p.c[i]; // y^2
    r.c[monomialIndex(r.degree, a, c + 2)] += p.c[i];
  });
  return r;
}

/// The harmonic part of p: sum_j (-1)^j (2m-2j-1)!! / ((2m-1)!! (2j)!!)
/// |s|^(2j) Lap^j p, the polynomial of the traceless part of p's tensor.
Poly harmonicProjection(const Poly& p)
{
  const int m = p.degree;
  Poly result = p;
  Poly lap = p;
  for (int j = 1; 2 * j <= m; ++j)
  {
    lap = laplacian(lap);
    Poly term = lap;
    for (int k = 0; k < j; ++k)
    {
      term = timesSquaredNorm(term);
    }
    const double sign = j % 2 == 0 ? 1.0 : -1.0;
    addScaled(result, term,
      sign * doubleFactorial(2 * m - 2 * j - 1) /
        (doubleFactorial(2 * m - 1) * doubleFactorial(2 * j)));
  }
  return result;
}

/// harmonicProjection of degree m as a matrix (row-major, monomialCount(m)
/// squared), built once: its columns are the projections of the monomials.
const std::vector<double>& projectionMatrix(int m)
{
  static const std::array<std::vector<double>, kDegree + 1> matrices = [] {
    std::array<std::vector<double>, kDegree + 1> all;
    for (int degree = 1; degree <= kDegree; ++degree)
    {
      const int n = monomialCount(degree);
      all[degree].assign(n * n, 0.0);
      for (int column = 0; column < n; ++column)
      {
        Poly unit;
        unit.degree = degree;
        unit.c[column] = 1.0;
        const Poly h = harmonicProjection(unit);
        for (int row = 0; row < n; ++row)
        {
          all[degree][row * n + column] = h.c[row];
        }
      }
    }
    return all;
  }();
  return matrices[m];
}

/// Fills degrees M..Last of the monomials of (x, y, z) from degree M - 1:
/// the rows with a >= 1 are x times all of degree M - 1, in the same order;
/// the last row (a = 0) is y times the previous last row, then z^M. Templated
/// so that every loop has a constant trip count and unrolls.
template <int M, int Last, class T>
void extendMonomials(T* monomials, T x, T y, T z)
{
  if constexpr (M <= Last)
  {
    constexpr int previousCount = monomialCount(M - 1);
    const T* previous = monomials + degreeOffset(M - 1);
    T* current = monomials + degreeOffset(M);
    for (int j = 0; j < previousCount; ++j)
    {
      current[j] = x * previous[j];
    }
    const T* previousRow = previous + (M - 1) * M / 2;
    for (int c = 0; c < M; ++c)
    {
      current[previousCount + c] = y * previousRow[c];
    }
    current[previousCount + M] = z * previousRow[M - 1];
    extendMonomials<M + 1, Last>(monomials, x, y, z);
  }
}

/// sum over degrees 1..M of a node's expansion polynomial at (x, y, z): the
/// monomials, then their dot product with the coefficients (eight interleaved
/// partial sums: one running sum would be a chain of dependent additions that
/// the compiler may not reassociate; the fixed split keeps results exact
/// functions of the input).
template <int M, class T>
double expansionSum(const T* coefficients, T x, T y, T z)
{
  constexpr int count = degreeOffset(M + 1);
  T monomials[count];
  monomials[0] = x;
  monomials[1] = y;
  monomials[2] = z;
  extendMonomials<2, M>(monomials, x, y, z);
  T partial[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int j = 0;
  for (; j + 8 <= count; j += 8)
  {
    for (int k = 0; k < 8; ++k)
    {
      partial[k] += coefficients[j + k] * monomials[j + k];
    }
  }
  for (int k = 0; j < count; ++j, ++k)
  {
    partial[k] += coefficients[j] * monomials[j];
  }
  for (int k = 0; k < 4; ++k)
  {
    partial[k] += partial[k + 4];
  }
  return static_cast<double>((partial[0] + partial[1]) + (partial[2] + partial[3]));
}

/// expansionSum to the lowest degree M whose threshold (distance / radius)^2
/// `ratio` reaches: thresholds[m - 1] is degree m's.
template <int M, class T>
double truncatedSum(const T* coefficients, T x, T y, T z, double ratio, const double* thresholds)
{
  if constexpr (M == 1)
  {
    return expansionSum<1>(coefficients, x, y, z);
  }
  else
  {
    if (ratio < thresholds[M - 2])
    {
      return expansionSum<M>(coefficients, x, y, z);
    }
    return truncatedSum<M - 1>(coefficients, x, y, z, ratio, thresholds);
  }
}

/// Zero area, or a needle whose angles are all below rounding (n = ab x ac):
/// its solid angle is nil except at distances below rounding, where it is
/// meaningless anyway. The negated test also catches zero-length edges.
bool isDegenerate(const Vec3& ab, const Vec3& ac, const Vec3& n)
{
  return !(n.squaredNorm() > 1e-30 * ab.squaredNorm() * ac.squaredNorm());
}

/// The solid angle at p of the non-degenerate triangle (a, b, c) with normal
/// n = (b - a) x (c - a), as Omega = 2 arg(denominator + i det) (Van Oosterom
/// & Strackee); product = |a - p| |b - p| |c - p|.
void halfAngle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n,
  double& det, double& denominator, double& product)
{
  const Vec3 ra = a - p;
  const Vec3 rb = b - p;
  const Vec3 rc = c - p;
  const double la = ra.norm();
  const double lb = rb.norm();
  const double lc = rc.norm();
  // det(ra, rb, rc) = r . n for r the ray to any corner (rb = ra + (b - a),
  // ...). Taking the corner nearest p: for far p the rays are almost parallel
  // and their direct triple product cancels catastrophically, while n comes
  // from the triangle's own edges; and when p is a vertex that ray is exactly
  // zero, so det is exactly 0 like the denominator (atan2(0, 0) = 0, where
  // rounding in a triple product of the other rays would give +-pi).
  const Vec3& nearest = (la <= lb && la <= lc) ? ra : (lb <= lc ? rb : rc);
  det = nearest.dot(n);
  denominator = la * lb * lc + ra.dot(rb) * lc + ra.dot(rc) * lb + rb.dot(rc) * la;
  product = la * lb * lc;
}

/// Sum of the triangles' solid angles at p, over 2. Adding arguments by
/// multiplying complex numbers saves the arctangents: while both factors have
/// a positive real part (arguments in (-pi/2, pi/2)) the product's argument
/// is exactly the sum, so one atan2 covers a run of triangles; each factor
/// is first divided by its modulus scale `product`, so long runs neither
/// overflow nor underflow.
template <class Corners>
double halfAngleSum(const Corners* triangles, int count, const Vec3& p)
{
  double sum = 0.0;
  double re = 1.0;
  double im = 0.0;
  for (int i = 0; i < count; ++i)
  {
    const Corners& t = triangles[i];
    double det = 0.0, denominator = 0.0, product = 0.0;
    halfAngle(p, t.a, t.b, t.c, t.n, det, denominator, product);
    if (!(denominator > 0.0))
    {
      sum += std::atan2(det, denominator); // |angle| >= pi / 2: on its own
      continue;
    }
    // denominator > 0 implies product > 0.
    const double scale = 1.0 / product;
    const double zr = denominator * scale;
    const double zi = det * scale;
    if (re > 0.0)
    {
      const double nextRe = re * zr - im * zi;
      im = re * zi + im * zr;
      re = nextRe;
    }
    else
    {
      sum += std::atan2(im, re);
      re = zr;
      im = zi;
    }
  }
  return sum + std::atan2(im, re);
}
} // namespace

double triangleSolidAngle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 n = ab.cross(ac);
  if (isDegenerate(ab, ac, n))
  {
    return 0.0;
  }
  double det = 0.0, denominator = 0.0, product = 0.0;
  halfAngle(p, a, b, c, n, det, denominator, product);
  return 2.0 * std::atan2(det, denominator);
}

double windingNumberBruteForce(const TriangleSurface& s, const Vec3& p)
{
  validate(s, "windingNumberBruteForce");
  double sum = 0.0;
  for (const Triangle& t : s.triangles)
  {
    sum += triangleSolidAngle(p, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]);
  }
  return sum * kInvFourPi;
}

namespace
{
/// A node's raw moment polynomials p_1..p_kDegree about its centre.
using RawMoments = std::array<Poly, kDegree>;

/// Adds a triangle's moments about `centre`: with u_i = v_i - centre,
/// int_t (d . s)^k dA = 2A k! / (k + 2)! h_k(u_0 . s, u_1 . s, u_2 . s), h_k
/// the complete homogeneous symmetric polynomial (integrate the multinomial
/// expansion of (sum_i lambda_i u_i . s)^k over the barycentric lambda).
void addTriangleMoments(RawMoments& moments, const Vec3& centre, const Vec3& v0,
  const Vec3& v1, const Vec3& v2)
{
  const Vec3 normal = areaNormal(v0, v1, v2); // A n
  const Vec3 u0 = v0 - centre;
  const Vec3 u1 = v1 - centre;
  const Vec3 u2 = v2 - centre;
  // h_k(x_1..x_j) = x_j h_(k-1)(x_1..x_j) + h_k(x_1..x_(j-1)), for j = 1, 2, 3.
  Poly h1, h2, h3, next;
  reset(h1, 0);
  h1.c[0] = 1.0;
  h2 = h1;
  h3 = h1;
  for (int k = 0; k < kDegree; ++k)
  {
    if (k > 0)
    {
      reset(next, k);
      addTimesLinear(h1, u0, 1.0, next);
      h1 = next;
      addTimesLinear(h2, u1, 1.0, next); // next = h1 + u1 h2
      h2 = next;
      addTimesLinear(h3, u2, 1.0, next); // next = h2 + u2 h3
      h3 = next;
    }
    addTimesLinear(h3, normal, 2.0 / ((k + 1) * (k + 2)), moments[k]);
  }
}

/// Moments about a new centre, d' = d + delta: (d' . s)^k expands binomially,
/// p'_(k+1) = sum_i binom(k, i) (delta . s)^(k-i) p_(i+1), summed by Horner's
/// rule in (delta . s).
void addTranslatedMoments(RawMoments& into, const RawMoments& from, const Vec3& delta)
{
  Poly sum, next;
  for (int k = 0; k < kDegree; ++k)
  {
    sum = from[0];
    double binomial = 1.0; // binom(k, i)
    for (int i = 1; i <= k; ++i)
    {
      binomial = binomial * (k - i + 1) / i;
      reset(next, i + 1);
      addTimesLinear(sum, delta, 1.0, next);
      addScaled(next, from[i], binomial);
      sum = next;
    }
    addScaled(into[k], sum, 1.0);
  }
}
} // namespace

/// While building: a subtree's raw moments.
struct WindingNumber::Moments
{
  RawMoments p;

  Moments()
  {
    for (int m = 1; m <= kDegree; ++m)
    {
      p[m - 1].degree = m;
    }
  }
};

WindingNumber::WindingNumber(const TriangleSurface& s, double beta)
  : beta_(beta)
{
  validate(s, "WindingNumber");
  if (!(beta >= 1.0))
  {
    throw std::invalid_argument("WindingNumber: beta must be >= 1 (got " +
      std::to_string(beta) + "): the expansion diverges inside a node's ball");
  }
  for (std::size_t v = 0; v < s.vertices.size(); ++v)
  {
    if (!s.vertices[v].allFinite())
    {
      throw std::invalid_argument(
        "WindingNumber: vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  // Far from a node, fewer terms reach the same accuracy: the error after
  // degree m falls like (radius / distance)^(m+1), so degree m is as good at
  // (distance / radius)^(m+1) >= beta^(kDegree+1) as kDegree is at the
  // acceptance distance beta * radius. Asking for half that error keeps the
  // sum's worst case (many nodes near their limits) where the full degree has
  // it: on the horse, 9% fewer operations for 10% more error.
  degreeThresholds_.resize(kDegree);
  for (int m = 1; m <= kDegree; ++m)
  {
    degreeThresholds_[m - 1] = std::pow(2.0 * std::pow(beta, kDegree + 1), 2.0 / (m + 1));
  }
  // Degenerate triangles add nothing, near (triangleSolidAngle) or far (zero
  // moments): the tree leaves them out.
  std::vector<Vec3> centroids(s.triangles.size());
  std::vector<Vec3> normals(s.triangles.size());
  std::vector<int> order;
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
  {
    const Vec3& a = s.vertices[s.triangles[t][0]];
    const Vec3& b = s.vertices[s.triangles[t][1]];
    const Vec3& c = s.vertices[s.triangles[t][2]];
    centroids[t] = (a + b + c) / 3.0;
    normals[t] = (b - a).cross(c - a);
    if (!isDegenerate(b - a, c - a, normals[t]))
    {
      order.push_back(static_cast<int>(t));
    }
  }
  const int count = static_cast<int>(order.size());
  if (count == 0)
  {
    return; // no tree: every winding number is 0
  }
  nodes_.reserve(2 * count / kLeafSize + 2);
  coefficients_.reserve(nodes_.capacity() * kCoefficients);
  Moments root;
  build(0, count, 0, order, centroids, s, root);
  triangles_.resize(count);
  for (int i = 0; i < count; ++i)
  {
    const Triangle& tri = s.triangles[order[i]];
    triangles_[i] = Corners{
      s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]], normals[order[i]]};
  }
}

int WindingNumber::build(int begin, int end, int depth, std::vector<int>& order,
  const std::vector<Vec3>& centroids, const TriangleSurface& s, Moments& moments)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  coefficients_.resize(coefficients_.size() + kCoefficients);
  Node node;
  // The expansion centre: the area-weighted centroid, the centre of the
  // node's "mass" of surface (the plain mean should the areas underflow).
  double area = 0.0;
  Vec3 weighted = Vec3::Zero();
  Vec3 mean = Vec3::Zero();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (int i = begin; i < end; ++i)
  {
    const int t = order[i];
    const Triangle& tri = s.triangles[t];
    const double a = areaNormal(s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]]).norm();
    area += a;
    weighted += a * centroids[t];
    mean += centroids[t];
    lo = lo.cwiseMin(centroids[t]);
    hi = hi.cwiseMax(centroids[t]);
  }
  node.centre = area > 0.0 ? Vec3(weighted / area) : Vec3(mean / (end - begin));
  for (int i = begin; i < end; ++i)
  {
    const Triangle& tri = s.triangles[order[i]];
    for (int k = 0; k < 3; ++k)
    {
      node.radius = std::max(node.radius, (s.vertices[tri[k]] - node.centre).norm());
    }
  }
  if (end - begin <= kLeafSize)
  {
    node.first = begin;
    node.count = end - begin;
    for (int i = begin; i < end; ++i)
    {
      const Triangle& tri = s.triangles[order[i]];
      addTriangleMoments(
        moments.p, node.centre, s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]]);
    }
  }
  else
  {
    // Split the centroids' box in half across its longest axis: spatially
    // compact nodes are accepted sooner, and on the horse this visits a third
    // fewer nodes and half the leaves that a median split does. From depth
    // kMidpointDepth on, or when one half would be empty, the median (ties by
    // index): it bounds the depth, so the query's fixed stack suffices.
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    int middle = begin;
    if (depth < kMidpointDepth)
    {
      const double cut = 0.5 * (lo[axis] + hi[axis]);
      middle = static_cast<int>(
        std::partition(order.begin() + begin, order.begin() + end,
          [&](int t) { return centroids[t][axis] < cut; }) -
        order.begin());
    }
    if (middle == begin || middle == end)
    {
      middle = (begin + end) / 2;
      std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end,
        [&](int a, int b) {
          return centroids[a][axis] < centroids[b][axis] ||
            (centroids[a][axis] == centroids[b][axis] && a < b);
        });
    }
    Moments left, right;
    node.first = build(begin, middle, depth + 1, order, centroids, s, left);
    node.right = build(middle, end, depth + 1, order, centroids, s, right);
    node.count = 0;
    addTranslatedMoments(moments.p, left.p, nodes_[node.first].centre - node.centre);
    addTranslatedMoments(moments.p, right.p, nodes_[node.right].centre - node.centre);
  }
  // Term m of the series: (-1)^k (2k+1)!! / k! H(p_m)(r^) / |r|^(m+1) / (4 pi),
  // k = m - 1. Stored divided by radius^m, to be evaluated at radius * r / |r|^2
  // (see farField): then every monomial is below 1 in magnitude and every
  // coefficient of the order of the radius, whatever the mesh's scale, so
  // single precision holds them (to ~1e-7 of the node's contribution, far
  // below the truncation error) at half the memory traffic.
  const double length = node.radius > 0.0 ? node.radius : 1.0;
  Coefficient* out = coefficients_.data() + static_cast<std::size_t>(index) * kCoefficients;
  for (int m = 1; m <= kDegree; ++m)
  {
    const int k = m - 1;
    const double scale = (k % 2 == 0 ? 1.0 : -1.0) * doubleFactorial(2 * k + 1) / factorial(k) *
      kInvFourPi / std::pow(length, m);
    const std::vector<double>& projection = projectionMatrix(m);
    const int n = monomialCount(m);
    for (int row = 0; row < n; ++row)
    {
      double h = 0.0;
      for (int column = 0; column < n; ++column)
      {
        h += projection[row * n + column] * moments.p[m - 1].c[column];
      }
      out[degreeOffset(m) + row] = static_cast<Coefficient>(scale * h);
    }
  }
  nodes_[index] = node;
  return index;
}

double WindingNumber::farField(int index, const Vec3& r, double squaredDistance) const
{
  // Term m is H_m(r / |r|) / |r|^(m+1) = H_m(t) / |r| with t = r / |r|^2 (H_m
  // homogeneous of degree m): one polynomial in t over all degrees. With the
  // stored scaling it is evaluated at u = radius * t, |u| < 1 / beta.
  const double radius = nodes_[index].radius;
  const double length = radius > 0.0 ? radius : 1.0;
  const Vec3 u = r * (length / squaredDistance);
  const Coefficient x = static_cast<Coefficient>(u.x());
  const Coefficient y = static_cast<Coefficient>(u.y());
  const Coefficient z = static_cast<Coefficient>(u.z());
  const Coefficient* c = coefficients_.data() + static_cast<std::size_t>(index) * kCoefficients;
  // Truncate where the dropped terms are as small as degree kDegree's error at
  // the acceptance distance (see degreeThresholds_).
  const double ratio = squaredDistance / (length * length);
  const double sum = truncatedSum<kDegree>(c, x, y, z, ratio, degreeThresholds_.data());
  return sum / std::sqrt(squaredDistance);
}

double WindingNumber::operator()(const Vec3& p) const
{
  // Depth-first, children in a fixed order: the sum's rounding depends on p
  // alone, never on threads.
  if (nodes_.empty())
  {
    return 0.0;
  }
  int stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  double farSum = 0.0;
  double nearSum = 0.0;
  while (top > 0)
  {
    const int index = stack[--top];
    const Node& node = nodes_[index];
    // Compare squares: no sqrt for the nodes it rejects. beta = infinity with
    // radius 0 gives NaN, which falls through to the exact sum.
    const double reach = beta_ * node.radius;
    const Vec3 r = node.centre - p;
    const double squaredDistance = r.squaredNorm();
    if (squaredDistance > reach * reach)
    {
      farSum += farField(index, r, squaredDistance);
      continue;
    }
    if (node.count > 0)
    {
      nearSum += halfAngleSum(triangles_.data() + node.first, node.count, p);
      continue;
    }
    stack[top++] = node.right;
    stack[top++] = node.first;
  }
  return farSum + nearSum * (2.0 * kInvFourPi);
}

std::vector<double> WindingNumber::evaluate(const std::vector<Vec3>& points) const
{
  const int count = static_cast<int>(points.size());
  std::vector<double> values(count);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < count; ++i)
  {
    values[i] = (*this)(points[i]);
  }
  return values;
}

std::vector<char> insideMask(const WindingNumber& winding, const std::vector<Vec3>& points)
{
  const std::vector<double> values = winding.evaluate(points);
  std::vector<char> inside(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    inside[i] = values[i] >= 0.5 ? 1 : 0;
  }
  return inside;
}

std::vector<char> insideMask(const TriangleSurface& s, const std::vector<Vec3>& points)
{
  return insideMask(WindingNumber(s), points);
}
} // namespace dmat
