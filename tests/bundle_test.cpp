// Bundles are a closed world: safe paths, verified blobs, archives followed; tiles round-trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/bundle/bundle_packer.h"
#include "common/core/sha256.h"
#include "common/image/tile_codec.h"
#include "common/rib/scene_loader.h"

namespace reyes {
namespace {

TEST(Manifest, PathSafety) {
  EXPECT_TRUE(is_safe_bundle_path("scene.rib"));
  EXPECT_TRUE(is_safe_bundle_path("sub/dir/a.rib.gz"));
  for (const char* bad : {"", "/etc/passwd", "../x.rib", "a/../../x", "a//b", "./a", "a/.", "a\\b"})
    EXPECT_FALSE(is_safe_bundle_path(bad)) << bad;
  Manifest m{"s.rib", {{"s.rib", sha256_hex("x"), 1}}};
  EXPECT_EQ(validate_manifest(m, 100, 10), "");
  Manifest trav{"s.rib", {{"s.rib", sha256_hex("x"), 1}, {"../evil", sha256_hex("y"), 1}}};
  EXPECT_NE(validate_manifest(trav, 100, 10).find("unsafe path"), std::string::npos);
  Manifest big{"s.rib", {{"s.rib", sha256_hex("x"), 1000}}};
  EXPECT_NE(validate_manifest(big, 100, 10).find("limit"), std::string::npos);
  Manifest missing{"t.rib", {{"s.rib", sha256_hex("x"), 1}}};
  EXPECT_NE(validate_manifest(missing, 100, 10).find("not in the bundle"), std::string::npos);
  Manifest parsed;
  ASSERT_TRUE(Manifest::parse(m.serialize(), parsed, nullptr));
  EXPECT_EQ(parsed.scene, "s.rib");
  ASSERT_EQ(parsed.files.size(), 1u);
  EXPECT_EQ(parsed.files[0].digest, m.files[0].digest);
}

TEST(Sha256, KnownVector) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

struct TempDir {
  std::filesystem::path p;
  TempDir() {
    p = std::filesystem::temp_directory_path() /
        ("reyes_bundle_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
  }
  ~TempDir() { std::filesystem::remove_all(p); }
  void write(const std::string& rel, const std::string& text) {
    std::filesystem::create_directories((p / rel).parent_path());
    std::ofstream(p / rel) << text;
  }
};

TEST(BlobStore, VerifiesDigestsAndEvicts) {
  TempDir t;
  BlobStore store(t.p / "blobs", 100);
  std::string err;
  EXPECT_FALSE(store.put(sha256_hex("abc"), "abd", &err));
  EXPECT_NE(err.find("does not match"), std::string::npos);
  std::string a(60, 'a'), b(60, 'b');
  ASSERT_TRUE(store.put(sha256_hex(a), a, &err));
  ASSERT_TRUE(store.put(sha256_hex(b), b, &err));  // over 100 bytes: the oldest goes
  EXPECT_TRUE(store.has(sha256_hex(b)));
  EXPECT_LE(store.bytes(), 100);
  EXPECT_FALSE(store.get("../../etc/passwd"));
}

TEST(Bundle, PacksReferencedArchivesAndNothingOutside) {
  TempDir t;
  t.write("scene/main.rib",
          "WorldBegin\nReadArchive \"parts/a.rib\"\nReadArchive \"../outside.rib\"\n"
          "ReadArchive \"inline\"\nProcedural \"DelayedReadArchive\" [\"parts/b.rib\"] [0 1 0 1 0 "
          "1]\nWorldEnd\n");
  t.write("scene/parts/a.rib", "ReadArchive \"c.rib\"\n");
  t.write("scene/parts/c.rib", "Sphere 1 -1 1 360\n");
  t.write("scene/parts/b.rib", "Sphere 1 -1 1 360\n");
  t.write("outside.rib", "Sphere 1 -1 1 360\n");
  PackedBundle b;
  std::string err;
  ASSERT_TRUE(pack_scene(t.p / "scene/main.rib", b, &err)) << err;
  EXPECT_EQ(b.manifest.scene, "main.rib");
  std::set<std::string> paths;
  for (const auto& f : b.manifest.files) paths.insert(f.path);
  EXPECT_EQ(paths,
            (std::set<std::string>{"main.rib", "parts/a.rib", "parts/b.rib", "parts/c.rib"}));
  // Materialize into a fresh folder from a blob store.
  BlobStore store(t.p / "blobs");
  for (const auto& [d, data] : b.blobs) ASSERT_TRUE(store.put(d, data, &err));
  ASSERT_TRUE(materialize_bundle(b.manifest, store, t.p / "out", &err)) << err;
  EXPECT_TRUE(std::filesystem::exists(t.p / "out/parts/c.rib"));
  Manifest evil = b.manifest;
  evil.files.push_back({"../../escape.rib", b.manifest.files[0].digest, 1});
  EXPECT_FALSE(materialize_bundle(evil, store, t.p / "out2", &err));
  EXPECT_FALSE(std::filesystem::exists(t.p / "escape.rib"));
}

// A scene sent to the farm cannot reach outside its own folder nor run anything: absolute
// paths, "..", a symbolic link out of the folder, and Procedural "RunProgram" and
// "DynamicLoad" are all refused with a message naming file:line; none of them is packed.
TEST(ClosedWorld, EscapesAndProgramsAreRefused) {
  TempDir t;
  t.write("secret.rib", "Sphere 1 -1 1 360\n");
  t.write("scene/ok.rib", "Sphere 1 -1 1 360\n");
  std::filesystem::create_symlink(t.p / "secret.rib", t.p / "scene/link.rib");
  const std::string head = "WorldBegin\n";
  struct Case {
    std::string line, message;
  } cases[] = {
      {"ReadArchive \"" + (t.p / "secret.rib").string() + "\"", "absolute path"},
      {"ReadArchive \"../secret.rib\"", "is outside the scene's folder"},
      {"ReadArchive \"link.rib\"", "is outside the scene's folder"},
      {"Procedural \"DelayedReadArchive\" [\"../secret.rib\"] [-1 1 -1 1 -1 1]",
       "is outside the scene's folder"},
  };
  for (const Case& c : cases) {
    t.write("scene/main.rib", head + c.line + "\nWorldEnd\n");
    Diagnostics diag;
    diag.set_quiet(true);
    BuildResult r = load_rib_file(t.p / "scene/main.rib", diag);
    ASSERT_FALSE(r.ok()) << c.line;
    EXPECT_NE(r.errors[0].find("main.rib:2"), std::string::npos) << r.errors[0];
    EXPECT_NE(r.errors[0].find(c.message), std::string::npos) << r.errors[0];
    PackedBundle b;
    std::string err;
    ASSERT_TRUE(pack_scene(t.p / "scene/main.rib", b, &err)) << err;
    for (const auto& f : b.manifest.files) EXPECT_EQ(f.path, "main.rib") << c.line;
  }
  for (const std::string kind : {"RunProgram", "DynamicLoad"}) {
    t.write("scene/main.rib",
            head + "Procedural \"" + kind + "\" [\"/bin/sh\" \"\"] [-1 1 -1 1 -1 1]\nWorldEnd\n");
    Diagnostics diag;
    diag.set_quiet(true);
    BuildResult r = load_rib_file(t.p / "scene/main.rib", diag);
    ASSERT_TRUE(r.ok());
    auto w = diag.warnings();
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("main.rib:2: Procedural \"" + kind + "\" refused"), std::string::npos)
        << w[0];
  }
}

TEST(TileCodec, RoundTripAndCorruption) {
  Tile t;
  t.rect = {16, 32, 19, 34};
  for (size_t i = 0; i < t.pixels(); ++i) {
    t.rgba.insert(t.rgba.end(), {0.1f * i, 0.2f, 0.3f, 1.0f});
    t.z.push_back(float(i));
  }
  std::string bytes = encode_tile(t);
  std::string err;
  auto back = decode_tile(bytes, 100, &err);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rect, t.rect);
  EXPECT_EQ(back->rgba, t.rgba);
  EXPECT_EQ(back->z, t.z);
  EXPECT_FALSE(decode_tile(bytes.substr(0, bytes.size() - 1), 100, &err));
  EXPECT_FALSE(decode_tile(bytes, 2, &err));  // over the pixel limit
  EXPECT_FALSE(decode_tile("garbage", 100, &err));
}

}  // namespace
}  // namespace reyes
