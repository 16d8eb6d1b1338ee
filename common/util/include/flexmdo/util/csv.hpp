#pragma once
// CSV fields as RFC 4180 writes them: a text with a comma, a double quote or
// a line break is enclosed in double quotes, its quotes doubled; anything
// else as it is. Every CSV writer of flexmdo uses this for text.
#include <string>

namespace flexmdo {

inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace flexmdo
