#include "polydem/contact/epa.hpp"

#include <cmath>

namespace polydem {
namespace {

constexpr int kNext[3] = {1, 2, 0};
using Face = EpaWorkspace::Face;

struct Expander {
  const MinkowskiPair& pair;
  EpaWorkspace& ws;
  double tol;       // convergence gap [m]
  double area_eps;  // smallest accepted |cross| of a face [m^2]
  std::uint32_t hint_a = 0, hint_b = 0;
  std::uint32_t pass = 0;

  const Vec3& w(int i) const { return ws.vertices[i].w; }

  int add_vertex(const SupportPoint& p) {
    if (ws.vertex_count >= EpaWorkspace::kMaxVertices) return -1;
    ws.vertices[ws.vertex_count] = p;
    return ws.vertex_count++;
  }

  // -1: out of capacity, -2: degenerate triangle.
  int new_face(int a, int b, int c) {
    const Vec3 n = (w(b) - w(a)).cross(w(c) - w(a));
    const double len = n.norm();
    if (!(len > area_eps)) return -2;
    int fi;
    if (ws.free_count > 0) fi = ws.free_faces[--ws.free_count];
    else if (ws.face_count < EpaWorkspace::kMaxFaces) fi = ws.face_count++;
    else return -1;
    Face& f = ws.faces[fi];
    f.n = n / len;
    f.d = f.n.dot(w(a) + w(b) + w(c)) / 3.0;
    f.v[0] = static_cast<std::uint16_t>(a), f.v[1] = static_cast<std::uint16_t>(b), f.v[2] = static_cast<std::uint16_t>(c);
    f.alive = 1;
    f.pass = 0;
    return fi;
  }

  void bind(int fa, int ea, int fb, int eb) {
    ws.faces[fa].adj[ea] = static_cast<std::uint16_t>(fb), ws.faces[fa].adj_edge[ea] = static_cast<std::uint8_t>(eb);
    ws.faces[fb].adj[eb] = static_cast<std::uint16_t>(fa), ws.faces[fb].adj_edge[eb] = static_cast<std::uint8_t>(ea);
  }

  // Builds a full-dimensional tetrahedron from the GJK simplex, adding support
  // points where the simplex is lower-dimensional. Returns false if A - B is flat.
  bool initial_tetrahedron(const GjkSimplex& s) {
    const double len_eps = 1e-9 * pair.scale();
    ws.vertex_count = 0;
    auto distinct = [&](const SupportPoint& p) {
      for (int i = 0; i < ws.vertex_count; ++i)
        if ((ws.vertices[i].w - p.w).norm() <= len_eps) return false;
      return true;
    };
    auto independent = [&](const SupportPoint& p) {
      const int n = ws.vertex_count;
      if (n == 0) return true;
      if (n == 1) return (p.w - w(0)).norm() > len_eps;
      if (n == 2) {
        const Vec3 e = w(1) - w(0);
        return e.cross(p.w - w(0)).norm() > len_eps * e.norm();
      }
      const Vec3 nrm = (w(1) - w(0)).cross(w(2) - w(0));
      return std::abs(nrm.dot(p.w - w(0))) > len_eps * nrm.norm();
    };
    for (int i = 0; i < s.count && ws.vertex_count < 4; ++i)
      if (distinct(s.v[i]) && independent(s.v[i])) ws.vertices[ws.vertex_count++] = s.v[i];
    // Search directions for the missing dimensions.
    static const Vec3 kAxes[6] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
    if (ws.vertex_count == 0) ws.vertices[ws.vertex_count++] = pair.support(Vec3::UnitX(), hint_a, hint_b);
    if (ws.vertex_count == 1) {
      for (const Vec3& d : kAxes) {
        const SupportPoint p = pair.support(d, hint_a, hint_b);
        if (independent(p)) { ws.vertices[ws.vertex_count++] = p; break; }
      }
    }
    if (ws.vertex_count == 2) {
      const Vec3 e = (w(1) - w(0)).normalized();
      Vec3 axis = std::abs(e.x()) < 0.57 ? Vec3::UnitX() : (std::abs(e.y()) < 0.57 ? Vec3::UnitY() : Vec3::UnitZ());
      const Vec3 d1 = e.cross(axis).normalized(), d2 = e.cross(d1);
      double best = -1;
      SupportPoint bp = ws.vertices[0];
      for (int k = 0; k < 6; ++k) {
        const double t = k * (M_PI / 3);
        const SupportPoint p = pair.support(std::cos(t) * d1 + std::sin(t) * d2, hint_a, hint_b);
        const double dist = e.cross(p.w - w(0)).norm();
        if (dist > best) best = dist, bp = p;
      }
      if (independent(bp)) ws.vertices[ws.vertex_count++] = bp;
    }
    if (ws.vertex_count == 3) {
      const Vec3 n = (w(1) - w(0)).cross(w(2) - w(0));
      const SupportPoint p1 = pair.support(n, hint_a, hint_b);
      const SupportPoint p2 = pair.support(-n, hint_a, hint_b);
      const SupportPoint& p = std::abs(n.dot(p1.w - w(0))) >= std::abs(n.dot(p2.w - w(0))) ? p1 : p2;
      if (independent(p)) ws.vertices[ws.vertex_count++] = p;
    }
    if (ws.vertex_count < 4) return false;
    // Orient so that face (0, 1, 2) has vertex 3 behind it.
    if ((w(1) - w(0)).cross(w(2) - w(0)).dot(w(3) - w(0)) > 0) std::swap(ws.vertices[1], ws.vertices[2]);
    ws.face_count = 0, ws.free_count = 0;
    const int f0 = new_face(0, 1, 2), f1 = new_face(0, 3, 1), f2 = new_face(1, 3, 2), f3 = new_face(2, 3, 0);
    if (f0 < 0 || f1 < 0 || f2 < 0 || f3 < 0) return false;
    bind(f0, 0, f1, 2), bind(f0, 1, f2, 2), bind(f0, 2, f3, 2);
    bind(f1, 0, f3, 1), bind(f1, 1, f2, 0), bind(f2, 1, f3, 0);
    return true;
  }

