#pragma once
// Compares two JSON documents (results.json, sections.json) number by number
// for tests: every number of `a` equal in `b` to `relative` (floats), every
// other value equal, keys in `skip` (timing, provenance) left out.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace flexmdo::testing {

inline void expect_same_numbers(const nlohmann::json& a, const nlohmann::json& b, const std::set<std::string>& skip,
                                double relative = 1e-12, const std::string& path = "") {
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (skip.count(it.key())) continue;
      ASSERT_TRUE(b.contains(it.key())) << path << "/" << it.key();
      expect_same_numbers(it.value(), b[it.key()], skip, relative, path + "/" + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i) {
      expect_same_numbers(a[i], b[i], skip, relative, path + "[" + std::to_string(i) + "]");
    }
  } else if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), relative * std::max({std::abs(x), std::abs(y), 1e-300})) << path << ": " << x << " vs " << y;
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

}  // namespace flexmdo::testing
