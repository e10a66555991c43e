// ProjectDatabase: persons, attributes, annotators and votes.
#include <algorithm>
#include <map>

#include "core/util/error.h"
#include "io/db/db_util.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace {

struct VoteKey {
  int64_t person_id = 0;
  int64_t attribute_id = 0;
  int64_t annotator_id = 0;
};

// Ids of an existing person, attribute and annotator; InputError naming the one that is missing.
VoteKey FindVoteKey(sqlite3* db, const std::filesystem::path& project, const std::string& person,
                    const std::string& attribute, const std::string& annotator) {
  const auto person_id = db::FindPersonId(db, person);
  if (!person_id) throw InputError(project, "there is no person '" + person + "' in the project");
  const auto attribute_id = db::FindAttributeId(db, attribute);
  if (!attribute_id)
    throw InputError(project, "there is no attribute '" + attribute + "' in the project");
  const auto annotator_id = db::FindAnnotatorId(db, annotator);
  if (!annotator_id)
    throw InputError(project, "there is no annotator '" + annotator + "' in the project");
  return {*person_id, *attribute_id, *annotator_id};
}

// "line N: " for an edit read from a file, so the votes job can name the CSV line.
std::string LinePrefix(const VoteEdit& edit) {
  return edit.line > 0 ? "line " + std::to_string(edit.line) + ": " : std::string();
}

// Attribute names become HDF5 dataset names (/labels/<attribute>) and CLI words.
bool IsSafeAttributeName(const std::string& name) {
  if (name.empty() || name.size() > 63 || name[0] < 'a' || name[0] > 'z') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Ids looked up once per name during one ApplyVoteEdits transaction.
class VoteKeyCache {
 public:
  VoteKeyCache(sqlite3* db, const std::filesystem::path& project) : db_(db), project_(project) {}

  VoteKey Find(const VoteEdit& edit) {
    VoteKey key;
    key.person_id = Lookup(persons_, edit.person_code, [&] {
                      return db::FindPersonId(db_, edit.person_code);
                    }).value_or(0);
    if (key.person_id == 0) {
      throw InputError(project_, LinePrefix(edit) + "there is no person '" + edit.person_code +
                                     "' in the project");
    }
    key.attribute_id = Lookup(attributes_, edit.attribute, [&] {
                         return db::FindAttributeId(db_, edit.attribute);
                       }).value_or(0);
    if (key.attribute_id == 0) {
      throw InputError(project_, LinePrefix(edit) + "there is no attribute '" + edit.attribute +
                                     "' in the project (see 'tessera attributes list')");
    }
    if (edit.annotator.empty())
      throw InputError(project_, LinePrefix(edit) + "an annotator needs a name");
    key.annotator_id = AnnotatorId(edit);
    return key;
  }

 private:
  // A new annotator is created for a vote; withdrawing a vote it cannot have creates nothing
  // (id 0 matches no vote).
  int64_t AnnotatorId(const VoteEdit& edit) {
    if (const auto known = annotators_.find(edit.annotator); known != annotators_.end())
      return known->second;
    std::optional<int64_t> id = db::FindAnnotatorId(db_, edit.annotator);
    if (!id && !edit.value) return 0;
    if (!id) {
      sqlite::Statement insert(db_, R"sql(
        INSERT INTO annotators (name, created_at)
        VALUES (?1, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')))sql");
      insert.Bind(1, edit.annotator).Run();
      id = sqlite::LastInsertId(db_);
    }
    return annotators_.emplace(edit.annotator, *id).first->second;
  }

  template <typename Load>
  static std::optional<int64_t> Lookup(std::map<std::string, std::optional<int64_t>>& cache,
                                       const std::string& name, const Load& load) {
    const auto known = cache.find(name);
    if (known != cache.end()) return known->second;
    return cache.emplace(name, load()).first->second;
  }

  sqlite3* db_;
  const std::filesystem::path& project_;
  std::map<std::string, std::optional<int64_t>> persons_, attributes_;
  std::map<std::string, int64_t> annotators_;
};

}  // namespace

std::vector<PersonRow> ProjectDatabase::Persons() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.id, p.code, s.code, p.dataset, p.first_recording_id
    FROM persons p JOIN subjects s ON s.id = p.subject_id ORDER BY p.code)sql");
  std::vector<PersonRow> persons;
  while (select.Step()) {
    persons.push_back(
        {select.Int(0), select.Text(1), select.Text(2), select.Text(3), select.OptInt(4)});
  }
  return persons;
}

std::vector<AttributeRow> ProjectDatabase::Attributes() const {
  sqlite::Statement select(reader(), "SELECT id, name, description FROM attributes ORDER BY id");
  std::vector<AttributeRow> attributes;
  while (select.Step()) attributes.push_back({select.Int(0), select.Text(1), select.Text(2)});
  return attributes;
}

