// Exact convex polyhedra: half-space clipping and mass properties in exact
// integer arithmetic (GMP, the number backend of CGAL's exact kernels).
//
// Representation: vertex v is the rational point (X, Y, Z) / (W 2^s), with
// integers X, Y, Z, W > 0 (GMP) and one binary scale s per polyhedron. Points
// given as doubles have W = 1; clipping creates points with W > 1. Nothing is
// ever rounded: a new vertex on edge (a, b) cut by N . X = D W is
// (Δb Pa - Δa Pb) with Δ = N . X - D W, reduced by the gcd of its four entries.
// Mass properties are sums of per-tetrahedron polynomials: tetrahedra whose
// vertices all have W = 1 and small coordinates are summed in 256-bit integers,
// the others as fractions without gcds (pairwise, fraction-free), and only the
// final quotients are rounded, correctly, to double.
#include "polydem/geometry/exact_polyhedron.hpp"

#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "exact_hull.hpp"

namespace polydem {
namespace {

using Z = mpz_class;
using Q = mpq_class;
using Int256 = boost::multiprecision::int256_t;

struct HPoint {
  Z x, y, z, w;
};

/// Number of fractional binary digits of x (0 for integers).
int fraction_bits(double x) {
  if (x == 0.0 || !std::isfinite(x)) return 0;
  int e = 0;
  const double f = std::frexp(std::abs(x), &e);  // x = f 2^e, f in [0.5, 1)
  auto m = static_cast<std::uint64_t>(std::ldexp(f, 53));
  int bits = 53 - e;
  while (bits > 0 && (m & 1u) == 0) m >>= 1, --bits;
  return std::max(bits, 0);
}

/// x 2^s as an exact integer (x 2^s must be an integer).
Z scaled_integer(double x, int s) {
  if (x == 0.0) return 0;
  int e = 0;
  const double f = std::frexp(x, &e);
  Z m;
  mpz_set_d(m.get_mpz_t(), std::ldexp(f, 53));  // exact: |f| 2^53 < 2^53 is an integer
  const int shift = e - 53 + s;
  if (shift >= 0) {
    mpz_mul_2exp(m.get_mpz_t(), m.get_mpz_t(), shift);
  } else {
    mpz_tdiv_q_2exp(m.get_mpz_t(), m.get_mpz_t(), -shift);  // exact by choice of s
  }
  return m;
}

/// num / den 2^exp2 rounded to the nearest double (den > 0).
double round_ratio(const Z& num, const Z& den, long exp2 = 0) {
  if (num == 0) return 0.0;
  mpfr_t n, d, r;
  mpfr_init2(n, std::max<mpfr_prec_t>(static_cast<mpfr_prec_t>(mpz_sizeinbase(num.get_mpz_t(), 2)), MPFR_PREC_MIN));
  mpfr_init2(d, std::max<mpfr_prec_t>(static_cast<mpfr_prec_t>(mpz_sizeinbase(den.get_mpz_t(), 2)), MPFR_PREC_MIN));
  mpfr_init2(r, 53);
  mpfr_set_z(n, num.get_mpz_t(), MPFR_RNDN);  // exact: precision holds every bit
  mpfr_set_z(d, den.get_mpz_t(), MPFR_RNDN);
  mpfr_div(r, n, d, MPFR_RNDN);  // the only rounding
  mpfr_mul_2si(r, r, exp2, MPFR_RNDN);  // exact (no overflow or underflow in practice)
  const double out = mpfr_get_d(r, MPFR_RNDN);
  mpfr_clears(n, d, r, static_cast<mpfr_ptr>(nullptr));
  return out;
}

Z det3(const Z& ax, const Z& ay, const Z& az, const Z& bx, const Z& by, const Z& bz, const Z& cx, const Z& cy,
       const Z& cz) {
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

/// Partial sums of the tetrahedron integrals over a set of fan triangles:
/// 6V = n0 / q, 24 (first moment) = n1 / q^2, 120 (second moment) = n2 / q^3,
/// in units of the polyhedron's scale. Second moments: xx yy zz xy yz zx.
/// q is the product of W over `verts`, the (sorted, distinct) fractional
/// vertices involved, so merging two sums uses the least common multiple of
/// their denominators without computing a gcd.
struct Moments {
  std::vector<int> verts;
  Z q = 1;
  Z n0 = 0;
  Z n1[3] = {0, 0, 0};
  Z n2[6] = {0, 0, 0, 0, 0, 0};

  void add(const Moments& o, const std::vector<HPoint>& vertices) {
    // fa: W of vertices only o has (scales this); fb: of vertices only this has.
    Z fa = 1, fb = 1;
    std::vector<int> merged;
    merged.reserve(verts.size() + o.verts.size());
    std::size_t i = 0, j = 0;
    while (i < verts.size() || j < o.verts.size()) {
      if (j == o.verts.size() || (i < verts.size() && verts[i] < o.verts[j])) {
        fb *= vertices[verts[i]].w;
        merged.push_back(verts[i++]);
      } else if (i == verts.size() || o.verts[j] < verts[i]) {
        fa *= vertices[o.verts[j]].w;
        merged.push_back(o.verts[j++]);
      } else {
        merged.push_back(verts[i]);
        ++i, ++j;
      }
    }
    verts = std::move(merged);
    if (fa == 1 && fb == 1) {
      n0 += o.n0;
      for (int k = 0; k < 3; ++k) n1[k] += o.n1[k];
      for (int k = 0; k < 6; ++k) n2[k] += o.n2[k];
      return;
    }
    const Z fa2 = fa * fa, fb2 = fb * fb, fa3 = fa2 * fa, fb3 = fb2 * fb;
    n0 = n0 * fa + o.n0 * fb;
    for (int k = 0; k < 3; ++k) n1[k] = n1[k] * fa2 + o.n1[k] * fb2;
    for (int k = 0; k < 6; ++k) n2[k] = n2[k] * fa3 + o.n2[k] * fb3;
    q *= fa;
  }
};

constexpr int kPairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {2, 0}};

/// Fan triangle (a, b, c) with the origin as apex, general homogeneous case.
Moments triangle_moments(const std::vector<HPoint>& vertices, int ia, int ib, int ic) {
  const HPoint& a = vertices[ia];
  const HPoint& b = vertices[ib];
  const HPoint& c = vertices[ic];
  Moments m;
  for (int v : {ia, ib, ic})
    if (vertices[v].w != 1) m.verts.push_back(v);
  std::sort(m.verts.begin(), m.verts.end());
  const Z wbc = b.w * c.w, wac = a.w * c.w, wab = a.w * b.w;
  m.q = a.w * wbc;
  const Z dn = det3(a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z);
  if (dn == 0) return m;  // zero numerators: any q is fine
  const Z* A[3] = {&a.x, &a.y, &a.z};
  const Z* B[3] = {&b.x, &b.y, &b.z};
  const Z* C[3] = {&c.x, &c.y, &c.z};
  Z s[3];
  for (int i = 0; i < 3; ++i) s[i] = *A[i] * wbc + *B[i] * wac + *C[i] * wab;
  const Z wbc2 = wbc * wbc, wac2 = wac * wac, wab2 = wab * wab;
  m.n0 = dn;
  for (int i = 0; i < 3; ++i) m.n1[i] = dn * s[i];
  for (int k = 0; k < 6; ++k) {
    const int i = kPairs[k][0], j = kPairs[k][1];
    m.n2[k] = dn * (*A[i] * *A[j] * wbc2 + *B[i] * *B[j] * wac2 + *C[i] * *C[j] * wab2 + s[i] * s[j]);
  }
  return m;
}

/// Same for W = 1 and |coordinates| < 2^40: fits 256-bit integers exactly
/// (|det| < 2^123, |quadratic| < 2^85, sums of < 2^40 terms < 2^248).
struct SmallMoments {
  Int256 n0 = 0;
  Int256 n1[3] = {0, 0, 0};
  Int256 n2[6] = {0, 0, 0, 0, 0, 0};

