#include "control/costs/convex_distance.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>

namespace isc {
namespace {

/// Below this core distance (m) the direction between witness points is no longer
/// trustworthy, and the cores are treated as overlapping.
constexpr double kCoreContact = 1e-9;
/// GJK stops when |v|² − v·w <= kGjkRelative |v|²: the distance is then within
/// ~kGjkRelative/2 of the truth, relative.
constexpr double kGjkRelative = 1e-13;

constexpr bool isSegmentCore(ShapeKind k) noexcept { return k == ShapeKind::kSphere || k == ShapeKind::kCapsule; }

/// Support point of the core (without the sweep radius) in direction d (base frame),
/// and the id of the vertex it is (GjkWarmStart): the end (0 = a, 1 = b) of a segment,
/// the corner of a box (bit i set = +half extent along axis i), the index in a hull.
template <ShapeKind K>
Vec3 coreSupport(const PlacedShape& s, const Vec3& d, std::uint8_t& id) noexcept {
  if constexpr (K == ShapeKind::kSphere) {
    id = 0;
    return s.p;
  } else if constexpr (K == ShapeKind::kCapsule) {
    const bool toB = d.dot(s.b - s.a) >= 0.0;
    id = toB ? 1 : 0;
    return toB ? s.b : s.a;
  } else if constexpr (K == ShapeKind::kBox) {
    const bool px = d.dot(s.axis[0]) >= 0.0, py = d.dot(s.axis[1]) >= 0.0, pz = d.dot(s.axis[2]) >= 0.0;
    id = static_cast<std::uint8_t>((px ? 1 : 0) | (py ? 2 : 0) | (pz ? 4 : 0));
    return s.vertex[id];
  } else {
    const auto& v = s.vertex;
    std::size_t best = 0;
    double best_dot = v[0].dot(d);
    for (std::size_t i = 1; i < static_cast<std::size_t>(s.vertex_count); ++i) {
      const double dd = v[i].dot(d);
      if (dd > best_dot) {
        best_dot = dd;
        best = i;
      }
    }
    id = static_cast<std::uint8_t>(best);
    return v[best];
  }
}

Vec3 coreSupport(const PlacedShape& s, const Vec3& d) noexcept {
  std::uint8_t id = 0;
  switch (s.kind) {
    case ShapeKind::kSphere:
      return coreSupport<ShapeKind::kSphere>(s, d, id);
    case ShapeKind::kCapsule:
      return coreSupport<ShapeKind::kCapsule>(s, d, id);
    case ShapeKind::kBox:
      return coreSupport<ShapeKind::kBox>(s, d, id);
    case ShapeKind::kConvexHull:
      return coreSupport<ShapeKind::kConvexHull>(s, d, id);
  }
  return s.p;
}

/// The core vertex with a given id at the shape's current placement; false for an id
/// the shape does not have (a warm start from another pair's table is never trusted).
template <ShapeKind K>
bool coreVertex(const PlacedShape& s, std::uint8_t id, Vec3& out) noexcept {
  if constexpr (K == ShapeKind::kSphere) {
    out = s.p;
    return id == 0;
  } else if constexpr (K == ShapeKind::kCapsule) {
    out = id == 1 ? s.b : s.a;
    return id <= 1;
  } else {
    if (id >= s.vertex_count) return false;
    out = s.vertex[id];
    return true;
  }
}

struct Simplex {
  std::array<Vec3, 4> w;  // a − b, points of the Minkowski difference of the cores
  std::array<Vec3, 4> a;
  std::array<Vec3, 4> b;
  std::array<double, 4> lambda;  // barycentric coordinates of the closest point
  std::array<std::uint8_t, 4> ida;  // vertex ids of a[i] and b[i] (coreSupport)
  std::array<std::uint8_t, 4> idb;
  int n = 0;
};

/// The sub-simplex holding the closest point: vertex indices (ascending) and weights.
/// Kept apart from the vertices so that reduction copies three doubles, not simplices.
struct Feature {
  std::array<int, 3> idx;
  std::array<double, 3> lambda;
  int n;
  Vec3 v;  // the closest point itself
};

Feature feature1(const Simplex& s, int i) noexcept {
  Feature f;
  f.idx = {i, 0, 0};
  f.lambda = {1.0, 0.0, 0.0};
  f.n = 1;
  f.v = s.w[static_cast<std::size_t>(i)];
  return f;
}

Feature feature2(const Simplex& s, int i, int j, double t) noexcept {
  Feature f;
  f.idx = {i, j, 0};
  f.lambda = {1.0 - t, t, 0.0};
  f.n = 2;
  f.v = (1.0 - t) * s.w[static_cast<std::size_t>(i)] + t * s.w[static_cast<std::size_t>(j)];
  return f;
}

// Closest point of the triangle (i, j, k) of s to the origin (Ericson 5.1.5).
Feature closestOnTriangle(const Simplex& s, int i, int j, int k) noexcept {
  const Vec3& a = s.w[static_cast<std::size_t>(i)];
  const Vec3& b = s.w[static_cast<std::size_t>(j)];
  const Vec3& c = s.w[static_cast<std::size_t>(k)];
  const Vec3 ab = b - a, ac = c - a;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) return feature1(s, i);
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) return feature1(s, j);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return feature2(s, i, j, d1 / (d1 - d3));
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) return feature1(s, k);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return feature2(s, i, k, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return feature2(s, j, k, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  Feature f;
  f.idx = {i, j, k};
  f.lambda = {1.0 - v - w, v, w};
  f.n = 3;
  f.v = a + v * ab + w * ac;
  return f;
}

// Reduces s in place to `f` (indices ascending, so forward copies never overwrite a source).
void apply(Simplex& s, const Feature& f) noexcept {
  for (int m = 0; m < f.n; ++m) {
    const auto src = static_cast<std::size_t>(f.idx[static_cast<std::size_t>(m)]);
    const auto dst = static_cast<std::size_t>(m);
    if (src != dst) {
      s.w[dst] = s.w[src];
      s.a[dst] = s.a[src];
      s.b[dst] = s.b[src];
      s.ida[dst] = s.ida[src];
      s.idb[dst] = s.idb[src];
    }
    s.lambda[dst] = f.lambda[dst];
  }
  s.n = f.n;
}

// The feature of s closest to the origin; false when the origin is inside the
// tetrahedron (the cores overlap).
bool closestFeature(const Simplex& s, Feature& out) noexcept {
  switch (s.n) {
    case 1:
      out = feature1(s, 0);
      return true;
    case 2: {
      const Vec3& a = s.w[0];
      const Vec3 ab = s.w[1] - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp(-a.dot(ab) / len2, 0.0, 1.0) : 0.0;
      out = t <= 0.0 ? feature1(s, 0) : t >= 1.0 ? feature1(s, 1) : feature2(s, 0, 1, t);
      return true;
    }
    case 3:
      out = closestOnTriangle(s, 0, 1, 2);
      return true;
    default: {
      // Ericson 5.1.6: only faces with the origin on their outer side can hold the closest
      // point; "<= 0" also takes every face of a flat tetrahedron, which is then correct.
      static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
      bool outside_any = false;
      double best = 0.0;
      for (const auto& f : kFaces) {
        const Vec3& a = s.w[static_cast<std::size_t>(f[0])];
        const Vec3 nrm = (s.w[static_cast<std::size_t>(f[1])] - a).cross(s.w[static_cast<std::size_t>(f[2])] - a);
        const double sign_origin = -a.dot(nrm);
        const double sign_opposite = (s.w[static_cast<std::size_t>(f[3])] - a).dot(nrm);
        if (sign_origin * sign_opposite > 0.0) continue;
        const Feature cand = closestOnTriangle(s, f[0], f[1], f[2]);
        const double d2 = cand.v.squaredNorm();
        if (!outside_any || d2 < best) {
          best = d2;
          out = cand;
          outside_any = true;
        }
      }
      return outside_any;
    }
  }
}

struct CoreDistance {
  double distance = 0.0;  // m; 0 when the cores overlap
  Vec3 a = Vec3::Zero();  // witness points on the cores
  Vec3 b = Vec3::Zero();
};

/// Rebuilds the simplex of the last query from its vertex ids at the new placements and
/// reduces it to its closest feature: consecutive samples along a trajectory move the
/// shapes little, so that feature is usually the answer and GJK only has to confirm it.
/// False (start cold) when there is nothing usable.
template <ShapeKind KA, ShapeKind KB>
bool warmSimplex(const PlacedShape& A, const PlacedShape& B, const GjkWarmStart& warm, Simplex& s,
                 Vec3& v) noexcept {
  s.n = 0;
  for (int i = 0; i < warm.count && i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto slot = static_cast<std::size_t>(s.n);
    if (!coreVertex<KA>(A, warm.a[k], s.a[slot]) || !coreVertex<KB>(B, warm.b[k], s.b[slot])) return false;
    s.w[slot] = s.a[slot] - s.b[slot];
    bool duplicate = false;
    for (std::size_t j = 0; j < slot; ++j) duplicate = duplicate || (s.w[j] - s.w[slot]).squaredNorm() == 0.0;
    if (duplicate) continue;
    s.ida[slot] = warm.a[k];
    s.idb[slot] = warm.b[k];
    ++s.n;
  }
  if (s.n == 0) return false;
  Feature f;
  if (!closestFeature(s, f) || !f.v.allFinite()) return false;
  apply(s, f);
  v = f.v;
  return true;
}

template <ShapeKind KA, ShapeKind KB>
CoreDistance gjk(const PlacedShape& A, const PlacedShape& B, GjkWarmStart* warm) noexcept {
  Simplex s;
  Vec3 v;
  if (warm == nullptr || warm->count == 0 || !warmSimplex<KA, KB>(A, B, *warm, s, v)) {
    Vec3 d = A.centre - B.centre;
    if (d.squaredNorm() == 0.0) d = Vec3::UnitX();
    s.a[0] = coreSupport<KA>(A, -d, s.ida[0]);
    s.b[0] = coreSupport<KB>(B, d, s.idb[0]);
    s.w[0] = s.a[0] - s.b[0];
    s.lambda[0] = 1.0;
    s.n = 1;
    v = s.w[0];
  }
  if (warm != nullptr) warm->count = 0;  // set again below once the query ends apart
  CoreDistance out;
  // v·w/|v| is a lower bound on the core distance: once it exceeds kCoreContact the cores are
  // apart, and a later "origin inside" from a nearly flat tetrahedron is rounding, not contact.
  bool apart = false;
  for (int it = 0; it < kGjkMaxIterations; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= kCoreContact * kCoreContact && !apart) return out;
    std::uint8_t ia = 0;
    std::uint8_t ib = 0;
    const Vec3 wa = coreSupport<KA>(A, -v, ia);
    const Vec3 wb = coreSupport<KB>(B, v, ib);
    const Vec3 w = wa - wb;
    const double vw = v.dot(w);
    apart = apart || (vw > 0.0 && vw * vw > kCoreContact * kCoreContact * vv);
    if (vv - vw <= kGjkRelative * vv) break;
    bool duplicate = false;
    for (int i = 0; i < s.n; ++i) duplicate = duplicate || (s.w[static_cast<std::size_t>(i)] - w).squaredNorm() == 0.0;
    if (duplicate) break;
    const auto slot = static_cast<std::size_t>(s.n);
    s.w[slot] = w;
    s.a[slot] = wa;
    s.b[slot] = wb;
    s.ida[slot] = ia;
    s.idb[slot] = ib;
    ++s.n;
    Feature f;
    if (!closestFeature(s, f)) {
      if (apart) {
        --s.n;  // back to the last simplex, whose closest point is v
        break;
      }
      return out;
    }
    if (f.v.squaredNorm() >= vv) {  // no progress: rounding floor reached
      --s.n;
      break;
    }
    apply(s, f);
    v = f.v;
  }
  for (int i = 0; i < s.n; ++i) {
    out.a += s.lambda[static_cast<std::size_t>(i)] * s.a[static_cast<std::size_t>(i)];
    out.b += s.lambda[static_cast<std::size_t>(i)] * s.b[static_cast<std::size_t>(i)];
  }
  out.distance = (out.a - out.b).norm();
  if (warm != nullptr && s.n <= 3) {
    warm->count = static_cast<std::uint8_t>(s.n);
    for (int i = 0; i < s.n; ++i) {
      warm->a[static_cast<std::size_t>(i)] = s.ida[static_cast<std::size_t>(i)];
      warm->b[static_cast<std::size_t>(i)] = s.idb[static_cast<std::size_t>(i)];
    }
  }
  return out;
}

