#include "ui/annotate_view.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QSplitter>
#include <QUndoCommand>
#include <QVBoxLayout>

#include "app/jobs/votes_job.h"
#include "core/util/error.h"
#include "ui/error_text.h"
#include "ui/image_view.h"

namespace tessera::ui {
namespace {

constexpr int kGalleryCrops = 6;
constexpr int kTile = 150;  // gallery icon height, pixels

// A vote already cast; undo casts the vote before it (none: withdraws), redo casts it again. Each
// is one CastVote, so every step is its own transaction and kept in the vote's history.
class VoteCommand : public QUndoCommand {
 public:
  VoteCommand(AnnotateView* view, std::filesystem::path project, VoteEdit edit,
              std::optional<VoteValue> before)
      : view_(view), project_(std::move(project)), edit_(std::move(edit)), before_(before) {
    setText(QString("%1 of %2: %3")
                .arg(QString::fromStdString(edit_.attribute),
                     QString::fromStdString(edit_.person_code), VoteText(edit_.value)));
  }
  void undo() override { Cast(before_); }
  void redo() override {
    if (applied_) {  // pushed after the vote was cast
      applied_ = false;
      return;
    }
    Cast(edit_.value);
  }

 private:
  void Cast(std::optional<VoteValue> value) {
    VoteEdit edit = edit_;
    edit.value = value;
    try {
      CastVote(project_, edit);
    } catch (const std::exception& e) {
      emit view_->message(ErrorLineOf(e));
    }
    view_->Refresh();
    emit view_->voted();
  }

  AnnotateView* view_;
  std::filesystem::path project_;
  VoteEdit edit_;
  std::optional<VoteValue> before_;
  bool applied_ = true;
};

}  // namespace

AnnotateView::AnnotateView(const ProjectSession& session, QUndoStack* undo, QWidget* parent)
    : QWidget(parent),
      session_(session),
      undo_(undo),
      filter_(new QComboBox(this)),
      recording_(new QComboBox(this)),
      queue_model_(this),
      queue_view_(new QListView(this)),
      person_label_(new QLabel(this)),
      gallery_(new QListWidget(this)),
      crop_(new CloudPanel(this)),
      votes_model_(this),
      panel_(new QTableView(this)) {
  filter_->addItems({"All persons", "Not yet voted by me", "In conflict"});
  queue_view_->setModel(&queue_model_);
  queue_view_->setSelectionMode(QAbstractItemView::SingleSelection);
  gallery_->setViewMode(QListView::IconMode);
  gallery_->setIconSize(QSize(kTile, kTile));
  gallery_->setResizeMode(QListView::Adjust);
  gallery_->setFocusPolicy(Qt::NoFocus);
  panel_->setModel(&votes_model_);
  panel_->setSelectionBehavior(QAbstractItemView::SelectRows);
  panel_->setSelectionMode(QAbstractItemView::SingleSelection);
  panel_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  panel_->horizontalHeader()->setStretchLastSection(true);
  panel_->verticalHeader()->hide();
  panel_->installEventFilter(this);
  queue_view_->installEventFilter(this);
  // The votes' keys work with the 3D view in focus.
  if (crop_->view() != nullptr) crop_->view()->installEventFilter(this);
  person_label_->setTextFormat(Qt::PlainText);
  QFont big = person_label_->font();
  big.setPointSizeF(big.pointSizeF() * 1.4);
  big.setBold(true);
  person_label_->setFont(big);

  auto* left = new QWidget(this);
  auto* left_layout = new QVBoxLayout(left);
  left_layout->setContentsMargins(0, 0, 0, 0);
  left_layout->addWidget(filter_);
  left_layout->addWidget(recording_);
  left_layout->addWidget(queue_view_);
  auto* right = new QWidget(this);
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(0, 0, 0, 0);
  right_layout->addWidget(person_label_);
  auto* looks = new QSplitter(this);
  looks->addWidget(gallery_);
  looks->addWidget(crop_);
  looks->setStretchFactor(0, 3);
  looks->setStretchFactor(1, 2);
  right_layout->addWidget(looks, 3);
  right_layout->addWidget(panel_, 2);
  auto* split = new QSplitter(this);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(1, 3);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(split);

  connect(filter_, &QComboBox::currentIndexChanged, this, [this] { Start(); });
  connect(recording_, &QComboBox::currentIndexChanged, this, [this] { Start(); });
  connect(queue_view_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& now) {
            if (now.isValid() && now.data(Qt::UserRole).toString() != currentPerson())
              ShowPerson(now.row(), 0);
          });
  connect(gallery_, &QListWidget::currentRowChanged, this, &AnnotateView::ShowCrop);
}

