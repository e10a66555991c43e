#include "ui/main_window.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

#include "app/jobs/detect_job.h"
#include "app/jobs/evaluate_job.h"
#include "app/jobs/export_job.h"
#include "app/jobs/import_job.h"
#include "app/jobs/report_job.h"
#include "app/jobs/train_job.h"

namespace tessera::ui {
namespace {

constexpr const char* kRecentKey = "recentProjects";

QString SummaryHtml(const ProjectDatabase& db) {
  const ProjectSummary s = db.Summary();
  auto row = [](const char* name, int64_t n) {
    return QString("<tr><td>%1</td><td align='right'>%2</td></tr>").arg(name).arg(n);
  };
  return QString("<h3>%1</h3><p>schema %2</p><table cellspacing='6'>")
             .arg(QString::fromStdString(db.path().string()).toHtmlEscaped())
             .arg(s.schema_version) +
         row("recordings", s.recordings) + row("frames", s.frames) + row("persons", s.persons) +
         row("tracks", s.tracks) + row("detections", s.detections) +
         row("annotators", s.annotators) + row("votes", s.votes) + "</table>";
}

}  // namespace

// docs/studio.md lists the same.
constexpr const char* kShortcuts =
    "<table cellspacing='4'>"
    "<tr><td><b>Y</b> / <b>N</b> / <b>U</b></td><td>vote yes / no / unsure on the current "
    "attribute, then the next one is current (after the last, the next person's first)</td></tr>"
    "<tr><td><b>Backspace</b></td><td>withdraw my vote on the current attribute</td></tr>"
    "<tr><td><b>Up</b> / <b>Down</b></td><td>previous / next attribute</td></tr>"
    "<tr><td><b>J</b>, <b>PgDown</b> / <b>K</b>, <b>PgUp</b></td><td>next / previous "
    "person</td></tr>"
    "<tr><td><b>Ctrl+Z</b> / <b>Ctrl+Shift+Z</b></td><td>undo / redo a vote</td></tr>"
    "<tr><td><b>Ctrl+B</b></td><td>blind mode: hide the others' votes and the labels</td></tr>"
    "<tr><td><b>Ctrl+1</b> … <b>Ctrl+5</b></td><td>project summary / Annotate / recordings / "
    "Review / Results</td></tr>"
    "<tr><td><b>Space</b>, <b>Left</b> / <b>Right</b></td><td>recordings: play or pause, one "
    "frame back / on</td></tr>"
    "<tr><td>mouse, <b>+</b> / <b>-</b>, <b>[</b> / <b>]</b>, <b>C</b>, <b>G</b>, "
    "<b>Home</b></td><td>3D view: drag to orbit (right or Shift: pan), zoom, point size, "
    "colouring, floor grid, fitted view</td></tr>"
    "<tr><td><b>Y</b> / <b>N</b>, <b>Backspace</b>, <b>J</b> / <b>K</b></td><td>Review, "
    "conflicts: decide yes / no, withdraw, next / previous</td></tr>"
    "<tr><td><b>A</b> / <b>R</b>, <b>Backspace</b>, <b>P</b>, <b>M</b>, <b>S</b>, "
    "<b>F2</b></td><td>Review, tracks: accept / reject, clear, assign to a person, merge, split, "
    "rename</td></tr>"
    "<tr><td><b>Ctrl+N</b>, <b>Ctrl+O</b>, <b>Ctrl+W</b></td><td>new, open, close "
    "project</td></tr></table>";

MainWindow::MainWindow(QString annotator, QWidget* parent)
    : QMainWindow(parent),
      annotator_(std::move(annotator)),
      undo_(new QUndoStack(this)),
      pages_(new QStackedWidget(this)),
      start_(new StartPage(pages_)),
      summary_(new QLabel(pages_)),
      annotate_(new AnnotateView(session_, undo_, pages_)),
      browser_(new RecordingBrowser(session_, pages_)),
      review_(new ReviewView(session_, pages_)),
      results_(new ResultsView(session_, pages_)),
      blind_(new QAction("&Blind mode", this)) {
  auto* file = menuBar()->addMenu("&File");
  file->addAction("&New project…", QKeySequence::New, this, &MainWindow::ChooseAndCreate);
  file->addAction("&Open project…", QKeySequence::Open, this, &MainWindow::ChooseAndOpen);
  file->addAction("&Close project", QKeySequence::Close, this, &MainWindow::CloseProject);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  auto* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence("Ctrl+Z"));
  QAction* redo = undo_->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence("Ctrl+Shift+Z"));
  edit->addAction(undo);
  edit->addAction(redo);
  auto* view = menuBar()->addMenu("&View");
  view->addAction("&Project summary", QKeySequence("Ctrl+1"), this, &MainWindow::ShowSummary);
  view->addAction("&Annotate", QKeySequence("Ctrl+2"), this, &MainWindow::ShowAnnotate);
  view->addAction("&Recordings", QKeySequence("Ctrl+3"), this, &MainWindow::ShowBrowser);
  view->addAction("Re&view", QKeySequence("Ctrl+4"), this, &MainWindow::ShowReview);
  view->addAction("Re&sults", QKeySequence("Ctrl+5"), this, &MainWindow::ShowResults);
  auto* jobs = menuBar()->addMenu("&Jobs");
  jobs->addAction("&Import…", QKeySequence("Ctrl+I"), this, [this] {
    if (session_.IsOpen()) OpenJob(MakeImportJob(session_.database().path()));
  });
  jobs->addAction("&Detect…", QKeySequence("Ctrl+D"), this, [this] {
    if (session_.IsOpen()) OpenJob(MakeDetectJob(session_.database().path()));
  });
  jobs->addAction("&Export…", QKeySequence("Ctrl+E"), this, [this] {
    if (session_.IsOpen()) OpenJob(MakeExportJob(session_.database().path()));
  });
  jobs->addAction("&Train…", this, [this] { OpenJob(MakeTrainJob()); });
  jobs->addAction("E&valuate…", this, [this] {
    if (session_.IsOpen()) OpenJob(MakeEvaluateJob(session_.database().path()));
  });
  jobs->addAction("&Report…", this, [this] {
    if (session_.IsOpen()) OpenJob(MakeReportJob(session_.database().path()));
  });
  view->addSeparator();
  blind_->setCheckable(true);
  blind_->setShortcut(QKeySequence("Ctrl+B"));
  blind_->setChecked(!annotator_.isEmpty());  // on by default for annotators
  connect(blind_, &QAction::toggled, annotate_, &AnnotateView::SetBlind);
  view->addAction(blind_);
  menuBar()->addMenu("&Help")->addAction("&Keyboard shortcuts", QKeySequence::HelpContents, this,
                                         &MainWindow::ShowShortcuts);
  annotate_->SetBlind(blind_->isChecked());
  annotate_->SetAnnotator(annotator_);
  auto show = [this](const QString& text) { statusBar()->showMessage(text, 8000); };
  connect(annotate_, &AnnotateView::message, this, show);
  connect(browser_, &RecordingBrowser::message, this, show);
  connect(review_, &ReviewView::message, this, show);
  connect(results_, &ResultsView::message, this, show);
  review_->SetReviewer(annotator_);
  connect(review_, &ReviewView::changed, this, [this] {
    summary_->setText(SummaryHtml(session_.database()));
    annotate_->Refresh();
    data_version_ = session_.database().DataVersion();  // our own commit: nothing to re-read
  });
  connect(annotate_, &AnnotateView::voted, this, [this] {
    summary_->setText(SummaryHtml(session_.database()));
    data_version_ = session_.database().DataVersion();  // our own commit: nothing to re-read
  });
  poll_.setInterval(kPollMs);
  connect(&poll_, &QTimer::timeout, this, &MainWindow::PollProject);
  connect(start_, &StartPage::newRequested, this, &MainWindow::ChooseAndCreate);
  connect(start_, &StartPage::openRequested, this, &MainWindow::ChooseAndOpen);
  connect(start_, &StartPage::recentChosen, this, &MainWindow::OpenProject);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  summary_->setTextFormat(Qt::RichText);
  summary_->setMargin(12);
  pages_->addWidget(start_);
  pages_->addWidget(summary_);
  pages_->addWidget(annotate_);
  pages_->addWidget(browser_);
  pages_->addWidget(review_);
  pages_->addWidget(results_);
  setCentralWidget(pages_);
  start_->SetRecent(RecentProjects());
  CloseProject();
  resize(1280, 760);
}

