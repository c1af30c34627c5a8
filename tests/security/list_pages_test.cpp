// ListJobs in pages against a real coordinator on loopback: the pages chain by token, in
// submission order, each job once; `reyes status` (FarmClient::list) follows them all.
#include "coordinator/coordinator.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "cli/farm_client.h"
#include "coordinator/job_pages.h"
#include "reyes/v1/farm.grpc.pb.h"
#include "tests/security/temp_folder.h"

namespace reyes {
namespace {

struct Served : test::TempFolder {
  CoordinatorConfig cfg;
  std::unique_ptr<Coordinator> coord;
  std::string addr;
  Served() : TempFolder("reyes_list_pages_test") {
    cfg.listen = "127.0.0.1:0";
    cfg.data_dir = p / "data";
    cfg.analysis.child_binary.clear();  // analyse in this process: this binary is no coordinator
    coord = std::make_unique<Coordinator>(cfg);
    std::string err;
    if (!coord->start(&err)) throw std::runtime_error(err);
    addr = "127.0.0.1:" + std::to_string(coord->port());
  }
  ~Served() { coord->shutdown(); }
};

// Submits `count` jobs of one small scene; returns their ids in submission order.
std::vector<std::string> submit_jobs(Served& s, int count) {
  s.write("scene/s.rib", "Format 16 16 1\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n");
  FarmClient client(FarmEndpoint{s.addr, {}});
  std::vector<std::string> ids;
  for (int i = 0; i < count; ++i) {
    std::string id, err;
    if (!client.submit((s.p / "scene/s.rib").string(), 0, 0, "", &id, &err)) {
      ADD_FAILURE() << err;
      break;
    }
    ids.push_back(id);
  }
  return ids;
}

TEST(ListPages, PagesChainInSubmissionOrder) {
  Served s;
  std::vector<std::string> ids = submit_jobs(s, 23);
  ASSERT_EQ(ids.size(), 23u);
  auto stub = v1::Farm::NewStub(grpc::CreateChannel(s.addr, grpc::InsecureChannelCredentials()));
  std::vector<std::string> seen;
  std::string token;
  int pages = 0;
  for (; pages < 100; ++pages) {
    v1::ListJobsRequest req;
    req.set_page_size(5);
    req.set_page_token(token);
    v1::ListJobsResponse resp;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->ListJobs(&ctx, req, &resp).ok());
    EXPECT_LE(resp.jobs_size(), 5);
    for (const auto& j : resp.jobs()) seen.push_back(j.job_id());
    token = resp.next_page_token();
    if (token.empty()) break;
  }
  EXPECT_EQ(pages, 4);  // 5 + 5 + 5 + 5 + 3
  EXPECT_EQ(seen, ids);
  v1::ListJobsRequest bad;
  bad.set_page_token("not a token");
  v1::ListJobsResponse resp;
  grpc::ClientContext ctx;
  EXPECT_EQ(stub->ListJobs(&ctx, bad, &resp).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(ListPages, ClientFollowsEveryPage) {
  Served s;
  std::vector<std::string> ids = submit_jobs(s, kDefaultJobPage * 2 + 7);
  FarmClient client(FarmEndpoint{s.addr, {}});
  std::vector<JobView> jobs;
  std::string err;
  ASSERT_TRUE(client.list(&jobs, &err)) << err;
  std::vector<std::string> listed;
  for (const auto& j : jobs) listed.push_back(j.id);
  EXPECT_EQ(listed, ids);
}

}  // namespace
}  // namespace reyes
