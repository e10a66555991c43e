#include "ui/annotation_models.h"

namespace tessera::ui {

QString LabelText(int label) {
  switch (label) {
    case 1:
      return "yes";
    case 0:
      return "no";
    case -2:
      return "tie";
    default:
      return "too few votes";
  }
}

QString VoteText(const std::optional<VoteValue>& value) {
  return value ? QString(ToString(*value)) : QString("—");
}

void PersonQueueModel::Set(std::vector<QueueEntry> entries, int attributes) {
  beginResetModel();
  entries_ = std::move(entries);
  attributes_ = attributes;
  endResetModel();
}

void PersonQueueModel::SetBlind(bool blind) {
  if (blind == blind_) return;
  blind_ = blind;
  if (!entries_.empty()) emit dataChanged(index(0), index(rowCount() - 1));
}

int PersonQueueModel::RowOf(const std::string& person) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].person == person) return static_cast<int>(i);
  return -1;
}

int PersonQueueModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(entries_.size());
}

QVariant PersonQueueModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const QueueEntry& e = entries_[static_cast<size_t>(index.row())];
  if (role == Qt::DisplayRole) {
    return QString("%1   %2/%3%4")
        .arg(QString::fromStdString(e.person))
        .arg(e.my_votes)
        .arg(attributes_)
        .arg(e.conflicts > 0 && !blind_ ? QString("   ⚑ %1").arg(e.conflicts) : QString());
  }
  if (role == Qt::UserRole) return QString::fromStdString(e.person);
  return {};
}

void AttributeVotesModel::Set(std::vector<AttributeVotes> votes) {
  beginResetModel();
  votes_ = std::move(votes);
  endResetModel();
}

void AttributeVotesModel::SetBlind(bool blind) {
  if (blind == blind_) return;
  blind_ = blind;
  if (!votes_.empty()) emit dataChanged(index(0, kVotes), index(rowCount() - 1, kLabel));
}

int AttributeVotesModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(votes_.size());
}

int AttributeVotesModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumns;
}

QVariant AttributeVotesModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const AttributeVotes& a = votes_[static_cast<size_t>(index.row())];
  if (role == Qt::ToolTipRole && index.column() == kAttribute)
    return QString::fromStdString(a.attribute.description);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case kAttribute:
      return QString::fromStdString(a.attribute.name);
    case kMine:
      return VoteText(a.mine);
    case kVotes:
      if (blind_) return QString("hidden");
      return QString("%1 yes · %2 no · %3 unsure").arg(a.all.yes).arg(a.all.no).arg(a.all.unsure);
    case kLabel:
      if (blind_) return QString("hidden");
      return LabelText(a.label) + (a.conflict ? QString(" (conflict)") : QString());
    default:
      return {};
  }
}

QVariant AttributeVotesModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kAttribute:
      return QString("attribute");
    case kMine:
      return QString("my vote");
    case kVotes:
      return QString("all votes");
    case kLabel:
      return QString("label");
    default:
      return {};
  }
}

}  // namespace tessera::ui
