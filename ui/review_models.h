#pragma once

#include <QAbstractTableModel>
#include <vector>

#include "app/jobs/review_job.h"
#include "core/labels/label_table.h"

namespace tessera::ui {

// The tables of the curator's Review view (docs/studio.md, Review). Each is a plain table over
// what the jobs computed; Set replaces everything (a reset), as a refresh reads it all again.

// Agreement per attribute: the annotators, Fleiss' kappa, Krippendorff's alpha, Cohen's kappa
// per pair, the annotation error per annotator where ground truth exists, and the conflicts.
class AgreementModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kAttribute, kAnnotators, kFleiss, kAlpha, kCohen, kError, kConflicts, kColumns };
  using QAbstractTableModel::QAbstractTableModel;
  void Set(std::vector<AttributeLabels> labels, const std::vector<Conflict>& conflicts);
  const std::vector<AttributeLabels>& labels() const { return labels_; }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<AttributeLabels> labels_;
  std::vector<int> conflicts_;  // per attribute
};

// The disagreement queue by vote entropy (ConflictQueue), one row per person and attribute.
class ConflictModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kPerson, kAttribute, kYes, kNo, kUnsure, kEntropy, kLabel, kColumns };
  using QAbstractTableModel::QAbstractTableModel;
  void Set(std::vector<Conflict> conflicts);
  const std::vector<Conflict>& conflicts() const { return conflicts_; }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<Conflict> conflicts_;
};

// A recording's tracks (ReviewTracks): name, person, source, frames, detections, reviews.
class TrackModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kTrack, kPerson, kSource, kFrames, kDetections, kAccepted, kRejected, kColumns };
  using QAbstractTableModel::QAbstractTableModel;
  void Set(std::vector<TrackReview> tracks);
  const std::vector<TrackReview>& tracks() const { return tracks_; }
  int RowOf(const std::string& track) const;  // -1 when there is none

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<TrackReview> tracks_;
};

// One track's detections in frame order: id, frame, score, review.
class DetectionModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kDetection, kFrame, kScore, kReview, kColumns };
  using QAbstractTableModel::QAbstractTableModel;
  void Set(std::vector<TrackDetection> detections);
  const std::vector<TrackDetection>& detections() const { return detections_; }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<TrackDetection> detections_;
};

}  // namespace tessera::ui
