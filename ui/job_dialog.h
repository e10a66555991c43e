#pragma once

#include <QDialog>
#include <QElapsedTimer>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <map>
#include <stop_token>
#include <thread>

#include "app/jobs/job_options.h"

namespace tessera::ui {

// A job run from the Studio (docs/studio.md, Jobs): a form of the job's described options, the
// same ones the CLI offers (app/jobs/job_options.h), then the run on a worker thread with its
// stage, done / total and time left, and Cancel. The result's lines, or the job's one-line error,
// appear below; a cancelled job leaves what it would have written unwritten (the jobs' rule).
class JobDialog : public QDialog {
  Q_OBJECT

 public:
  JobDialog(JobRun job, QWidget* parent = nullptr);
  ~JobDialog() override;

  // The field of an option (QLineEdit, QCheckBox or QComboBox), for scripts and tests.
  QWidget* field(const std::string& option) const { return fields_.at(option); }
  // Passes the fields to the job's options (each parsed and checked there) and starts the job;
  // false, with the option's one line shown, when a field is refused.
  bool Start();
  void Cancel();  // asks the running job to stop; safe from any thread
  bool running() const { return worker_.joinable() && !finished_; }
  QString resultText() const { return output_->toPlainText(); }
  bool succeeded() const { return succeeded_; }

 signals:
  // Emitted on the worker thread at every report, before the job goes on.
  void reported(const QString& stage, qint64 done, qint64 total);
  void finished(bool succeeded);

 private:
  class Sink;
  void ShowProgress(const QString& stage, qint64 done, qint64 total);
  void Finish(bool succeeded, const QStringList& lines);

  JobRun job_;
  std::map<std::string, QWidget*> fields_;
  QLabel* stage_;
  QProgressBar* bar_;
  QLabel* left_;
  QPlainTextEdit* output_;
  QPushButton* run_;
  QPushButton* cancel_;
  QElapsedTimer clock_;
  std::stop_source stop_;
  std::jthread worker_;
  bool finished_ = false;
  bool succeeded_ = false;
};

}  // namespace tessera::ui
