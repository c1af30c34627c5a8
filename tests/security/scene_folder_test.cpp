// One rule for the files a scene names, on every path: `reyes render --local` (the scene
// builder on the user's folder) and the farm (the packer, then the builder on the unpacked
// bundle) follow a symbolic link that stays in the scene's folder and refuse one that leads
// out, with the same message.
#include "common/rib/scene_folder.h"

#include <gtest/gtest.h>

#include <set>

#include "common/bundle/bundle_packer.h"
#include "common/rib/scene_loader.h"
#include "common/rib/tokenizer.h"
#include "tests/security/temp_folder.h"

namespace reyes {
namespace {

struct Dir : test::TempFolder {
  Dir() : TempFolder("reyes_scene_folder_test") {}
};

const char* kWorld = "Sphere 1 -1 1 360\n";

// The scene's first error as `reyes render --local` reports it ("" when it loads).
std::string local_error(const std::filesystem::path& scene) {
  Diagnostics diag;
  diag.set_quiet(true);
  BuildResult r = load_rib_file(scene, diag);
  return r.ok() ? "" : r.errors[0];
}

// The same scene through the farm's path: packed, unpacked elsewhere, loaded there. Returns
// the packing error, or the first scene error ("" when it loads).
std::string farm_error(const std::filesystem::path& scene, const std::filesystem::path& work) {
  PackedBundle b;
  std::string err;
  if (!pack_scene(scene, b, &err)) return err;
  BlobStore store(work / "blobs");
  for (const auto& [d, data] : b.blobs)
    if (!store.put(d, data, &err)) return "store: " + err;
  if (!materialize_bundle(b.manifest, store, work / "bundle", &err)) return "unpack: " + err;
  return local_error(work / "bundle" / b.manifest.scene);
}

TEST(SceneFolder, LinkInsideIsFollowedOnBothPaths) {
  Dir d;
  d.write("scene/world.rib", kWorld);
  d.write("scene/parts/deep.rib", kWorld);
  std::filesystem::create_symlink("world.rib", d.p / "scene/alias.rib");
  std::filesystem::create_directory_symlink("parts", d.p / "scene/partlink");
  d.write("scene/main.rib",
          "WorldBegin\nReadArchive \"alias.rib\"\nReadArchive \"partlink/deep.rib\"\nWorldEnd\n");
  EXPECT_EQ(local_error(d.p / "scene/main.rib"), "");
  EXPECT_EQ(farm_error(d.p / "scene/main.rib", d.p / "farm"), "");
  PackedBundle b;
  std::string err;
  ASSERT_TRUE(pack_scene(d.p / "scene/main.rib", b, &err)) << err;
  std::set<std::string> paths;
  for (const auto& f : b.manifest.files) paths.insert(f.path);
  EXPECT_EQ(paths, (std::set<std::string>{"main.rib", "alias.rib", "partlink/deep.rib"}));
}

TEST(SceneFolder, LinkOutsideIsRefusedTheSameOnBothPaths) {
  Dir d;
  d.write("secret.rib", kWorld);
  d.write("scene/sub/x.rib", kWorld);
  std::filesystem::create_symlink(d.p / "secret.rib", d.p / "scene/link.rib");
  std::filesystem::create_directory_symlink(d.p, d.p / "scene/up");
  for (const std::string name : {"link.rib", "up/secret.rib", "../secret.rib", "sub/../../secret.rib"}) {
    d.write("scene/main.rib", "WorldBegin\nReadArchive \"" + name + "\"\nWorldEnd\n");
    std::string local = local_error(d.p / "scene/main.rib");
    EXPECT_NE(local.find("main.rib:2: ReadArchive: \"" + name +
                         "\" is outside the scene's folder; refused"),
              std::string::npos)
        << local;
    std::string farm = farm_error(d.p / "scene/main.rib", d.p / ("farm-" + std::to_string(name.size())));
    EXPECT_NE(farm.find("main.rib:2: ReadArchive: \"" + name +
                        "\" is outside the scene's folder; refused"),
              std::string::npos)
        << name << ": " << farm;
  }
}

TEST(SceneFolder, MissingArchiveNamesNoLocalFolder) {
  Dir d;
  d.write("scene/main.rib", "WorldBegin\nReadArchive \"parts/none.rib\"\nWorldEnd\n");
  std::string local = local_error(d.p / "scene/main.rib");
  EXPECT_NE(local.find("not found (looked for parts/none.rib in the scene's folder)"),
            std::string::npos)
      << local;
  std::string farm = farm_error(d.p / "scene/main.rib", d.p / "farm");
  ASSERT_NE(farm.find("main.rib:2"), std::string::npos) << farm;
  EXPECT_EQ(farm.substr(farm.find("main.rib:2")), local.substr(local.find("main.rib:2")));
}

TEST(SceneFolder, RibBytesLimitIsNamedAsDocumented) {
  Dir d;
  d.write("big.rib", std::string(64, '#') + "\n");
  try {
    read_rib_file((d.p / "big.rib").string(), 16);
    FAIL() << "the limit was not applied";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("limit \"ribbytes\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reyes
