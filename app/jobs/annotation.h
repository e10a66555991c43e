#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/labels/label_table.h"
#include "io/db/project_database.h"

namespace tessera {

// What the Studio's Annotate view shows (docs/studio.md): the queue of persons, one person's
// votes per attribute, and the crops of their gallery. Votes are cast with CastVote
// (app/jobs/votes_job.h), the code of `tessera vote`.

// The attributes annotators vote on, in the order of `tessera attributes list`: all of the
// project's but the control attribute, whose label is a coin flip (docs/design.md, Attributes).
std::vector<AttributeRow> VotedAttributes(const ProjectDatabase& db);

enum class QueueFilter { kAll, kNotVotedByMe, kInConflict };

struct QueueOptions {
  QueueFilter filter = QueueFilter::kAll;
  std::string annotator;                // "me" of kNotVotedByMe
  std::optional<int64_t> recording_id;  // only the persons seen in this recording
};

struct QueueEntry {
  std::string person;
  int my_votes = 0;   // of the voted attributes
  int conflicts = 0;  // voted attributes whose yes and no votes disagree, undecided
};

// The persons in code order. kNotVotedByMe keeps those the annotator has not voted on for every
// voted attribute; kInConflict those with an undecided disagreement (yes and no votes, no
// adjudication: the entries of ConflictQueue that are not merely short of votes).
std::vector<QueueEntry> AnnotationQueue(const ProjectDatabase& db, const QueueOptions& options);

struct AttributeVotes {
  AttributeRow attribute;
  std::optional<VoteValue> mine;  // the annotator's current vote
  VoteCounts all;                 // everybody's, the annotator's included
  int label = -1;                 // PersonLabel::label: 1, 0, -1 too few votes, -2 tie
  bool conflict = false;
};

// One person's votes on the voted attributes (VotedAttributes order). InputError for an unknown
// person.
std::vector<AttributeVotes> PersonVotes(const ProjectDatabase& db, const std::string& person,
                                        const std::string& annotator);

struct PersonCrop {
  int64_t recording_id = 0;
  long frame_index = 0;
  cv::Mat image;  // CV_8UC3 RGB: the detection's box of the frame, or the drawn crop cloud
};

// Up to `max_crops` views of a person, spread over their recordings and, within each, over the
// frames (the first and last frames they are seen in among them). Recordings of pre-segmented
// crops (SRL) give the crop's cloud seen from the sensor's side.
std::vector<PersonCrop> PersonGallery(const ProjectDatabase& db, const std::string& person,
                                      int max_crops);

}  // namespace tessera