void AnnotateView::SetAnnotator(const QString& annotator) {
  annotator_ = annotator;
  Refresh();
}

void AnnotateView::SetBlind(bool blind) {
  votes_model_.SetBlind(blind);
  queue_model_.SetBlind(blind);
}

void AnnotateView::FillRecordings() {
  const QVariant chosen = recording_->currentData();
  const QSignalBlocker quiet(recording_);
  recording_->clear();
  recording_->addItem("All recordings");
  for (const RecordingRow& r : session_.database().Recordings())
    recording_->addItem(QString("%1 · %2").arg(r.id).arg(QString::fromStdString(r.name)),
                        QVariant::fromValue<qlonglong>(r.id));
  const int at = chosen.isValid() ? recording_->findData(chosen) : 0;
  recording_->setCurrentIndex(at < 0 ? 0 : at);
}

void AnnotateView::Refresh() {
  if (!session_.IsOpen()) return;
  try {
    Reload();
  } catch (const std::exception& e) {
    // Another writer merged the person away, or the file is busy: the reason in the status bar,
    // and the view as it was (the next poll or key tries again).
    error_ = ErrorLineOf(e);
    emit message(error_);
  }
}

void AnnotateView::Reload() {
  const QString person = currentPerson();
  const int attribute = std::max(0, currentAttribute());
  FillRecordings();
  QueueOptions options;
  options.filter = static_cast<QueueFilter>(filter_->currentIndex());
  options.annotator = annotator_.toStdString();
  if (recording_->currentData().isValid())
    options.recording_id = recording_->currentData().toLongLong();
  const ProjectDatabase& db = session_.database();
  queue_model_.Set(AnnotationQueue(db, options), static_cast<int>(VotedAttributes(db).size()));
  // The person stays current while they exist, even when a vote took them out of the filter.
  int row = queue_model_.RowOf(person.toStdString());
  if (row < 0 && !person.isEmpty()) {
    try {
      votes_model_.Set(PersonVotes(db, person.toStdString(), annotator_.toStdString()));
      panel_->selectRow(attribute);
      return;
    } catch (const InputError&) {
      // Merged or renamed by another writer: on to the queue's first person.
      emit message(person + " is no longer in the project");
      ShowPerson(0, 0);
      return;
    }
  }
  ShowPerson(row < 0 ? 0 : row, attribute);
}

void AnnotateView::Start() {
  if (!session_.IsOpen()) return;
  person_label_->clear();
  votes_model_.Set({});
  Refresh();
  ShowPerson(0, 0);
  panel_->setFocus();
}

void AnnotateView::ShowPerson(int row, int attribute) {
  if (row < 0 || row >= queue_model_.rowCount()) {
    person_label_->setText(queue_model_.rowCount() == 0 ? "No person in this queue" : "");
    votes_model_.Set({});
    gallery_->clear();
    gallery_person_.clear();
    crop_->SetFrame(std::nullopt, {}, true, "no person");
    return;
  }
  const std::string person = queue_model_.entries()[static_cast<size_t>(row)].person;
  {
    const QSignalBlocker quiet(queue_view_->selectionModel());
    queue_view_->setCurrentIndex(queue_model_.index(row));
  }
  person_label_->setText(QString::fromStdString(person));
  try {
    votes_model_.Set(PersonVotes(session_.database(), person, annotator_.toStdString()));
  } catch (const std::exception& e) {
    error_ = ErrorLineOf(e);
    emit message(error_);
    votes_model_.Set({});
    return;
  }
  panel_->selectRow(std::clamp(attribute, 0, std::max(0, votes_model_.rowCount() - 1)));
  if (person != gallery_person_) LoadGallery();
}

