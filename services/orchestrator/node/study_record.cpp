#include "study_record.hpp"

#include <sqlite3.h>

#include <cstdio>
#include <initializer_list>
#include <stdexcept>

namespace flexmdo::orchestrator {

namespace {

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// A prepared statement, finalized on every path.
struct Statement {
  sqlite3_stmt* s = nullptr;
  ~Statement() { sqlite3_finalize(s); }
  // Binds texts to ?1, ?2, ... in order.
  void texts(std::initializer_list<std::string> values) {
    int i = 0;
    for (const auto& v : values) sqlite3_bind_text(s, ++i, v.c_str(), -1, SQLITE_TRANSIENT);
  }
};

}  // namespace

StudyRecord::StudyRecord(const std::string& path) : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) fail("cannot open");
  sqlite3_busy_timeout(db_, 5000);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=FULL");
  exec("CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  exec("CREATE TABLE IF NOT EXISTS steps (id INTEGER PRIMARY KEY AUTOINCREMENT, discipline TEXT NOT NULL, "
       "concept TEXT NOT NULL, iteration INTEGER NOT NULL, request_hash TEXT NOT NULL, reply BLOB NOT NULL, "
       "served_by TEXT NOT NULL, wall_time_s REAL NOT NULL, completed_utc TEXT NOT NULL DEFAULT (datetime('now')), "
       "UNIQUE (discipline, request_hash))");
}

StudyRecord::~StudyRecord() { sqlite3_close(db_); }

void StudyRecord::fail(const std::string& what) const {
  throw std::runtime_error("study record " + path_ + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "no database"));
}

void StudyRecord::exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "?";
    sqlite3_free(error);
    throw std::runtime_error("study record " + path_ + ": " + sql.substr(0, 40) + "...: " + message);
  }
}

void StudyRecord::set(const std::string& key, const std::string& value) {
  Statement st;
  if (sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO study (key, value) VALUES (?, ?)", -1, &st.s, nullptr) != SQLITE_OK)
    fail("prepare");
  st.texts({key, value});
  if (sqlite3_step(st.s) != SQLITE_DONE) fail("writing " + key);
}

std::optional<std::string> StudyRecord::get(const std::string& key) const {
  Statement st;
  if (sqlite3_prepare_v2(db_, "SELECT value FROM study WHERE key = ?", -1, &st.s, nullptr) != SQLITE_OK) fail("prepare");
  st.texts({key});
  if (sqlite3_step(st.s) != SQLITE_ROW) return std::nullopt;
  return std::string(reinterpret_cast<const char*>(sqlite3_column_text(st.s, 0)));
}

std::optional<RecordedStep> StudyRecord::find(const std::string& discipline, std::uint64_t hash) const {
  Statement st;
  if (sqlite3_prepare_v2(db_,
                         "SELECT concept, iteration, reply, served_by, wall_time_s FROM steps "
                         "WHERE discipline = ? AND request_hash = ?",
                         -1, &st.s, nullptr) != SQLITE_OK)
    fail("prepare");
  st.texts({discipline, hex(hash)});
  if (sqlite3_step(st.s) != SQLITE_ROW) return std::nullopt;
  RecordedStep r;
  r.discipline = discipline;
  r.request_hash = hash;
  r.concept = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 0));
  r.iteration = sqlite3_column_int(st.s, 1);
  const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(st.s, 2));
  r.reply.assign(blob, blob + sqlite3_column_bytes(st.s, 2));
  r.served_by = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 3));
  r.wall_time_s = sqlite3_column_double(st.s, 4);
  return r;
}

void StudyRecord::add(const RecordedStep& step) {
  Statement st;
  if (sqlite3_prepare_v2(db_,
                         "INSERT OR IGNORE INTO steps (discipline, concept, iteration, request_hash, reply, served_by, "
                         "wall_time_s) VALUES (?, ?, ?, ?, ?, ?, ?)",
                         -1, &st.s, nullptr) != SQLITE_OK)
    fail("prepare");
  st.texts({step.discipline, step.concept});
  sqlite3_bind_int(st.s, 3, step.iteration);
  const std::string h = hex(step.request_hash);
  sqlite3_bind_text(st.s, 4, h.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_blob(st.s, 5, step.reply.data(), static_cast<int>(step.reply.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 6, step.served_by.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(st.s, 7, step.wall_time_s);
  if (sqlite3_step(st.s) != SQLITE_DONE) fail("recording a " + step.discipline + " step");
}

int StudyRecord::step_count() const {
  Statement st;
  if (sqlite3_prepare_v2(db_, "SELECT COUNT(*) FROM steps", -1, &st.s, nullptr) != SQLITE_OK) fail("prepare");
  return sqlite3_step(st.s) == SQLITE_ROW ? sqlite3_column_int(st.s, 0) : 0;
}

}  // namespace flexmdo::orchestrator