  void add_triangle(const std::int64_t* a, const std::int64_t* b, const std::int64_t* c) {
    const Int256 dn = Int256(a[0]) * (Int256(b[1]) * c[2] - Int256(b[2]) * c[1]) -
                      Int256(a[1]) * (Int256(b[0]) * c[2] - Int256(b[2]) * c[0]) +
                      Int256(a[2]) * (Int256(b[0]) * c[1] - Int256(b[1]) * c[0]);
    if (dn == 0) return;
    std::int64_t s[3];
    for (int i = 0; i < 3; ++i) s[i] = a[i] + b[i] + c[i];
    n0 += dn;
    for (int i = 0; i < 3; ++i) n1[i] += dn * s[i];
    for (int k = 0; k < 6; ++k) {
      const int i = kPairs[k][0], j = kPairs[k][1];
      const Int256 quad = Int256(a[i]) * a[j] + Int256(b[i]) * b[j] + Int256(c[i]) * c[j] + Int256(s[i]) * s[j];
      n2[k] += dn * quad;
    }
  }
};

Z to_mpz(const Int256& v) {
  Z out;
  const std::string digits = v.str();
  out.set_str(digits, 10);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------

struct ExactPolyhedron::Impl {
  int scale = 0;  // coordinates are X / (W 2^scale)
  std::vector<HPoint> vertices;
  std::vector<std::vector<int>> faces;  // CCW seen from outside

  void set_vertices(std::span<const Vec3> pts) {
    scale = 0;
    for (const Vec3& p : pts)
      for (int i = 0; i < 3; ++i) scale = std::max(scale, fraction_bits(p[i]));
    vertices.clear();
    vertices.reserve(pts.size());
    for (const Vec3& p : pts)
      vertices.push_back({scaled_integer(p.x(), scale), scaled_integer(p.y(), scale), scaled_integer(p.z(), scale), 1});
  }

  Q coordinate(const HPoint& v, int axis) const {
    const Z& c = axis == 0 ? v.x : axis == 1 ? v.y : v.z;
    Q q(c, v.w);
    q.canonicalize();
    mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), scale);
    return q;
  }

