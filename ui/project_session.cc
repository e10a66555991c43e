#include "ui/project_session.h"

#include "core/util/error.h"

namespace tessera::ui {

template <typename F>
bool ProjectSession::Try(F&& f) {
  error_.clear();
  try {
    f();
    return true;
  } catch (const InputError& e) {
    error_ = QString::fromStdString(ErrorLine(e.where(), e.what()));
  } catch (const std::filesystem::filesystem_error& e) {
    error_ = QString::fromStdString(ErrorLine(e.path1().string(), e.code().message()));
  }
  return false;
}

bool ProjectSession::Open(const std::filesystem::path& path) {
  return Try([&] {
    db_ = std::make_unique<ProjectDatabase>(
        ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite));
  });
}

bool ProjectSession::Create(const std::filesystem::path& path) {
  return Try([&] { ProjectDatabase::Create(path); }) && Open(path);
}

QString ProjectSession::WindowTitle() const {
  if (!IsOpen()) return "Tessera Studio";
  return QString("Tessera Studio — %1").arg(QString::fromStdString(db_->path().filename()));
}

}  // namespace tessera::ui
