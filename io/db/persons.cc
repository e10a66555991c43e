// ProjectDatabase: persons, subjects and tracks (assigning, renaming, merging).
#include <algorithm>
#include <cctype>

#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

int64_t PersonIdOrThrow(sqlite3* db, const std::filesystem::path& project,
                        const std::string& code) {
  const auto id = db::FindPersonId(db, code);
  if (!id) throw InputError(project, "there is no person '" + code + "' in the project");
  return *id;
}

std::optional<int64_t> FindSubjectId(sqlite3* db, const std::string& code) {
  sqlite::Statement find(db, "SELECT id FROM subjects WHERE code = ?1");
  find.Bind(1, code);
  if (!find.Step()) return std::nullopt;
  return find.Int(0);
}

int64_t SubjectFor(sqlite3* db, const std::string& code, const std::string& dataset) {
  if (const auto id = FindSubjectId(db, code)) return *id;
  sqlite::Statement insert(db, "INSERT INTO subjects (code, dataset) VALUES (?1, ?2)");
  insert.Bind(1, code).Bind(2, dataset).Run();
  return sqlite::LastInsertId(db);
}

// Removes subjects no person belongs to any more (after a move or a merge).
void RemoveEmptySubjects(sqlite3* db) {
  sqlite::Exec(db, R"sql(
    DELETE FROM subjects WHERE NOT EXISTS (SELECT 1 FROM persons p WHERE p.subject_id = subjects.id))sql");
}