  void compact() {
    std::vector<int> remap(vertices.size(), -1);
    std::vector<HPoint> kept;
    for (auto& f : faces)
      for (int& v : f) {
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(kept.size());
          kept.push_back(std::move(vertices[v]));
        }
        v = remap[v];
      }
    vertices = std::move(kept);
  }
};

ExactPolyhedron::ExactPolyhedron() : impl_(std::make_unique<Impl>()) {}
ExactPolyhedron::~ExactPolyhedron() = default;
ExactPolyhedron::ExactPolyhedron(const ExactPolyhedron& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ExactPolyhedron& ExactPolyhedron::operator=(const ExactPolyhedron& o) {
  if (this != &o) *impl_ = *o.impl_;
  return *this;
}
ExactPolyhedron::ExactPolyhedron(ExactPolyhedron&&) noexcept = default;
ExactPolyhedron& ExactPolyhedron::operator=(ExactPolyhedron&&) noexcept = default;

ExactPolyhedron ExactPolyhedron::hull(std::span<const Vec3> points) {
  std::vector<Vec3> verts;
  std::vector<std::vector<int>> faces;
  detail::hull_faces(points, 0.0, verts, faces);
  ExactPolyhedron p;
  p.impl_->set_vertices(verts);
  p.impl_->faces = std::move(faces);
  return p;
}

ExactPolyhedron ExactPolyhedron::from_faces(std::span<const Vec3> vertices,
                                            std::span<const std::vector<int>> faces) {
  for (const Vec3& v : vertices)
    if (!v.allFinite()) throw std::invalid_argument("polyhedron: non-finite vertex");
  for (const auto& f : faces) {
    if (f.size() < 3) throw std::invalid_argument("polyhedron: face with fewer than 3 vertices");
    for (int v : f)
      if (v < 0 || static_cast<std::size_t>(v) >= vertices.size())
        throw std::invalid_argument("polyhedron: face refers to vertex " + std::to_string(v) + " of " +
                                    std::to_string(vertices.size()));
  }
  ExactPolyhedron p;
  p.impl_->set_vertices(vertices);
  p.impl_->faces.assign(faces.begin(), faces.end());
  if (!p.is_valid_exact()) throw std::invalid_argument("polyhedron: not closed, convex and outward-oriented");
  return p;
}

bool ExactPolyhedron::empty() const { return impl_->faces.empty(); }
std::size_t ExactPolyhedron::vertex_count() const { return impl_->vertices.size(); }
std::size_t ExactPolyhedron::face_count() const { return impl_->faces.size(); }

bool ExactPolyhedron::clip(const HalfSpace& h) {
  if (!h.normal.allFinite() || !std::isfinite(h.offset) || h.normal.isZero())
    throw std::invalid_argument("clip: half-space must have a finite non-zero normal and finite offset");
  Impl& m = *impl_;
  // N . X <= D W with integers: n 2^t and d 2^t 2^scale.
  int t = fraction_bits(h.offset);
  for (int i = 0; i < 3; ++i) t = std::max(t, fraction_bits(h.normal[i]));
  const Z nx = scaled_integer(h.normal.x(), t), ny = scaled_integer(h.normal.y(), t),
          nz = scaled_integer(h.normal.z(), t), d = scaled_integer(h.offset, t + m.scale);

  const std::size_t nv = m.vertices.size();
  std::vector<Z> dist(nv);
  std::vector<int> side(nv);
  bool any_out = false, any_in = false;
  for (std::size_t i = 0; i < nv; ++i) {
    const HPoint& v = m.vertices[i];
    dist[i] = nx * v.x + ny * v.y + nz * v.z - d * v.w;
    side[i] = sgn(dist[i]);
    any_out |= side[i] > 0;
    any_in |= side[i] < 0;
  }
  if (!any_out) return false;
  if (!any_in) throw std::domain_error("clip: the half-space leaves nothing of the polyhedron");

  // New vertex on each crossing edge, shared by the two faces of the edge.
  std::map<std::pair<int, int>, int> edge_vertex;
  auto crossing = [&](int a, int b) {
    if (side[a] > 0) std::swap(a, b);  // a inside (Δa < 0), b outside (Δb > 0)
    auto [it, inserted] = edge_vertex.try_emplace({a, b}, 0);
    if (inserted) {
      const HPoint& pa = m.vertices[a];
      const HPoint& pb = m.vertices[b];
      const Z& da = dist[a];
      const Z& db = dist[b];
      HPoint p{db * pa.x - da * pb.x, db * pa.y - da * pb.y, db * pa.z - da * pb.z, db * pa.w - da * pb.w};
      Z g;
      mpz_gcd(g.get_mpz_t(), p.x.get_mpz_t(), p.y.get_mpz_t());
      mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), p.z.get_mpz_t());
      mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), p.w.get_mpz_t());
      if (g > 1) {
        mpz_divexact(p.x.get_mpz_t(), p.x.get_mpz_t(), g.get_mpz_t());
        mpz_divexact(p.y.get_mpz_t(), p.y.get_mpz_t(), g.get_mpz_t());
        mpz_divexact(p.z.get_mpz_t(), p.z.get_mpz_t(), g.get_mpz_t());
        mpz_divexact(p.w.get_mpz_t(), p.w.get_mpz_t(), g.get_mpz_t());
      }
      m.vertices.push_back(std::move(p));
      it->second = static_cast<int>(m.vertices.size()) - 1;
    }
    return it->second;
  };
  auto on_plane = [&](int v) { return static_cast<std::size_t>(v) >= nv || side[v] == 0; };

  std::vector<std::vector<int>> faces;
  faces.reserve(m.faces.size() + 1);
  std::unordered_map<int, int> cap_next;  // cap boundary, CCW seen along +n
  for (const auto& f : m.faces) {
    std::vector<int> out;
    out.reserve(f.size() + 2);
    const std::size_t k = f.size();
    for (std::size_t i = 0; i < k; ++i) {
      const int a = f[i], b = f[(i + 1) % k];
      if (side[a] <= 0) out.push_back(a);
      if ((side[a] < 0 && side[b] > 0) || (side[a] > 0 && side[b] < 0)) out.push_back(crossing(a, b));
    }
    if (out.size() < 3) continue;
    const std::size_t ko = out.size();
    for (std::size_t i = 0; i < ko; ++i) {
      const int a = out[i], b = out[(i + 1) % ko];
      if (on_plane(a) && on_plane(b)) cap_next[b] = a;
    }
    faces.push_back(std::move(out));
  }
  if (cap_next.size() < 3) throw std::logic_error("clip: degenerate cap face");
  faces.push_back(detail::chain_loop(cap_next, "clip: cap face"));
  m.faces = std::move(faces);
  m.compact();
  return true;
}