QStringList MainWindow::RecentProjects() { return QSettings().value(kRecentKey).toStringList(); }

bool MainWindow::OpenProject(const QString& path) {
  return Opened(session_.Open(path.toStdString()));
}

bool MainWindow::CreateProject(const QString& path) {
  return Opened(session_.Create(path.toStdString()));
}

bool MainWindow::Opened(bool ok) {
  if (!ok) {
    start_->ShowError(session_.error());
    statusBar()->showMessage(session_.error());
    return false;
  }
  Remember(QString::fromStdString(session_.database().path().string()));
  ShowProject();
  return true;
}

void MainWindow::CloseProject() {
  poll_.stop();
  undo_->clear();  // its votes belong to the project closed
  session_.Close();
  setWindowTitle(session_.WindowTitle());
  pages_->setCurrentWidget(start_);
  start_->recentList()->setFocus();  // Enter opens the newest recent project
  statusBar()->showMessage(annotator_.isEmpty() ? "No project open"
                                                : "No project open · annotator " + annotator_);
}

void MainWindow::ShowProject() {
  setWindowTitle(session_.WindowTitle());
  undo_->clear();
  summary_->setText(SummaryHtml(session_.database()));
  data_version_ = session_.database().DataVersion();
  poll_.start();
  start_->ShowError({});
  // An annotator starts in Annotate on the queue's first person.
  if (annotator_.isEmpty()) {
    ShowSummary();
  } else {
    ShowAnnotate();
  }
}

