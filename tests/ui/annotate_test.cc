// The Annotate view (issue 14, docs/studio.md) on the real main window over a real project: the
// annotator's start, a keyboard session with undo and redo checked against `votes export`, blind
// mode, a write by another connection noticed by the poll, and the Studio and a `tessera vote`
// loop writing at once.
#include <QAbstractItemModelTester>
#include <QLabel>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>

#include "app/jobs/import_job.h"
#include "app/jobs/votes_job.h"
#include "io/fixtures/fixture_recordings.h"
#include "ui/main_window.h"

using tessera::VoteValue;

namespace {

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

class AnnotateTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("TesseraTest");
    QCoreApplication::setApplicationName("annotate_test");
  }

  void init() {
    QSettings().clear();
    dir_ = std::make_unique<QTemporaryDir>();
    project_ = dir_->filePath("lab.db").toStdString();
    tessera::ProjectDatabase::Create(project_);
    const std::filesystem::path recording = dir_->filePath("tess").toStdString();
    tessera::WriteTesseraFixture(recording, 4);
    tessera::ImportOptions import;
    import.project = project_;
    import.paths = {recording};
    tessera::NullProgress progress;
    tessera::RunImport(import, progress);
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    for (const auto& p : db.Persons()) persons_.push_back(p.code);
    for (const auto& a : tessera::VotedAttributes(db)) attributes_.push_back(a.name);
  }
  void cleanup() {
    persons_.clear();
    attributes_.clear();
  }

  void anAnnotatorStartsOnTheFirstPersonsFirstAttribute() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    auto* view = window.annotateView();
    QVERIFY(view->isVisible());
    QCOMPARE(view->currentPerson().toStdString(), persons_.front());
    QCOMPARE(view->currentAttribute(), 0);
    QCOMPARE(QApplication::focusWidget(), view->panel());
    QVERIFY(window.blindAction()->isChecked());  // on by default for annotators
    QCOMPARE(view->votesModel().index(0, tessera::ui::AttributeVotesModel::kVotes).data(),
             QVariant("hidden"));
    QCOMPARE(view->gallery()->count() > 0, true);  // crops of the person's frames
    QCOMPARE(view->votesModel().rowCount(), static_cast<int>(attributes_.size()));
  }

  // A person code is whatever a lab typed or a file held: shown as text, never as markup.
  void aHostilePersonCodeIsShownAsText() {
    const std::string hostile = "<b>bold</b><img_src=x>&amp;";
    {
      auto db = tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kWrite);
      db.RenamePerson(persons_.front(), hostile);
    }
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QCOMPARE(window.annotateView()->currentPerson().toStdString(), hostile);
    int shown = 0;
    for (const QLabel* label : window.findChildren<QLabel*>()) {
      if (!label->text().contains("<b>bold</b>")) continue;
      ++shown;
      QCOMPARE(label->textFormat(), Qt::PlainText);
    }
    QVERIFY(shown >= 1);
  }

  void theModelsPassQtsModelTester() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    auto* view = window.annotateView();
    QAbstractItemModelTester queue(const_cast<tessera::ui::PersonQueueModel*>(&view->queueModel()),
                                   QAbstractItemModelTester::FailureReportingMode::QtTest);
    QAbstractItemModelTester votes(
        const_cast<tessera::ui::AttributeVotesModel*>(&view->votesModel()),
        QAbstractItemModelTester::FailureReportingMode::QtTest);
    view->Vote(VoteValue::kYes);
    view->NextPerson();
    window.blindAction()->toggle();
    view->Refresh();
  }

  // Y, N on the first two attributes, U then undone and redone, a withdrawal, the next person:
  // the project then holds exactly those votes.
  void aKeyboardSessionIsWhatVotesExportShows() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QWidget* panel = window.annotateView()->panel();
    QTest::keyClick(panel, Qt::Key_Y);
    QTest::keyClick(panel, Qt::Key_N);
    QTest::keyClick(panel, Qt::Key_U);  // third attribute
    QCOMPARE(window.annotateView()->currentAttribute(), 3);
    QTest::keyClick(panel, Qt::Key_Z, Qt::ControlModifier);                      // undo the unsure
    QTest::keyClick(panel, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // and redo it
    QTest::keyClick(panel, Qt::Key_Up);
    QTest::keyClick(panel, Qt::Key_Backspace);  // withdraw the unsure again
    QTest::keyClick(panel, Qt::Key_J);          // next person
    QCOMPARE(window.annotateView()->currentPerson().toStdString(), persons_[1]);
    QTest::keyClick(panel, Qt::Key_Y);
    const std::filesystem::path csv = dir_->filePath("votes.csv").toStdString();
    QCOMPARE(tessera::ExportVotes(project_, csv), 3);
    const std::string expected = "annotator,person,attribute,value\nalice," + persons_[0] + "," +
                                 attributes_[0] + ",yes\nalice," + persons_[0] + "," +
                                 attributes_[1] + ",no\nalice," + persons_[1] + "," +
                                 attributes_[0] + ",yes\n";
    QCOMPARE(Slurp(csv), expected);
  }

  void undoRestoresTheVoteBeforeAndKeepsTheHistory() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    auto* view = window.annotateView();
    QVERIFY(view->Vote(VoteValue::kYes));
    view->panel()->selectRow(0);
    QVERIFY(view->Vote(VoteValue::kNo));
    window.undoStack()->undo();
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    const auto votes = db.Votes();
    QCOMPARE(votes.size(), size_t{1});
    QCOMPARE(votes[0].value, VoteValue::kYes);
    QCOMPARE(db.VoteHistory(persons_[0]).size(), size_t{3});  // yes, no, and yes again
    window.undoStack()->undo();
    QVERIFY(tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead)
                .Votes()
                .empty());
    QCOMPARE(view->currentPerson().toStdString(), persons_[0]);
  }

  void withoutAnAnnotatorNothingIsCast() {
    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.ShowAnnotate();
    QVERIFY(!window.annotateView()->Vote(VoteValue::kYes));
    QVERIFY(window.annotateView()->lastError().contains("--annotator"));
    QVERIFY(!window.blindAction()->isChecked());
  }

  void aCommitOfAnotherWriterIsNoticed() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.blindAction()->setChecked(false);
    auto* view = window.annotateView();
    const QModelIndex votes = view->votesModel().index(0, tessera::ui::AttributeVotesModel::kVotes);
    QVERIFY(votes.data().toString().startsWith("0 yes"));
    tessera::CastVote(project_, {"bob", persons_[0], attributes_[0], VoteValue::kYes});
    QTRY_VERIFY_WITH_TIMEOUT(view->votesModel()
                                 .index(0, tessera::ui::AttributeVotesModel::kVotes)
                                 .data()
                                 .toString()
                                 .startsWith("1 yes"),
                             5 * tessera::ui::MainWindow::kPollMs);
    QVERIFY(window.SummaryText().contains("votes"));
  }

  // Another writer renames the shown person: the view moves on to the queue's first, nothing
  // fails.
  void aPersonRenamedAwayMovesTheViewOn() {
    QVERIFY(persons_.size() >= 2);
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    auto* view = window.annotateView();
    QCOMPARE(view->currentPerson().toStdString(), persons_[0]);
    try {
      tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kWrite)
          .RenamePerson(persons_[0], "zz_renamed");  // sorts last
    } catch (const std::exception& e) {
      QFAIL(e.what());
    }
    window.PollProject();
    QCOMPARE(view->currentPerson().toStdString(), persons_[1]);
    QVERIFY(view->Vote(VoteValue::kNo));
  }

  // The Studio votes on every attribute of every person while `tessera vote` casts bob's votes
  // in a loop: every vote of both is in the project afterwards.
  void theStudioAndATesseraVoteLoopLoseNoVote() {
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    auto* view = window.annotateView();
    QProcess loop;
    QString script = "set -e; for p in";
    for (const auto& p : persons_) script += " " + QString::fromStdString(p);
    script += "; do for a in";
    for (const auto& a : attributes_) script += " " + QString::fromStdString(a);
    script += QString(
                  "; do '%1' vote --project '%2' --annotator bob --person $p --attribute $a "
                  "--value no > /dev/null; done; done")
                  .arg(TESSERA_CLI, QString::fromStdString(project_.string()));
    loop.start("/bin/sh", {"-c", script});
    QVERIFY(loop.waitForStarted());
    const int total = static_cast<int>(persons_.size() * attributes_.size());
    for (int i = 0; i < total; ++i) {
      QVERIFY2(view->Vote(VoteValue::kYes), qPrintable(view->lastError()));
      QCoreApplication::processEvents();
    }
    QVERIFY(loop.waitForFinished(120000));
    QCOMPARE(loop.exitCode(), 0);
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    int alice = 0, bob = 0;
    for (const auto& v : db.Votes()) {
      if (v.annotator == "alice" && v.value == VoteValue::kYes) ++alice;
      if (v.annotator == "bob" && v.value == VoteValue::kNo) ++bob;
    }
    QCOMPARE(alice, total);
    QCOMPARE(bob, total);
  }

 private:
  std::unique_ptr<QTemporaryDir> dir_;
  std::filesystem::path project_;
  std::vector<std::string> persons_, attributes_;
};

QTEST_MAIN(AnnotateTest)
#include "annotate_test.moc"
