// Gauss-Seidel sweeps of tangent-plane harmonic averages with a flip check.
#include "framework/map/smoothing.h"

#include "framework/map/foldover_free.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace tailor::map {

nlohmann::json SmoothingStats::to_json() const {
  return {{"sweeps", sweeps},
          {"moves", moves},
          {"rejected_moves", rejected},
          {"last_max_move_in_edges", last_max_move},
          {"candidates", candidates},
          {"flipped_before_untangling", flipped_before_untangling},
          {"untangle_sweeps", untangle_sweeps},
          {"untangle_moves", untangle_moves},
          {"flipped_before_energy", flipped_before_energy},
          {"energy_rounds", energy_rounds},
          {"energy_moves", energy_moves},
          {"flipped_after", flipped_after},
          {"consistency_moves", consistency_moves},
          {"consistency_passes_run", consistency_passes_run}};
}

std::vector<char> movable_band(const mesh::TriangleMesh& m, const std::vector<Index>& seeds,
                               const std::vector<char>& fixed, int band) {
  std::vector<int> ring(m.n_vertices(), -1);
  std::vector<Index> frontier;
  for (Index v : seeds)
    if (ring[v] < 0) ring[v] = 0, frontier.push_back(v);
  for (int r = 1; r <= band; ++r) {
    std::vector<Index> next;
    for (Index v : frontier)
      m.for_each_neighbor(v, [&](Index u) {
        if (ring[u] < 0) ring[u] = r, next.push_back(u);
      });
    frontier = std::move(next);
  }
  std::vector<char> movable(m.n_vertices(), 0);
  for (Index v = 0; v < m.n_vertices(); ++v) movable[v] = ring[v] >= 0 && !fixed[v];
  return movable;
}

namespace {

// Cotangent weight of edge {v, u} (the angles opposite it), clamped at zero.
double edge_weight(const mesh::TriangleMesh& m, Index v, Index u) {
  double w = 0;
  auto cot_opposite = [&](Index h) {
    const Index c = m.tail(mesh::TriangleMesh::prev(h));
    const Eigen::Vector3d a = m.position(m.tail(h)) - m.position(c);
    const Eigen::Vector3d b = m.position(m.head(h)) - m.position(c);
    const double s = a.cross(b).norm();
    return s > 0 ? a.dot(b) / s : 0.0;
  };
  const Index h = m.find_edge(v, u);
  if (h == mesh::kInvalid) return 0;
  w += cot_opposite(h);
  if (const Index o = m.opposite(h); o != mesh::kInvalid) w += cot_opposite(o);
  return std::max(0.5 * w, 0.0);
}

}  // namespace

namespace {

struct Smoother {
  const mesh::TriangleMesh& m;
  std::vector<Eigen::Vector3d>& image;
  std::vector<Index>& image_face;
  const TriangleLocator& target;
  const SurfaceNormals& normals;
  double scale;  // target lengths times this are comparable with the source's
  std::vector<std::vector<Index>> faces_at;
  std::vector<Eigen::Vector3d> image_normal;  // the target's normal at each image (unit)
  bool guard = true;

  // The faces at every vertex and the target's normal at every image.
  void prepare() {
    image_normal.assign(m.n_vertices(), Eigen::Vector3d::Zero());
    for (Index v = 0; v < m.n_vertices(); ++v)
      if (mapped(v)) image_normal[v] = normals.at(image_face[v], image[v]);
    faces_at.assign(m.n_vertices(), {});
    for (Index f = 0; f < m.n_faces(); ++f)
      for (Index v : m.triangle(f)) faces_at[v].push_back(f);
  }

  bool mapped(Index v) const { return image[v].allFinite() && image_face[v] >= 0; }
  const Eigen::Vector3d& normal_of(Index v) const { return image_normal[v]; }

