// A bare Farm client for tests/farm/disk_full_test.py: uploads a generated blob in 1 MiB
// chunks (never holding it whole, so three at once measure the coordinator, not this
// tool), or submits a one-file manifest with a chosen declared size.
//
//   upload_tool ADDR put MIB SEED     prints the blob's digest
//   upload_tool ADDR submit DIGEST SIZE   prints the job id
// On a refused call: prints "CODE_NUMBER message" on stderr and exits 1.
#include <grpcpp/grpcpp.h>

#include <cstdio>
#include <string>

#include "common/core/sha256.h"
#include "reyes/v1/farm.grpc.pb.h"

namespace {

constexpr size_t kChunk = 1 << 20;

// Chunk i of the blob made from `seed`: distinct per seed, so concurrent uploads differ.
std::string make_chunk(long long seed, long long i) {
  std::string c(kChunk, static_cast<char>('a' + seed % 26));
  std::string tag = std::to_string(seed) + ":" + std::to_string(i);
  c.replace(0, tag.size(), tag);
  return c;
}

std::string digest_of(long long mib, long long seed) {
  reyes::Sha256 h;
  for (long long i = 0; i < mib; ++i) h.update(make_chunk(seed, i));
  return h.hex();
}

int refused(const grpc::Status& st) {
  std::fprintf(stderr, "%d %s\n", static_cast<int>(st.error_code()), st.error_message().c_str());
  return 1;
}

int put(reyes::v1::Farm::Stub& stub, long long mib, long long seed) {
  const std::string digest = digest_of(mib, seed);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  reyes::v1::PutBlobsResponse resp;
  auto writer = stub.PutBlobs(&ctx, &resp);
  for (long long i = 0; i < mib; ++i) {
    reyes::v1::BlobChunk c;
    if (i == 0) c.set_digest(digest);
    c.set_data(make_chunk(seed, i));
    c.set_last(i + 1 == mib);
    if (!writer->Write(c)) break;  // refused: Finish() says why
  }
  writer->WritesDone();
  grpc::Status st = writer->Finish();
  if (!st.ok()) return refused(st);
  std::printf("%s\n", digest.c_str());
  return 0;
}

int submit(reyes::v1::Farm::Stub& stub, const std::string& digest, long long size) {
  reyes::v1::SubmitJobRequest req;
  req.mutable_manifest()->set_scene("a.rib");
  auto* f = req.mutable_manifest()->add_files();
  f->set_path("a.rib");
  f->set_digest(digest);
  f->set_size(size);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  reyes::v1::SubmitJobResponse resp;
  grpc::Status st = stub.SubmitJob(&ctx, req, &resp);
  if (!st.ok()) return refused(st);
  std::printf("%s\n", resp.job_id().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: upload_tool ADDR put MIB SEED | ADDR submit DIGEST SIZE\n");
    return 2;
  }
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(64 << 20);
  auto channel = grpc::CreateCustomChannel(argv[1], grpc::InsecureChannelCredentials(), args);
  auto stub = reyes::v1::Farm::NewStub(channel);
  const std::string mode = argv[2];
  if (mode == "put") return put(*stub, std::stoll(argv[3]), std::stoll(argv[4]));
  if (mode == "submit") return submit(*stub, argv[3], std::stoll(argv[4]));
  return 2;
}
