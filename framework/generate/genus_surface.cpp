// Implementation of the genus-G test-surface generator: a chain of conformally
// gridded tori joined by short tubes, built directly (no remeshing) in O(V).
#include "framework/generate/genus_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include "framework/core/error.h"

namespace tailor::generate {
namespace {

using mesh::Index;
constexpr double kPi = std::numbers::pi;

// Shape constants (all lengths in units of the minor radius; the major
// radius R is an option).
constexpr double kMinor = 1.0;       // torus minor radius r
constexpr double kHoleRadius = 0.7;  // radius of the round hole, arc length
constexpr double kFillet = 0.3;      // radius of the fillet between torus and tube
constexpr double kGap = 1.5;         // gap between the outer equators of neighbours
constexpr double kMinMajor = 1.5, kMaxMajor = 6.0;

// Centre distance of neighbouring tori.
double spacing(double major) { return 2.0 * (major + kMinor) + kGap; }

// Minimum grid: 20 x 8 cells per torus of major radius 3; slenderer rings
// get more cells around, in proportion to their outer circumference, so the
// minimum grid's cells stay within about 30 % of square (8 rows, 36 cells
// around at R = 6).
constexpr int kMinNw = 8;
int min_nu(double major) {
  return std::max(20, 2 * static_cast<int>(std::lround(2.5 * (major + kMinor))));
}

constexpr int kMaxGenus = 64;
constexpr std::int64_t kMinTarget = 1000;
constexpr std::int64_t kMaxTarget = 2'000'000;

// The torus is parameterized conformally: with dw = r dv / (R + r cos v) the
// metric is (R + r cos v)^2 (du^2 + dw^2), and w has period 2 pi r / sqrt(R^2 - r^2).
// A uniform (u, w) grid therefore has near-square cells everywhere.
double period_w(double major) {
  return 2.0 * kPi * kMinor / std::sqrt(major * major - kMinor * kMinor);
}

// Signed offset of grid index i in [0, n) from 0, in [-n/2, n/2).
int signed_offset(int i, int n) { return i < n / 2 ? i : i - n; }
int wrap(int i, int n) { return ((i % n) + n) % n; }

// Minor angle v at (real) row y in [-nw/2, nw/2]: uniform steps in w.
double minor_angle(double major, double y, int nw) {
  const double phi = kPi * y / nw;
  const double stretch = std::sqrt((major + kMinor) / (major - kMinor));
  return 2.0 * std::atan2(stretch * std::sin(phi), std::cos(phi));
}

// Point of a torus centred at (cx, 0, 0) with axis z. (u, v) is positively
// oriented: d/du x d/dv points outward.
Eigen::Vector3d torus_point(double major, double cx, double u, double v) {
  const double rho = major + kMinor * std::cos(v);
  return {cx + rho * std::cos(u), rho * std::sin(u), kMinor * std::sin(v)};
}

// Position of grid offset (a, b) (Chebyshev radius d = max(|a|, |b|) > 0)
// along its square ring, counter-clockwise from (d, 0), in [0, 8d).
int ring_position(int a, int b) {
  const int d = std::max(std::abs(a), std::abs(b));
  if (a == d && b >= 0 && b < d) return b;
  if (b == d && a > -d) return d + (d - a);
  if (a == -d && b > -d) return 3 * d + (d - b);
  if (b == -d && a < d) return 5 * d + (a + d);
  return 7 * d + (b + d);
}

// Inverse of ring_position: the grid offset at position p of ring d.
std::pair<int, int> ring_offset(int d, int p) {
  if (p < d) return {d, p};
  if (p < 3 * d) return {2 * d - p, d};
  if (p < 5 * d) return {-d, 4 * d - p};
  if (p < 7 * d) return {p - 6 * d, -d};
  return {d, p - 8 * d};
}

// Grid offsets of the boundary loop of the hole (Chebyshev ring k), in ring
// order.
std::vector<std::pair<int, int>> hole_loop(int k) {
  std::vector<std::pair<int, int>> loop(8 * static_cast<std::size_t>(k));
  for (int p = 0; p < 8 * k; ++p) loop[p] = ring_offset(k, p);
  return loop;
}

struct Layout {
  double major = 3.0;  // torus major radius R
  int nu = 0;          // cells around the major circle (even)
  int nw = 0;          // cells around the minor circle (even)
  double cell = 0.0;   // cell size at the outer equator
  int k = 0;           // the hole removes the vertices at Chebyshev distance < k
  int fillet = 0;      // Chebyshev rings k .. k + fillet - 1 form the fillet
  int outer = 0;       // Chebyshev distance where the hole's grid warp ends
  int m = 0;           // intermediate vertex rings per tube
  std::int64_t vertices = 0;
};

// Ring spacing of the circular rings around a hole, in cells: ring d has 8d
// vertices on a circle of radius 4d / pi cells, so they are one cell apart.
constexpr double kRingStep = 4.0 / kPi;

struct Warped {
  Eigen::Vector2d grid;  // warped grid offset from the hole centre, in cells
  double lift = 0.0;     // displacement along the tube axis (away from the torus)
};

// Warp of grid offset (a, b) near a hole (Chebyshev distance d >= k). Rings
// k .. k + fillet are circles lifted along the tube axis so that the profile
// is a quarter circle of radius kFillet, tangent to the tube at ring k and to
// the torus at its end; further out the circles blend back into the square
// rings of the grid, reaching them at `outer`. The warp commutes with the
// mirror a -> -a.
Warped warp(const Layout& L, int a, int b) {
  const int d = std::max(std::abs(a), std::abs(b));
  if (d >= L.outer) return {Eigen::Vector2d(a, b), 0.0};
  const double fillet = kFillet / L.cell;    // fillet radius, cells
  const double arc = kRingStep * (d - L.k);  // profile arc length, cells
  const double phi = arc / fillet;           // angle along the fillet
  double radius = kRingStep * L.k, lift = 0.0;
  if (phi < kPi / 2) {
    radius += fillet * (1.0 - std::cos(phi));
    lift = kFillet * (1.0 - std::sin(phi));
  } else {
    radius += fillet + (arc - fillet * kPi / 2);
  }
  const int blend_start = L.k + L.fillet;
  const double t =
      d <= blend_start ? 1.0 : static_cast<double>(L.outer - d) / (L.outer - blend_start);
  const double beta = t * t * (3.0 - 2.0 * t);
  const double f = 2.0 * kPi * ring_position(a, b) / (8.0 * d);
  const Eigen::Vector2d circle = radius * Eigen::Vector2d(std::cos(f), std::sin(f));
  return {(1.0 - beta) * Eigen::Vector2d(a, b) + beta * circle, lift};
}

// Point of the hole loop (on the torus centred at 0, hole at u = 0).
Eigen::Vector3d hole_point(const Layout& L, int a, int b) {
  const Warped w = warp(L, a, b);
  Eigen::Vector3d p = torus_point(L.major, 0.0, 2.0 * kPi * w.grid.x() / L.nu,
                                  minor_angle(L.major, w.grid.y(), L.nw));
  p.x() += w.lift;
  return p;
}

Layout make_layout(double major, int nu, int nw, int genus) {
  Layout L;
  L.major = major;
  L.nu = nu;
  L.nw = nw;
  L.cell = (major + kMinor) * 2.0 * kPi / nu;
  const auto set_rings = [&](int k) {
    L.k = k;
    // Rings whose profile angle is below pi/2 are on the fillet.
    L.fillet = static_cast<int>(std::ceil(kFillet / L.cell * (kPi / 2) / kRingStep));
    L.outer = k + L.fillet + std::max(2, static_cast<int>(std::lround(1.5 * k)));
  };
  set_rings(std::max(1, static_cast<int>(std::lround(kHoleRadius / kRingStep / L.cell))));
  while (L.k > 1 && (L.outer > nw / 2 - 1 || L.outer > nu / 4 - 1)) set_rings(L.k - 1);
  L.outer = std::min({L.outer, nw / 2, nu / 4});  // keeps the warp zones disjoint
  if (genus > 1) {
    // Tube rings about one loop edge apart, from a sample of the loop.
    const int n = 8 * L.k, samples = std::min(n, 32);
    double edge = 0.0, length = 0.0;
    for (int i = 0; i < samples; ++i) {
      const int q = static_cast<int>(static_cast<std::int64_t>(i) * n / samples);
      const auto [a0, b0] = ring_offset(L.k, q);
      const auto [a1, b1] = ring_offset(L.k, (q + 1) % n);
      const Eigen::Vector3d p = hole_point(L, a0, b0);
      edge += (hole_point(L, a1, b1) - p).norm();
      length += 2.0 * (spacing(major) / 2.0 - p.x());
    }
    L.m = std::max(1, static_cast<int>(std::lround(length / edge)) - 1);
  }
  const std::int64_t G = genus;
  const std::int64_t removed = (2 * L.k - 1) * (2 * L.k - 1);
  L.vertices = G * L.nu * L.nw + (G - 1) * (8 * std::int64_t{L.k} * L.m - 2 * removed);
  return L;
}

// The grid closest to the target vertex count among grids with near-square
// cells (aspect within 15%; the minimum grid may be less square). Holes and
// tubes change the count by a few percent only, so only grids near the plain
// torus estimate are tried.
Layout choose_layout(double major, int genus, std::int64_t target) {
  const double cells_per_torus = static_cast<double>(target) / genus;
  const double nu_estimate = std::sqrt(cells_per_torus * 2.0 * kPi / period_w(major));
  const int nu_lo = std::max(min_nu(major), 2 * static_cast<int>(std::floor(0.35 * nu_estimate)));
  const int nu_hi = std::max(nu_lo, 2 * static_cast<int>(std::ceil(0.65 * nu_estimate)));
  Layout best;
  double best_score = 0.0;
  const auto consider = [&](int nu, int nw, double square_nw) {
    const double aspect = std::abs(std::log(nw / square_nw));
    if (aspect > 0.15 && nw != kMinNw) return;
    const Layout L = make_layout(major, nu, nw, genus);
    const double score =
        std::abs(static_cast<double>(L.vertices - target)) / target + 0.25 * aspect;
    if (best.nu == 0 || score < best_score) {
      best = L;
      best_score = score;
    }
  };
  for (int nu = nu_lo; nu <= nu_hi; nu += 2) {
    const double square_nw = nu * period_w(major) / (2.0 * kPi);
    const int nw_square = std::max(kMinNw, 2 * static_cast<int>(std::lround(square_nw / 2.0)));
    // Each row of cells adds genus * nu vertices: try the row count nearest
    // the target and its neighbours.
    const Layout L = make_layout(major, nu, nw_square, genus);
    const double rows =
        static_cast<double>(target - L.vertices) / (static_cast<double>(genus) * nu);
    const int nw_fit = nw_square + 2 * static_cast<int>(std::lround(rows / 2.0));
    for (int nw : {nw_square, nw_fit - 2, nw_fit, nw_fit + 2})
      if (nw >= kMinNw) consider(nu, nw, square_nw);
  }
  return best;
}

// Minimum interior angle (radians) of triangle (a, b, c).
double min_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d p[3] = {a, b, c};
  double smallest = kPi;
  for (int i = 0; i < 3; ++i)
    smallest = std::min(smallest, mesh::corner_angle(p[i], p[(i + 1) % 3], p[(i + 2) % 3]));
  return smallest;
}

class Builder {
 public:
  Builder(const Layout& L, int genus) : L_(L), genus_(genus) {
    cos_u_.resize(L.nu);
    sin_u_.resize(L.nu);
    for (int i = 0; i < L.nu; ++i) {
      const double u = 2.0 * kPi * i / L.nu;
      cos_u_[i] = std::cos(u);
      sin_u_[i] = std::sin(u);
    }
    cos_v_.resize(L.nw);
    sin_v_.resize(L.nw);
    for (int j = 0; j < L.nw; ++j) {
      const double v = minor_angle(L.major, signed_offset(j, L.nw), L.nw);
      cos_v_[j] = std::cos(v);
      sin_v_[j] = std::sin(v);
    }
    if (genus > 1) {
      loop_ = hole_loop(L.k);
      for (const auto& [a, b] : loop_) neck_ += hole_point(L, a, b).tail<2>().norm();
      neck_ /= static_cast<double>(loop_.size());
    }
    const std::int64_t faces = 2 * (L.vertices - 2 + 2 * std::int64_t{genus});
    out_.positions.reserve(static_cast<std::size_t>(L.vertices));
    out_.triangles.reserve(static_cast<std::size_t>(faces));
  }