  // Calls f(p, q) for every triangle (v, p, q) of v's one-ring (counter-
  // clockwise) whose other corners are mapped; false if one is not.
  template <class F>
  bool for_each_fan_triangle(Index v, F&& f) const {
    bool complete = true;
    for (Index face : faces_at[v]) {
      const auto& t = m.triangle(face);
      int c = 0;
      while (t[c] != v) ++c;
      const Index p = t[(c + 1) % 3], q = t[(c + 2) % 3];
      if (!mapped(p) || !mapped(q)) {
        complete = false;
        continue;
      }
      f(p, q);
    }
    return complete;
  }

  // Area-weighted symmetric Dirichlet energy of v's one-ring with v's image
  // at x (infinite when a triangle is flipped or degenerate).
  double fan_energy(Index v, const Eigen::Vector3d& x, Index face) const {
    double sum = 0;
    for_each_fan_triangle(v, [&](Index p, Index q) {
      if (std::isinf(sum)) return;
      const Eigen::Vector3d e1 = m.position(p) - m.position(v), e2 = m.position(q) - m.position(v);
      const Eigen::Vector3d i1 = scale * (image[p] - x), i2 = scale * (image[q] - x);
      const Eigen::Vector3d ns = e1.cross(e2), ni = i1.cross(i2);
      const double area_s = 0.5 * ns.norm(), area_i = 0.5 * ni.norm();
      const Eigen::Vector3d n = normals.at(face, x) + normal_of(p) + normal_of(q);
      if (!(area_s > 0)) return;
      if (!(area_i > 0) || ni.dot(n) <= 0) {
        sum = std::numeric_limits<double>::infinity();
        return;
      }
      // |J|^2 for the linear map taking (e1, e2) to (i1, i2), via the Gram
      // matrices: |J|^2 = tr(G_i G_s^-1), det J = area_i / area_s.
      const double s11 = e1.dot(e1), s12 = e1.dot(e2), s22 = e2.dot(e2);
      const double g11 = i1.dot(i1), g12 = i1.dot(i2), g22 = i2.dot(i2);
      const double det_s = s11 * s22 - s12 * s12;
      const double frob = (g11 * s22 - 2 * g12 * s12 + g22 * s11) / det_s;
      const double det = area_i / area_s;
      sum += area_s * frob * (1 + 1 / (det * det));
    });
    return sum;
  }

  // Flipped triangles of v's one-ring with v's image at (x, face).
  int fan_flips(Index v, const Eigen::Vector3d& x, Index face) const {
    int flips = 0;
    for_each_fan_triangle(v, [&](Index p, Index q) {
      const Eigen::Vector3d n = normals.at(face, x) + normal_of(p) + normal_of(q);
      if (image_flipped(x, image[p], image[q], n)) ++flips;
    });
    return flips;
  }

  // The average of the neighbours' images in the tangent plane at v's image,
  // with cotangent weights (uniform = false) or uniform ones, on the target.
  std::optional<LocatedPoint> average(Index v, bool uniform) const {
    const Eigen::Vector3d x = image[v];
    const Eigen::Vector3d& n = normal_of(v);
    if (n.squaredNorm() == 0) return std::nullopt;
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    Eigen::Vector2d sum_uv = Eigen::Vector2d::Zero();
    double sum = 0;
    bool complete = true;
    m.for_each_neighbor(v, [&](Index u) {
      if (!mapped(u)) {
        complete = false;
        return;
      }
      const double w = uniform ? 1.0 : edge_weight(m, v, u);
      const Eigen::Vector3d d = image[u] - x;
      sum_uv += w * Eigen::Vector2d(d.dot(t1), d.dot(t2));
      sum += w;
    });
    if (!complete || !(sum > 0)) return std::nullopt;
    const Eigen::Vector2d uv = sum_uv / sum;
    return target.closest(Eigen::Vector3d(x + uv.x() * t1 + uv.y() * t2));
  }

