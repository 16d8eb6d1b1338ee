#include "flexmdo/util/yaml_reader.hpp"

#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

namespace flexmdo {

namespace {

// A key given twice in one map: yaml-cpp keeps both and answers with the
// first, so the second (maybe out of range) would be silently ignored.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& source, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) refuse_duplicate_keys(node[i], source, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> lines;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    const int line = it->first.Mark().line + 1;
    const std::string where = path.empty() ? key : path + "." + key;
    if (const auto seen = lines.find(key); seen != lines.end()) {
      throw InvalidInput(source + ":" + std::to_string(line) + ": key " + where + " is given twice (first at line " +
                         std::to_string(seen->second) + "); keep one");
    }
    lines[key] = line;
    refuse_duplicate_keys(it->second, source, where);
  }
}

}  // namespace

bool is_utf8_text(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t') || c == 0x7f) return false;
      ++i;
      continue;
    }
    const int extra = (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : -1;
    if (extra < 0 || c == 0xc0 || c == 0xc1 || c > 0xf4) return false;
    if (i + static_cast<std::size_t>(extra) >= s.size()) return false;
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

std::string locate_message(const YAML::Node& root, const std::string& source, const std::string& message) {
  YAML::Node scope = root;
  // Descend through the list entries the message names, in order.
  static const std::regex entry(R"((beams|sections|strips|panels|load_cases|concepts|monitoring_stations)\[(\d+)\])");
  const std::string head = message.substr(0, message.find(" = "));
  std::function<YAML::Node(const YAML::Node&, const std::string&)> find_key =
      [&](const YAML::Node& n, const std::string& key) -> YAML::Node {
    if (n.IsMap()) {
      for (auto it = n.begin(); it != n.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
      }
      for (auto it = n.begin(); it != n.end(); ++it) {
        YAML::Node f = find_key(it->second, key);
        if (f.IsDefined()) return f;
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        YAML::Node f = find_key(n[i], key);
        if (f.IsDefined()) return f;
      }
    }
    return YAML::Node(YAML::NodeType::Undefined);
  };
  for (auto it = std::sregex_iterator(head.begin(), head.end(), entry); it != std::sregex_iterator(); ++it) {
    const std::string list = (*it)[1];
    const std::size_t index = std::stoul((*it)[2]);
    const YAML::Node l = find_key(scope, list);
    if (l.IsDefined() && l.IsSequence() && index < l.size()) scope = l[index];
  }
  std::smatch m;
  int line = scope.IsDefined() ? scope.Mark().line + 1 : 1;
  if (std::regex_search(head, m, std::regex(R"(([A-Za-z_][A-Za-z0-9_]*)(\[\d+\])?$)")) ||
      std::regex_search(message, m, std::regex(R"(([A-Za-z_][A-Za-z0-9_]*) = )"))) {
    std::string key = m[1];
    YAML::Node at = find_key(scope, key);
    if (!at.IsDefined() && key.size() > 4 && key.compare(key.size() - 4, 4, "_rad") == 0) {
      at = find_key(scope, key.substr(0, key.size() - 4) + "_deg");
    }
    if (at.IsDefined()) line = at.Mark().line + 1;
  }
  return source + ":" + std::to_string(std::max(line, 1)) + ": " + message;
}

YAML::Node load_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InvalidInput(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  refuse_duplicate_keys(root, source, "");
  return root;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace flexmdo
