#include "sim/internal/glb_bytes.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/sim/test_helpers.h"

namespace handloop::sim::internal {
namespace {

// A GLB whose BIN chunk has views over [0, 8) and [12, 16); bytes 8-11 and 16-19 are
// covered by no view and hold junk.
std::string MakeGlb() {
  return testing::GlbBytes(R"({"bufferViews":[{"buffer":0,"byteLength":8},)"
                           R"({"buffer":0,"byteOffset":12,"byteLength":4}]})",
                           "AAAAAAAAjunkBBBBjunk");
}

TEST(GlbBytes, ZeroesExactlyTheBytesNoBufferViewCovers) {
  std::string glb = MakeGlb();
  const std::string before = glb;
  EXPECT_EQ(ZeroUnreferencedGlbBytes(&glb), 8u);
  const size_t bin_start = glb.size() - 20;
  EXPECT_EQ(glb.substr(0, bin_start), before.substr(0, bin_start));
  EXPECT_EQ(glb.substr(bin_start), std::string("AAAAAAAA\0\0\0\0BBBB\0\0\0\0", 20));
  EXPECT_EQ(ZeroUnreferencedGlbBytes(&glb), 0u);  // idempotent
}

TEST(GlbBytes, LeavesViewsOfTheWrongTypeAlone) {
  std::string glb = MakeGlb();
  const size_t view = glb.find("\"byteOffset\":12");
  ASSERT_NE(view, std::string::npos);
  glb.replace(view, 16, "\"byteOffset\":\"x\"");  // same length, a string offset
  const std::string before = glb;
  EXPECT_EQ(ZeroUnreferencedGlbBytes(&glb), 0u);
  EXPECT_EQ(glb, before);
}

TEST(GlbBytes, LeavesOtherDataAlone) {
  for (std::string bytes :
       {std::string("not a glb at all, clearly"), MakeGlb().substr(0, 40), std::string()}) {
    const std::string before = bytes;
    EXPECT_EQ(ZeroUnreferencedGlbBytes(&bytes), 0u);
    EXPECT_EQ(bytes, before);
  }
}

}  // namespace
}  // namespace handloop::sim::internal