MassProperties ExactPolyhedron::mass_properties(double scale) const {
  const Impl& m = *impl_;
  if (m.faces.empty()) throw std::logic_error("mass properties of an empty polyhedron");
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("mass properties: scale must be positive");

  // Small integer coordinates of W = 1 vertices for the 256-bit path.
  const Z limit = Z(1) << 40;
  std::vector<std::array<std::int64_t, 3>> small(m.vertices.size());
  std::vector<char> is_small(m.vertices.size(), 0);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const HPoint& v = m.vertices[i];
    if (v.w == 1 && abs(v.x) < limit && abs(v.y) < limit && abs(v.z) < limit) {
      is_small[i] = 1;
      small[i] = {v.x.get_si(), v.y.get_si(), v.z.get_si()};
    }
  }
  SmallMoments fast;
  std::vector<Moments> parts;
  for (const auto& f : m.faces) {
    // Fan from a W = 1 vertex where the face has one: fewer fractional triangles.
    std::size_t apex = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (m.vertices[f[i]].w == 1) {
        apex = i;
        break;
      }
    const std::size_t k = f.size();
    for (std::size_t i = 1; i + 1 < k; ++i) {
      const int a = f[apex], b = f[(apex + i) % k], c = f[(apex + i + 1) % k];
      if (is_small[a] && is_small[b] && is_small[c]) {
        fast.add_triangle(small[a].data(), small[b].data(), small[c].data());
      } else {
        parts.push_back(triangle_moments(m.vertices, a, b, c));
      }
    }
  }
  // Pairwise (tree) reduction of neighbouring triangles: shared vertices keep
  // the common denominators near their least common multiple.
  while (parts.size() > 1) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < parts.size(); i += 2) {
      if (i + 1 < parts.size()) parts[i].add(parts[i + 1], m.vertices);
      if (out != i) parts[out] = std::move(parts[i]);
      ++out;
    }
    parts.resize(out);
  }
  Moments total;
  total.n0 = to_mpz(fast.n0);
  for (int i = 0; i < 3; ++i) total.n1[i] = to_mpz(fast.n1[i]);
  for (int i = 0; i < 6; ++i) total.n2[i] = to_mpz(fast.n2[i]);
  if (!parts.empty()) total.add(parts.front(), m.vertices);
  if (total.n0 <= 0) throw std::logic_error("mass properties: non-positive volume (inward faces?)");

  // User scale k = mk 2^ek, exactly; coordinates carry 2^-scale.
  int ek = 0;
  const double fk = std::frexp(scale, &ek);
  const Z mk = scaled_integer(fk, 53);
  ek -= 53;
  const long s = m.scale;
  const Z& q = total.q;
  const Z& N0 = total.n0;
  const Z q3 = q * q * q;

  MassProperties p;
  // V = N0 / (6 q) 2^-3s k^3
  p.volume = round_ratio(N0 * mk * mk * mk, 6 * q, 3L * ek - 3 * s);
  // c_i = N1_i / (4 q N0) 2^-s k
  for (int i = 0; i < 3; ++i) p.centroid[i] = round_ratio(total.n1[i] * mk, 4 * q * N0, ek - s);
  // C_ij = (4 N0 N2_ij - 5 N1_i N1_j) / (480 q^3 N0) 2^-5s k^5
  Z c[6];
  for (int k = 0; k < 6; ++k) {
    const int i = kPairs[k][0], j = kPairs[k][1];
    c[k] = 4 * N0 * total.n2[k] - 5 * total.n1[i] * total.n1[j];
  }
  const Z mk5 = mk * mk * mk * mk * mk;
  const Z den = 480 * q3 * N0;
  const long e5 = 5L * ek - 5 * s;
  p.inertia(0, 0) = round_ratio((c[1] + c[2]) * mk5, den, e5);
  p.inertia(1, 1) = round_ratio((c[2] + c[0]) * mk5, den, e5);
  p.inertia(2, 2) = round_ratio((c[0] + c[1]) * mk5, den, e5);
  p.inertia(0, 1) = p.inertia(1, 0) = round_ratio(-c[3] * mk5, den, e5);
  p.inertia(1, 2) = p.inertia(2, 1) = round_ratio(-c[4] * mk5, den, e5);
  p.inertia(2, 0) = p.inertia(0, 2) = round_ratio(-c[5] * mk5, den, e5);
  compute_principal_frame(p);
  return p;
}