Vec3 fromCcd(const ccd_vec3_t* v) noexcept { return {v->v[0], v->v[1], v->v[2]}; }
void toCcd(const Vec3& x, ccd_vec3_t* v) noexcept {
  v->v[0] = x.x();
  v->v[1] = x.y();
  v->v[2] = x.z();
}

/// What libccd sees of a shape during one penetration query: the shape, and the
/// support-evaluation budget both shapes of the query draw from.
struct MprShape {
  const PlacedShape* shape;
  int* supportCalls;
  int budget;
};

// libccd callbacks: the full (swept) shape. Once the query's budget is spent both shapes
// answer the origin, so the Minkowski support point is 0: each of MPR's loops (portal
// discovery, refinement, penetration) then stops at its next test (a support point not
// beyond the portal, or the tolerance reached). That bounds loops libccd itself does not
// count, whatever the geometry.
void ccdSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* m = static_cast<const MprShape*>(obj);
  if (++*m->supportCalls > m->budget) {
    toCcd(Vec3::Zero(), out);
    return;
  }
  const PlacedShape& s = *m->shape;
  const Vec3 d = fromCcd(dir);
  const double n = d.norm();
  Vec3 x = coreSupport(s, d);
  if (n > 0.0) x += (s.radius / n) * d;
  toCcd(x, out);
}