int64_t ProjectDatabase::AddAnnotator(const std::string& name) {
  if (name.empty()) throw InputError(std::string("--annotator"), "an annotator needs a name");
  int64_t id = 0;
  Write([&] {
    if (const auto existing = db::FindAnnotatorId(db_, name)) {
      id = *existing;
      return;
    }
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO annotators (name, created_at) VALUES (?1, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')))sql");
    insert.Bind(1, name).Run();
    id = sqlite::LastInsertId(db_);
  });
  return id;
}

void ProjectDatabase::SetVote(const std::string& person_code, const std::string& attribute,
                              const std::string& annotator, VoteValue value) {
  Write([&] {
    const VoteKey key = FindVoteKey(db_, path_, person_code, attribute, annotator);
    // The history triggers record the insert or the change; an unchanged vote writes nothing.
    sqlite::Statement upsert(db_, R"sql(
      INSERT INTO votes (person_id, attribute_id, annotator_id, value, updated_at)
      VALUES (?1, ?2, ?3, ?4, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
      ON CONFLICT (person_id, attribute_id, annotator_id) DO UPDATE
        SET value = excluded.value, updated_at = excluded.updated_at
        WHERE value IS NOT excluded.value)sql");
    upsert.Bind(1, key.person_id).Bind(2, key.attribute_id).Bind(3, key.annotator_id);
    upsert.Bind(4, ToString(value)).Run();
  });
}

bool ProjectDatabase::WithdrawVote(const std::string& person_code, const std::string& attribute,
                                   const std::string& annotator) {
  bool removed = false;
  Write([&] {
    const VoteKey key = FindVoteKey(db_, path_, person_code, attribute, annotator);
    sqlite::Statement remove(db_, R"sql(
      DELETE FROM votes WHERE person_id = ?1 AND attribute_id = ?2 AND annotator_id = ?3)sql");
    remove.Bind(1, key.person_id).Bind(2, key.attribute_id).Bind(3, key.annotator_id).Run();
    removed = sqlite::Changes(db_) > 0;
  });
  return removed;
}

std::vector<VoteChange> ProjectDatabase::VoteHistory(const std::string& person_code) const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.code, t.name, a.name, h.old_value, h.new_value, h.changed_at
    FROM vote_history h
    JOIN persons p ON p.id = h.person_id
    JOIN attributes t ON t.id = h.attribute_id
    JOIN annotators a ON a.id = h.annotator_id
    WHERE p.code = ?1 ORDER BY h.id)sql");
  select.Bind(1, person_code);
  std::vector<VoteChange> changes;
  while (select.Step()) {
    changes.push_back({select.Text(0), select.Text(1), select.Text(2),
                       db::ParseVoteCode(select.Text(3)), db::ParseVoteCode(select.Text(4)),
                       select.Text(5)});
  }
  return changes;
}

std::vector<VoteRow> ProjectDatabase::Votes() const {
  sqlite::Statement select(reader(), R"sql(
    SELECT p.code, t.name, a.name, v.value, v.updated_at
    FROM votes v
    JOIN persons p ON p.id = v.person_id
    JOIN attributes t ON t.id = v.attribute_id
    JOIN annotators a ON a.id = v.annotator_id
    ORDER BY p.code, t.id, a.name)sql");
  std::vector<VoteRow> votes;
  while (select.Step()) {
    const auto value = db::ParseVoteCode(select.Text(3));
    if (!value) db::ThrowDamaged("a vote without a value");
    votes.push_back({select.Text(0), select.Text(1), select.Text(2), *value, select.Text(4)});
  }
  return votes;
}

VoteEditCounts ProjectDatabase::ApplyVoteEdits(const std::vector<VoteEdit>& edits) {
  VoteEditCounts counts;
  if (edits.empty()) return counts;  // nothing to write (and no migration for nothing)
  Write([&] {
    VoteKeyCache keys(db_, path_);
    sqlite::Statement current(db_, R"sql(
      SELECT value FROM votes WHERE person_id = ?1 AND attribute_id = ?2 AND annotator_id = ?3)sql");
    sqlite::Statement insert(db_, R"sql(
      INSERT INTO votes (person_id, attribute_id, annotator_id, value, updated_at)
      VALUES (?1, ?2, ?3, ?4, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')))sql");
    sqlite::Statement update(db_, R"sql(
      UPDATE votes SET value = ?4, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now')
      WHERE person_id = ?1 AND attribute_id = ?2 AND annotator_id = ?3)sql");
    sqlite::Statement remove(db_, R"sql(
      DELETE FROM votes WHERE person_id = ?1 AND attribute_id = ?2 AND annotator_id = ?3)sql");
    for (const VoteEdit& edit : edits) {
      const VoteKey key = keys.Find(edit);
      const auto bind_key = [&](sqlite::Statement& statement) -> sqlite::Statement& {
        return statement.Bind(1, key.person_id).Bind(2, key.attribute_id).Bind(3, key.annotator_id);
      };
      std::optional<VoteValue> old_value;
      if (bind_key(current).Step()) old_value = db::ParseVoteCode(current.Text(0));
      current.Reset();
      // The history triggers record each insert, change and delete.
      if (old_value == edit.value) {
        ++counts.unchanged;
      } else if (!edit.value) {
        bind_key(remove).Run();
        ++counts.withdrawn;
      } else if (!old_value) {
        bind_key(insert).Bind(4, ToString(*edit.value)).Run();
        ++counts.set;
      } else {
        bind_key(update).Bind(4, ToString(*edit.value)).Run();
        ++counts.changed;
      }
    }
  });
  return counts;
}

int64_t ProjectDatabase::AddAttribute(const std::string& name, const std::string& description) {
  if (!IsSafeAttributeName(name)) {
    throw InputError(path_, "attribute name '" + name +
                                "' must be a lower-case letter followed by up to 62 lower-case "
                                "letters, digits or '_' (it names HDF5 datasets)");
  }
  int64_t id = 0;
  Write([&] {
    if (db::FindAttributeId(db_, name)) {
      throw InputError(path_, "there is an attribute '" + name + "' already");
    }
    sqlite::Statement insert(db_, "INSERT INTO attributes (name, description) VALUES (?1, ?2)");
    insert.Bind(1, name).Bind(2, description).Run();
    id = sqlite::LastInsertId(db_);
  });
  return id;
}

}  // namespace tessera