std::vector<Vec3> ExactPolyhedron::rounded_vertices(const Vec3& origin, const Mat3& axes, double scale) const {
  const Impl& m = *impl_;
  if (!(scale > 0) || !std::isfinite(scale)) throw std::invalid_argument("rounded vertices: scale must be positive");
  // k X / (W 2^s) - o = (mk X 2^(ek - s - E) - mo W 2^(eo - E)) / W * 2^E,
  // with k = mk 2^ek, o = mo 2^eo and E the smaller exponent: no gcd needed.
  auto split = [](double x, Z& mant, long& exp) {
    int e = 0;
    const double f = std::frexp(x, &e);
    mant = scaled_integer(f, 53);
    exp = e - 53;
  };
  Z mk;
  long ek;
  split(scale, mk, ek);
  ek -= m.scale;
  Z mo[3];
  long eo[3];
  for (int i = 0; i < 3; ++i) split(origin[i], mo[i], eo[i]);
  const bool identity = axes == Mat3::Identity();
  std::vector<Vec3> out;
  out.reserve(m.vertices.size());
  Z a, b;
  for (const HPoint& v : m.vertices) {
    Vec3 r;
    const Z* c[3] = {&v.x, &v.y, &v.z};
    for (int i = 0; i < 3; ++i) {
      const long E = origin[i] == 0.0 ? ek : std::min(ek, eo[i]);
      a = mk * *c[i];
      mpz_mul_2exp(a.get_mpz_t(), a.get_mpz_t(), static_cast<mp_bitcnt_t>(ek - E));
      if (origin[i] != 0.0) {
        b = mo[i] * v.w;
        mpz_mul_2exp(b.get_mpz_t(), b.get_mpz_t(), static_cast<mp_bitcnt_t>(eo[i] - E));
        a -= b;
      }
      r[i] = round_ratio(a, v.w, E);
    }
    out.push_back(identity ? r : Vec3(axes.transpose() * r));
  }
  return out;
}

