// `planet tileset`, end to end: a static tileset folder whose every link names a file in it.
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "gtest/gtest.h"
#include "planet/proto/formats.h"
#include "planet/proto/tile.h"
#include "planet/proto/tileset.h"

namespace planet::tools {
namespace {

namespace fs = std::filesystem;

// Every content URI of a tileset file, resolved against the file's folder.
void CollectLinks(const json& tile, const fs::path& folder, std::set<fs::path>& out) {
  if (tile.contains("content")) {
    out.insert(fs::weakly_canonical(folder / tile["content"]["uri"].get<std::string>()));
  }
  if (tile.contains("children")) {
    for (const json& child : tile["children"]) CollectLinks(child, folder, out);
  }
}

TEST_F(PlanetCliTest, TilesetWritesAFolderWhoseLinksAllNameItsFiles) {
  const fs::path out = dir_ / "tileset";
  const json summary = RunJson({"tileset", "--seed", "3", "--path", "CTL", "--levels", "4",
                                "--depth", "2", "--radius", "1000", "-o", out.string()});
  EXPECT_EQ(summary["tiles"], 1 + 4 + 16 + 64 + 256);
  EXPECT_EQ(summary["tileset_files"], 1 + 256);  // files start 4 levels below the top
  EXPECT_EQ(summary["deepest_node_level"], 7);
  std::set<fs::path> files, linked;
  uint64_t bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    files.insert(fs::weakly_canonical(entry.path()));
    bytes += entry.file_size();
  }
  EXPECT_EQ(summary["bytes"], bytes);
  const fs::path entry = fs::weakly_canonical(out / "tileset.json");
  linked.insert(entry);
  for (const fs::path& file : files) {
    if (file.extension() != ".json") continue;
    const json tileset = json::parse(ReadFile(file));
    EXPECT_EQ(tileset["asset"]["version"], "1.1");
    EXPECT_EQ(tileset["root"].contains("transform"), file == entry) << file;
    CollectLinks(tileset["root"], file.parent_path(), linked);
  }
  EXPECT_EQ(linked, files);  // every link names a file, every file is linked
  const json root = json::parse(ReadFile(out / "tileset.json"))["root"];
  EXPECT_EQ(root["transform"][0].get<double>(), 1000.0);
  EXPECT_EQ(root["content"]["uri"], "tiles/CTL.glb");
}

TEST_F(PlanetCliTest, TilesetGlbFilesAreTheServersTiles) {
  const fs::path out = dir_ / "t";
  RunJson({"tileset", "--path", "", "--levels", "1", "--depth", "3", "-o", out.string()});
  const auto info = proto::MakePlanetInfo({}, proto::kDefaultWaterFraction);
  ASSERT_TRUE(info.ok());
  const auto root = proto::BuildTile(*info, generator::Path(), 3, false);
  EXPECT_EQ(ReadFile(out / "tiles" / "root.glb"), *proto::Encode(*root, proto::Format::kGlb));
  const auto c = proto::BuildTile(*info, *generator::Path::FromString("C"), 3, true);
  EXPECT_EQ(ReadFile(out / "tiles" / "C.glb"), *proto::Encode(*c, proto::Format::kGlb));
  EXPECT_TRUE(fs::is_regular_file(out / "tileset.json"));
}

TEST_F(PlanetCliTest, TilesetCarriesTheFineScaleScheduleIntoItsTiles) {
  const fs::path out = dir_ / "detail";
  RunJson({"tileset", "--path", "C", "--levels", "0", "--depth", "3", "--detail-level", "2",
           "--detail-roughness", "0.5", "-o", out.string()});
  generator::PlanetParams params;
  params.detail_level = 2;
  params.detail_roughness = 0.5;
  const auto info = proto::MakePlanetInfo(params, proto::kDefaultWaterFraction);
  ASSERT_TRUE(info.ok());
  const auto c = proto::BuildTile(*info, *generator::Path::FromString("C"), 3, true);
  EXPECT_EQ(ReadFile(out / "tiles" / "C.glb"), *proto::Encode(*c, proto::Format::kGlb));
  const auto plain = proto::MakePlanetInfo({}, proto::kDefaultWaterFraction);
  const auto c_plain = proto::BuildTile(*plain, *generator::Path::FromString("C"), 3, true);
  EXPECT_NE(ReadFile(out / "tiles" / "C.glb"), *proto::Encode(*c_plain, proto::Format::kGlb));
  const json tileset = json::parse(ReadFile(out / "tileset.json"));
  EXPECT_EQ(tileset["asset"]["tilesetVersion"], proto::TilesetVersion());
  // --detail-roughness alone is refused, as by every planet command.
  EXPECT_EQ(
      Run({"tileset", "--path", "C", "--detail-roughness", "0.5", "-o", (dir_ / "x").string()})
          .exit_code,
      1);
}

TEST_F(PlanetCliTest, TilesetRejectsBadOptions) {
  const std::string out = (dir_ / "bad").string();
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"tileset", "--path", "CX", "-o", out},
           {"tileset", "--path", "C", "--levels", "7", "-o", out},
           {"tileset", "--path", "C", "--depth", "0", "-o", out},
           {"tileset", "--path", "C", "--depth", "9", "-o", out},
           {"tileset", "--path", "CCCCCCCCCCCCCCCCCCCCCCCC", "--levels", "1", "-o", out},
           {"tileset", "--path", "C", "--radius", "0", "-o", out},
           {"tileset", "--path", "C", "--radius", "inf", "-o", out},
           {"tileset", "--path", "C", "--roughness", "2", "-o", out},
       }) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 1) << args[2] << " " << args[3];
    EXPECT_NE(r.err.find("planet: error:"), std::string::npos);
    EXPECT_FALSE(fs::exists(out)) << args[3];  // nothing written
  }
  // An output path under a regular file cannot be created.
  std::ofstream(dir_ / "file") << "x";
  EXPECT_EQ(Run({"tileset", "--path", "C", "--levels", "0", "-o", (dir_ / "file" / "t").string()})
                .exit_code,
            1);
}

}  // namespace
}  // namespace planet::tools
