#include "ui/main_window.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QMenuBar>
#include <QSettings>
#include <QStatusBar>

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

MainWindow::MainWindow(QString annotator, QWidget* parent)
    : QMainWindow(parent),
      annotator_(std::move(annotator)),
      pages_(new QStackedWidget(this)),
      start_(new StartPage(pages_)),
      summary_(new QLabel(pages_)) {
  auto* file = menuBar()->addMenu("&File");
  file->addAction("&New project…", QKeySequence::New, this, &MainWindow::ChooseAndCreate);
  file->addAction("&Open project…", QKeySequence::Open, this, &MainWindow::ChooseAndOpen);
  file->addAction("&Close project", QKeySequence::Close, this, &MainWindow::CloseProject);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  connect(start_, &StartPage::newRequested, this, &MainWindow::ChooseAndCreate);
  connect(start_, &StartPage::openRequested, this, &MainWindow::ChooseAndOpen);
  connect(start_, &StartPage::recentChosen, this, &MainWindow::OpenProject);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  summary_->setTextFormat(Qt::RichText);
  summary_->setMargin(12);
  pages_->addWidget(start_);
  pages_->addWidget(summary_);
  setCentralWidget(pages_);
  start_->SetRecent(RecentProjects());
  CloseProject();
  resize(900, 600);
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
  session_.Close();
  setWindowTitle(session_.WindowTitle());
  pages_->setCurrentWidget(start_);
  start_->recentList()->setFocus();  // Enter opens the newest recent project
  statusBar()->showMessage(annotator_.isEmpty() ? "No project open"
                                                : "No project open · annotator " + annotator_);
}

void MainWindow::ShowProject() {
  setWindowTitle(session_.WindowTitle());
  summary_->setText(SummaryHtml(session_.database()));
  pages_->setCurrentWidget(summary_);
  start_->ShowError({});
  statusBar()->showMessage(annotator_.isEmpty() ? "" : "annotator " + annotator_);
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