std::vector<std::vector<int>> ExactPolyhedron::faces() const { return impl_->faces; }

bool ExactPolyhedron::is_valid_exact() const {
  const Impl& m = *impl_;
  if (m.faces.size() < 4) return false;
  // Closed: every directed edge has its reverse exactly once.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : m.faces)
    for (std::size_t i = 0; i < f.size(); ++i) ++edges[{f[i], f[(i + 1) % f.size()]}];
  for (const auto& [e, count] : edges) {
    if (count != 1) return false;
    auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) return false;
  }
  using P = std::array<Q, 3>;
  std::vector<P> pts;
  pts.reserve(m.vertices.size());
  for (const HPoint& v : m.vertices) pts.push_back({m.coordinate(v, 0), m.coordinate(v, 1), m.coordinate(v, 2)});
  auto dot = [](const P& a, const P& b) { return Q(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]); };
  // Convex and outward: every vertex on or below every (exactly planar) face,
  // with the face normal from Newell's formula.
  for (const auto& f : m.faces) {
    P n = {0, 0, 0};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const P& a = pts[f[i]];
      const P& b = pts[f[(i + 1) % f.size()]];
      n[0] += a[1] * b[2] - a[2] * b[1];
      n[1] += a[2] * b[0] - a[0] * b[2];
      n[2] += a[0] * b[1] - a[1] * b[0];
    }
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) return false;
    const Q off = dot(n, pts[f[0]]);
    for (int v : f)
      if (dot(n, pts[v]) != off) return false;
    bool strictly_below = false;
    for (const P& v : pts) {
      const int s = sgn(dot(n, v) - off);
      if (s > 0) return false;
      strictly_below |= s < 0;
    }
    if (!strictly_below) return false;
  }
  return true;
}

