#include "ge/core/study_spec.h"

#include <fstream>
#include <iterator>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "temp_files.h"

namespace ge {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kData = std::string(GE_SOURCE_DIR) + "/data";

class StudySpecTest : public ::testing::Test {
 protected:
  std::string Study(const std::string& body) const { return dir_.Write("study.yaml", body); }
  testing::TempDir dir_;
};

TEST_F(StudySpecTest, ExpandsGlobsInOrderAndAppliesTheOverrides) {
  const StudySpec study =
      LoadStudyFile(Study("name: small\ngrippers: ['" + kData + "/grippers/[cg]_*.yaml', " + kData +
                          "/grippers/a_standard.yaml]\ntasks: [" + kData +
                          "/tasks/table_cylinders.yaml]\nseeds: 3\n"
                          "overrides: {samples: 120, robustness: 7}\n"));
  EXPECT_EQ(study.name, "small");
  ASSERT_EQ(study.grippers.size(), 3u);
  EXPECT_EQ(study.grippers[0].name, "c_flat");
  EXPECT_EQ(study.grippers[1].name, "g_clumsy");
  EXPECT_EQ(study.grippers[2].name, "a_standard");
  ASSERT_EQ(study.tasks.size(), 1u);
  EXPECT_EQ(study.tasks[0].sampling.n, 120);
  EXPECT_EQ(study.samples, 120);
  EXPECT_EQ(study.tasks[0].robustness.n, 7);
  EXPECT_EQ(study.robustness, 7);
  EXPECT_THAT(study.seeds, ElementsAre(1u, 2u, 3u));
}

TEST_F(StudySpecTest, TakesAListOfSeedsAndFilesRelativeToTheStudy) {
  std::ifstream flat(kData + "/grippers/c_flat.yaml");
  dir_.Write("g/flat.yaml", std::string(std::istreambuf_iterator<char>(flat), {}));
  const StudySpec study = LoadStudyFile(Study("grippers: [g/flat.yaml]\ntasks: [" + kData +
                                              "/tasks/table_cylinders.yaml]\n"
                                              "seeds: [7, 0, 42]\n"));
  EXPECT_EQ(study.name, "study");
  EXPECT_EQ(study.gripper_files[0], dir_.Path("g/flat.yaml"));
  EXPECT_THAT(study.seeds, ElementsAre(7u, 0u, 42u));
  EXPECT_EQ(study.samples, std::nullopt);
  EXPECT_EQ(study.tasks[0].sampling.n, 500);  // the task's own
}

struct BadStudy {
  const char* body;
  const char* message;
};

class BadStudyTest : public StudySpecTest, public ::testing::WithParamInterface<BadStudy> {};

TEST_P(BadStudyTest, NamesTheFileTheLineAndTheValue) {
  std::string body = GetParam().body;
  for (std::size_t at = body.find("$DATA"); at != std::string::npos; at = body.find("$DATA")) {
    body.replace(at, 5, kData);
  }
  const std::string path = Study(body);
  EXPECT_THAT([&] { LoadStudyFile(path); },
              ThrowsMessage<InputError>(HasSubstr(path + ":" + GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadStudyTest,
    ::testing::Values(
        BadStudy{"grippers: [nope/a.yaml]\ntasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n",
                 "1:12: grippers[0] (nope/a.yaml) must name an existing file"},
        BadStudy{"grippers: [$DATA/grippers/*.yml]\ntasks: [$DATA/tasks/table_cylinders.yaml]\n"
                 "seeds: 1\n",
                 "1:12: grippers[0] ("},  // … matches no file
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 0\n",
                 "3:8: seeds (0) must be a count from 1 to 100000"},
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: [1, 1]\n",
                 "3:12: seeds[1] (1) repeats an earlier seed"},
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml, $DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n",
                 "1:"},  // … is named 'a_standard', like an earlier entry
        BadStudy{"grippers: []\ntasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n",
                 "1:11: grippers ([]) must be a non-empty list of files"},
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\noverides: {samples: 5}\n",
                 "4:1: unknown key overides (did you mean overrides?)"},
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n"
                 "overrides: {samples: -5}\n",
                 "4:22: overrides.samples (-5) must be between 1 and 10000000"},
        BadStudy{"grippers: [$DATA/grippers/a_standard.yaml]\n"
                 "tasks: [$DATA/tasks/table_cylinders.yaml]\nseeds: 1\n"
                 "overrides: {robustness: -1}\n",
                 "4:25: overrides.robustness (-1) must be between 0 and 1000000"}));

TEST_F(StudySpecTest, ABadGripperFileIsBlamedOnItsOwnLine) {
  const std::string gripper = dir_.Write("bad.yaml", "name: bad\njaw: {length_mm: -100}\n");
  EXPECT_THAT(
      [&] {
        LoadStudyFile(Study("grippers: [bad.yaml]\ntasks: [" + kData +
                            "/tasks/table_cylinders.yaml]\nseeds: 1\n"));
      },
      ThrowsMessage<InputError>(HasSubstr(gripper + ":2:")));
}

}  // namespace
}  // namespace ge
