// Single-threaded, silent Ceres solves with their summary.
#include "framework/map/ceres_run.h"

#include <fmt/format.h>

namespace tailor::map {

CeresRun solve_quietly(ceres::Problem& problem, ceres::LinearSolverType solver, int max_iterations,
                       double function_tolerance) {
  ceres::Solver::Options so;
  so.linear_solver_type = solver;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.num_threads = 1;  // half-patches run in parallel already
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  CeresRun out;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.termination = fmt::format("{}: {}", ceres::TerminationTypeToString(summary.termination_type),
                                summary.message);
  return out;
}

}  // namespace tailor::map
