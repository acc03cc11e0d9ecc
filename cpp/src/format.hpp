// Internal: numbers and name lists in error messages.
#pragma once

#include <algorithm>
#include <cctype>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace robodyn::detail {

inline std::string fmt(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

/// A vector as [x0, x1, ...], each at full precision.
template <typename Vector>
std::string fmt_vector(const Vector& v) {
  std::string out = "[";
  for (Eigen::Index k = 0; k < v.size(); ++k) out += (k ? ", " : "") + fmt(v[k]);
  return out + "]";
}

/// The edit (Levenshtein) distance between a and b, ignoring case.
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  const auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
    }
  }
  return row[b.size()];
}

/// "valid <what>: x, y, ... (closest first)": the names nearest to `name` by edit distance, at
/// most `shown` of them, then how many more there are.
inline std::string valid_names(const std::string& name, std::vector<std::string> names, const std::string& what,
                               std::size_t shown = 12) {
  if (names.empty()) return "there are no " + what;
  std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    return edit_distance(name, a) < edit_distance(name, b);
  });
  std::string out = "valid " + what + ": ";
  for (std::size_t k = 0; k < std::min(shown, names.size()); ++k) out += (k ? ", '" : "'") + names[k] + "'";
  if (names.size() > shown) out += ", ... (" + std::to_string(names.size() - shown) + " more)";
  return out + " (closest first)";
}

}  // namespace robodyn::detail