void ccdCentre(const void* obj, ccd_vec3_t* out) { toCcd(static_cast<const MprShape*>(obj)->shape->centre, out); }

Separation fromCores(const PlacedShape& A, const PlacedShape& B, const Vec3& ca, const Vec3& cb,
                     double core_distance) noexcept {
  Separation s;
  // One reciprocal for the three components: a division is as slow as the sqrt before it.
  s.normal = (ca - cb) * (1.0 / core_distance);
  s.distance = core_distance - A.radius - B.radius;
  s.point_a = ca - A.radius * s.normal;
  s.point_b = cb + B.radius * s.normal;
  return s;
}

}  // namespace

Separation penetration(const PlacedShape& A, const PlacedShape& B, int supportBudget) noexcept {
  ccd_t ccd{};
  ccd.first_dir = ccdFirstDirDefault;
  ccd.support1 = ccdSupport;
  ccd.support2 = ccdSupport;
  ccd.center1 = ccdCentre;
  ccd.center2 = ccdCentre;
  ccd.max_iterations = kMprMaxIterations;
  ccd.epa_tolerance = 1e-6;
  ccd.mpr_tolerance = 1e-9;
  ccd.dist_tolerance = 1e-9;
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir{};
  ccd_vec3_t pos{};
  Separation s;
  // Penetration of obj2 into obj1: translating obj2 by depth·dir separates them, so with
  // obj2 = a, dir is the direction that increases d(a, b).
  int calls = 0;
  const MprShape a{&A, &calls, supportBudget};
  const MprShape b{&B, &calls, supportBudget};
  if (ccdMPRPenetration(&b, &a, &ccd, &depth, &dir, &pos) == 0 && std::isfinite(depth) && calls <= supportBudget) {
    const Vec3 n = fromCcd(&dir);
    const double len = n.norm();
    s.distance = -depth;
    s.normal = len > 0.0 ? Vec3(n / len) : Vec3((A.centre - B.centre).normalized());
    // pos lies midway between the two contact surfaces.
    s.point_a = fromCcd(&pos) - 0.5 * depth * s.normal;
    s.point_b = fromCcd(&pos) + 0.5 * depth * s.normal;
    return s;
  }
  // Cores touching within kCoreContact but MPR finds no overlap: grazing contact, the
  // shapes overlap by their sweep radii. The budget ran out: the cores overlap by an
  // unknown depth, taken as the bounding spheres' overlap (an over-estimate: the cost
  // pushes harder, never less). Either way apart along the centres.
  const double overlap = A.bounding_radius + B.bounding_radius - (A.centre - B.centre).norm();
  s.distance = calls > supportBudget ? -std::max(overlap, A.radius + B.radius) : -(A.radius + B.radius);
  const Vec3 c = A.centre - B.centre;
  s.normal = c.squaredNorm() > 0.0 ? Vec3(c.normalized()) : Vec3::UnitZ();
  s.point_a = A.centre;
  s.point_b = B.centre;
  return s;
}


