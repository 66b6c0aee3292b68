// L-BFGS (Ceres' gradient solver) on the foldover-free energy of
// foldover_free.h, over tangent-plane displacements of the active images.
#include "framework/map/foldover_free.h"

#include <ceres/ceres.h>
#include <Eigen/Geometry>

namespace tailor::map {

namespace {

// The triangles around the active vertices, with their fixed data.
struct Term {
  std::array<Index, 3> corner;
  std::array<int, 3> slot;  // the corner's active index, or -1 if it stays
  Eigen::Vector3d e1, e2;   // source edges from corner 0
  Eigen::Vector3d normal;   // unit, the target's normals at the corners summed
};

class FoldoverEnergy final : public ceres::FirstOrderFunction {
 public:
  FoldoverEnergy(const FoldoverProblem& p, const std::vector<Index>& active, double eps)
      : p_(p), active_(active), eps_(eps) {
    const mesh::TriangleMesh& m = *p.source;
    std::vector<int> slot(m.n_vertices(), -1);
    for (std::size_t i = 0; i < active.size(); ++i) slot[active[i]] = static_cast<int>(i);
    auto mapped = [&](Index v) { return (*p.image)[v].allFinite() && (*p.image_face)[v] >= 0; };
    // The faces around the active vertices, each once, in the order the
    // active vertices list them (the sums and so L-BFGS's path follow it).
    std::vector<Index> faces;
    std::vector<char> taken(m.n_faces(), 0);
    for (Index v : active)
      for (Index f : (*p.faces_at)[v])
        if (!taken[f]) taken[f] = 1, faces.push_back(f);
    for (Index f : faces) {
      const auto& t = m.triangle(f);
      if (!mapped(t[0]) || !mapped(t[1]) || !mapped(t[2])) continue;
      Term term;
      term.corner = t;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int c = 0; c < 3; ++c) {
        term.slot[c] = slot[t[c]];
        n += (*p.image_normal)[t[c]];
      }
      term.e1 = m.position(t[1]) - m.position(t[0]);
      term.e2 = m.position(t[2]) - m.position(t[0]);
      if (n.squaredNorm() == 0 || !(term.e1.cross(term.e2).squaredNorm() > 0)) continue;
      term.normal = n.normalized();
      terms_.push_back(term);
    }
    for (Index v : active) {
      const Eigen::Vector3d& n = (*p.image_normal)[v];
      const Eigen::Vector3d t1 =
          n.squaredNorm() > 0 ? n.unitOrthogonal() : Eigen::Vector3d::UnitX();
      frame_.push_back({t1, n.cross(t1)});
    }
  }

  int NumParameters() const override { return 2 * static_cast<int>(active_.size()); }

  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    using Jet = ceres::Jet<double, 6>;
    *cost = 0;
    if (gradient) std::fill(gradient, gradient + NumParameters(), 0.0);
    for (const Term& t : terms_) {
      std::array<Eigen::Matrix<Jet, 3, 1>, 3> y;
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector3d& base = (*p_.image)[t.corner[c]];
        for (int k = 0; k < 3; ++k) y[c][k] = Jet(base[k]);
        if (t.slot[c] < 0) continue;
        const auto& [t1, t2] = frame_[t.slot[c]];
        Jet du(x[2 * t.slot[c]], 2 * c), dv(x[2 * t.slot[c] + 1], 2 * c + 1);
        for (int k = 0; k < 3; ++k) y[c][k] += du * t1[k] + dv * t2[k];
      }
      const Jet e = foldover_energy<Jet>(y[0], y[1], y[2], t.e1, t.e2, t.normal, p_.scale, eps_);
      if (!ceres::isfinite(e.a)) return false;
      *cost += e.a;
      if (!gradient) continue;
      for (int c = 0; c < 3; ++c)
        if (t.slot[c] >= 0) {
          gradient[2 * t.slot[c]] += e.v[2 * c];
          gradient[2 * t.slot[c] + 1] += e.v[2 * c + 1];
        }
    }
    return true;
  }

  // The energy of the images as they are (no displacement).
  double current() const {
    double e = 0;
    const std::vector<double> zero(NumParameters(), 0.0);
    Evaluate(zero.data(), &e, nullptr);
    return e;
  }

  // The images at displacements x, projected onto the target.
  void apply(const std::vector<double>& x) const {
    for (std::size_t i = 0; i < active_.size(); ++i) {
      const Index v = active_[i];
      const auto& [t1, t2] = frame_[i];
      const Eigen::Vector3d q = (*p_.image)[v] + x[2 * i] * t1 + x[2 * i + 1] * t2;
      if (!q.allFinite()) continue;
      const LocatedPoint on = p_.target->closest(q);
      (*p_.image)[v] = on.point;
      (*p_.image_face)[v] = on.at.face;
      (*p_.image_normal)[v] = p_.normals->at(on.at.face, on.point);
    }
  }

 private:
  const FoldoverProblem& p_;
  const std::vector<Index>& active_;
  double eps_;
  std::vector<Term> terms_;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> frame_;  // tangent axes per active
};

}  // namespace

double minimize_foldover_energy(const FoldoverProblem& problem, const std::vector<Index>& active,
                                double eps, int iterations) {
  if (active.empty()) return 0;
  auto* energy = new FoldoverEnergy(problem, active, eps);
  std::vector<double> x(energy->NumParameters(), 0.0);
  double before = 0;
  energy->Evaluate(x.data(), &before, nullptr);
  ceres::GradientProblem gradient_problem(energy);  // takes ownership
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::LBFGS;
  options.max_num_iterations = iterations;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, gradient_problem, x.data(), &summary);
  // Back onto the target; a long step in the tangent planes can land far
  // from where the energy was measured, so halve it until the projected
  // images have a lower energy (or give up and keep them where they were).
  const std::vector<Eigen::Vector3d> image = *problem.image, normal = *problem.image_normal;
  const std::vector<Index> face = *problem.image_face;
  for (int halving = 0; halving < 8; ++halving) {
    energy->apply(x);
    if (energy->current() < before) return before;
    *problem.image = image, *problem.image_normal = normal, *problem.image_face = face;
    for (double& xi : x) xi *= 0.5;
  }
  return before;
}

}  // namespace tailor::map
