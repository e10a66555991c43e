#include "ui/review_models.h"

#include <QStringList>

#include "ui/annotation_models.h"

namespace tessera::ui {
namespace {

QString Figure(const std::optional<double>& value, int n) {
  return value ? QString("%1 (n = %2)").arg(*value, 0, 'f', 2).arg(n) : QString("—");
}

QString Text(const std::string& s) { return QString::fromStdString(s); }

template <typename Row>
int Rows(const QModelIndex& parent, const std::vector<Row>& rows) {
  return parent.isValid() ? 0 : static_cast<int>(rows.size());
}

QVariant Header(int section, Qt::Orientation orientation, int role,
                std::initializer_list<const char*> names) {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  if (section < 0 || static_cast<size_t>(section) >= names.size()) return {};
  return QString(*(names.begin() + section));
}

}  // namespace

void AgreementModel::Set(std::vector<AttributeLabels> labels,
                         const std::vector<Conflict>& conflicts) {
  beginResetModel();
  labels_ = std::move(labels);
  conflicts_.assign(labels_.size(), 0);
  for (const Conflict& c : conflicts)
    for (size_t k = 0; k < labels_.size(); ++k)
      if (labels_[k].attribute == c.attribute) ++conflicts_[k];
  endResetModel();
}

int AgreementModel::rowCount(const QModelIndex& parent) const { return Rows(parent, labels_); }

int AgreementModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumns;
}

QVariant AgreementModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || role != Qt::DisplayRole) return {};
  const auto row = static_cast<size_t>(index.row());
  const AttributeLabels& l = labels_[row];
  const AttributeAgreement& a = l.agreement;
  switch (index.column()) {
    case kAttribute:
      return Text(l.attribute);
    case kAnnotators:
      return static_cast<int>(a.annotators.size());
    case kFleiss:
      return Figure(a.fleiss_kappa, a.fleiss_persons);
    case kAlpha:
      return Figure(a.krippendorff_alpha, a.alpha_votes);
    case kCohen: {
      QStringList pairs;
      for (const PairKappa& p : a.cohen_kappa) {
        pairs << QString("%1–%2 %3")
                     .arg(Text(p.annotator_a), Text(p.annotator_b),
                          p.kappa ? QString::number(*p.kappa, 'f', 2) : QString("—"));
      }
      return pairs.isEmpty() ? QString("—") : pairs.join(" · ");
    }
    case kError: {
      if (l.errors.empty()) return QString("no ground truth");
      QStringList errors;
      for (const AnnotationError& e : l.errors)
        errors << QString("%1 %2%").arg(Text(e.annotator)).arg(100.0 * e.Rate(), 0, 'f', 1);
      return errors.join(" · ");
    }
    case kConflicts:
      return conflicts_[row];
    default:
      return {};
  }
}

QVariant AgreementModel::headerData(int section, Qt::Orientation orientation, int role) const {
  return Header(section, orientation, role,
                {"attribute", "annotators", "Fleiss κ", "Krippendorff α", "Cohen κ per pair",
                 "annotation error", "conflicts"});
}

void ConflictModel::Set(std::vector<Conflict> conflicts) {
  beginResetModel();
  conflicts_ = std::move(conflicts);
  endResetModel();
}

int ConflictModel::rowCount(const QModelIndex& parent) const { return Rows(parent, conflicts_); }

int ConflictModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumns;
}

QVariant ConflictModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || role != Qt::DisplayRole) return {};
  const Conflict& c = conflicts_[static_cast<size_t>(index.row())];
  switch (index.column()) {
    case kPerson:
      return Text(c.person);
    case kAttribute:
      return Text(c.attribute);
    case kYes:
      return c.counts.yes;
    case kNo:
      return c.counts.no;
    case kUnsure:
      return c.counts.unsure;
    case kEntropy:
      return QString::number(c.entropy, 'f', 3);
    case kLabel:
      return LabelText(c.label);
    default:
      return {};
  }
}

QVariant ConflictModel::headerData(int section, Qt::Orientation orientation, int role) const {
  return Header(section, orientation, role,
                {"person", "attribute", "yes", "no", "unsure", "entropy (bits)", "label"});
}

void TrackModel::Set(std::vector<TrackReview> tracks) {
  beginResetModel();
  tracks_ = std::move(tracks);
  endResetModel();
}

int TrackModel::RowOf(const std::string& track) const {
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (tracks_[i].track.name == track) return static_cast<int>(i);
  return -1;
}

int TrackModel::rowCount(const QModelIndex& parent) const { return Rows(parent, tracks_); }

int TrackModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumns;
}

QVariant TrackModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const TrackReview& t = tracks_[static_cast<size_t>(index.row())];
  if (role == Qt::UserRole) return Text(t.track.name);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case kTrack:
      return t.track.name.empty() ? QString("(no track)") : Text(t.track.name);
    case kPerson:
      return t.track.person_code.empty() ? QString("—") : Text(t.track.person_code);
    case kSource:
      return QString(ToString(t.track.source));
    case kFrames:
      return QString("%1–%2").arg(t.FirstFrame()).arg(t.LastFrame());
    case kDetections:
      return static_cast<int>(t.detections.size());
    case kAccepted:
      return static_cast<qlonglong>(t.accepted);
    case kRejected:
      return static_cast<qlonglong>(t.rejected);
    default:
      return {};
  }
}

QVariant TrackModel::headerData(int section, Qt::Orientation orientation, int role) const {
  return Header(section, orientation, role,
                {"track", "person", "source", "frames", "detections", "accepted", "rejected"});
}

void DetectionModel::Set(std::vector<TrackDetection> detections) {
  beginResetModel();
  detections_ = std::move(detections);
  endResetModel();
}

int DetectionModel::rowCount(const QModelIndex& parent) const { return Rows(parent, detections_); }

int DetectionModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumns;
}

QVariant DetectionModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const TrackDetection& d = detections_[static_cast<size_t>(index.row())];
  if (role == Qt::UserRole) return static_cast<qlonglong>(d.id);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case kDetection:
      return static_cast<qlonglong>(d.id);
    case kFrame:
      return static_cast<qlonglong>(d.frame_index);
    case kScore:
      return d.score ? QString::number(*d.score, 'f', 3) : QString("—");
    case kReview:
      return d.review ? QString(ToString(*d.review)) : QString("—");
    default:
      return {};
  }
}

QVariant DetectionModel::headerData(int section, Qt::Orientation orientation, int role) const {
  return Header(section, orientation, role, {"detection", "frame", "score", "review"});
}

}  // namespace tessera::ui
