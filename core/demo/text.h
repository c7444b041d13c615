#pragma once
// Small text helpers for the readers. Every parse failure names file:line[:column].

#include <string>
#include <string_view>
#include <vector>

namespace synergos::demo::text {

/// Splits into lines (LF or CRLF; the CR is removed). A UTF-8 byte-order mark at the start is
/// removed and `*had_bom` (if given) set. A final line break does not start an empty last line.
std::vector<std::string_view> SplitLines(std::string_view text, bool* had_bom = nullptr);

/// Fields separated by `sep`, kept empty where two separators meet.
std::vector<std::string_view> SplitFields(std::string_view line, char sep);

/// Fields separated by runs of spaces or tabs; no empty fields.
std::vector<std::string_view> SplitWhitespace(std::string_view line);

std::string_view Trim(std::string_view s);

/// Parses a whole field (surrounding blanks allowed) as a double, including "nan" and "inf".
/// Returns false if the field is empty or not entirely a number.
bool ParseDouble(std::string_view field, double* out);

/// "file:line" or "file:line:column" (1-based).
std::string Where(const std::string& file, int line, int column = 0);

/// Formats a double so that reading it back gives the same value ("%.17g").
std::string Exact(double v);

}  // namespace synergos::demo::text