PlacedShape placeShape(const CollisionShape& shape, const Pose& base_T_owner) noexcept {
  return placeShape(shape, base_T_owner, shape.bounding_centre(), shape.bounding_radius());
}

PlacedShape placeShape(const CollisionShape& shape, const Pose& base_T_owner, const Vec3& bounding_centre,
                       double bounding_radius) noexcept {
  PlacedShape s;
  placeShapeInto(s, shape, base_T_owner, bounding_centre, bounding_radius);
  return s;
}

void placeShapeInto(PlacedShape& s, const CollisionShape& shape, const Pose& base_T_owner,
                    const Vec3& bounding_centre, double bounding_radius) noexcept {
  // base_T_owner * placement formed in place, not as a local pose copied into s
  // (docs/timing.md, "Store forwarding").
  s.R.noalias() = base_T_owner.R * shape.placement.R;
  s.p.noalias() = base_T_owner.R * shape.placement.p;
  s.p += base_T_owner.p;
  const auto T = [&s](const Vec3& x) -> Vec3 { return s.R * x + s.p; };
  s.kind = shape.kind;
  s.half_extents = shape.kind == ShapeKind::kBox ? shape.half_extents : Vec3::Zero();
  s.radius = shape.radius;
  s.centre = T(bounding_centre);
  s.bounding_radius = bounding_radius;
  if (shape.kind == ShapeKind::kCapsule) {
    s.a = T(shape.segment_a);
    s.b = T(shape.segment_b);
  } else {
    s.a = s.b = s.p;
  }
  s.vertex_count = 0;
  if (shape.kind == ShapeKind::kBox) {
    for (int i = 0; i < 3; ++i) s.axis[static_cast<std::size_t>(i)] = shape.half_extents[i] * s.R.col(i);
    for (std::size_t id = 0; id < 8; ++id) {
      s.vertex[id] = s.p + ((id & 1) ? s.axis[0] : Vec3(-s.axis[0])) + ((id & 2) ? s.axis[1] : Vec3(-s.axis[1])) +
                     ((id & 4) ? s.axis[2] : Vec3(-s.axis[2]));
    }
    s.vertex_count = 8;
  } else if (shape.kind == ShapeKind::kConvexHull) {
    for (int i = 0; i < shape.vertex_count; ++i) {
      s.vertex[static_cast<std::size_t>(i)] = T(shape.vertices[static_cast<std::size_t>(i)]);
    }
    s.vertex_count = shape.vertex_count;
  }
}

