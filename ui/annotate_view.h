#pragma once

#include <QComboBox>
#include <QLabel>
#include <QListView>
#include <QListWidget>
#include <QTableView>
#include <QUndoStack>
#include <QWidget>

#include "ui/annotation_models.h"
#include "ui/cloud_panel.h"
#include "ui/project_session.h"

namespace tessera::ui {

// The annotator's view (docs/studio.md, Annotate): the person queue, the current person's gallery
// and the attribute panel, keyboard first. Every vote is CastVote (the code of `tessera vote`),
// one transaction, pushed on `undo` so Ctrl+Z restores the vote before.
class AnnotateView : public QWidget {
  Q_OBJECT

 public:
  AnnotateView(const ProjectSession& session, QUndoStack* undo, QWidget* parent = nullptr);

  void SetAnnotator(const QString& annotator);
  const QString& annotator() const { return annotator_; }
  void SetBlind(bool blind);
  // Re-reads the queue and the current person from the project, keeping the person and the
  // attribute where they still exist (after a vote, an undo, or another writer's commit).
  void Refresh();
  // Shows the queue's first person with the first attribute current, the focus on the panel.
  void Start();

  // Casts `value` (empty: withdraw) for the current person and attribute; then the next attribute
  // is current, after the last one the next person's first. False (and the CLI's line in
  // lastError()) when the project refused it.
  bool Vote(std::optional<VoteValue> value);
  void NextPerson();
  void PreviousPerson();

  QString currentPerson() const;
  int currentAttribute() const;  // row in the panel, -1 without a person
  const QString& lastError() const { return error_; }
  QTableView* panel() const { return panel_; }
  QListView* queue() const { return queue_view_; }
  QListWidget* gallery() const { return gallery_; }
  // The 3D view of one crop of the current person: the gallery's chosen one, the first at first.
  CloudPanel* crop() const { return crop_; }
  QComboBox* filter() const { return filter_; }
  QComboBox* recording() const { return recording_; }
  const PersonQueueModel& queueModel() const { return queue_model_; }
  const AttributeVotesModel& votesModel() const { return votes_model_; }

 signals:
  void voted();  // after a vote, an undo or a redo: the project has changed
  void message(const QString& text);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Reload();  // Refresh's work; throws what the project throws
  void ShowPerson(int row, int attribute);
  void LoadGallery();
  void ShowCrop(int gallery_item);
  void FillRecordings();

  const ProjectSession& session_;
  QUndoStack* undo_;
  QString annotator_;
  QString error_;
  QComboBox* filter_;
  QComboBox* recording_;
  PersonQueueModel queue_model_;
  QListView* queue_view_;
  QLabel* person_label_;
  QListWidget* gallery_;
  CloudPanel* crop_;
  AttributeVotesModel votes_model_;
  QTableView* panel_;
  std::string gallery_person_;  // whose crops the gallery holds
};

}  // namespace tessera::ui
