#pragma once
// The study record: a SQLite database in the study folder (study.sqlite)
// with one row per completed step (loads, section-sizer or condensation
// call): its request's hash and its reply, serialized as on the wire. Each
// row is committed before the loop goes on (journal WAL, synchronous FULL),
// so a study killed at any moment keeps every step it finished; resume
// replays the loop and takes each recorded reply instead of calling again.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace flexmdo::orchestrator {

struct RecordedStep {
  std::string discipline;             ///< loads, section-sizer, condensation
  std::string concept;
  int iteration = 0;
  std::uint64_t request_hash = 0;     ///< FNV-1a of the serialized request, header cleared
  std::vector<unsigned char> reply;   ///< the serialized reply (CDR)
  std::string served_by;              ///< implementation and instance
  double wall_time_s = 0;
};

class StudyRecord {
 public:
  /// Opens DIR/study.sqlite, creating it and its tables when missing.
  /// Throws std::runtime_error naming the file on a SQLite error.
  explicit StudyRecord(const std::string& path);
  ~StudyRecord();
  StudyRecord(const StudyRecord&) = delete;
  StudyRecord& operator=(const StudyRecord&) = delete;

  /// Study metadata (case text, transport, study id...).
  void set(const std::string& key, const std::string& value);
  std::optional<std::string> get(const std::string& key) const;

  std::optional<RecordedStep> find(const std::string& discipline, std::uint64_t request_hash) const;
  /// Adds a step in its own transaction (a second one of the same request is ignored).
  void add(const RecordedStep& step);
  int step_count() const;
  const std::string& path() const { return path_; }

 private:
  void exec(const std::string& sql) const;
  [[noreturn]] void fail(const std::string& what) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace flexmdo::orchestrator
