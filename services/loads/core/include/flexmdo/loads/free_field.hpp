#pragma once
// Writing Nastran bulk data in free field (the writers of bulk_data.hpp and
// bulk_data_export.hpp): full-precision reals and cards of 8 fields a line.
#include <cstdio>
#include <string>

namespace flexmdo::loads::free_field {

/// A Nastran real to 17 digits: always a '.' before any exponent.
inline std::string real(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17G", x);
  std::string s = buf;
  const auto e = s.find('E');
  const std::string mantissa = s.substr(0, e), exponent = e == std::string::npos ? "" : s.substr(e);
  return (mantissa.find('.') == std::string::npos ? mantissa + "." : mantissa) + exponent;
}

/// One free-field card: the name and 8 fields on the first line, 8 on each
/// continuation line (a leading comma).
class Card {
 public:
  explicit Card(std::string name) : text_(std::move(name)) {}
  Card& f(const std::string& v) {
    if (count_ == 8) {
      text_ += "\n";
      count_ = 0;
    }
    text_ += "," + v;
    ++count_;
    return *this;
  }
  Card& i(long v) { return f(std::to_string(v)); }
  Card& r(double v) { return f(real(v)); }
  Card& blank(int n = 1) {
    for (int k = 0; k < n; ++k) f("");
    return *this;
  }
  /// The card and its newline.
  std::string line() const { return text_ + "\n"; }

 private:
  std::string text_;
  int count_ = 0;
};

}  // namespace flexmdo::loads::free_field
