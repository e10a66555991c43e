#pragma once

#include <QAction>
#include <QLabel>
#include <QMainWindow>
#include <QStackedWidget>
#include <QTimer>
#include <QUndoStack>

#include "app/jobs/job_options.h"
#include "ui/annotate_view.h"
#include "ui/job_dialog.h"
#include "ui/project_session.h"
#include "ui/recording_browser.h"
#include "ui/results_view.h"
#include "ui/review_view.h"
#include "ui/start_page.h"

namespace tessera::ui {

// Tessera Studio's main window (docs/studio.md). Without a project it shows the start page; with
// one, the project's summary, the Annotate view, the recording browser and the curator's Review
// and the researcher's Results (Ctrl+1 to 5). It polls
// the project's data_version and refreshes when another writer (a CLI job, another Studio) has
// committed.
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
  AnnotateView* annotateView() const { return annotate_; }
  RecordingBrowser* browser() const { return browser_; }
  ReviewView* reviewView() const { return review_; }
  ResultsView* resultsView() const { return results_; }
  QUndoStack* undoStack() const { return undo_; }
  QAction* blindAction() const { return blind_; }
  void ShowSummary();
  void ShowAnnotate();
  void ShowBrowser();
  void ShowReview();
  void ShowResults();
  // Opens a job's dialog over the open project (Jobs menu); it is deleted when closed.
  JobDialog* OpenJob(JobRun job);
  // Refreshes the views when the project changed since the last look; what the poll timer runs.
  void PollProject();
  static constexpr int kPollMs = 500;

  static constexpr int kMaxRecent = 10;
  static QStringList RecentProjects();

 private:
  void ChooseAndOpen();
  void ChooseAndCreate();
  bool Opened(bool ok);
  void Remember(const QString& path);
  void ShowProject();
  void ShowShortcuts();
  void StatusLine();

  QString annotator_;
  ProjectSession session_;
  QUndoStack* undo_;
  QStackedWidget* pages_;
  StartPage* start_;
  QLabel* summary_;
  AnnotateView* annotate_;
  RecordingBrowser* browser_;
  ReviewView* review_;
  ResultsView* results_;
  QAction* blind_;
  QTimer poll_;
  int64_t data_version_ = -1;
};

}  // namespace tessera::ui
