// Pictures in an experiment's summary: for the first N models of
// DIR/summary.tsv, the job with the lowest final cost is rendered (`tailor
// render`, iso view) before and after its search into DIR/pictures/, and
// summary.md gets a "Pictures" section showing them.
#pragma once

#include <string>

namespace tailor::apps {

/// Renders and links the pictures; returns how many PNGs were written. A
/// machine without chromium or the built viewer, or a job whose render
/// fails, gives a warning on stderr (unless quiet), not an error.
int add_summary_pictures(const std::string& dir, int models, bool quiet);

}  // namespace tailor::apps