  GeneratedSurface build() {
    std::vector<Index> previous, current;
    for (int t = 0; t < genus_; ++t) {
      current = add_torus(t);
      if (t > 0) add_tube(previous, current);
      std::swap(previous, current);
    }
    return std::move(out_);
  }

 private:
  // Offsets of grid index (i, j) of torus t from the centres of its holes
  // facing +x (at u = 0) and facing -x (at u = pi), and which of the two
  // holes torus t has.
  struct HoleOffsets {
    bool plus = false, minus = false;
    int a_plus = 0, a_minus = 0, b = 0;
  };
  HoleOffsets offsets(int t, int i, int j) const {
    HoleOffsets h;
    h.plus = t + 1 < genus_;
    h.minus = t > 0;
    h.a_plus = signed_offset(i, L_.nu);
    h.a_minus = i - L_.nu / 2;
    h.b = signed_offset(j, L_.nw);
    return h;
  }
  static int chebyshev(int a, int b) { return std::max(std::abs(a), std::abs(b)); }

  std::vector<Index> add_torus(int t) {
    const double cx = (t - 0.5 * (genus_ - 1)) * spacing(L_.major);
    const int nu = L_.nu, nw = L_.nw;
    std::vector<Index> id(static_cast<std::size_t>(nu) * nw, mesh::kInvalid);
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nw; ++j) {
        const HoleOffsets h = offsets(t, i, j);
        // A vertex is in at most one hole's warp zone (the zones are disjoint).
        int side = -1, a = 0;
        if (h.plus && chebyshev(h.a_plus, h.b) < L_.outer) side = 0, a = h.a_plus;
        if (h.minus && chebyshev(h.a_minus, h.b) < L_.outer) side = 1, a = h.a_minus;
        Eigen::Vector3d p;
        if (side < 0) {
          const double rho = L_.major + kMinor * cos_v_[j];
          p = Eigen::Vector3d(cx + rho * cos_u_[i], rho * sin_u_[i], kMinor * sin_v_[j]);
        } else if (chebyshev(a, h.b) < L_.k) {
          continue;  // removed: strictly inside the hole
        } else {
          const Warped w = warp(L_, a, h.b);
          p = torus_point(L_.major, cx, (side == 0 ? 0.0 : kPi) + 2.0 * kPi * w.grid.x() / nu,
                          minor_angle(L_.major, w.grid.y(), nw));
          p.x() += side == 0 ? w.lift : -w.lift;
        }
        id[static_cast<std::size_t>(i) * nw + j] = static_cast<Index>(out_.positions.size());
        out_.positions.push_back(p);
      }
    }
    for (int i = 0; i < nu; ++i) {
      const int i1 = (i + 1) % nu;
      for (int j = 0; j < nw; ++j) {
        const int j1 = (j + 1) % nw;
        const Index a = id[static_cast<std::size_t>(i) * nw + j];
        const Index b = id[static_cast<std::size_t>(i1) * nw + j];
        const Index c = id[static_cast<std::size_t>(i1) * nw + j1];
        const Index d = id[static_cast<std::size_t>(i) * nw + j1];
        if (a < 0 || b < 0 || c < 0 || d < 0) continue;  // inside a hole
        const HoleOffsets h = offsets(t, i, j);
        const auto near_hole = [&](int off) {
          return off >= -L_.outer - 1 && off <= L_.outer && h.b >= -L_.outer - 1 && h.b <= L_.outer;
        };
        const bool in_warp = (h.plus && near_hole(h.a_plus)) || (h.minus && near_hole(h.a_minus));
        add_quad(a, b, c, d, (i + j) % 2 == 0, in_warp);
      }
    }
    return id;
  }

  // Joins the +x hole of the torus with grid ids `left` to the -x hole of the
  // next torus (`right`) by rings of quads. Ring vertices interpolate the two
  // (mirror-image) hole loops along x, and their cross-section blends towards
  // an exact circle at mid-tube.
  void add_tube(const std::vector<Index>& left, const std::vector<Index>& right) {
    const int n = static_cast<int>(loop_.size());
    std::vector<Index> ring_a(n), ring_b(n);
    for (int q = 0; q < n; ++q) {
      const auto [a, b] = loop_[q];
      const int j = wrap(b, L_.nw);
      ring_a[q] = left[static_cast<std::size_t>(wrap(a, L_.nu)) * L_.nw + j];
      ring_b[q] = right[static_cast<std::size_t>(L_.nu / 2 - a) * L_.nw + j];  // u -> pi - u
    }
    std::vector<Index> ring_prev = ring_a, ring_next(n);
    for (int l = 0; l <= L_.m; ++l) {
      if (l == L_.m) {
        ring_next = ring_b;
      } else {
        const double s = static_cast<double>(l + 1) / (L_.m + 1);
        const double blend = std::sin(kPi * s);
        for (int q = 0; q < n; ++q) {
          const Eigen::Vector3d& pa = out_.positions[ring_a[q]];
          const Eigen::Vector3d& pb = out_.positions[ring_b[q]];
          Eigen::Vector3d p = (1.0 - s) * pa + s * pb;
          const double angle = 2.0 * kPi * q / n;
          const Eigen::Vector2d circle(neck_ * std::cos(angle), neck_ * std::sin(angle));
          p.tail<2>() = (1.0 - blend) * p.tail<2>() + blend * circle;
          ring_next[q] = static_cast<Index>(out_.positions.size());
          out_.positions.push_back(p);
        }
      }
      // The tube parameter (q, s) is positively oriented (the outward normal
      // points away from the x axis), so these quads use the loop edges in the
      // direction opposite to the torus quads.
      for (int q = 0; q < n; ++q) {
        const int q1 = (q + 1) % n;
        add_quad(ring_prev[q], ring_prev[q1], ring_next[q1], ring_next[q], (q + l) % 2 == 0, true);
      }
      std::swap(ring_prev, ring_next);
    }
  }

  // Counter-clockwise quad a b c d split along a-c or b-d: the given diagonal,
  // or with `best` the split with the larger minimum angle.
  void add_quad(Index a, Index b, Index c, Index d, bool diagonal_ac, bool best) {
    if (best) {
      const auto& P = out_.positions;
      const double ac = std::min(min_angle(P[a], P[b], P[c]), min_angle(P[a], P[c], P[d]));
      const double bd = std::min(min_angle(P[a], P[b], P[d]), min_angle(P[b], P[c], P[d]));
      constexpr double kTolerance = 1e-6;  // keep the checkerboard on near-ties
      if (ac > bd + kTolerance) diagonal_ac = true;
      if (bd > ac + kTolerance) diagonal_ac = false;
    }
    if (diagonal_ac) {
      out_.triangles.push_back({a, b, c});
      out_.triangles.push_back({a, c, d});
    } else {
      out_.triangles.push_back({a, b, d});
      out_.triangles.push_back({b, c, d});
    }
  }

  const Layout& L_;
  const int genus_;
  std::vector<double> cos_u_, sin_u_, cos_v_, sin_v_;
  std::vector<std::pair<int, int>> loop_;
  double neck_ = 0.0;  // radius of the circular mid-tube cross-section
  GeneratedSurface out_;
};

}  // namespace

