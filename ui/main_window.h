#pragma once

#include <QLabel>
#include <QMainWindow>
#include <QStackedWidget>

#include "ui/project_session.h"
#include "ui/start_page.h"

namespace tessera::ui {

// Tessera Studio's main window (docs/studio.md). Without a project it shows the start page; with
// one, the project's summary (the recording browser and the annotation views come next).
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QString annotator = {}, QWidget* parent = nullptr);

  // Open or create a project; on failure the start page shows the CLI's one line and the window
  // keeps what it had. Return whether it worked.
  bool OpenProject(const QString& path);
  bool CreateProject(const QString& path);
  void CloseProject();

  const ProjectSession& session() const { return session_; }
  StartPage* startPage() const { return start_; }
  QString SummaryText() const { return summary_->text(); }
  const QString& annotator() const { return annotator_; }

  static constexpr int kMaxRecent = 10;
  static QStringList RecentProjects();

 private:
  void ChooseAndOpen();
  void ChooseAndCreate();
  bool Opened(bool ok);
  void Remember(const QString& path);
  void ShowProject();

  QString annotator_;
  ProjectSession session_;
  QStackedWidget* pages_;
  StartPage* start_;
  QLabel* summary_;
};

}  // namespace tessera::ui
