// Seeded mutations of the shipped inputs (examples/bizjet.yaml through
// `flexmdo-orchestrator check`, examples/panels.yaml through
// `flexmdo-panel-sizer size`): deleted keys, NaN, 1e300, 1e-300, negative
// numbers, strings for numbers, duplicated keys, truncation and random
// bytes. Every run must end by itself (no signal, no hang) with 0 (still a
// valid input; 3 for a panels file whose panels are infeasible) or 2
// (rejected), and every rejection must name the file and a line (FILE:LINE:).
#include "process.hpp"

#include "flexmdo/util/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

namespace flexmdo {
namespace {

using testing::bin;
using testing::ChildProcess;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Lines that hold a "key: value" (not comments, not blank).
std::vector<std::size_t> key_lines(const std::vector<std::string>& lines) {
  std::vector<std::size_t> out;
  const std::regex key(R"(^\s*(- )?[A-Za-z_][A-Za-z0-9_]*:)");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (std::regex_search(lines[i], key)) out.push_back(i);
  }
  return out;
}

// One mutation of `text`; `what` says which, for the failure message.
std::string mutate(const std::string& text, std::mt19937& rng, std::string& what) {
  auto lines = lines_of(text);
  const auto keys = key_lines(lines);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::regex number(R"(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
  const char* replacements[] = {".nan", "nan", "1e300", "-1e300", "1e-300", "-1", "0", "abc", "\"\"", "[1, 2]", "{a: 1}",
                                "1e21", "-0.0", ".inf"};
  const int kind = static_cast<int>(pick(6));
  if (kind == 0) {  // delete a key line
    const std::size_t i = keys[pick(keys.size())];
    what = "deleted line " + std::to_string(i + 1) + ": " + lines[i];
    lines.erase(lines.begin() + static_cast<long>(i));
    return join(lines);
  }
  if (kind == 1 || kind == 2) {  // replace a number on a key line
    std::vector<std::size_t> numeric;
    for (auto i : keys) {
      if (std::regex_search(lines[i].substr(lines[i].find(':') + 1), number)) numeric.push_back(i);
    }
    const std::size_t i = numeric[pick(numeric.size())];
    const std::string value = replacements[pick(std::size(replacements))];
    const std::size_t colon = lines[i].find(':');
    std::string tail = lines[i].substr(colon + 1);
    std::smatch m;
    std::regex_search(tail, m, number);
    tail = m.prefix().str() + value + m.suffix().str();
    what = "line " + std::to_string(i + 1) + ": " + lines[i] + "  ->  " + value;
    lines[i] = lines[i].substr(0, colon + 1) + tail;
    return join(lines);
  }
  if (kind == 3) {  // duplicate a key line (same key twice in one map)
    const std::size_t i = keys[pick(keys.size())];
    std::string copy = lines[i];
    const std::size_t dash = copy.find("- ");
    if (dash != std::string::npos && copy.find_first_not_of(' ') == dash) copy[dash] = ' ';
    what = "duplicated line " + std::to_string(i + 1) + ": " + lines[i];
    lines.insert(lines.begin() + static_cast<long>(i) + 1, copy);
    return join(lines);
  }
  if (kind == 4) {  // truncate
    const std::size_t at = pick(text.size());
    what = "truncated at byte " + std::to_string(at);
    return text.substr(0, at);
  }
  std::string out = text;  // random bytes
  const std::size_t at = pick(out.size());
  const std::size_t n = 1 + pick(8);
  std::string bytes;
  for (std::size_t k = 0; k < n; ++k) bytes += static_cast<char>(pick(256));
  what = std::to_string(n) + " random bytes at byte " + std::to_string(at);
  out.insert(at, bytes);
  return out;
}

struct Tally {
  int accepted = 0, rejected = 0;
};

// Runs `command FILE` on each mutant (with `--out DIR` when the command
// writes outputs).
Tally run_mutations(const std::string& source, int count, unsigned seed, const std::vector<std::string>& command,
                    bool writes_outputs, const std::vector<int>& valid_exits) {
  const std::string text = read_text_file(source);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("flexmdo-mutation-" + std::to_string(::getpid()) + "-" + std::to_string(seed));
  std::filesystem::create_directories(dir);
  std::mt19937 rng(seed);
  Tally t;
  for (int k = 0; k < count; ++k) {
    std::string what;
    const std::string mutated = mutate(text, rng, what);
    const std::string file = (dir / ("mutant-" + std::to_string(k) + ".yaml")).string();
    std::ofstream(file, std::ios::binary) << mutated;
    std::vector<std::string> argv = command;
    argv.push_back(file);
    if (writes_outputs) {
      argv.push_back("--out");
      argv.push_back((dir / "out").string());
    }
    ChildProcess p(argv);
    const int rc = p.wait(30.0);
    const std::string out = p.output();
    SCOPED_TRACE("mutant " + std::to_string(k) + " (" + what + "): exit " + std::to_string(rc) + "\n" + out);
    if (rc == -1 || rc >= 128) {
      ADD_FAILURE() << (rc == -1 ? "hung for 30 s" : "killed by signal " + std::to_string(rc - 128));
      continue;
    }
    EXPECT_TRUE(rc == 2 || std::count(valid_exits.begin(), valid_exits.end(), rc) == 1)
        << "exit " << rc << " is neither a valid run nor a rejection as bad input (2)";
    if (rc == 2) {
      ++t.rejected;
      const std::regex located(std::regex_replace(file, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") + R"(:\d+:)");
      EXPECT_TRUE(std::regex_search(out, located)) << "the rejection does not name " << file << ":LINE:";
    } else {
      ++t.accepted;
    }
    std::filesystem::remove(file);
  }
  std::filesystem::remove_all(dir);
  return t;
}

TEST(Mutations, CaseFileMutantsAreAcceptedOrRejectedWithFileAndLine) {
  const std::string src = std::string(std::getenv("FLEXMDO_SOURCE_DIR")) + "/examples/bizjet.yaml";
  const Tally t = run_mutations(src, 240, 20261214u, {bin("flexmdo-orchestrator"), "check"}, false, {0});
  std::printf("case file: %d mutants rejected (exit 2), %d still valid (exit 0)\n", t.rejected, t.accepted);
  EXPECT_GT(t.rejected, 120);  // most mutations break something
}

TEST(Mutations, PanelsFileMutantsAreAcceptedOrRejectedWithFileAndLine) {
  const std::string src = std::string(std::getenv("FLEXMDO_SOURCE_DIR")) + "/examples/panels.yaml";
  const Tally t = run_mutations(src, 120, 7u, {bin("flexmdo-panel-sizer"), "size"}, true, {0, 3});
  std::printf("panels file: %d mutants rejected (exit 2), %d still valid (exit 0 or 3)\n", t.rejected, t.accepted);
  EXPECT_GT(t.rejected, 50);
}

}  // namespace
}  // namespace flexmdo
