#include "calib/sqlite_handle.hpp"

#include <cstdio>

namespace ugm {

namespace {

// file: URI of a path, for the immutable open: '%', '?' and '#' would otherwise be read as syntax.
std::string file_uri(const std::string& path) {
  std::string uri = "file:";
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", static_cast<unsigned char>(c));
      uri += escaped;
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

SqliteConnection::SqliteConnection(const std::filesystem::path& file, Mode mode) : file_(file.string()) {
  const int flags = mode == Mode::read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  auto open = [&](const std::string& name, int extra_flags) {
    if (sqlite3_open_v2(name.c_str(), &db_, flags | extra_flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw SqliteError("run database " + file_ + ": cannot be opened (" + message + ")");
    }
  };
  open(file_, 0);
  if (mode == Mode::read_only) {
    // A WAL database whose folder we cannot write (a colleague's file, an archive) cannot get its
    // shared-memory file, and SQLite then refuses even to read. Nobody who shares our rights can
    // be writing it, so it is opened as immutable: read as it lies on disk, no locks, no -shm.
    const int rc = sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
    if ((rc & 0xff) == SQLITE_READONLY || (rc & 0xff) == SQLITE_CANTOPEN) {
      sqlite3_close(db_);
      db_ = nullptr;
      open(file_uri(file_), SQLITE_OPEN_URI);
    }
  }
  // Two processes writing at once wait for each other instead of failing (WAL lets readers go on).
  sqlite3_busy_timeout(db_, 60000);
}

SqliteConnection::~SqliteConnection() { sqlite3_close(db_); }

void SqliteConnection::fail(const std::string& what) const {
  const int code = sqlite3_errcode(db_);
  std::string message = "run database " + file_ + ": " + what + ": " + sqlite3_errmsg(db_);
  if (code == SQLITE_NOTADB) message = "run database " + file_ + ": this file is not an SQLite database (" + sqlite3_errmsg(db_) + "); give another --db path";
  throw SqliteError(message);
}

void SqliteConnection::execute(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    if (sqlite3_errcode(db_) == SQLITE_NOTADB) fail("reading it");
    throw SqliteError("run database " + file_ + ": " + message);
  }
}

Statement SqliteConnection::prepare(const std::string& sql) const { return Statement(*this, sql); }

Statement::Statement(const SqliteConnection& connection, const std::string& sql) : connection_(&connection) {
  if (sqlite3_prepare_v2(connection.raw(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) connection.fail("preparing a query");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_, index, value.c_str(), static_cast<int>(value.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind(int index, std::nullopt_t) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind_optional(int index, const std::optional<double>& value) {
  return value ? bind(index, *value) : bind(index, std::nullopt);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  connection_->fail("running a query");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::text(int c) const {
  const unsigned char* t = sqlite3_column_text(stmt_, c);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : std::string();
}

Transaction::Transaction(SqliteConnection& connection) : connection_(connection) { connection_.execute("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(connection_.raw(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  connection_.execute("COMMIT");
  done_ = true;
}

}  // namespace ugm