void AnnotateView::LoadGallery() {
  const QSignalBlocker quiet(gallery_);
  gallery_->clear();
  gallery_person_ = currentPerson().toStdString();
  if (gallery_person_.empty()) return;
  try {
    for (const PersonCrop& crop :
         PersonGallery(session_.database(), gallery_person_, kGalleryCrops)) {
      const QPixmap tile = QPixmap::fromImage(ToQImage(crop.image))
                               .scaled(kTile, kTile, Qt::KeepAspectRatio, Qt::SmoothTransformation);
      auto* item = new QListWidgetItem(
          QIcon(tile), QString("rec %1 · frame %2").arg(crop.recording_id).arg(crop.frame_index));
      item->setData(Qt::UserRole, QVariant::fromValue<qlonglong>(crop.recording_id));
      item->setData(Qt::UserRole + 1, QVariant::fromValue<qlonglong>(crop.frame_index));
      gallery_->addItem(item);
    }
  } catch (const std::exception& e) {
    emit message(ErrorLineOf(e));  // a recording moved away: the votes still work
  }
  gallery_->setCurrentRow(0);
  ShowCrop(gallery_->currentRow());
}

void AnnotateView::ShowCrop(int gallery_item) {
  const QListWidgetItem* item = gallery_->item(gallery_item);
  if (item == nullptr) {
    crop_->SetFrame(std::nullopt, {}, true, "no crop of this person");
    return;
  }
  try {
    const auto cloud = PersonCropCloud(session_.database(), item->data(Qt::UserRole).toLongLong(),
                                       item->data(Qt::UserRole + 1).toLongLong(), gallery_person_);
    crop_->SetFrame(cloud, {}, true, "this frame's recording has no sensor pose: no cloud");
  } catch (const std::exception& e) {
    crop_->SetFrame(std::nullopt, {}, true, ErrorLineOf(e));
  }
}

QString AnnotateView::currentPerson() const {
  return votes_model_.rowCount() == 0 ? QString() : person_label_->text();
}

int AnnotateView::currentAttribute() const {
  if (votes_model_.rowCount() == 0) return -1;
  const QModelIndex at = panel_->currentIndex();
  return at.isValid() ? at.row() : 0;
}

bool AnnotateView::Vote(std::optional<VoteValue> value) {
  const int attribute = currentAttribute();
  if (attribute < 0 || annotator_.isEmpty()) {
    error_ = annotator_.isEmpty() ? "no annotator: start the Studio with --annotator NAME"
                                  : "no person to vote on";
    emit message(error_);
    return false;
  }
  const AttributeVotes& row = votes_model_.votes()[static_cast<size_t>(attribute)];
  VoteEdit edit{annotator_.toStdString(), currentPerson().toStdString(), row.attribute.name, value};
  const std::optional<VoteValue> before = row.mine;
  try {
    CastVote(session_.database().path(), edit);
  } catch (const std::exception& e) {
    error_ = ErrorLineOf(e);
    emit message(error_);
    return false;
  }
  error_.clear();
  undo_->push(new VoteCommand(this, session_.database().path(), edit, before));
  const int person_row = queue_model_.RowOf(edit.person_code);
  Refresh();
  if (attribute + 1 < votes_model_.rowCount()) {
    panel_->selectRow(attribute + 1);
  } else {
    // After the last attribute, the next person of the queue as it was (a filter may have taken
    // this one out: then the person now at its row is the next).
    const int now = queue_model_.RowOf(edit.person_code);
    ShowPerson(now >= 0 ? now + 1 : person_row, 0);
  }
  emit voted();
  return true;
}

void AnnotateView::NextPerson() {
  const int row = queue_model_.RowOf(currentPerson().toStdString());
  if (row + 1 < queue_model_.rowCount()) ShowPerson(row + 1, 0);
}

void AnnotateView::PreviousPerson() {
  const int row = queue_model_.RowOf(currentPerson().toStdString());
  if (row > 0) ShowPerson(row - 1, 0);
}

bool AnnotateView::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return QWidget::eventFilter(watched, event);
  const auto* key = static_cast<QKeyEvent*>(event);
  if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
    return QWidget::eventFilter(watched, event);
  switch (key->key()) {
    case Qt::Key_Y:
      Vote(VoteValue::kYes);
      return true;
    case Qt::Key_N:
      Vote(VoteValue::kNo);
      return true;
    case Qt::Key_U:
      Vote(VoteValue::kUnsure);
      return true;
    case Qt::Key_Backspace:
      Vote(std::nullopt);
      return true;
    case Qt::Key_J:
    case Qt::Key_PageDown:
      NextPerson();
      return true;
    case Qt::Key_K:
    case Qt::Key_PageUp:
      PreviousPerson();
      return true;
    default:
      return QWidget::eventFilter(watched, event);
  }
}

}  // namespace tessera::ui
