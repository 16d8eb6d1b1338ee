#include "flexmdo/util/yaml_reader.hpp"

#include <fstream>
#include <map>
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
