#include "ui/review_view.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QKeyEvent>
#include <QSplitter>
#include <QVBoxLayout>
#include <algorithm>
#include <set>

#include "app/jobs/labels_job.h"
#include "ui/error_text.h"

namespace tessera::ui {
namespace {

QTableView* MakeTable(QAbstractItemModel* model, QWidget* parent,
                      QAbstractItemView::SelectionMode mode) {
  auto* view = new QTableView(parent);
  view->setModel(model);
  view->setSelectionBehavior(QAbstractItemView::SelectRows);
  view->setSelectionMode(mode);
  view->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view->horizontalHeader()->setStretchLastSection(true);
  view->verticalHeader()->hide();
  view->setWordWrap(false);
  return view;
}

void SelectRow(QTableView* view, int row) {
  if (row < 0 || row >= view->model()->rowCount()) return;
  view->setCurrentIndex(view->model()->index(row, 0));
  view->selectRow(row);
}

}  // namespace

ReviewView::ReviewView(const ProjectSession& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      tabs_(new QTabWidget(this)),
      agreement_(this),
      agreement_view_(MakeTable(&agreement_, this, QAbstractItemView::SingleSelection)),
      conflicts_(this),
      conflict_view_(MakeTable(&conflicts_, this, QAbstractItemView::SingleSelection)),
      conflict_help_(new QLabel(this)),
      recordings_(new QComboBox(this)),
      tracks_(this),
      track_view_(MakeTable(&tracks_, this, QAbstractItemView::SingleSelection)),
      detections_(this),
      detection_view_(MakeTable(&detections_, this, QAbstractItemView::ExtendedSelection)) {
  conflict_help_->setText(
      "Y / N decide yes / no over the votes · Backspace withdraws the decision · J / K next / "
      "previous");
  auto* conflict_page = new QWidget(this);
  auto* conflict_layout = new QVBoxLayout(conflict_page);
  conflict_layout->addWidget(conflict_view_);
  conflict_layout->addWidget(conflict_help_);

  auto* tracks_page = new QWidget(this);
  auto* tracks_layout = new QVBoxLayout(tracks_page);
  tracks_layout->addWidget(recordings_);
  auto* split = new QSplitter(Qt::Horizontal, tracks_page);
  split->addWidget(track_view_);
  split->addWidget(detection_view_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  tracks_layout->addWidget(split, 1);
  tracks_layout->addWidget(new QLabel(
      "A / R accept / reject the chosen detections (on the track list: the whole track) · "
      "Backspace clears · P assign to a person · M merge a track in · S split at the chosen "
      "detection · F2 rename",
      tracks_page));

  tabs_->addTab(agreement_view_, "Agreement");
  tabs_->addTab(conflict_page, "Conflicts");
  tabs_->addTab(tracks_page, "Tracks and detections");
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tabs_);
  for (QWidget* w : {static_cast<QWidget*>(conflict_view_), static_cast<QWidget*>(track_view_),
                     static_cast<QWidget*>(detection_view_)})
    w->installEventFilter(this);
  recordings_->setFocusPolicy(Qt::NoFocus);
  connect(recordings_, &QComboBox::currentIndexChanged, this, [this] { RefreshTracks(); });
  connect(track_view_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& now) { ShowTrack(now.row()); });
}

void ReviewView::Refresh() {
  if (!session_.IsOpen()) return;
  try {
    RefreshLabels();
    const int64_t chosen = RecordingId();
    {
      const QSignalBlocker quiet(recordings_);
      recordings_->clear();
      for (const RecordingRow& r : session_.database().Recordings()) {
        recordings_->addItem(QString("%1 · %2").arg(r.id).arg(QString::fromStdString(r.name)),
                             QVariant::fromValue<qlonglong>(r.id));
        if (r.id == chosen) recordings_->setCurrentIndex(recordings_->count() - 1);
      }
    }
    RefreshTracks();
  } catch (const std::exception& e) {
    error_ = ErrorLineOf(e);
    emit message(error_);
  }
}

void ReviewView::RefreshLabels() {
  const int at = std::max(0, conflict_view_->currentIndex().row());
  const std::vector<AttributeLabels> labels = ComputeProjectLabels(session_.database(), {});
  std::vector<Conflict> queue = ConflictQueue(labels);
  agreement_.Set(labels, queue);
  conflicts_.Set(std::move(queue));
  agreement_view_->resizeColumnsToContents();
  conflict_view_->resizeColumnsToContents();
  // The decided conflict leaves the queue: the one after it takes its row.
  SelectRow(conflict_view_, std::min(at, conflicts_.rowCount() - 1));
}

int64_t ReviewView::RecordingId() const {
  return recordings_->currentData().isValid() ? recordings_->currentData().toLongLong() : 0;
}

QString ReviewView::currentTrack() const {
  const QModelIndex at = track_view_->currentIndex();
  return at.isValid() ? at.data(Qt::UserRole).toString() : QString();
}

void ReviewView::RefreshTracks() {
  const std::string track = currentTrack().toStdString();
  const int detection = detection_view_->currentIndex().row();
  if (RecordingId() == 0) {
    tracks_.Set({});
    detections_.Set({});
    return;
  }
  tracks_.Set(ReviewTracks(session_.database(), RecordingId()));
  track_view_->resizeColumnsToContents();
  const int row = tracks_.RowOf(track);
  SelectRow(track_view_, row >= 0 ? row : 0);
  ShowTrack(track_view_->currentIndex().row());
  SelectRow(detection_view_, std::min(detection, detections_.rowCount() - 1));
}

void ReviewView::ShowTrack(int row) {
  if (row < 0 || row >= tracks_.rowCount()) {
    detections_.Set({});
    return;
  }
  detections_.Set(tracks_.tracks()[static_cast<size_t>(row)].detections);
  SelectRow(detection_view_, 0);
}

std::vector<int64_t> ReviewView::ChosenDetections(bool whole_track) const {
  std::vector<int64_t> ids;
  if (whole_track) {
    for (const TrackDetection& d : detections_.detections()) ids.push_back(d.id);
    return ids;
  }
  std::set<int> rows;
  for (const QModelIndex& i : detection_view_->selectionModel()->selectedRows())
    rows.insert(i.row());
  if (rows.empty() && detection_view_->currentIndex().isValid())
    rows.insert(detection_view_->currentIndex().row());
  for (const int r : rows) ids.push_back(detections_.detections()[static_cast<size_t>(r)].id);
  return ids;
}

bool ReviewView::NeedReviewer() {
  if (!reviewer_.isEmpty()) return false;
  error_ = "no reviewer: start the Studio with --annotator NAME to record decisions";
  emit message(error_);
  return true;
}

template <typename F>
bool ReviewView::Edit(F&& edit) {
  try {
    edit(session_.database().path());
    error_.clear();
  } catch (const std::exception& e) {
    error_ = ErrorLineOf(e);
    emit message(error_);
    return false;
  }
  Refresh();
  emit changed();
  return true;
}

bool ReviewView::Adjudicate(std::optional<int> value) {
  const int row = conflict_view_->currentIndex().row();
  if (row < 0 || row >= conflicts_.rowCount() || NeedReviewer()) return false;
  const Conflict c = conflicts_.conflicts()[static_cast<size_t>(row)];
  return Edit([&](const std::filesystem::path& project) {
    AdjudicateLabel(project, c.person, c.attribute, value, reviewer_.toStdString());
  });
}

bool ReviewView::ReviewChosen(std::optional<DetectionReview> review) {
  const std::vector<int64_t> ids = ChosenDetections(track_view_->hasFocus());
  if (ids.empty() || (review && NeedReviewer())) return false;
  return Edit([&](const std::filesystem::path& project) {
    ReviewDetections(project, ids, review, reviewer_.toStdString());
  });
}

bool ReviewView::AssignTrack(const QString& person) {
  return Edit([&](const std::filesystem::path& project) {
    ApplyTrackEdit(project, {TrackEditKind::kAssign, RecordingId(), currentTrack().toStdString(),
                             person.toStdString(), 0});
  });
}

bool ReviewView::MergeIntoTrack(const QString& absorbed) {
  return Edit([&](const std::filesystem::path& project) {
    ApplyTrackEdit(project, {TrackEditKind::kMerge, RecordingId(), currentTrack().toStdString(),
                             absorbed.toStdString(), 0});
  });
}

bool ReviewView::SplitTrackAtChosen() {
  const int row = detection_view_->currentIndex().row();
  if (row < 0 || row >= detections_.rowCount()) return false;
  const long frame = detections_.detections()[static_cast<size_t>(row)].frame_index;
  const std::string track = currentTrack().toStdString();
  return Edit([&](const std::filesystem::path& project) {
    const std::string name = SplitTrackName(session_.database(), RecordingId(), track, frame);
    ApplyTrackEdit(project, {TrackEditKind::kSplit, RecordingId(), track, name, frame});
  });
}

bool ReviewView::RenameTrack(const QString& name) {
  const std::string track = currentTrack().toStdString();
  const bool done = Edit([&](const std::filesystem::path& project) {
    ApplyTrackEdit(project, {TrackEditKind::kRename, RecordingId(), track, name.toStdString(), 0});
  });
  if (done) SelectRow(track_view_, tracks_.RowOf(name.toStdString()));
  return done;
}

void ReviewView::AskPerson() {
  QStringList persons;
  for (const PersonRow& p : session_.database().Persons())
    persons << QString::fromStdString(p.code);
  bool ok = false;
  const QString person = QInputDialog::getItem(
      this, "Assign track", "Person (a new code creates the person):", persons, 0, true, &ok);
  if (ok && !person.isEmpty()) AssignTrack(person);
}

void ReviewView::AskMerge() {
  QStringList others;
  for (const TrackReview& t : tracks_.tracks())
    if (!t.track.name.empty() && QString::fromStdString(t.track.name) != currentTrack())
      others << QString::fromStdString(t.track.name);
  bool ok = false;
  const QString other = QInputDialog::getItem(
      this, "Merge tracks", "Track that joins " + currentTrack() + ":", others, 0, false, &ok);
  if (ok && !other.isEmpty()) MergeIntoTrack(other);
}

void ReviewView::AskRename() {
  bool ok = false;
  const QString name = QInputDialog::getText(this, "Rename track", "New name:", QLineEdit::Normal,
                                             currentTrack(), &ok);
  if (ok && !name.isEmpty() && name != currentTrack()) RenameTrack(name);
}

bool ReviewView::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return QWidget::eventFilter(watched, event);
  const auto* key = static_cast<QKeyEvent*>(event);
  if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
    return QWidget::eventFilter(watched, event);
  if (watched == conflict_view_) {
    const int row = conflict_view_->currentIndex().row();
    switch (key->key()) {
      case Qt::Key_Y:
        Adjudicate(1);
        return true;
      case Qt::Key_N:
        Adjudicate(0);
        return true;
      case Qt::Key_Backspace:
        Adjudicate(std::nullopt);
        return true;
      case Qt::Key_J:
        SelectRow(conflict_view_, row + 1);
        return true;
      case Qt::Key_K:
        SelectRow(conflict_view_, row - 1);
        return true;
      default:
        return QWidget::eventFilter(watched, event);
    }
  }
  switch (key->key()) {
    case Qt::Key_A:
      ReviewChosen(DetectionReview::kAccepted);
      return true;
    case Qt::Key_R:
      ReviewChosen(DetectionReview::kRejected);
      return true;
    case Qt::Key_Backspace:
      ReviewChosen(std::nullopt);
      return true;
    case Qt::Key_P:
      AskPerson();
      return true;
    case Qt::Key_M:
      AskMerge();
      return true;
    case Qt::Key_S:
      SplitTrackAtChosen();
      return true;
    case Qt::Key_F2:
      AskRename();
      return true;
    default:
      return QWidget::eventFilter(watched, event);
  }
}

}  // namespace tessera::ui