bool GenusSurfaceOptions::is_valid(std::string* why) const {
  std::string reason;
  if (genus < 1 || genus > kMaxGenus) {
    reason = fmt::format("genus must be between 1 and {}, got {}", kMaxGenus, genus);
  } else if (target_vertices < kMinTarget || target_vertices > kMaxTarget) {
    reason = fmt::format("target_vertices must be between {} and {}, got {}", kMinTarget,
                         kMaxTarget, target_vertices);
  } else if (!(bend_degrees >= 0 && bend_degrees <= 180)) {
    reason = fmt::format("bend must be between 0 and 180 degrees, got {}", bend_degrees);
  } else if (!(taper >= 0 && taper <= 0.5)) {
    reason = fmt::format("taper must be between 0 and 0.5, got {}", taper);
  } else if (!(major_radius >= kMinMajor && major_radius <= kMaxMajor)) {
    reason = fmt::format("major radius must be between {} and {} (tube radii), got {}", kMinMajor,
                         kMaxMajor, major_radius);
  }
  if (reason.empty()) return true;
  if (why) *why = std::move(reason);
  return false;
}

namespace {
// Tapers the cross-section along x, then bends the x axis onto a circular arc
// (the x-y plane), both smooth and injective for the allowed ranges.
void deform(GeneratedSurface& s, double bend_degrees, double taper) {
  if (bend_degrees == 0 && taper == 0) return;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : s.positions) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
  const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
  const double angle = bend_degrees * kPi / 180;
  for (auto& p : s.positions) {
    const double x = p.x() - mid;
    const double scale = 1 + taper * (half > 0 ? x / half : 0);
    double y = p.y() * scale, z = p.z() * scale;
    if (angle > 0) {
      const double radius = 2 * half / angle;  // the chain's length becomes the arc's
      const double theta = x / radius;
      p = Eigen::Vector3d(mid + (radius - y) * std::sin(theta),
                          radius - (radius - y) * std::cos(theta), z);
    } else {
      p = Eigen::Vector3d(p.x(), y, z);
    }
  }
}
}  // namespace

GeneratedSurface generate_genus_surface(const GenusSurfaceOptions& options) {
  std::string why;
  if (!options.is_valid(&why)) throw InvalidInput("invalid genus surface options: " + why);
  const Layout layout = choose_layout(options.major_radius, options.genus, options.target_vertices);
  GeneratedSurface s = Builder(layout, options.genus).build();
  deform(s, options.bend_degrees, options.taper);
  return s;
}

}  // namespace tailor::generate
