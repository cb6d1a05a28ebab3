#include "capsule/common/csv.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "capsule/common/error.hpp"

namespace capsule {

void for_each_csv_line(std::istream& in, const std::function<void(int, const std::string&)>& on_line) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) on_line(number, line);
  }
}

std::vector<std::string> split_csv_line(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(line);
  while (std::getline(is, cur, sep)) out.push_back(cur);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

double parse_csv_number(const std::string& text, const std::string& where) {
  std::string t = text;
  t.erase(0, t.find_first_not_of(" \t"));
  t.erase(t.find_last_not_of(" \t\r") + 1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v))
    throw InputError(where + ": '" + text + "' is not a finite number");
  return v;
}

}  // namespace capsule