// The first row where the two persons disagree, as a message; empty when they agree everywhere.
// Each query yields (what, kept's value, absorbed's value) for one clash.
std::string FirstDisagreement(sqlite3* db, int64_t kept, int64_t absorbed,
                              const std::string& kept_code, const std::string& absorbed_code) {
  static constexpr const char* kQueries[] = {
      R"sql(
      SELECT 'annotator ''' || n.name || ''' voted ' || t.name, k.value, a.value
      FROM votes k JOIN votes a ON a.attribute_id = k.attribute_id AND a.annotator_id = k.annotator_id
      JOIN attributes t ON t.id = k.attribute_id JOIN annotators n ON n.id = k.annotator_id
      WHERE k.person_id = ?1 AND a.person_id = ?2 AND k.value <> a.value
      ORDER BY t.id, n.name LIMIT 1)sql",
      R"sql(
      SELECT 'the adjudication of ' || t.name || ' is', k.value, a.value
      FROM adjudications k JOIN adjudications a ON a.attribute_id = k.attribute_id
      JOIN attributes t ON t.id = k.attribute_id
      WHERE k.person_id = ?1 AND a.person_id = ?2 AND k.value <> a.value
      ORDER BY t.id LIMIT 1)sql",
      R"sql(
      SELECT 'the reference label ' || t.name || ' of ' || k.source || ' is', k.value, a.value
      FROM reference_labels k JOIN reference_labels a
        ON a.attribute_id = k.attribute_id AND a.source = k.source
      JOIN attributes t ON t.id = k.attribute_id
      WHERE k.person_id = ?1 AND a.person_id = ?2 AND k.value <> a.value
      ORDER BY t.id, k.source LIMIT 1)sql",
      R"sql(
      SELECT 'the true attribute ' || t.name || ' is', k.value, a.value
      FROM ground_truth_attributes k JOIN ground_truth_attributes a ON a.attribute_id = k.attribute_id
      JOIN attributes t ON t.id = k.attribute_id
      WHERE k.person_id = ?1 AND a.person_id = ?2 AND k.value <> a.value
      ORDER BY t.id LIMIT 1)sql",
  };
  for (const char* sql : kQueries) {
    sqlite::Statement clash(db, sql);
    clash.Bind(1, kept).Bind(2, absorbed);
    if (clash.Step()) {
      return clash.Text(0) + " " + clash.Text(1) + " for '" + kept_code + "' but " + clash.Text(2) +
             " for '" + absorbed_code + "'";
    }
  }
  return {};
}

// Moves the absorbed person's rows to the kept one. Called after FirstDisagreement found none, so
// a row that exists for both is identical and the absorbed copy is dropped.
void MoveRows(sqlite3* db, int64_t kept, int64_t absorbed) {
  static constexpr const char* kMoves[] = {
      "UPDATE tracks SET person_id = ?1 WHERE person_id = ?2",
      "UPDATE detections SET person_id = ?1 WHERE person_id = ?2",
      "UPDATE predictions SET person_id = ?1 WHERE person_id = ?2",
      // votes_keep_owner forbids moving a vote: it is withdrawn from the absorbed person and cast
      // for the kept one (value and time kept), and vote_history records both.
      R"sql(
      INSERT INTO votes (person_id, attribute_id, annotator_id, value, updated_at)
        SELECT ?1, a.attribute_id, a.annotator_id, a.value, a.updated_at FROM votes a
        WHERE a.person_id = ?2 AND NOT EXISTS (
          SELECT 1 FROM votes k WHERE k.person_id = ?1 AND k.attribute_id = a.attribute_id
                                  AND k.annotator_id = a.annotator_id)
        ORDER BY a.id)sql",
      "DELETE FROM votes WHERE person_id = ?2",
      R"sql(
      UPDATE adjudications SET person_id = ?1 WHERE person_id = ?2 AND attribute_id NOT IN (
        SELECT attribute_id FROM adjudications WHERE person_id = ?1))sql",
      "DELETE FROM adjudications WHERE person_id = ?2",
      R"sql(
      UPDATE reference_labels SET person_id = ?1 WHERE person_id = ?2 AND NOT EXISTS (
        SELECT 1 FROM reference_labels k WHERE k.person_id = ?1
          AND k.attribute_id = reference_labels.attribute_id AND k.source = reference_labels.source))sql",
      "DELETE FROM reference_labels WHERE person_id = ?2",
      R"sql(
      UPDATE ground_truth_attributes SET person_id = ?1 WHERE person_id = ?2 AND attribute_id NOT IN (
        SELECT attribute_id FROM ground_truth_attributes WHERE person_id = ?1))sql",
      "DELETE FROM ground_truth_attributes WHERE person_id = ?2",
      R"sql(
      UPDATE persons SET first_recording_id = coalesce(first_recording_id,
        (SELECT first_recording_id FROM persons WHERE id = ?2)) WHERE id = ?1)sql",
      "DELETE FROM persons WHERE id = ?2",
  };
  for (const char* sql : kMoves) {
    sqlite::Statement move(db, sql);
    // The deletes name ?2 only; SQLite still counts ?1 as a parameter, so binding it is fine.
    move.Bind(1, kept).Bind(2, absorbed).Run();
  }
}

}  // namespace

void ProjectDatabase::AssignTrack(int64_t recording_id, const std::string& track,
                                  const std::string& person_code) {
  db::CheckCode(path_, "person", person_code);
  Write([&] {
    sqlite::Statement recording(db_, "SELECT 1 FROM recordings WHERE id = ?1");
    recording.Bind(1, recording_id);
    if (!recording.Step()) {
      throw InputError(path_,
                       "there is no recording " + std::to_string(recording_id) + " in the project");
    }
    sqlite::Statement find(db_, "SELECT id FROM tracks WHERE recording_id = ?1 AND name = ?2");
    find.Bind(1, recording_id).Bind(2, track);
    if (!find.Step()) {
      throw InputError(path_, "recording " + std::to_string(recording_id) + " has no track '" +
                                  track + "' (see 'tessera persons tracks')");
    }
    const int64_t track_id = find.Int(0);
    std::optional<int64_t> person_id = db::FindPersonId(db_, person_code);
    if (!person_id) {
      // A person named by hand is its own subject until told otherwise (`persons subject`); a
      // subject of that code that is left from earlier is reused.
      const int64_t subject_id = SubjectFor(db_, person_code, "manual");
      sqlite::Statement insert(db_, R"sql(
        INSERT INTO persons (code, subject_id, dataset, first_recording_id)
        VALUES (?1, ?2, 'manual', ?3))sql");
      insert.Bind(1, person_code).Bind(2, subject_id).Bind(3, recording_id).Run();
      person_id = sqlite::LastInsertId(db_);
    }
    sqlite::Statement link(db_, "UPDATE tracks SET person_id = ?1 WHERE id = ?2");
    link.Bind(1, *person_id).Bind(2, track_id).Run();
    sqlite::Statement detections(db_, "UPDATE detections SET person_id = ?1 WHERE track_id = ?2");
    detections.Bind(1, *person_id).Bind(2, track_id).Run();
  });
}

std::vector<TrackRow> ProjectDatabase::Tracks(std::optional<int64_t> recording_id) const {
  if (recording_id) {
    sqlite::Statement recording(reader(), "SELECT 1 FROM recordings WHERE id = ?1");
    recording.Bind(1, *recording_id);
    if (!recording.Step()) {
      throw InputError(
          path_, "there is no recording " + std::to_string(*recording_id) + " in the project");
    }
  }
  sqlite::Statement select(reader(), R"sql(
    SELECT t.id, t.recording_id, t.name, coalesce(p.code, ''), t.source,
           (SELECT count(*) FROM detections d WHERE d.track_id = t.id)
    FROM tracks t LEFT JOIN persons p ON p.id = t.person_id
    WHERE ?1 IS NULL OR t.recording_id = ?1
    ORDER BY t.recording_id, t.name)sql");
  select.Bind(1, recording_id);
  std::vector<TrackRow> tracks;
  while (select.Step()) {
    tracks.push_back({select.Int(0), select.Int(1), select.Text(2), select.Text(3),
                      db::ParseSourceCode(select.Text(4)), select.Int(5)});
  }
  return tracks;
}

std::vector<PersonStats> ProjectDatabase::PersonsWithStats() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.id, p.code, s.code, p.dataset, p.first_recording_id,
           (SELECT count(*) FROM tracks t WHERE t.person_id = p.id),
           (SELECT count(*) FROM detections d WHERE d.person_id = p.id),
           (SELECT count(*) FROM votes v WHERE v.person_id = p.id)
    FROM persons p JOIN subjects s ON s.id = p.subject_id ORDER BY p.code)sql");
  std::vector<PersonStats> persons;
  while (select.Step()) {
    PersonStats stats;
    stats.person = {select.Int(0), select.Text(1), select.Text(2), select.Text(3),
                    select.OptInt(4)};
    stats.tracks = select.Int(5);
    stats.detections = select.Int(6);
    stats.votes = select.Int(7);
    persons.push_back(std::move(stats));
  }
  return persons;
}

void ProjectDatabase::RenamePerson(const std::string& code, const std::string& new_code) {
  db::CheckCode(path_, "person", new_code);
  Write([&] {
    const int64_t id = PersonIdOrThrow(db_, path_, code);
    if (db::FindPersonId(db_, new_code)) {
      throw InputError(path_, "there is a person '" + new_code +
                                  "' already; to join the two use 'tessera persons merge'");
    }
    // Everything refers to the person by id, so the code is all that changes (its subject too
    // stays as it is).
    sqlite::Statement rename(db_, "UPDATE persons SET code = ?1 WHERE id = ?2");
    rename.Bind(1, new_code).Bind(2, id).Run();
  });
}

void ProjectDatabase::MergePersons(const std::string& kept, const std::string& absorbed) {
  Write([&] {
    const int64_t kept_id = PersonIdOrThrow(db_, path_, kept);
    const int64_t absorbed_id = PersonIdOrThrow(db_, path_, absorbed);
    if (kept_id == absorbed_id) {
      throw InputError(path_, "cannot merge person '" + kept + "' with itself");
    }
    const std::string clash = FirstDisagreement(db_, kept_id, absorbed_id, kept, absorbed);
    if (!clash.empty()) {
      throw InputError(path_, "cannot merge '" + absorbed + "' into '" + kept + "': " + clash +
                                  " (settle it first)");
    }
    MoveRows(db_, kept_id, absorbed_id);
    RemoveEmptySubjects(db_);
  });
}

void ProjectDatabase::SetSubject(const std::string& person_code, const std::string& subject_code) {
  db::CheckCode(path_, "subject", subject_code);
  Write([&] {
    const int64_t id = PersonIdOrThrow(db_, path_, person_code);
    sqlite::Statement dataset(db_, "SELECT dataset FROM persons WHERE id = ?1");
    dataset.Bind(1, id).Step();
    const int64_t subject_id = SubjectFor(db_, subject_code, dataset.Text(0));
    sqlite::Statement move(db_, "UPDATE persons SET subject_id = ?1 WHERE id = ?2");
    move.Bind(1, subject_id).Bind(2, id).Run();
    RemoveEmptySubjects(db_);
  });
}

}  // namespace tessera
