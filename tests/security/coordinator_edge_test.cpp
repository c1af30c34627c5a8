// What the coordinator's edge sends back: texts without its data directory, jobs in pages.
#include <gtest/gtest.h>

#include "coordinator/client_text.h"
#include "coordinator/job_pages.h"

namespace reyes {
namespace {

TEST(ClientText, DataDirectoryIsNotShown) {
  const std::filesystem::path dir = "/var/lib/reyes";
  EXPECT_EQ(without_data_dir("/var/lib/reyes/scenes/0123abcd/main.rib:2: Sphere: bad", dir),
            "main.rib:2: Sphere: bad");
  EXPECT_EQ(without_data_dir("main.rib:3: ReadArchive: archive \"x.rib\" not found (looked for "
                             "/var/lib/reyes/scenes/0123abcd/parts/x.rib)",
                             dir),
            "main.rib:3: ReadArchive: archive \"x.rib\" not found (looked for parts/x.rib)");
  EXPECT_EQ(without_data_dir("outside the scene's folder /var/lib/reyes/scenes/0123abcd; refused",
                             dir),
            "outside the scene's folder <bundle>; refused");
  EXPECT_EQ(without_data_dir("cannot write /var/lib/reyes/blobs/ab.tmp: disk full", dir),
            "cannot write <data-dir>/blobs/ab.tmp: disk full");
  EXPECT_EQ(without_data_dir("two: /var/lib/reyes/a and /var/lib/reyes/b", dir),
            "two: <data-dir>/a and <data-dir>/b");
  EXPECT_EQ(without_data_dir("no paths here: data reyes", dir), "no paths here: data reyes");
  EXPECT_EQ(without_data_dir("", dir), "");
}

TEST(ClientText, RelativeDataDirectoryIsShownAbsolute) {
  // A relative --data-dir: messages carry its absolute form, which is hidden; the relative
  // spelling alone is left (it could be an ordinary word).
  std::filesystem::path abs = std::filesystem::absolute("data");
  EXPECT_EQ(without_data_dir(abs.string() + "/tiles/x: gone; data", "data"),
            "<data-dir>/tiles/x: gone; data");
}

JobRec job(long long seq) {
  JobRec j;
  j.id = "job-" + std::to_string(seq);
  j.seq = seq;
  return j;
}

TEST(JobPages, SizesAndTokens) {
  EXPECT_EQ(job_page_size(0), kDefaultJobPage);
  EXPECT_EQ(job_page_size(-5), kDefaultJobPage);
  EXPECT_EQ(job_page_size(7), 7);
  EXPECT_EQ(job_page_size(1 << 30), kMaxJobPage);
  long long after = -1;
  EXPECT_TRUE(parse_job_page_token("", &after));
  EXPECT_EQ(after, 0);
  EXPECT_TRUE(parse_job_page_token(job_page_token(42), &after));
  EXPECT_EQ(after, 42);
  for (const char* bad : {"x", "-1", "12a", "99999999999999999999999", " 1"})
    EXPECT_FALSE(parse_job_page_token(bad, &after)) << bad;
}

TEST(JobPages, PagesWalkEveryJobOnceInSubmissionOrder) {
  std::vector<JobRec> jobs;
  for (long long s : {5, 1, 3, 2, 4, 7, 6}) jobs.push_back(job(s));
  auto first = jobs_after(jobs, 0, 3);
  ASSERT_EQ(first.size(), 4u);  // one more than the page: more follow
  EXPECT_EQ(first[0]->seq, 1);
  EXPECT_EQ(first[2]->seq, 3);
  auto rest = jobs_after(jobs, 3, 3);
  ASSERT_EQ(rest.size(), 4u);
  EXPECT_EQ(rest[0]->seq, 4);
  auto last = jobs_after(jobs, 6, 3);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0]->seq, 7);
  EXPECT_TRUE(jobs_after(jobs, 7, 3).empty());
}

}  // namespace
}  // namespace reyes