namespace {

/// Half the derivative of the squared distance from x0 + t d to the box [−h, h] (box frame).
double distanceSlope(const Vec3& x0, const Vec3& d, const Vec3& h, double t) noexcept {
  const Vec3 x = x0 + t * d;
  const Vec3 excess = x - x.cwiseMax(-h).cwiseMin(h);
  return excess.dot(d);
}

}  // namespace

void closestPointsOfSegmentAndBox(const Vec3& p, const Vec3& q, const PlacedShape& box, Vec3& on_segment,
                                  Vec3& on_box) noexcept {
  const Vec3& h = box.half_extents;
  const Vec3 x0 = box.R.transpose() * (p - box.p);
  const Vec3 d = box.R.transpose() * (q - p);
  double t = 0.0;
  const double g0 = distanceSlope(x0, d, h, 0.0);
  const double g1 = distanceSlope(x0, d, h, 1.0);
  if (g0 >= 0.0) {
    t = 0.0;
  } else if (g1 <= 0.0) {
    t = 1.0;
  } else {
    // The slope is < 0 at lo and > 0 at hi with no face crossing in between.
    double lo = 0.0, g_lo = g0, hi = 1.0, g_hi = g1;
    for (int i = 0; i < 3; ++i) {
      if (d[i] == 0.0) continue;
      const double inv = 1.0 / d[i];
      for (const double face : {-h[i], h[i]}) {
        const double b = (face - x0[i]) * inv;
        if (!(b > lo && b < hi)) continue;
        const double g = distanceSlope(x0, d, h, b);
        if (g <= 0.0) {
          lo = b;
          g_lo = g;
        } else {
          hi = b;
          g_hi = g;
        }
      }
    }
    t = std::clamp(lo - g_lo * (hi - lo) / (g_hi - g_lo), lo, hi);
  }
  const Vec3 x = x0 + t * d;
  on_segment = p + t * (q - p);
  on_box = box.p + box.R * x.cwiseMax(-h).cwiseMin(h);
}

