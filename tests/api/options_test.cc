// The request options shared by the command line and the query string.
#include "api/options.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::api {
namespace {

TEST(Options, TheDefaultLevelsAreOneConstantEverywhere) {
  EXPECT_EQ(default_levels_text(), "0.001,0.002,0.004,0.008");  // the command line's --levels
  const std::vector<double> from_text = parse_levels(default_levels_text());
  EXPECT_EQ(from_text, SegmentationOptions{}.levels_m);
  EXPECT_EQ(ClusteringOptions{}.max_error_m, SegmentationOptions{}.levels_m.back());
}

TEST(Options, LevelsReadAsBeforeInAnyLocale) {
  EXPECT_EQ(parse_levels("0.001, +0.002"), (std::vector<double>{0.001, 0.002}));
  EXPECT_EQ(levels_text(parse_levels("1e-3,0.25")), "0.001,0.25");
  for (const char* bad : {"", "0.001,", "0,001", "0.001 ", "0", "2", "nan", "inf", "x"})
    EXPECT_THROW(parse_levels(bad), InputError) << "'" << bad << "'";
  EXPECT_NO_THROW(
      parse_levels("0.001,0.002,0.003,0.004,0.005,0.006,0.007,0.008,0.009,0.01,0.011,0.012,0.013,"
                   "0.014,0.015,0.016"));
  try {
    parse_levels(
        "0.001,0.002,0.003,0.004,0.005,0.006,0.007,0.008,0.009,0.01,0.011,0.012,0.013,0.014,0.015,"
        "0.016,0.017");
    ADD_FAILURE() << "17 levels accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "levels: at most 16 thresholds");
  }
}

}  // namespace
}  // namespace quadgrasp::api