  int closest_face() const {
    int best = -1;
    double best_d = INFINITY;
    for (int i = 0; i < ws.face_count; ++i)
      if (ws.faces[i].alive && ws.faces[i].d < best_d) best_d = ws.faces[i].d, best = i;
    return best;
  }

  // Removes the faces visible from vertex wi (starting at `start`) and closes
  // the hole with a fan of new faces. Returns an EpaStatus-like code: 0 ok,
  // 1 out of capacity, 2 degenerate.
  int expand(int wi, int start) {
    ++pass;
    const Vec3& p = w(wi);
    const double vis_eps = 1e-14 * pair.scale();
    // Flood fill of the visible faces; horizon edges collected on the way.
    std::uint16_t stack[EpaWorkspace::kMaxFaces];
    std::uint16_t removed[EpaWorkspace::kMaxFaces];
    struct Edge { std::uint16_t face, edge; };
    Edge horizon[EpaWorkspace::kMaxFaces];
    int top = 0, n_removed = 0, n_horizon = 0;
    stack[top++] = static_cast<std::uint16_t>(start);
    ws.faces[start].pass = pass;
    while (top > 0) {
      const int fi = stack[--top];
      removed[n_removed++] = static_cast<std::uint16_t>(fi);
      for (int e = 0; e < 3; ++e) {
        const int g = ws.faces[fi].adj[e];
        Face& fg = ws.faces[g];
        if (fg.pass == pass) continue;
        if (fg.n.dot(p) - fg.d > vis_eps) {
          fg.pass = pass;
          stack[top++] = static_cast<std::uint16_t>(g);
        } else {
          horizon[n_horizon++] = {static_cast<std::uint16_t>(fi), static_cast<std::uint16_t>(e)};
        }
      }
    }
    // A face reached twice as non-visible contributes one horizon edge per
    // shared edge; that is fine. Each horizon vertex must start exactly one edge.
    std::int16_t start_of[EpaWorkspace::kMaxVertices];
    for (int h = 0; h < n_horizon; ++h) {
      const Face& f = ws.faces[horizon[h].face];
      start_of[f.v[horizon[h].edge]] = -1, start_of[f.v[kNext[horizon[h].edge]]] = -1;
    }
    for (int h = 0; h < n_horizon; ++h) {
      const int a = ws.faces[horizon[h].face].v[horizon[h].edge];
      if (start_of[a] != -1) return 2;  // horizon is not a simple loop
      start_of[a] = static_cast<std::int16_t>(h);
    }
    if (n_horizon < 3) return 2;
    for (int i = 0; i < n_removed; ++i) ws.faces[removed[i]].alive = 0;
    int made[EpaWorkspace::kMaxFaces];
    for (int h = 0; h < n_horizon; ++h) {
      const Face& f = ws.faces[horizon[h].face];
      const int e = horizon[h].edge;
      const int a = f.v[e], b = f.v[kNext[e]];
      const int nf = new_face(a, b, wi);
      if (nf < 0) return nf == -1 ? 1 : 2;
      made[h] = nf;
      bind(nf, 0, f.adj[e], f.adj_edge[e]);
    }
    for (int h = 0; h < n_horizon; ++h) {
      const int b = ws.faces[made[h]].v[1];
      const int next = start_of[b];
      if (next < 0) return 2;
      bind(made[h], 1, made[next], 2);
    }
    for (int i = 0; i < n_removed; ++i) ws.free_faces[ws.free_count++] = removed[i];
    return 0;
  }
};

}  // namespace

EpaResult epa(const MinkowskiPair& pair, const GjkSimplex& simplex, EpaWorkspace& ws, const EpaSettings& settings) {
  EpaResult r;
  const double scale = pair.scale();
  Expander x{pair, ws, settings.relative_tolerance * scale, 1e-24 * scale * scale};
  if (simplex.count > 0) x.hint_a = simplex.v[0].ia, x.hint_b = simplex.v[0].ib;
  if (!x.initial_tetrahedron(simplex)) {
    r.status = EpaStatus::degenerate;
    return r;
  }
  EpaStatus status = EpaStatus::max_iterations;
  int best = -1;
  Face best_face = ws.faces[0];
  int it = 0;
  for (; it < settings.max_iterations; ++it) {
    best = x.closest_face();
    if (best < 0) { status = EpaStatus::degenerate; break; }
    const Face& f = ws.faces[best];
    best_face = f;
    const SupportPoint p = pair.support(f.n, x.hint_a, x.hint_b);
    if (p.w.dot(f.n) - f.d <= x.tol) { status = EpaStatus::converged; break; }
    bool known = false;
    for (int i = 0; i < ws.vertex_count && !known; ++i) known = ws.vertices[i].ia == p.ia && ws.vertices[i].ib == p.ib;
    if (known) { status = EpaStatus::converged; break; }
    const int wi = x.add_vertex(p);
    if (wi < 0) { status = EpaStatus::out_of_capacity; break; }
    const int code = x.expand(wi, best);
    if (code != 0) {
      // The polytope may be damaged; the last closest face (copied) stands.
      status = code == 1 ? EpaStatus::out_of_capacity : EpaStatus::degenerate;
      break;
    }
  }
  r.iterations = it;
  if (best < 0) {
    r.status = EpaStatus::degenerate;
    return r;
  }
  const Face& f = best_face;
  r.depth = f.d;
  r.normal = f.n;
  const SupportPoint& a = ws.vertices[f.v[0]];
  const SupportPoint& b = ws.vertices[f.v[1]];
  const SupportPoint& c = ws.vertices[f.v[2]];
  r.face[0] = a, r.face[1] = b, r.face[2] = c;
  // Barycentric coordinates of the origin's projection onto the face.
  const Vec3 p = f.n * f.d;
  const Vec3 e0 = b.w - a.w, e1 = c.w - a.w, e2 = p - a.w;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  double v = 1.0 / 3, u = 1.0 / 3;
  if (den > 0) v = (d11 * d20 - d01 * d21) / den, u = (d00 * d21 - d01 * d20) / den;
  const double t = 1 - v - u;
  r.point_a = t * a.a + v * b.a + u * c.a;
  r.point_b = t * a.b + v * b.b + u * c.b;
  if (status == EpaStatus::converged && r.depth <= x.tol) status = EpaStatus::touching;
  r.status = status;
  return r;
}

}  // namespace polydem
