// The votes CSV (io/files/vote_csv.h): strict reading with line numbers, skipping bad lines, and
// writing what reads back the same.
#include "io/files/vote_csv.h"

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

class VoteCsvTest : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& text) {
    testing::WriteFileBytes(path_, text);
    return path_;
  }
  // The message of the InputError reading `text` throws (empty when there is none).
  std::string ErrorOf(const std::string& text) {
    try {
      ReadVoteCsv(Write(text), false);
    } catch (const InputError& error) {
      EXPECT_EQ(error.where(), path_.string());
      return error.what();
    }
    return {};
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "votes.csv";
};

constexpr const char* kHeader = "annotator,person,attribute,value\n";

TEST_F(VoteCsvTest, ReadsTheGeneratorsFormat) {
  const VoteCsv csv =
      ReadVoteCsv(Write(std::string(kHeader) + "annotator_1,tiny_person_001,gender,yes\n"
                                               "annotator_2,tiny_person_001,gender,no\n"
                                               "annotator_3,tiny_person_002,jacket,unsure\n"
                                               "annotator_3,tiny_person_002,jacket,none\n"),
                  false);
  ASSERT_EQ(csv.edits.size(), 4u);
  EXPECT_TRUE(csv.skipped.empty());
  EXPECT_EQ(csv.edits[0].annotator, "annotator_1");
  EXPECT_EQ(csv.edits[0].person_code, "tiny_person_001");
  EXPECT_EQ(csv.edits[0].attribute, "gender");
  EXPECT_EQ(csv.edits[0].value, VoteValue::kYes);
  EXPECT_EQ(csv.edits[0].line, 2);
  EXPECT_EQ(csv.edits[1].value, VoteValue::kNo);
  EXPECT_EQ(csv.edits[2].value, VoteValue::kUnsure);
  EXPECT_FALSE(csv.edits[3].value);  // none = withdraw
  EXPECT_EQ(csv.edits[3].line, 5);
}

TEST_F(VoteCsvTest, AcceptsBomCrlfQuotesAndTrailingBlankLines) {
  const VoteCsv csv = ReadVoteCsv(Write("\xEF\xBB\xBF"
                                        "annotator,person,attribute,value\r\n"
                                        "\"Smith, Ann\",p1,gender,yes\r\n"
                                        "\"say \"\"hi\"\"\",\"p\n2\",jacket,\"no\"\r\n"
                                        "bob,p3,gender,unsure\r\n"
                                        "\r\n\n"),
                                  false);
  ASSERT_EQ(csv.edits.size(), 3u);
  EXPECT_EQ(csv.edits[0].annotator, "Smith, Ann");
  EXPECT_EQ(csv.edits[1].annotator, "say \"hi\"");
  EXPECT_EQ(csv.edits[1].person_code, "p\n2");
  EXPECT_EQ(csv.edits[1].value, VoteValue::kNo);
  EXPECT_EQ(csv.edits[1].line, 3);
  EXPECT_EQ(csv.edits[2].line, 5);  // the quoted line break counts
  // No newline at the end is fine too.
  EXPECT_EQ(ReadVoteCsv(Write(std::string(kHeader) + "a,p,gender,yes"), false).edits.size(), 1u);
  EXPECT_TRUE(ReadVoteCsv(Write(kHeader), false).edits.empty());
}