void MainWindow::ShowSummary() {
  if (!session_.IsOpen()) return;
  pages_->setCurrentWidget(summary_);
  StatusLine();
}

void MainWindow::ShowAnnotate() {
  if (!session_.IsOpen()) return;
  pages_->setCurrentWidget(annotate_);
  annotate_->Start();
  StatusLine();
}

void MainWindow::ShowBrowser() {
  if (!session_.IsOpen()) return;
  pages_->setCurrentWidget(browser_);
  browser_->Refresh();
  browser_->timeline()->setFocus();
  StatusLine();
}

void MainWindow::ShowReview() {
  if (!session_.IsOpen()) return;
  pages_->setCurrentWidget(review_);
  review_->Refresh();
  review_->conflictTable()->setFocus();
  StatusLine();
}

void MainWindow::ShowResults() {
  if (!session_.IsOpen()) return;
  pages_->setCurrentWidget(results_);
  results_->Refresh();
  results_->experiments()->setFocus();
  StatusLine();
}

JobDialog* MainWindow::OpenJob(JobRun job) {
  auto* dialog = new JobDialog(std::move(job), this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &JobDialog::finished, this, [this] { PollProject(); });
  dialog->show();
  return dialog;
}

void MainWindow::StatusLine() {
  statusBar()->showMessage(annotator_.isEmpty()
                               ? "no annotator: start with --annotator NAME to vote"
                               : "annotator " + annotator_);
}

void MainWindow::PollProject() {
  if (!session_.IsOpen()) return;
  try {
    const int64_t version = session_.database().DataVersion();
    if (version == data_version_) return;
    data_version_ = version;
    summary_->setText(SummaryHtml(session_.database()));
    annotate_->Refresh();
    if (pages_->currentWidget() == browser_) browser_->Refresh();
    if (pages_->currentWidget() == review_) review_->Refresh();
    if (pages_->currentWidget() == results_) results_->Refresh();
  } catch (const std::exception& e) {
    statusBar()->showMessage(QString::fromUtf8(e.what()));  // busy: the next poll tries again
  }
}

void MainWindow::ShowShortcuts() {
  QMessageBox::information(this, "Keyboard shortcuts", kShortcuts);
}

void MainWindow::Remember(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  QStringList recent = RecentProjects();
  recent.removeAll(absolute);
  recent.prepend(absolute);
  while (recent.size() > kMaxRecent) recent.removeLast();
  QSettings().setValue(kRecentKey, recent);
  start_->SetRecent(recent);
}

void MainWindow::ChooseAndOpen() {
  const QString path = QFileDialog::getOpenFileName(this, "Open project", {},
                                                    "Tessera projects (*.db);;All files (*)");
  if (!path.isEmpty()) OpenProject(path);
}

void MainWindow::ChooseAndCreate() {
  const QString path =
      QFileDialog::getSaveFileName(this, "New project", "lab.db", "Tessera projects (*.db)");
  if (!path.isEmpty()) CreateProject(path);
}

}  // namespace tessera::ui
