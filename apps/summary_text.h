// Text of the experiment summary's tables (summary.tsv, summary.md): cells
// escaped so that any model name or error message (a tab, a newline, '|',
// HTML) stays inside its cell and shows as text.
#pragma once

#include <string>

namespace tailor::apps {

/// A TSV cell on one line: backslash, tab, newline and carriage return as
/// \\, \t, \n and \r.
std::string tsv_escape(const std::string& s);
/// The text of a cell tsv_escape wrote.
std::string tsv_unescape(const std::string& s);
/// A Markdown table cell: '|' as \|, '<', '>' and '&' as HTML entities
/// (names show as text, never as markup), line breaks and tabs as spaces.
std::string markdown_cell(const std::string& s);

}  // namespace tailor::apps
