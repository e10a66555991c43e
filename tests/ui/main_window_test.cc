// Opening projects in the Studio (issue 14, docs/studio.md): the start page without a project,
// the title with one, the CLI's line for a missing, damaged or newer file, recent projects.
#include "ui/main_window.h"

#include <sqlite3.h>

#include <QListWidget>
#include <QMenuBar>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>

namespace {

std::string Bytes(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void SetUserVersion(const QString& path, int version) {
  sqlite3* db = nullptr;
  QCOMPARE(sqlite3_open(path.toUtf8().constData(), &db), SQLITE_OK);
  const std::string sql = "PRAGMA user_version = " + std::to_string(version);
  QCOMPARE(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // QSettings in a test location
    QCoreApplication::setOrganizationName("TesseraTest");
    QCoreApplication::setApplicationName("main_window_test");
  }
  void init() { QSettings().clear(); }

  void startsOnTheStartPageWithoutAProject() {
    tessera::ui::MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QCOMPARE(window.windowTitle(), QString("Tessera Studio"));
    QVERIFY(window.startPage()->isVisible());
    QVERIFY(!window.menuBar()->actions().isEmpty());
  }

  void opensAProjectAndNamesItInTheTitle() {
    QTemporaryDir dir;
    const QString path = dir.filePath("lab.db");
    tessera::ProjectDatabase::Create(path.toStdString());
    tessera::ui::MainWindow window("alice");
    QVERIFY(window.OpenProject(path));
    QCOMPARE(window.windowTitle(), QString("Tessera Studio — lab.db"));
    QVERIFY(window.SummaryText().contains("recordings"));
    QVERIFY(!window.startPage()->isVisibleTo(&window));
    window.CloseProject();
    QCOMPARE(window.windowTitle(), QString("Tessera Studio"));
  }

  void createsANewProjectLikeInit() {
    QTemporaryDir dir;
    const QString path = dir.filePath("new.db");
    tessera::ui::MainWindow window;
    QVERIFY(window.CreateProject(path));
    QCOMPARE(window.windowTitle(), QString("Tessera Studio — new.db"));
    QVERIFY(!window.CreateProject(path));  // exists: refused, as `tessera init` refuses it
    QVERIFY(window.startPage()->ErrorText().contains(path));
  }

  void refusesMissingDamagedAndNewerFilesWithTheCliLine() {
    QTemporaryDir dir;
    tessera::ui::MainWindow window;
    const QString missing = dir.filePath("missing.db");
    QVERIFY(!window.OpenProject(missing));
    QCOMPARE(window.startPage()->ErrorText(),
             missing + ": no such project file (create one with `tessera init`)");
    QVERIFY(!QFile::exists(missing));

    const QString damaged = dir.filePath("damaged.db");
    {
      QFile f(damaged);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("this is not a database, only some text that is long enough to look like one");
    }
    const std::string before = Bytes(damaged);
    QVERIFY(!window.OpenProject(damaged));
    QVERIFY(window.startPage()->ErrorText().startsWith(damaged + ": "));
    QCOMPARE(Bytes(damaged), before);

    const QString newer = dir.filePath("newer.db");
    tessera::ProjectDatabase::Create(newer.toStdString());
    SetUserVersion(newer, 999);
    QVERIFY(!window.OpenProject(newer));
    QVERIFY(window.startPage()->ErrorText().startsWith(newer + ": "));
    QVERIFY(window.startPage()->ErrorText().contains("999"));
    QCOMPARE(window.windowTitle(), QString("Tessera Studio"));
  }

  void remembersRecentProjectsNewestFirst() {
    QTemporaryDir dir;
    const QString a = dir.filePath("a.db"), b = dir.filePath("b.db");
    tessera::ProjectDatabase::Create(a.toStdString());
    tessera::ProjectDatabase::Create(b.toStdString());
    {
      tessera::ui::MainWindow window;
      QVERIFY(window.OpenProject(a));
      QVERIFY(window.OpenProject(b));
      QVERIFY(window.OpenProject(a));
    }
    QCOMPARE(tessera::ui::MainWindow::RecentProjects(), (QStringList{a, b}));
    // A new window lists them, and Enter on the first opens it.
    tessera::ui::MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QListWidget* recent = window.startPage()->recentList();
    QCOMPARE(recent->count(), 2);
    recent->setFocus();
    QTest::keyClick(recent, Qt::Key_Return);
    QCOMPARE(window.windowTitle(), QString("Tessera Studio — a.db"));
  }
};

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
