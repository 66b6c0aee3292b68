// One Ceres solve as the map stage runs them: single-threaded (half-patches
// run in parallel already), silent, and summarized for metrics.json.
#pragma once

#include <string>

#include <ceres/ceres.h>

namespace tailor::map {

struct CeresRun {
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;  // half the sum of squared residuals
  std::string termination;                  // Ceres' termination type and message
};

CeresRun solve_quietly(ceres::Problem& problem, ceres::LinearSolverType solver, int max_iterations,
                       double function_tolerance);

}  // namespace tailor::map
