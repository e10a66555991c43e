#pragma once

#include <QAbstractListModel>
#include <QAbstractTableModel>
#include <vector>

#include "app/jobs/annotation.h"

namespace tessera::ui {

// The Annotate view's person queue (AnnotationQueue): one row per person, "code  k/n" with the
// annotator's votes of the n voted attributes and, unless blind, ⚑ and the attributes in conflict
// (a disagreement would tell how the others voted); Qt::UserRole is the person code.
class PersonQueueModel : public QAbstractListModel {
  Q_OBJECT

 public:
  using QAbstractListModel::QAbstractListModel;
  void Set(std::vector<QueueEntry> entries, int attributes);
  void SetBlind(bool blind);
  const std::vector<QueueEntry>& entries() const { return entries_; }
  // The row of `person`, or -1.
  int RowOf(const std::string& person) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;

 private:
  std::vector<QueueEntry> entries_;
  int attributes_ = 0;
  bool blind_ = true;
};

// One person's attributes (PersonVotes), one row each: the attribute, the annotator's vote, and
// unless blind everybody's votes and the label. Blind mode (docs/design.md's annotators) hides the
// last two columns' contents so an annotator is not swayed by the others.
class AttributeVotesModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kAttribute, kMine, kVotes, kLabel, kColumns };
  using QAbstractTableModel::QAbstractTableModel;
  void Set(std::vector<AttributeVotes> votes);
  void SetBlind(bool blind);
  bool blind() const { return blind_; }
  const std::vector<AttributeVotes>& votes() const { return votes_; }

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<AttributeVotes> votes_;
  bool blind_ = true;
};

// A label code's words: "yes", "no", "tie", "too few votes".
QString LabelText(int label);
// "yes", "no", "unsure", or "—" for no vote.
QString VoteText(const std::optional<VoteValue>& value);

}  // namespace tessera::ui