  // The centroid of the kernel of v's link in the tangent plane at v's image:
  // the points from which every one-ring triangle is counter-clockwise (the
  // intersection of the half-planes left of the link's edges, clipped from a
  // box around the neighbours). Empty when no position of v alone unfolds it.
  std::optional<LocatedPoint> kernel_centre(Index v) const {
    const Eigen::Vector3d x = image[v];
    const Eigen::Vector3d& n = normal_of(v);
    if (n.squaredNorm() == 0) return std::nullopt;
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    auto chart = [&](Index u) {
      const Eigen::Vector3d d = image[u] - x;
      return Eigen::Vector2d(d.dot(t1), d.dot(t2));
    };
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges;
    double extent = 0;
    const bool complete = for_each_fan_triangle(v, [&](Index p, Index q) {
      edges.push_back({chart(p), chart(q)});
      extent = std::max({extent, chart(p).norm(), chart(q).norm()});
    });
    if (!complete || edges.empty() || !(extent > 0)) return std::nullopt;
    std::vector<Eigen::Vector2d> poly = {{-2 * extent, -2 * extent},
                                         {2 * extent, -2 * extent},
                                         {2 * extent, 2 * extent},
                                         {-2 * extent, 2 * extent}};
    for (const auto& edge : edges) {
      const Eigen::Vector2d a = edge.first, e = edge.second - a;  // captured below (clang 14)
      auto side = [&](const Eigen::Vector2d& y) {
        const Eigen::Vector2d d = y - a;
        return e.x() * d.y() - e.y() * d.x();  // > 0: left of a -> b
      };
      std::vector<Eigen::Vector2d> clipped;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d& p = poly[i];
        const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
        const double sp = side(p), sq = side(q);
        if (sp > 0) clipped.push_back(p);
        if ((sp > 0) != (sq > 0)) clipped.push_back(p + (sp / (sp - sq)) * (q - p));
      }
      poly = std::move(clipped);
      if (poly.size() < 3) return std::nullopt;
    }
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& p : poly) centre += p;
    centre /= static_cast<double>(poly.size());
    return target.closest(Eigen::Vector3d(x + centre.x() * t1 + centre.y() * t2));
  }

  // The foldover-free energy (foldover_free.h) of v's one-ring with v's
  // image at x and the target's normal there `nv`.
  double untangling_energy(Index v, const Eigen::Vector3d& x, const Eigen::Vector3d& nv,
                           double eps) const {
    double sum = 0;
    for_each_fan_triangle(v, [&](Index p, Index q) {
      const Eigen::Vector3d e1 = m.position(p) - m.position(v), e2 = m.position(q) - m.position(v);
      const Eigen::Vector3d n = nv + normal_of(p) + normal_of(q);
      if (!(e1.cross(e2).squaredNorm() > 0) || n.squaredNorm() == 0) return;
      sum += foldover_energy<double>(x, image[p], image[q], e1, e2, n.normalized(), scale, eps);
    });
    return sum;
  }

  // The smallest signed area ratio (det) of v's one-ring triangles.
  double min_det(Index v) const {
    double lowest = std::numeric_limits<double>::infinity();
    for_each_fan_triangle(v, [&](Index p, Index q) {
      const Eigen::Vector3d e1 = m.position(p) - m.position(v), e2 = m.position(q) - m.position(v);
      const Eigen::Vector3d n = normal_of(v) + normal_of(p) + normal_of(q);
      if (!(e1.cross(e2).squaredNorm() > 0) || n.squaredNorm() == 0) return;
      lowest = std::min(lowest, foldover_det<double>(image[v], image[p], image[q], e1, e2,
                                                     n.normalized(), scale));
    });
    return lowest;
  }

  // A few damped Newton steps (finite differences) on untangling_energy() in
  // the tangent plane at v's image, then back onto the target; kept when the
  // energy there is lower. Returns whether v moved.
  bool untangle_vertex(Index v, double eps) {
    const Eigen::Vector3d x0 = image[v];
    const Eigen::Vector3d nv = normal_of(v);
    if (nv.squaredNorm() == 0) return false;
    const Eigen::Vector3d t1 = nv.unitOrthogonal(), t2 = nv.cross(t1);
    double reach = 0;
    int n_neighbours = 0;
    bool complete = true;
    m.for_each_neighbor(v, [&](Index u) {
      if (!mapped(u))
        complete = false;
      else
        reach += (image[u] - x0).norm(), ++n_neighbours;
    });
    if (!complete || n_neighbours == 0 || !(reach > 0)) return false;
    reach /= n_neighbours;
    auto energy = [&](const Eigen::Vector2d& d) {
      return untangling_energy(v, x0 + d.x() * t1 + d.y() * t2, nv, eps);
    };
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    double e = energy(d);
    const double e_start = untangling_energy(v, x0, nv, eps);
    const double h = 1e-4 * reach;
    const Eigen::Vector2d hx(h, 0), hy(0, h);
    for (int iteration = 0; iteration < 6; ++iteration) {
      const double exp = energy(d + hx), exm = energy(d - hx);
      const double eyp = energy(d + hy), eym = energy(d - hy);
      const Eigen::Vector2d g((exp - exm) / (2 * h), (eyp - eym) / (2 * h));
      Eigen::Matrix2d hessian;
      hessian(0, 0) = (exp - 2 * e + exm) / (h * h);
      hessian(1, 1) = (eyp - 2 * e + eym) / (h * h);
      hessian(0, 1) = hessian(1, 0) =
          (energy(d + hx + hy) - energy(d + hx - hy) - energy(d - hx + hy) + energy(d - hx - hy)) /
          (4 * h * h);
      if (!g.allFinite() || g.norm() == 0) break;
      Eigen::Vector2d step;
      if (hessian.allFinite() && hessian(0, 0) > 0 && hessian.determinant() > 0)
        step = -hessian.inverse() * g;
      else
        step = -0.1 * reach * g.normalized();
      if (step.norm() > 0.5 * reach) step *= 0.5 * reach / step.norm();
      bool improved = false;
      for (double alpha = 1; alpha > 1e-3; alpha *= 0.5) {
        const double trial = energy(d + alpha * step);
        if (trial < e) {
          d += alpha * step, e = trial, improved = true;
          break;
        }
      }
      if (!improved || (d.norm() > 0 && step.norm() < 1e-6 * reach)) break;
    }
    if (!(e < e_start) || d.norm() == 0) return false;
    const LocatedPoint p = target.closest(Eigen::Vector3d(x0 + d.x() * t1 + d.y() * t2));
    const Eigen::Vector3d np = normals.at(p.at.face, p.point);
    if (!(untangling_energy(v, p.point, np, eps) < e_start)) return false;
    if (guard && fan_flips(v, p.point, p.at.face) > fan_flips(v, x0, image_face[v])) return false;
    image[v] = p.point;
    image_face[v] = p.at.face;
    image_normal[v] = np;
    return true;
  }

  // Moves v if that leaves its one-ring with fewer flips, or none. Returns
  // the distance moved (0 if not moved); *rejected is set when a candidate
  // was refused.
  double try_move(Index v, bool untangle, bool* rejected) {
    const int before = fan_flips(v, image[v], image_face[v]);
    for (int kind = 0; kind < 3; ++kind) {  // cotangent average, uniform average, kernel centre
      if (kind > 0 && !untangle) break;
      const std::optional<LocatedPoint> p = kind == 2 ? kernel_centre(v) : average(v, kind == 1);
      if (!p) continue;
      const int after = fan_flips(v, p->point, p->at.face);
      // Relaxation keeps a move that lowers the one-ring's distortion (so an
      // exact map stays exact); untangling one that removes flips.
      const bool better = untangle ? (after < before)
                                   : (after == 0 && fan_energy(v, p->point, p->at.face) <
                                                        fan_energy(v, image[v], image_face[v]));
      if (better) {
        const double moved = (p->point - image[v]).norm();
        image[v] = p->point;
        image_face[v] = p->at.face;
        image_normal[v] = normals.at(image_face[v], image[v]);
        return moved;
      }
      *rejected = true;
    }
    return 0;
  }
};

}  // namespace

