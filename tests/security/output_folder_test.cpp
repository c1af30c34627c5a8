// The client writes what a coordinator names only inside its output folder.
#include "cli/output_folder.h"

#include <gtest/gtest.h>

#include "tests/security/temp_folder.h"

namespace reyes {
namespace {

struct Folder : test::TempFolder {
  Folder() : TempFolder("reyes_output_folder_test") { std::filesystem::create_directories(p / "out"); }
};

TEST(OutputFolder, FolderOfDashO) {
  EXPECT_EQ(output_folder(""), ".");
  EXPECT_EQ(output_folder("out.tif"), ".");
  EXPECT_EQ(output_folder("renders/out.tif"), "renders");
  EXPECT_EQ(output_folder("/abs/renders/out.tif"), "/abs/renders");
}

TEST(OutputFolder, RelativeNamesInsideAreWritten) {
  Folder f;
  std::string why;
  for (const char* ok : {"x.tif", "subdir/x.tif", "a/b/c.0001.exr", "./x.tif", "caf\xc3\xa9.png"}) {
    auto p = path_inside(f.p / "out", ok, &why);
    ASSERT_TRUE(p) << ok << ": " << why;
    EXPECT_EQ(p->lexically_relative(f.p / "out"), std::filesystem::path(ok).lexically_normal());
  }
}

TEST(OutputFolder, HostileNamesAreRefused) {
  Folder f;
  struct Case {
    std::string name, rule;
  } cases[] = {
      {"", "empty"},
      {"/tmp/abs.tif", "absolute"},
      {"//etc/x", "absolute"},
      {"../x.tif", "climb"},
      {"../../x.tif", "climb"},
      {"a/../../x.tif", "climb"},
      {"a/..", "climb"},
      {"subdir/", "does not name a file"},
      {".", "does not name a file"},
      {"evil\n.tif", "control characters"},
      {"\x1b[31m.tif", "control characters"},
      {std::string(300, 'a') + ".tif", "longer than 255"},
      {std::string(5000, 'a'), "longer than 4096"},
  };
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(path_inside(f.p / "out", c.name, &why)) << c.name;
    EXPECT_NE(why.find(c.rule), std::string::npos) << c.name << ": " << why;
    EXPECT_NE(why.find("refused to write"), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << "the message names the name escaped";
  }
}

TEST(OutputFolder, SymbolicLinksOutAreRefused) {
  Folder f;
  std::filesystem::create_directories(f.p / "elsewhere");
  std::filesystem::create_directories(f.p / "out/real");
  std::filesystem::create_directory_symlink(f.p / "elsewhere", f.p / "out/link");
  std::filesystem::create_directory_symlink(f.p / "out/real", f.p / "out/alias");
  std::filesystem::create_symlink(f.p / "elsewhere/target.tif", f.p / "out/file.tif");
  std::string why;
  EXPECT_FALSE(path_inside(f.p / "out", "link/x.tif", &why));
  EXPECT_NE(why.find("symbolic link"), std::string::npos) << why;
  EXPECT_FALSE(path_inside(f.p / "out", "file.tif", &why));
  EXPECT_TRUE(path_inside(f.p / "out", "alias/x.tif", &why)) << why;
}

}  // namespace
}  // namespace reyes
