// The committed meshes are exactly what `handloop mesh` makes from meshes/recipes.txt.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace handloop {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

struct Recipe {
  std::string file;
  std::string arguments;
};

std::vector<Recipe> ReadRecipes() {
  std::ifstream in(std::string(HANDLOOP_SOURCE_DIR) + "/meshes/recipes.txt");
  std::vector<Recipe> recipes;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.find(' ');
    recipes.push_back(
        {line.substr(0, space), space == std::string::npos ? "" : line.substr(space + 1)});
  }
  return recipes;
}

TEST(CommittedMeshes, EachIsWhatTheGeneratorProduces) {
  const std::vector<Recipe> recipes = ReadRecipes();
  ASSERT_EQ(recipes.size(), 4u);
  const std::string dir = ::testing::TempDir() + "/handloop_committed_meshes";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const Recipe& recipe : recipes) {
    const std::string regenerated = dir + "/" + recipe.file;
    const std::string command = std::string(HANDLOOP_CLI) + " mesh --out " + regenerated + " " +
                                recipe.arguments + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const std::string committed =
        ReadBytes(std::string(HANDLOOP_SOURCE_DIR) + "/meshes/" + recipe.file);
    ASSERT_FALSE(committed.empty()) << recipe.file << " is missing from meshes/";
    EXPECT_TRUE(committed == ReadBytes(regenerated))
        << recipe.file << " differs from what `handloop mesh " << recipe.arguments
        << "` makes now; run meshes/regenerate.sh and say why in the commit";
  }
}

}  // namespace
}  // namespace handloop
