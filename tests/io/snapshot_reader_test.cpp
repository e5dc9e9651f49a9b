// run.json's scene path and overrides as `pancake render` reads them back.
#include "io/snapshot_reader.hpp"

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "test_support.hpp"

namespace pancake {
namespace {

TEST(SnapshotReader, ReadsTheScenePathAndOverridesEvenWithBracketsInside) {
  testing::TempDir dir("pancake-reader");
  testing::write_file(dir / "run.json",
                      "{\n  \"scene\": {\n    \"path\": \"/a/b \\\"c\\\".toml\",\n    \"sha256\": \"00\",\n"
                      "    \"overrides\": [\"water.table_resolution=[32, 32]\", \"waves.height=4\"]\n  },\n"
                      "  \"seed\": 1\n}\n");
  EXPECT_EQ(read_run_scene_path(dir.path()), "/a/b \"c\".toml");
  const auto o = read_run_overrides(dir.path());
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0], "water.table_resolution=[32, 32]");
  EXPECT_EQ(o[1], "waves.height=4");
}

TEST(SnapshotReader, OlderRunsWithoutOverridesGiveNone) {
  testing::TempDir dir("pancake-reader-old");
  testing::write_file(dir / "run.json", "{\"scene\": {\"path\": \"s.toml\", \"sha256\": \"00\"}, \"overrides\": [\"x\"]}");
  EXPECT_TRUE(read_run_overrides(dir.path()).empty());
}

}  // namespace
}  // namespace pancake