TEST_F(VoteCsvTest, RefusesBadLinesNamingTheLine) {
  const std::string h = kHeader;
  EXPECT_EQ(ErrorOf(""),
            "line 1: the file is empty; expected the header "
            "'annotator,person,attribute,value'");
  EXPECT_EQ(ErrorOf("annotator,person,attribute\na,p,gender\n"),
            "line 1: the header must be 'annotator,person,attribute,value'");
  EXPECT_EQ(ErrorOf("person,annotator,attribute,value\n"),
            "line 1: the header must be 'annotator,person,attribute,value'");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,yes\na,p,gender\n"),
            "line 3: expected 4 fields (annotator,person,attribute,value), found 3");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,yes,extra\n"),
            "line 2: expected 4 fields (annotator,person,attribute,value), found 5");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,maybe\n"),
            "line 2: the value 'maybe' is not yes, no, unsure or none");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,Yes\n"),
            "line 2: the value 'Yes' is not yes, no, unsure or none");
  EXPECT_EQ(ErrorOf(h + "a,,gender,yes\n"), "line 2: the person is empty");
  EXPECT_EQ(ErrorOf(h + ",p,gender,yes\n"), "line 2: the annotator is empty");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,\n"), "line 2: the value is empty");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,yes\n\na,p,jacket,no\n"), "line 3: a blank line");
  EXPECT_EQ(ErrorOf(h + "a,p\"q,gender,yes\n"),
            "line 2: a quote inside a field that is not quoted");
  EXPECT_EQ(ErrorOf(h + "\"a\"b,p,gender,yes\n"),
            "line 2: text after the closing quote of a field");
  EXPECT_EQ(ErrorOf(h + "a,p,gender,yes\n\"a,p,gender,yes\n"),
            "line 3: a quoted field is not closed");
  try {
    ReadVoteCsv(dir_ / "missing.csv", false);
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), (dir_ / "missing.csv").string());
  }
}

TEST_F(VoteCsvTest, SkipsBadLinesWhenAskedAndReportsEach) {
  const VoteCsv csv = ReadVoteCsv(Write(std::string(kHeader) + "a,p1,gender,yes\n"
                                                               "a,p1,gender\n"
                                                               "a,p2,gender,perhaps\n"
                                                               "a,p\"x,gender,no\n"
                                                               "b,p2,jacket,no\n"),
                                  true);
  ASSERT_EQ(csv.edits.size(), 2u);
  EXPECT_EQ(csv.edits[1].line, 6);
  ASSERT_EQ(csv.skipped.size(), 3u);
  EXPECT_EQ(csv.skipped[0],
            "line 3: expected 4 fields (annotator,person,attribute,value), found 3");
  EXPECT_EQ(csv.skipped[1], "line 4: the value 'perhaps' is not yes, no, unsure or none");
  EXPECT_EQ(csv.skipped[2], "line 5: a quote inside a field that is not quoted");
  // A bad header is never skipped: without it no line can be read.
  EXPECT_THROW(ReadVoteCsv(Write("who,what\na,p,gender,yes\n"), true), InputError);
}

TEST_F(VoteCsvTest, WritesWhatReadsBackTheSame) {
  const std::vector<VoteRow> rows = {
      {"p1", "gender", "ann", VoteValue::kYes, ""},
      {"p,2", "jacket", "O'Neil \"Bob\"", VoteValue::kNo, ""},
      {"p3", "long_hair", "line\nbreak", VoteValue::kUnsure, ""},
  };
  WriteVoteCsv(path_, rows);
  EXPECT_EQ(testing::ReadFileBytes(path_), std::string(kHeader) +
                                               "ann,p1,gender,yes\n"
                                               "\"O'Neil \"\"Bob\"\"\",\"p,2\",jacket,no\n"
                                               "\"line\nbreak\",p3,long_hair,unsure\n");
  const VoteCsv back = ReadVoteCsv(path_, false);
  ASSERT_EQ(back.edits.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back.edits[i].person_code, rows[i].person_code);
    EXPECT_EQ(back.edits[i].attribute, rows[i].attribute);
    EXPECT_EQ(back.edits[i].annotator, rows[i].annotator);
    EXPECT_EQ(back.edits[i].value, rows[i].value);
  }
  // Nothing but the file itself is left in the folder (the temporary name was renamed).
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteVoteCsv(dir_ / "no_folder" / "v.csv", rows), InputError);
}

}  // namespace
}  // namespace tessera
