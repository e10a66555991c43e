// Jobs from the Studio (issue 14, docs/studio.md): the export's dialog is built from the same
// option descriptions as `tessera export`, runs the job on a worker thread, shows a refused field's
// one line, and a Cancel leaves no file behind and the project as it was.
#include "ui/job_dialog.h"

#include <QCheckBox>
#include <QLineEdit>
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/jobs/evaluate_job.h"
#include "app/jobs/export_job.h"
#include "app/jobs/import_job.h"
#include "io/fixtures/fixture_recordings.h"

namespace fs = std::filesystem;

namespace {

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (pipe != nullptr && fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  if (pipe != nullptr) pclose(pipe);
  return out;
}

void SetText(tessera::ui::JobDialog& dialog, const std::string& option, const QString& text) {
  qobject_cast<QLineEdit*>(dialog.field(option))->setText(text);
}

}  // namespace

class JobDialogTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    project_ = dir_->filePath("lab.db").toStdString();
    tessera::ProjectDatabase::Create(project_);
    const fs::path recording = dir_->filePath("tess").toStdString();
    tessera::WriteTesseraFixture(recording, 12);
    tessera::ImportOptions import;
    import.project = project_;
    import.paths = {recording};
    tessera::NullProgress progress;
    tessera::RunImport(import, progress);
  }

  // Every option the dialog offers is one `tessera export --help` lists, with the same default.
  void theDialogOffersTheClisOptions() {
    tessera::ui::JobDialog dialog(tessera::MakeExportJob(project_));
    const std::string help = Run(std::string("'") + TESSERA_CLI + "' export --help");
    tessera::ExportOptions defaults;
    tessera::JobOptions described;
    tessera::DescribeExportOptions(defaults, described);
    QVERIFY(described.all().size() >= 10);
    for (const tessera::JobOption& o : described.all()) {
      QVERIFY2(help.find(o.name) != std::string::npos, o.name.c_str());
      QVERIFY(dialog.field(o.name) != nullptr);
    }
    QCOMPARE(qobject_cast<QLineEdit*>(dialog.field("--min-votes"))->text(), QString("2"));
    QVERIFY(help.find("--min-votes INT=2") != std::string::npos);
    QCOMPARE(qobject_cast<QLineEdit*>(dialog.field("--source"))->text(), QString("ground_truth"));
  }

  void exportsAsTheCliDoes() {
    tessera::ui::JobDialog dialog(tessera::MakeExportJob(project_));
    const fs::path out = fs::path(dir_->path().toStdString()) / "studio.h5";
    SetText(dialog, "OUT", QString::fromStdString(out.string()));
    SetText(dialog, "--frame-step", "2");
    QSignalSpy finished(&dialog, &tessera::ui::JobDialog::finished);
    QVERIFY(dialog.Start());
    QVERIFY(finished.wait(60000));
    QVERIFY2(dialog.succeeded(), qPrintable(dialog.resultText()));
    QVERIFY(dialog.resultText().startsWith("wrote " + QString::fromStdString(out.string())));
    QVERIFY(fs::exists(out));
    const fs::path cli = fs::path(dir_->path().toStdString()) / "cli.h5";
    Run(std::string("'") + TESSERA_CLI + "' export -q --project '" + project_.string() +
        "' --frame-step 2 '" + cli.string() + "'");
    const auto info = [](const fs::path& file) {
      std::string json =
          Run(std::string("'") + TESSERA_CLI + "' dataset info --json '" + file.string() + "'");
      // The file name is the one line that differs.
      const size_t at = json.find("\"file\"");
      return json.substr(json.find('\n', at));
    };
    QCOMPARE(info(out), info(cli));
  }

  void aRefusedFieldShowsItsLine() {
    tessera::ui::JobDialog dialog(tessera::MakeExportJob(project_));
    SetText(dialog, "--min-votes", "two");
    SetText(dialog, "OUT", dir_->filePath("x.h5"));
    QVERIFY(!dialog.Start());
    QVERIFY2(dialog.resultText().contains("--min-votes: 'two' is not a whole number"),
             qPrintable(dialog.resultText()));
    SetText(dialog, "--min-votes", "2");
    SetText(dialog, "OUT", "");
    QVERIFY(!dialog.Start());
    QVERIFY(dialog.resultText().contains("OUT: is required"));
    QVERIFY(!fs::exists(dir_->filePath("x.h5").toStdString()));
  }

  // The evaluation from its dialog over a copy of the tiny fixture project: cancelled at its first
  // report it stores nothing; run to the end it stores one experiment, as `tessera evaluate`.
  void evaluatesAndCancelsAnEvaluation() {
    const fs::path tiny = TESSERA_TINY_PROJECT_DIR;
    if (!fs::exists(tiny / "complete")) QFAIL("the tiny_project fixture did not run");
    const fs::path project = fs::path(dir_->path().toStdString()) / "tiny.db";
    fs::copy_file(tiny / "project.db", project);
    const fs::path cache = fs::path(dir_->path().toStdString()) / "cache";
    const std::string before = Bytes(project);
    for (const bool cancel : {true, false}) {
      tessera::ui::JobDialog dialog(tessera::MakeEvaluateJob(project));
      SetText(dialog, "--dataset", QString::fromStdString((tiny / "tiny.h5").string()));
      SetText(dialog, "--rounds", "1");
      SetText(dialog, "--attributes", "gender");
      SetText(dialog, "--name", "from_the_studio");
      SetText(dialog, "--cache", QString::fromStdString(cache.string()));
      if (cancel) {
        connect(
            &dialog, &tessera::ui::JobDialog::reported, &dialog, [&dialog] { dialog.Cancel(); },
            Qt::DirectConnection);
      }
      QSignalSpy finished(&dialog, &tessera::ui::JobDialog::finished);
      QVERIFY(dialog.Start());
      QVERIFY(finished.wait(120000));
      const auto db =
          tessera::ProjectDatabase::Open(project, tessera::ProjectDatabase::Access::kRead);
      if (cancel) {
        QVERIFY2(dialog.resultText().startsWith("cancelled"), qPrintable(dialog.resultText()));
        QVERIFY(db.Experiments().empty());
        QCOMPARE(Bytes(project), before);
      } else {
        QVERIFY2(dialog.succeeded(), qPrintable(dialog.resultText()));
        QVERIFY(dialog.resultText().startsWith("experiment "));
        QCOMPARE(db.Experiments().size(), size_t{1});
        QCOMPARE(db.Experiments().front().name, std::string("from_the_studio"));
      }
      if (fs::exists(cache))
        for (const auto& entry : fs::recursive_directory_iterator(cache))
          QVERIFY2(entry.path().string().find("partial") == std::string::npos,
                   entry.path().c_str());
    }
  }

  // A shard of the evaluation from its dialog (--shard, --shard-dir): its file, and the project
  // as it was (docs/scaling.md).
  void runsAnEvaluationShardWithoutTheProject() {
    const fs::path tiny = TESSERA_TINY_PROJECT_DIR;
    if (!fs::exists(tiny / "complete")) QFAIL("the tiny_project fixture did not run");
    const fs::path project = fs::path(dir_->path().toStdString()) / "shard.db";
    fs::copy_file(tiny / "project.db", project);
    const std::string before = Bytes(project);
    const fs::path shards = fs::path(dir_->path().toStdString()) / "shards";
    tessera::ui::JobDialog dialog(tessera::MakeEvaluateJob(project));
    SetText(dialog, "--dataset", QString::fromStdString((tiny / "tiny.h5").string()));
    SetText(dialog, "--rounds", "1");
    SetText(dialog, "--attributes", "gender");
    SetText(dialog, "--cache", dir_->filePath("cache"));
    SetText(dialog, "--shard", "1/2");
    SetText(dialog, "--shard-dir", QString::fromStdString(shards.string()));
    QSignalSpy finished(&dialog, &tessera::ui::JobDialog::finished);
    QVERIFY(dialog.Start());
    QVERIFY(finished.wait(120000));
    QVERIFY2(dialog.succeeded(), qPrintable(dialog.resultText()));
    QVERIFY2(dialog.resultText().startsWith("shard 1/2: "), qPrintable(dialog.resultText()));
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(shards)) {
      QVERIFY2(entry.path().filename().string().find(".shard-1-of-2.json") != std::string::npos,
               entry.path().c_str());
      ++files;
    }
    QCOMPARE(files, size_t{1});
    QCOMPARE(Bytes(project), before);
  }

  // The export dialog with --shard: a shard file of the frames, the project read as a snapshot
  // and left unchanged, with no write-ahead log beside it.
  void exportsAShardWithoutWritingTheProject() {
    const fs::path tiny = TESSERA_TINY_PROJECT_DIR;
    if (!fs::exists(tiny / "complete")) QFAIL("the tiny_project fixture did not run");
    const fs::path project = fs::path(dir_->path().toStdString()) / "export_shard.db";
    fs::copy_file(tiny / "project.db", project);
    const std::string before = Bytes(project);
    const fs::path shards = fs::path(dir_->path().toStdString()) / "export_shards";
    tessera::ui::JobDialog dialog(tessera::MakeExportJob(project));
    SetText(dialog, "--shard", "0/2");
    SetText(dialog, "--shard-dir", QString::fromStdString(shards.string()));
    QSignalSpy finished(&dialog, &tessera::ui::JobDialog::finished);
    QVERIFY(dialog.Start());
    QVERIFY(finished.wait(120000));
    QVERIFY2(dialog.succeeded(), qPrintable(dialog.resultText()));
    QVERIFY2(dialog.resultText().contains(".shard-0-of-2.h5: "), qPrintable(dialog.resultText()));
    QCOMPARE(Bytes(project), before);
    QVERIFY(!fs::exists(project.string() + "-wal"));
  }

  // Cancel as the first progress report arrives: the job stops before it has written anything.
  void cancelLeavesNoFileAndTheProjectAsItWas() {
    const std::string before = Bytes(project_);
    tessera::ui::JobDialog dialog(tessera::MakeExportJob(project_));
    const fs::path out = fs::path(dir_->path().toStdString()) / "cancelled.h5";
    SetText(dialog, "OUT", QString::fromStdString(out.string()));
    connect(
        &dialog, &tessera::ui::JobDialog::reported, &dialog, [&dialog] { dialog.Cancel(); },
        Qt::DirectConnection);
    QSignalSpy finished(&dialog, &tessera::ui::JobDialog::finished);
    QVERIFY(dialog.Start());
    QVERIFY(finished.wait(60000));
    QVERIFY(!dialog.succeeded());
    QVERIFY2(dialog.resultText().startsWith("cancelled"), qPrintable(dialog.resultText()));
    for (const auto& entry : fs::directory_iterator(dir_->path().toStdString()))
      QVERIFY2(entry.path().filename().string().rfind("cancelled", 0) != 0,
               entry.path().c_str());  // neither the file nor a partial one
    QCOMPARE(Bytes(project_), before);
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  fs::path project_;
};

QTEST_MAIN(JobDialogTest)
#include "job_dialog_test.moc"
