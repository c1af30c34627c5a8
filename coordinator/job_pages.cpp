#include "coordinator/job_pages.h"

#include <algorithm>
#include <charconv>

namespace reyes {

int job_page_size(int requested) {
  if (requested <= 0) return kDefaultJobPage;
  return std::min(requested, kMaxJobPage);
}

bool parse_job_page_token(const std::string& token, long long* after_seq) {
  *after_seq = 0;
  if (token.empty()) return true;
  if (token.size() > 20) return false;
  const char* end = token.data() + token.size();
  auto [p, ec] = std::from_chars(token.data(), end, *after_seq);
  return ec == std::errc() && p == end && *after_seq >= 0;
}

std::string job_page_token(long long seq) { return std::to_string(seq); }

std::vector<const JobRec*> jobs_after(const std::vector<JobRec>& jobs, long long after_seq,
                                      int limit) {
  std::vector<const JobRec*> out;
  for (const JobRec& j : jobs)
    if (j.seq > after_seq) out.push_back(&j);
  std::sort(out.begin(), out.end(), [](const JobRec* a, const JobRec* b) { return a->seq < b->seq; });
  if (out.size() > static_cast<size_t>(limit) + 1) out.resize(static_cast<size_t>(limit) + 1);
  return out;
}

}  // namespace reyes