ConvexShape ExactPolyhedron::to_convex_shape(const MassProperties& props, const ShapeCleanup& cleanup,
                                             ShapeConversionReport* report, double scale) const {
  std::vector<Vec3> pts = rounded_vertices(props.centroid, props.principal_axes, scale);
  if (pts.size() < 4) throw std::logic_error("to_convex_shape: fewer than 4 vertices");
  double radius = 0.0;
  for (const Vec3& p : pts) radius = std::max(radius, p.norm());
  // Weld vertices closer than the tolerance (relative to size), keeping the
  // first of each cluster (deterministic order).
  // Sweep in x over the vertices sorted by x: only neighbours within `weld`
  // in x are compared (O(n log n) for well-spread vertices).
  const double weld = cleanup.weld_tolerance * radius;
  std::vector<std::uint32_t> by_x(pts.size());
  std::iota(by_x.begin(), by_x.end(), 0u);
  std::sort(by_x.begin(), by_x.end(), [&](std::uint32_t a, std::uint32_t b) {
    return pts[a].x() < pts[b].x() || (pts[a].x() == pts[b].x() && a < b);
  });
  std::vector<char> dropped(pts.size(), 0);
  for (std::size_t i = 0; i < by_x.size(); ++i) {
    const std::uint32_t a = by_x[i];
    if (dropped[a]) continue;
    for (std::size_t j = i + 1; j < by_x.size() && pts[by_x[j]].x() - pts[a].x() <= weld; ++j) {
      const std::uint32_t b = by_x[j];
      if (!dropped[b] && (pts[a] - pts[b]).squaredNorm() <= weld * weld) dropped[std::max(a, b)] = 1;
    }
  }
  std::vector<Vec3> kept;
  kept.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!dropped[i]) kept.push_back(pts[i]);
  ConvexShape shape;
  if (kept.size() == pts.size()) {
    // Nothing to weld: the exact faces with their vertices rounded are the
    // shape, unless rounding made a face (a sliver) measurably non-planar or
    // non-convex, which the re-hull below cleans up.
    shape.vertices = std::move(pts);
    for (const auto& f : impl_->faces) {
      for (int v : f) shape.face_vertices.push_back(static_cast<std::uint32_t>(v));
      shape.face_offsets.push_back(static_cast<std::uint32_t>(shape.face_vertices.size()));
    }
    shape.finalize();
    if (!shape.is_valid(nullptr, 1e-12)) shape = ConvexShape{};
  }
  if (shape.vertices.empty()) shape = ConvexShape::from_points(kept, cleanup.coplanar_tolerance * radius);
  if (report) {
    report->exact_vertices = impl_->vertices.size();
    report->shape_vertices = shape.vertex_count();
    report->shape_faces = shape.face_count();
    report->relative_volume_change = (shape.volume() - props.volume) / props.volume;
  }
  return shape;
}

}  // namespace polydem
