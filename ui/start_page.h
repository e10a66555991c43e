#pragma once

#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QStringList>
#include <QWidget>

namespace tessera::ui {

// What the Studio shows without a project: New, Open and the recent projects (Enter or a double
// click opens one), and the last refusal in the CLI's words.
class StartPage : public QWidget {
  Q_OBJECT

 public:
  explicit StartPage(QWidget* parent = nullptr);
  void SetRecent(const QStringList& paths);
  void ShowError(const QString& line);
  QString ErrorText() const { return error_->text(); }
  QListWidget* recentList() const { return recent_; }

 signals:
  void newRequested();
  void openRequested();
  void recentChosen(const QString& path);

 private:
  QListWidget* recent_;
  QLabel* error_;
};

}  // namespace tessera::ui
