#pragma once
// A thin RAII layer over SQLite's C API: one connection, prepared statements with bound
// parameters (values never enter SQL text), errors as exceptions that name the database file.

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace ugm {

class SqliteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Statement;

class SqliteConnection {
 public:
  enum class Mode { read_write_create, read_only };
  SqliteConnection(const std::filesystem::path& file, Mode mode);
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;
  ~SqliteConnection();

  sqlite3* raw() const { return db_; }
  const std::string& file() const { return file_; }
  void execute(const std::string& sql);          // statements without results or parameters
  Statement prepare(const std::string& sql) const;
  std::int64_t last_insert_id() const { return sqlite3_last_insert_rowid(db_); }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string file_;
};

class Statement {
 public:
  Statement(const SqliteConnection& connection, const std::string& sql);
  Statement(Statement&& other) noexcept : connection_(other.connection_), stmt_(other.stmt_) { other.stmt_ = nullptr; }
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);
  Statement& bind(int index, std::nullopt_t);
  Statement& bind_optional(int index, const std::optional<double>& value);
  bool step();          // true while a row is available
  void run();           // step to completion
  void reset();

  int columns() const { return sqlite3_column_count(stmt_); }
  std::string column_name(int c) const { return sqlite3_column_name(stmt_, c); }
  bool is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::string text(int c) const;
  int type(int c) const { return sqlite3_column_type(stmt_, c); }
  sqlite3_stmt* raw() const { return stmt_; }

 private:
  const SqliteConnection* connection_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back if the scope is left by an exception.
class Transaction {
 public:
  explicit Transaction(SqliteConnection& connection);
  ~Transaction();
  void commit();

 private:
  SqliteConnection& connection_;
  bool done_ = false;
};

}  // namespace ugm
