#pragma once
// ListJobs in pages: jobs in submission order, after the job a page token names, so that a
// reply stays far below the 64 MiB message limit however many jobs there are.
#include <cstddef>
#include <string>
#include <vector>

#include "coordinator/job_types.h"

namespace reyes {

inline constexpr int kDefaultJobPage = 100;
inline constexpr int kMaxJobPage = 1000;
inline constexpr size_t kMaxJobPageBytes = 8u << 20;  // a page stops growing past this

// The page size to use for a requested one (0 or less: the default; capped at the maximum).
int job_page_size(int requested);

// The job seq a page token names ("" is the start: 0); false for a token that is not one.
bool parse_job_page_token(const std::string& token, long long* after_seq);
std::string job_page_token(long long seq);

// Jobs after `after_seq` in submission order (at most `limit` + 1, to tell if more follow).
std::vector<const JobRec*> jobs_after(const std::vector<JobRec>& jobs, long long after_seq,
                                      int limit);

}  // namespace reyes
