// The summary of an experiment folder, rebuilt from its jobs alone
// (DIR/jobs/<id>/job.json and the decomposition.json each job wrote):
// DIR/summary.tsv (one row per job: model, V, g, b, configuration, status,
// initial and final cost, reduction, accepted steps, evaluated moves,
// every built-in criterion's cost of the final decomposition (the
// cross-evaluation: how optimizing X changes Y), the spread of its pants'
// areas, per-phase seconds, peak RSS, error) and DIR/summary.md. Every cell
// is escaped (apps/summary_text.h: model names and errors are arbitrary
// text), so a name with a tab, a newline, '|' or HTML never breaks a table.
#pragma once

#include <string>

namespace tailor::apps {

struct SummaryCounts {
  int jobs = 0, ok = 0, failed = 0;
};

/// \throw ReadError when DIR has no jobs folder.
SummaryCounts write_experiment_summary(const std::string& dir);

}  // namespace tailor::apps