long move_where_fold_free(const mesh::TriangleMesh& m,
                          const std::vector<std::optional<LocatedPoint>>& candidate,
                          std::vector<Eigen::Vector3d>& image, std::vector<Index>& image_face,
                          const TriangleLocator& target, const SurfaceNormals& target_normals,
                          double target_scale, double max_energy_ratio, int sweeps,
                          double long_move, long* long_moves) {
  Smoother s{m, image, image_face, target, target_normals, target_scale, {}, {}};
  s.prepare();
  long moves = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    long moved = 0;
    for (Index v = 0; v < m.n_vertices(); ++v) {
      if (!candidate[v] || !s.mapped(v) || m.is_boundary_vertex(v)) continue;
      const LocatedPoint& p = *candidate[v];
      const double move = (p.point - image[v]).squaredNorm();
      if (move == 0) continue;
      const int before = s.fan_flips(v, image[v], image_face[v]);
      if (s.fan_flips(v, p.point, p.at.face) > before) continue;
      const double e_before = s.fan_energy(v, image[v], image_face[v]);
      const double e_after = s.fan_energy(v, p.point, p.at.face);
      if (std::isfinite(e_before) && !(e_after <= max_energy_ratio * e_before)) continue;
      image[v] = p.point;
      image_face[v] = p.at.face;
      s.image_normal[v] = target_normals.at(p.at.face, p.point);
      ++moved;
      if (long_moves && move > long_move * long_move) ++*long_moves;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

SmoothingStats smooth_map(const mesh::TriangleMesh& m, const std::vector<char>& movable,
                          std::vector<Eigen::Vector3d>& image, std::vector<Index>& image_face,
                          const TriangleLocator& target, const SurfaceNormals& target_normals,
                          double target_mean_edge, double target_scale,
                          const SmoothingOptions& options, const std::vector<char>* pinned) {
  SmoothingStats stats;
  Smoother s{m, image, image_face, target, target_normals, target_scale, {}, {}};
  s.prepare();
  std::vector<Index> candidates;
  for (Index v = 0; v < m.n_vertices(); ++v)
    if (movable[v] && s.mapped(v)) candidates.push_back(v);
  stats.candidates = static_cast<int>(candidates.size());
  std::vector<char> fixed(m.n_vertices(), 0);
  for (Index v = 0; v < m.n_vertices(); ++v)
    fixed[v] = m.is_boundary_vertex(v) || !s.mapped(v) || (pinned && (*pinned)[v]);

  // Relaxation across the cycles.
  for (int sweep = 0; sweep < options.iterations; ++sweep) {
    double max_move = 0;
    for (Index v : candidates) {
      bool rejected = false;
      const double d = s.try_move(v, false, &rejected);
      if (d > 0) ++stats.moves, max_move = std::max(max_move, d);
      if (rejected) ++stats.rejected;
    }
    stats.sweeps = sweep + 1;
    stats.last_max_move = target_mean_edge > 0 ? max_move / target_mean_edge : 0;
    if (stats.last_max_move < options.tolerance) break;
  }
  if (options.iterations == 0) return stats;
  auto flipped_faces = [&] {
    std::vector<Index> faces;
    for (Index f = 0; f < m.n_faces(); ++f) {
      const auto& t = m.triangle(f);
      if (!s.mapped(t[0]) || !s.mapped(t[1]) || !s.mapped(t[2])) continue;
      const Eigen::Vector3d n = s.normal_of(t[0]) + s.normal_of(t[1]) + s.normal_of(t[2]);
      if (image_flipped(image[t[0]], image[t[1]], image[t[2]], n)) faces.push_back(f);
    }
    return faces;
  };
  // The movable vertices within `rings` rings of the given faces' corners.
  auto around = [&](const std::vector<Index>& faces, int rings) {
    std::vector<char> in_set(m.n_vertices(), 0);
    std::vector<Index> set, frontier;
    auto add = [&](Index u) {
      if (!in_set[u]) in_set[u] = 1, frontier.push_back(u);
    };
    for (Index f : faces)
      for (Index v : m.triangle(f)) add(v);
    for (int r = 0; r <= rings; ++r) {
      std::vector<Index> current = std::move(frontier);
      frontier.clear();
      for (Index v : current) {
        if (!fixed[v]) set.push_back(v);
        if (r < rings) m.for_each_neighbor(v, add);
      }
    }
    return set;
  };
  // Untangling: wherever an image triangle is flipped (the chord criterion
  // of the metrics), move its corners and their neighbours while that
  // removes flips.
  for (int sweep = 0; sweep < 100; ++sweep) {
    const std::vector<Index> folds = flipped_faces();
    if (sweep == 0) stats.flipped_before_untangling = static_cast<int>(folds.size());
    if (folds.empty()) break;
    long moved = 0;
    for (Index v : around(folds, sweep >= 10 ? 2 : 1)) {  // stubborn folds: two rings
      bool rejected = false;
      if (s.try_move(v, true, &rejected) > 0) ++moved;
    }
    stats.untangle_moves += moved;
    stats.untangle_sweeps = sweep + 1;
    if (moved == 0 && sweep >= 10) break;
  }
  // The folds left: the foldover-free energy around them (3 rings), its
  // eps lowered by the rule of Garanzha et al. (2021) as the energy falls.
  // Each round runs L-BFGS on all of them jointly, then a Gauss-Seidel sweep
  // of single-vertex Newton steps. The first phase lets a sweep's move add a
  // fold where the energy says so; the second, from the best state (fewest
  // folds) so far, keeps only moves that add none. The best state is kept.
  std::vector<Index> folds = flipped_faces();
  stats.flipped_before_energy = static_cast<int>(folds.size());
  if (!folds.empty() && options.untangle_rounds > 0) {
    std::vector<Eigen::Vector3d> best_image = image;
    std::vector<Index> best_face = image_face;
    std::vector<Eigen::Vector3d> best_normal = s.image_normal;
    std::size_t best = folds.size();
    const FoldoverProblem problem{&m,          &image,  &image_face,     &s.image_normal,
                                  &s.faces_at, &target, &target_normals, target_scale};
    for (int phase = 0; phase < 2 && !folds.empty(); ++phase) {
      s.guard = phase == 1;
      double eps = 0.01;   // in units of det (the target is scaled to the source's area)
      int since_best = 0;  // rounds since the fewest folds went down: 20 end the phase
      for (int round = 0; round < options.untangle_rounds && !folds.empty() && since_best < 20;
           ++round) {
        const std::vector<Index> active = around(folds, 3);
        auto energy = [&] {
          double e = 0;
          for (Index v : active) e += s.untangling_energy(v, image[v], s.normal_of(v), eps);
          return e;
        };
        const double e_before = energy();
        minimize_foldover_energy(problem, active, eps, options.untangle_iterations);
        for (Index v : active)
          if (s.untangle_vertex(v, eps)) ++stats.energy_moves;
        const double e_after = energy();
        double dmin = std::numeric_limits<double>::infinity();
        for (Index v : active) dmin = std::min(dmin, s.min_det(v));
        const double sigma = std::max(e_before > 0 ? 1 - e_after / e_before : 0.0, 0.1);
        const double mu = (1 - sigma) * 0.5 * (dmin + std::sqrt(eps * eps + dmin * dmin));
        eps = dmin < mu ? std::max(2 * std::sqrt(mu * (mu - dmin)), 1e-9) : 1e-9;
        ++stats.energy_rounds;
        folds = flipped_faces();
        ++since_best;
        if (folds.size() < best) {
          best = folds.size();
          best_image = image, best_face = image_face, best_normal = s.image_normal;
          since_best = 0;
        }
      }
      image = best_image, image_face = best_face, s.image_normal = best_normal;
      folds = flipped_faces();
    }
  }
  stats.flipped_after = static_cast<int>(folds.size());
  return stats;
}

}  // namespace tailor::map
