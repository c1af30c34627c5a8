// The tokenizer and parser against a recording target.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "common/rib/parser.h"
#include "common/rib/tokenizer.h"

namespace reyes {
namespace {

struct Recorder : RibTarget {
  std::vector<RibRequest> reqs;
  std::vector<std::string> errors;
  void request(const RibRequest& r) override { reqs.push_back(r); }
  void syntax_error(const SourceLoc& loc, const std::string& m) override {
    errors.push_back(loc.str() + ": " + m);
  }
};

TEST(RibParser, RequestsWithTypedArguments) {
  Recorder rec;
  int n = parse_rib(
      "version 3.03\n# comment\nFormat 640 480 1\nSurface \"plastic\" \"Kd\" [0.5]\n"
      "Display \"a.tif\" \"file\" \"rgba\" \"string compression\" [\"lzw\"]\n",
      "t.rib", rec);
  EXPECT_EQ(n, 0);
  ASSERT_EQ(rec.reqs.size(), 4u);
  EXPECT_EQ(rec.reqs[0].name, "version");
  EXPECT_EQ(rec.reqs[1].name, "Format");
  ASSERT_EQ(rec.reqs[1].args.size(), 3u);
  EXPECT_EQ(rec.reqs[1].args[1].number, 480);
  EXPECT_EQ(rec.reqs[1].loc.line, 3);
  EXPECT_EQ(rec.reqs[2].args[0].string, "plastic");
  EXPECT_EQ(rec.reqs[2].args[2].kind, RibValue::Kind::NumberArray);
  EXPECT_EQ(rec.reqs[3].args[4].kind, RibValue::Kind::StringArray);
  EXPECT_EQ(rec.reqs[3].args[4].strings[0], "lzw");
}

TEST(RibParser, NumbersInAllForms) {
  Recorder rec;
  parse_rib("Translate -1.5e2 +3 .25\nRotate 1E-3 0 0 1", "t.rib", rec);
  ASSERT_EQ(rec.reqs.size(), 2u);
  EXPECT_DOUBLE_EQ(rec.reqs[0].args[0].number, -150.0);
  EXPECT_DOUBLE_EQ(rec.reqs[0].args[1].number, 3.0);
  EXPECT_DOUBLE_EQ(rec.reqs[0].args[2].number, 0.25);
  EXPECT_DOUBLE_EQ(rec.reqs[1].args[0].number, 0.001);
}

TEST(RibParser, StringEscapesAndLineCount) {
  Recorder rec;
  parse_rib("Option \"a\\tb\\\"c\\101\"\n\n\nWorldBegin", "t.rib", rec);
  ASSERT_EQ(rec.reqs.size(), 2u);
  EXPECT_EQ(rec.reqs[0].args[0].string, "a\tb\"cA");
  EXPECT_EQ(rec.reqs[1].loc.line, 4);
}

TEST(RibParser, SyntaxErrorsCarryFileAndLine) {
  Recorder rec;
  int n = parse_rib("Format 1 2 3\nSphere 1 [ 2 \"x\" ]\nColor 1 2 3\nSurface \"unterminated\n",
                    "bad.rib", rec);
  EXPECT_EQ(n, 2);
  ASSERT_EQ(rec.errors.size(), 2u);
  EXPECT_NE(rec.errors[0].find("bad.rib:2"), std::string::npos) << rec.errors[0];
  EXPECT_NE(rec.errors[0].find("mixes strings and numbers"), std::string::npos);
  EXPECT_NE(rec.errors[1].find("unterminated string"), std::string::npos) << rec.errors[1];
  // The good requests around the bad one still arrive.
  ASSERT_EQ(rec.reqs.size(), 2u);
  EXPECT_EQ(rec.reqs[1].name, "Color");
}

TEST(RibParser, StrayTokensAndBrackets) {
  Recorder rec;
  int n = parse_rib("12 \"x\" WorldBegin ] Sphere 1 -1 1 360 [ 1 2", "t.rib", rec);
  EXPECT_EQ(n, 3);
  EXPECT_NE(rec.errors[0].find("expected a request name"), std::string::npos);
  EXPECT_NE(rec.errors[1].find("']' without '['"), std::string::npos);
  EXPECT_NE(rec.errors[2].find("unterminated array"), std::string::npos);
}

TEST(RibParser, BinaryRibIsRefusedWithAMessage) {
  Recorder rec;
  std::string text = "Format 1 1 1\n";
  text += static_cast<char>(0x90);
  int n = parse_rib(text, "bin.rib", rec);
  EXPECT_EQ(n, 1);
  EXPECT_NE(rec.errors[0].find("binary RIB"), std::string::npos);
}

TEST(RibTokenizer, ReadsGzippedFiles) {
  auto path = std::filesystem::temp_directory_path() / "reyes_tokenizer_test.rib.gz";
  const std::string text = "WorldBegin\nSphere 1 -1 1 360\nWorldEnd\n";
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
  EXPECT_EQ(read_rib_file(path.string(), 1 << 20), text);
  EXPECT_THROW(read_rib_file(path.string(), 8), std::runtime_error);  // inflated size limit
  std::filesystem::remove(path);
  EXPECT_THROW(read_rib_file("/nonexistent/x.rib", 100), std::runtime_error);
}

}  // namespace
}  // namespace reyes