void closestPointsOfSegments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1,
                             Vec3& c2) noexcept {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-24;  // m²: a segment this short is a point
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // both points
  } else if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      // Parallel segments: any s is closest; 0 is as good as another.
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

namespace {

template <ShapeKind KA, ShapeKind KB>
Separation separationOf(const PlacedShape& a, const PlacedShape& b, GjkWarmStart* warm) noexcept {
  Vec3 ca;
  Vec3 cb;
  double dist = 0.0;
  if constexpr (isSegmentCore(KA) && isSegmentCore(KB)) {
    (void)warm;
    closestPointsOfSegments(a.a, a.b, b.a, b.b, ca, cb);
    dist = (ca - cb).norm();
  } else if constexpr (isSegmentCore(KA) && KB == ShapeKind::kBox) {
    (void)warm;
    closestPointsOfSegmentAndBox(a.a, a.b, b, ca, cb);
    dist = (ca - cb).norm();
  } else if constexpr (KA == ShapeKind::kBox && isSegmentCore(KB)) {
    (void)warm;
    closestPointsOfSegmentAndBox(b.a, b.b, a, cb, ca);
    dist = (ca - cb).norm();
  } else {
    const CoreDistance c = gjk<KA, KB>(a, b, warm);
    ca = c.a;
    cb = c.b;
    dist = c.distance;
  }
  if (dist > kCoreContact) return fromCores(a, b, ca, cb, dist);
  return penetration(a, b);
}

template <ShapeKind KA>
SeparationFunction separationAgainst(ShapeKind b) noexcept {
  switch (b) {
    case ShapeKind::kSphere:
      return &separationOf<KA, ShapeKind::kSphere>;
    case ShapeKind::kCapsule:
      return &separationOf<KA, ShapeKind::kCapsule>;
    case ShapeKind::kBox:
      return &separationOf<KA, ShapeKind::kBox>;
    case ShapeKind::kConvexHull:
      return &separationOf<KA, ShapeKind::kConvexHull>;
  }
  return &separationOf<KA, ShapeKind::kSphere>;
}

}  // namespace

SeparationFunction separationFunction(ShapeKind a, ShapeKind b) noexcept {
  switch (a) {
    case ShapeKind::kSphere:
      return separationAgainst<ShapeKind::kSphere>(b);
    case ShapeKind::kCapsule:
      return separationAgainst<ShapeKind::kCapsule>(b);
    case ShapeKind::kBox:
      return separationAgainst<ShapeKind::kBox>(b);
    case ShapeKind::kConvexHull:
      return separationAgainst<ShapeKind::kConvexHull>(b);
  }
  return separationAgainst<ShapeKind::kSphere>(b);
}

Separation separation(const PlacedShape& a, const PlacedShape& b, GjkWarmStart* warm) noexcept {
  return separationFunction(a.kind, b.kind)(a, b, warm);
}

}  // namespace isc
