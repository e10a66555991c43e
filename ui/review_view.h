#pragma once

#include <QComboBox>
#include <QLabel>
#include <QTabWidget>
#include <QTableView>
#include <QWidget>

#include "ui/project_session.h"
#include "ui/review_models.h"

namespace tessera::ui {

// The curator's Review view (docs/studio.md, Review): agreement per attribute, the conflict
// queue by entropy with keyboard adjudication, and a recording's tracks and detections, to
// accept or reject detections and to assign, merge, split and rename tracks. Every change goes
// through app/jobs (review_job.h), each one transaction of its own, as the CLI's commands do.
//
// Conflicts: Y / N decide yes / no, Backspace withdraws the decision, J / K next / previous.
// Tracks and detections: A / R accept / reject the chosen detections (on the track list: all of
// the track's), Backspace clears their review, P assigns the track to a person, M merges another
// track into it, S splits it at the chosen detection's frame, F2 renames it.
class ReviewView : public QWidget {
  Q_OBJECT

 public:
  ReviewView(const ProjectSession& session, QWidget* parent = nullptr);

  // The name decisions are recorded under (the Studio's --annotator); without one nothing is
  // changed and the message says so.
  void SetReviewer(const QString& reviewer) { reviewer_ = reviewer; }
  // Reads everything again, keeping the chosen conflict, recording, track and detection.
  void Refresh();

  // What the keys do, for scripts and tests: each returns whether the project changed.
  bool Adjudicate(std::optional<int> value);  // the current conflict
  bool ReviewChosen(std::optional<DetectionReview> review);
  bool AssignTrack(const QString& person);
  bool MergeIntoTrack(const QString& absorbed);
  bool SplitTrackAtChosen();
  bool RenameTrack(const QString& name);

  QTabWidget* tabs() const { return tabs_; }
  QTableView* agreementTable() const { return agreement_view_; }
  QTableView* conflictTable() const { return conflict_view_; }
  QTableView* trackTable() const { return track_view_; }
  QTableView* detectionTable() const { return detection_view_; }
  QComboBox* recordings() const { return recordings_; }
  const AgreementModel& agreementModel() const { return agreement_; }
  const ConflictModel& conflictModel() const { return conflicts_; }
  const TrackModel& trackModel() const { return tracks_; }
  const DetectionModel& detectionModel() const { return detections_; }
  QString currentTrack() const;
  const QString& lastError() const { return error_; }

 signals:
  void message(const QString& text);
  void changed();  // the view wrote to the project

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void RefreshLabels();
  void RefreshTracks();
  void ShowTrack(int row);
  int64_t RecordingId() const;
  std::vector<int64_t> ChosenDetections(bool whole_track) const;
  bool NeedReviewer();
  // Runs one edit of the project; a refusal is the CLI's one line in the message.
  template <typename F>
  bool Edit(F&& edit);
  void AskPerson();
  void AskMerge();
  void AskRename();

  const ProjectSession& session_;
  QString reviewer_;
  QTabWidget* tabs_;
  AgreementModel agreement_;
  QTableView* agreement_view_;
  ConflictModel conflicts_;
  QTableView* conflict_view_;
  QLabel* conflict_help_;
  QComboBox* recordings_;
  TrackModel tracks_;
  QTableView* track_view_;
  DetectionModel detections_;
  QTableView* detection_view_;
  QString error_;
};

}  // namespace tessera::ui
