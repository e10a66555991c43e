#include "ui/job_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QToolButton>
#include <QVBoxLayout>

#include "core/util/error.h"
#include "ui/error_text.h"

namespace tessera::ui {

// The worker thread's progress: each report is a signal, queued to the dialog's thread.
class JobDialog::Sink final : public ProgressSink {
 public:
  explicit Sink(JobDialog* dialog) : dialog_(dialog) {}
  void Report(std::string_view stage, int64_t done, int64_t total) override {
    emit dialog_->reported(QString::fromUtf8(stage.data(), static_cast<qsizetype>(stage.size())),
                           done, total);
  }

 private:
  JobDialog* dialog_;
};

namespace {

QWidget* MakeField(const JobOption& option, QWidget* parent) {
  const QString value = QString::fromStdString(option.value());
  switch (option.kind) {
    case OptionKind::kFlag: {
      auto* box = new QCheckBox(parent);
      box->setChecked(value == "true");
      return box;
    }
    case OptionKind::kChoice: {
      auto* combo = new QComboBox(parent);
      for (const std::string& c : option.choices) combo->addItem(QString::fromStdString(c));
      combo->setCurrentText(value);
      return combo;
    }
    case OptionKind::kPathList: {
      auto* lines = new QPlainTextEdit(value, parent);
      lines->setPlaceholderText("one path per line");
      lines->setMaximumHeight(80);
      return lines;
    }
    default: {
      auto* edit = new QLineEdit(value, parent);
      if (option.kind == OptionKind::kList) edit->setPlaceholderText("comma-separated");
      return edit;
    }
  }
}

QString FieldText(const QWidget* field) {
  if (const auto* box = qobject_cast<const QCheckBox*>(field))
    return box->isChecked() ? "true" : "false";
  if (const auto* combo = qobject_cast<const QComboBox*>(field)) return combo->currentText();
  if (const auto* lines = qobject_cast<const QPlainTextEdit*>(field)) return lines->toPlainText();
  return qobject_cast<const QLineEdit*>(field)->text();
}

// A path field with a button that opens the file dialog.
QWidget* WithBrowse(QLineEdit* edit, OptionKind kind, QWidget* parent) {
  auto* row = new QWidget(parent);
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(edit, 1);
  auto* browse = new QToolButton(row);
  browse->setText("…");
  layout->addWidget(browse);
  QObject::connect(browse, &QToolButton::clicked, edit, [edit, kind] {
    const QString path = kind == OptionKind::kOutputPath
                             ? QFileDialog::getSaveFileName(edit, "Choose where to write")
                             : QFileDialog::getOpenFileName(edit, "Choose a file");
    if (!path.isEmpty()) edit->setText(path);
  });
  return row;
}

}  // namespace

JobDialog::JobDialog(JobRun job, QWidget* parent)
    : QDialog(parent),
      job_(std::move(job)),
      stage_(new QLabel(this)),
      bar_(new QProgressBar(this)),
      left_(new QLabel(this)),
      output_(new QPlainTextEdit(this)),
      run_(new QPushButton("Run", this)),
      cancel_(new QPushButton("Cancel", this)) {
  setWindowTitle(QString::fromStdString(job_.title));
  stage_->setTextFormat(Qt::PlainText);  // a job's stage may name a file
  auto* form = new QFormLayout;
  for (const JobOption& o : job_.options.all()) {
    QWidget* field = MakeField(o, this);
    field->setToolTip(QString::fromStdString(o.help));
    fields_[o.name] = field;
    auto* edit = qobject_cast<QLineEdit*>(field);
    const bool path = o.kind == OptionKind::kInputPath || o.kind == OptionKind::kOutputPath;
    QString label = QString::fromStdString(o.name);
    if (o.required) label += " *";
    form->addRow(label, path && edit != nullptr ? WithBrowse(edit, o.kind, this) : field);
  }
  output_->setReadOnly(true);
  output_->setMaximumBlockCount(200);
  cancel_->setEnabled(false);
  auto* buttons = new QDialogButtonBox(this);
  buttons->addButton(run_, QDialogButtonBox::AcceptRole);
  buttons->addButton(cancel_, QDialogButtonBox::RejectRole);
  auto* close = buttons->addButton(QDialogButtonBox::Close);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(stage_);
  layout->addWidget(bar_);
  layout->addWidget(left_);
  layout->addWidget(output_, 1);
  layout->addWidget(buttons);
  connect(run_, &QPushButton::clicked, this, [this] { Start(); });
  connect(cancel_, &QPushButton::clicked, this, &JobDialog::Cancel);
  connect(close, &QPushButton::clicked, this, &QDialog::reject);
  connect(this, &JobDialog::reported, this, &JobDialog::ShowProgress, Qt::QueuedConnection);
}

JobDialog::~JobDialog() {
  stop_.request_stop();  // the jthread joins; a cancelled job writes nothing
}

bool JobDialog::Start() {
  if (running()) return false;
  output_->clear();
  try {
    for (const JobOption& o : job_.options.all()) {
      const std::string text = FieldText(fields_.at(o.name)).toStdString();
      if (o.required && text.empty()) throw InputError(o.name, "is required");
      o.assign(text);
    }
    if (job_.check) job_.check();
  } catch (const std::exception& e) {
    output_->setPlainText(ErrorLineOf(e));
    return false;
  }
  if (worker_.joinable()) worker_.join();
  stop_ = std::stop_source();
  finished_ = false;
  succeeded_ = false;
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  stage_->setText("starting");
  bar_->setRange(0, 0);
  clock_.start();
  worker_ = std::jthread([this, token = stop_.get_token()] {
    Sink sink(this);
    QStringList lines;
    bool ok = false;
    try {
      for (const std::string& line : job_.run(sink, token)) lines << QString::fromStdString(line);
      ok = true;
    } catch (const Cancelled&) {
      lines << "cancelled: nothing was written and the project is as it was";
    } catch (const std::exception& e) {
      lines << ErrorLineOf(e);
    }
    QMetaObject::invokeMethod(
        this, [this, ok, lines] { Finish(ok, lines); }, Qt::QueuedConnection);
  });
  return true;
}

void JobDialog::Cancel() { stop_.request_stop(); }

void JobDialog::ShowProgress(const QString& stage, qint64 done, qint64 total) {
  if (finished_) return;
  stage_->setText(stage);
  if (total > 0) {
    bar_->setRange(0, 1000);
    bar_->setValue(static_cast<int>(1000 * std::min(done, total) / total));
    if (done > 0) {
      const double seconds = static_cast<double>(clock_.elapsed()) / 1000.0 *
                             static_cast<double>(total - done) / static_cast<double>(done);
      left_->setText(
          QString("%1 of %2 · about %3 s left").arg(done).arg(total).arg(seconds, 0, 'f', 0));
    }
  } else {
    bar_->setRange(0, 0);  // busy, no total known
    left_->setText(QString("%1 done").arg(done));
  }
}

void JobDialog::Finish(bool succeeded, const QStringList& lines) {
  finished_ = true;
  succeeded_ = succeeded;
  run_->setEnabled(true);
  cancel_->setEnabled(false);
  bar_->setRange(0, 1);
  bar_->setValue(succeeded ? 1 : 0);
  stage_->setText(succeeded ? "done" : "stopped");
  left_->setText(QString("%1 s").arg(static_cast<double>(clock_.elapsed()) / 1000.0, 0, 'f', 1));
  output_->setPlainText(lines.join("\n"));
  emit finished(succeeded);
}

}  // namespace tessera::ui
