#pragma once
// The project's one CSV reader: the tables it writes (aerodynamic, damping, split-model tables)
// hold numbers and plain names, so a field is everything between two separators: no quoting, no
// escapes. Used by every table reader (aero/src/table.cpp, damping.cpp, afterbody.cpp).
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace capsule {

/// Calls on_line(line_number, line) for each line of `in` that is not empty, numbered from 1,
/// a trailing CR (a file written on Windows) dropped first.
void for_each_csv_line(std::istream& in, const std::function<void(int line_number, const std::string& line)>& on_line);

/// The fields of one line split at `sep`. A trailing separator gives a last empty field (so
/// "a,b," has three); an empty line has none. Nothing is trimmed.
std::vector<std::string> split_csv_line(const std::string& line, char sep = ',');

/// A field as a finite number (std::from_chars, the C locale): leading blanks and tabs, trailing
/// blanks, tabs and a CR ignored. Anything else, an empty field, inf or nan throw InputError
/// "<where>: '<text>' is not a finite number".
double parse_csv_number(const std::string& text, const std::string& where);

}  // namespace capsule
