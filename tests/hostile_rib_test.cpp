// Hostile scenes (issue 11): sizes past the limits are refused before anything is
// allocated, and numbers where integers are meant (1e30, -1e30) saturate instead of
// converting with undefined behaviour (the UBSan build checks that).
#include <gtest/gtest.h>

#include <string>

#include "test_util.h"

namespace {

TEST(HostileRib, FormatPastTheLimitsIsRefusedBeforeAnyAllocation) {
  auto f = slvk::test::renderRib(
      "Format 32 24 1\nFormat 100000 100000 1\nFormat 30000 30000 1\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(f.image.width, 32);  // the last Format within the limits
  EXPECT_NE(f.allMessages().find("test.rib:2: error: Format 100000 100000 is past the limits"),
            std::string::npos)
      << f.allMessages();
  EXPECT_NE(f.allMessages().find("test.rib:3: error: Format 30000 30000 is past the limits"),
            std::string::npos)
      << f.allMessages();
}

TEST(HostileRib, HugeNumbersWhereIntegersAreMeantSaturate) {
  auto f = slvk::test::renderRib(
      "Format 16 16 1\nPixelSamples 1e30 -1e30\nOption \"limits\" \"bucketsize\" [1e30 -1e30]\n"
      "Option \"limits\" \"gridsize\" [1e30]\nSides 1e30\nBasis \"bezier\" 1e30 \"bezier\" -1e30\n"
      "WorldBegin\nLightSource \"distantlight\" 1e30\nIlluminate -1e30 1\n"
      "ObjectBegin 1e30\nSphere 1 -1 1 360\nObjectEnd\nObjectInstance -1e30\n"
      "Surface \"matte\"\nTranslate 0 0 5\nSphere 1 -1 1 360\nWorldEnd\n");
  ASSERT_EQ(f.image.width, 16) << f.allMessages();
  EXPECT_GT(f.coverage(), 0);  // the sphere still renders
  EXPECT_NE(f.allMessages().find("Illuminate: no light with id"), std::string::npos)
      << f.allMessages();
}

}  // namespace
