#include "ui/start_page.h"

#include <QHBoxLayout>
#include <QVBoxLayout>

namespace tessera::ui {

StartPage::StartPage(QWidget* parent)
    : QWidget(parent), recent_(new QListWidget(this)), error_(new QLabel(this)) {
  error_->setTextFormat(Qt::PlainText);  // the error line names the user's file
  auto* title = new QLabel("<h2>Tessera Studio</h2>", this);
  auto* create = new QPushButton("&New project…", this);
  auto* open = new QPushButton("&Open project…", this);
  connect(create, &QPushButton::clicked, this, &StartPage::newRequested);
  connect(open, &QPushButton::clicked, this, &StartPage::openRequested);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(create);
  buttons->addWidget(open);
  buttons->addStretch();
  recent_->setObjectName("recentProjects");
  connect(recent_, &QListWidget::itemActivated, this,
          [this](QListWidgetItem* item) { emit recentChosen(item->text()); });
  error_->setObjectName("openError");
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #b00020");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title);
  layout->addLayout(buttons);
  layout->addWidget(new QLabel("Recent projects:", this));
  layout->addWidget(recent_, 1);
  layout->addWidget(error_);
}

void StartPage::SetRecent(const QStringList& paths) {
  recent_->clear();
  recent_->addItems(paths);
  if (recent_->count() > 0) recent_->setCurrentRow(0);
}

void StartPage::ShowError(const QString& line) { error_->setText(line); }

}  // namespace tessera::ui
