#pragma once

#include <QString>
#include <filesystem>
#include <memory>

#include "io/db/project_database.h"

namespace tessera::ui {

// The project the Studio has open: the same ProjectDatabase, with the same checks, as the CLI's
// commands, so a file the CLI refuses is refused here with the CLI's line (docs/studio.md).
class ProjectSession {
 public:
  // Opens an existing project; on failure returns false and error() is the CLI's one line.
  bool Open(const std::filesystem::path& path);
  // Creates a new, empty project (as `tessera init`) and opens it.
  bool Create(const std::filesystem::path& path);
  void Close() { db_.reset(); }

  bool IsOpen() const { return db_ != nullptr; }
  const ProjectDatabase& database() const { return *db_; }
  const QString& error() const { return error_; }
  // "Tessera Studio — lab.db", or "Tessera Studio" without a project.
  QString WindowTitle() const;

 private:
  template <typename F>
  bool Try(F&& f);

  std::unique_ptr<ProjectDatabase> db_;
  QString error_;
};

}  // namespace tessera::ui
