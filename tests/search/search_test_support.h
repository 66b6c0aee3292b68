// Shared helper of the search tests: an observer that keeps every accepted
// step and every reported candidate.
#pragma once

#include <vector>

#include "search/search.h"

namespace tailor::search {

struct Recorder : SearchObserver {
  std::vector<SearchStep> steps;
  std::vector<Candidate> candidates;
  void on_step(const SearchStep& s) override { steps.push_back(s); }
  void on_candidates(const std::vector<Candidate>& rows) override {
    candidates.insert(candidates.end(), rows.begin(), rows.end());
  }
};

}  // namespace tailor::search
