#include "glassbench/datasets/exr.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

using glassbench::testing::RealDataDir;
using glassbench::testing::ScratchDir;
using glassbench::testing::WriteText;

cv::Mat RandomImage(int rows, int cols, int type, std::uint64_t seed) {
  cv::Mat image(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, -1e3, 1e3);
  return image;
}

double MaxDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

TEST(ExrRoundTrip, SingleChannelFloatIsExact) {
  ScratchDir dir("exr");
  const cv::Mat depth = RandomImage(37, 53, CV_32FC1, 1);
  WriteExr(dir / "depth.exr", depth);
  const cv::Mat read = ReadExr(dir / "depth.exr");
  ASSERT_EQ(read.type(), CV_32FC1);
  ASSERT_EQ(read.size(), depth.size());
  EXPECT_EQ(MaxDifference(read, depth), 0.0);
}

TEST(ExrRoundTrip, ThreeChannelFloatIsExactAndKeepsBgrOrder) {
  ScratchDir dir("exr");
  const cv::Mat normals = RandomImage(20, 31, CV_32FC3, 2);
  WriteExr(dir / "normals.exr", normals);
  const cv::Mat read = ReadExr(dir / "normals.exr");
  ASSERT_EQ(read.type(), CV_32FC3);
  ASSERT_EQ(read.size(), normals.size());
  EXPECT_EQ(MaxDifference(read, normals), 0.0);
  // OpenCV's own EXR reader agrees on the channel order (B, G, R in memory).
  const cv::Mat by_opencv = cv::imread((dir / "normals.exr").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(by_opencv.type(), CV_32FC3);
  EXPECT_EQ(MaxDifference(by_opencv, normals), 0.0);
}

TEST(ExrRoundTrip, NonContinuousRoiAndSpecialValues) {
  ScratchDir dir("exr");
  cv::Mat big = RandomImage(10, 10, CV_32FC1, 3);
  big.at<float>(3, 3) = std::numeric_limits<float>::infinity();
  big.at<float>(4, 4) = 0.0f;
  const cv::Mat roi = big(cv::Rect(2, 2, 5, 4));
  ASSERT_FALSE(roi.isContinuous());
  WriteExr(dir / "roi.exr", roi);
  const cv::Mat read = ReadExr(dir / "roi.exr");
  ASSERT_EQ(read.size(), roi.size());
  for (int r = 0; r < roi.rows; ++r) {
    for (int c = 0; c < roi.cols; ++c)
      EXPECT_EQ(read.at<float>(r, c), roi.at<float>(r, c)) << r << "," << c;
  }
}

TEST(ExrRead, OpenCvWrittenHalfFile) {
  ScratchDir dir("exr");
  cv::Mat image(8, 9, CV_32FC3, cv::Scalar(0.5, 0.25, 2.0));
  const std::vector<int> params = {cv::IMWRITE_EXR_TYPE, cv::IMWRITE_EXR_TYPE_HALF};
  ASSERT_TRUE(cv::imwrite((dir / "half.exr").string(), image, params));
  const cv::Mat read = ReadExr(dir / "half.exr");
  ASSERT_EQ(read.type(), CV_32FC3);
  EXPECT_EQ(MaxDifference(read, image), 0.0);  // these values are exact in HALF
}

TEST(ExrRead, RealClearGraspD435Depth) {
  const cv::Mat depth =
      ReadExr(RealDataDir() / "cleargrasp_real_val_d435/000000080-transparent-depth-img.exr");
  ASSERT_EQ(depth.type(), CV_32FC3);
  ASSERT_EQ(depth.cols, 1280);
  ASSERT_EQ(depth.rows, 720);
  std::vector<cv::Mat> bgr;
  cv::split(depth, bgr);
  EXPECT_EQ(MaxDifference(bgr[0], bgr[1]), 0.0);
  EXPECT_EQ(MaxDifference(bgr[1], bgr[2]), 0.0);
  const cv::Mat& d = bgr[0];
  int zeros = 0;
  int valid = 0;
  int implausible = 0;
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      const float v = d.at<float>(r, c);
      if (v == 0.0f) {
        ++zeros;
      } else {
        ++valid;
        if (!(v >= 0.2f && v <= 3.0f)) ++implausible;
      }
    }
  }
  const double total = static_cast<double>(d.total());
  // A D435 in front of transparent bottles: most pixels valid, a visible share missing.
  EXPECT_GT(zeros / total, 0.005);
  EXPECT_LT(zeros / total, 0.6);
  EXPECT_GT(valid / total, 0.4);
  EXPECT_LE(implausible, valid / 1000) << "valid depth outside 0.2-3 m";
}

TEST(ExrReadErrors, TruncatedFile) {
  ScratchDir dir("exr");
  WriteExr(dir / "full.exr", RandomImage(64, 64, CV_32FC3, 4));
  const std::string full = ReadFileToString(dir / "full.exr");
  for (double fraction : {0.0, 0.001, 0.01, 0.05, 0.2, 0.5, 0.9, 0.99}) {
    const std::size_t cut = static_cast<std::size_t>(fraction * static_cast<double>(full.size()));
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(full.size()));
    const auto path = dir / "cut.exr";
    WriteText(path, full.substr(0, cut));
    GB_EXPECT_ERROR(ReadExr(path), path.string());
  }
  // The real HALF file cut in half.
  const std::string real = ReadFileToString(
      RealDataDir() / "cleargrasp_real_val_d435/000000080-transparent-depth-img.exr");
  WriteText(dir / "real_cut.exr", real.substr(0, real.size() / 2));
  GB_EXPECT_ERROR(ReadExr(dir / "real_cut.exr"), (dir / "real_cut.exr").string());
}

TEST(ExrReadErrors, NotAnExrFile) {
  ScratchDir dir("exr");
  const auto path = dir / "text.exr";
  WriteText(path,
            "this is not an OpenEXR file, just some text that is long enough to hold a header\n");
  GB_EXPECT_ERROR(ReadExr(path), path.string(), "not an OpenEXR file");
  const auto png = dir / "image.exr";
  std::vector<uchar> bytes;
  cv::imencode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)), bytes);
  WriteText(png, std::string(bytes.begin(), bytes.end()));
  GB_EXPECT_ERROR(ReadExr(png), png.string());
  GB_EXPECT_ERROR(ReadExr(dir / "absent.exr"), (dir / "absent.exr").string());
}

// Found by tests/fuzz/image_fuzz.cc: a 754-byte file whose "channels" attribute claims 1.9 GB
// made OpenEXR allocate that much before failing (and time out under ASan). The header is walked
// first now; multi-part and deep files are refused by name.
TEST(ExrReadErrors, AHeaderAttributeLargerThanTheFileIsRefusedBeforeAllocating) {
  ScratchDir dir("exr");
  WriteExr(dir / "good.exr", RandomImage(8, 8, CV_32FC1, 2));
  std::string bytes = ReadFileToString(dir / "good.exr");
  const std::size_t channels = bytes.find("channels");
  ASSERT_NE(channels, std::string::npos);
  const std::size_t size_at = bytes.find('\0', bytes.find('\0', channels) + 1) + 1;
  const std::uint32_t huge = 1936286720u;
  std::memcpy(bytes.data() + size_at, &huge, 4);
  WriteText(dir / "huge.exr", bytes);
  GB_EXPECT_ERROR(ReadExr(dir / "huge.exr"), (dir / "huge.exr").string(),
                  "attribute 'channels' claims 1936286720 bytes, more than the file holds");
  // A data window millions of pixels wide sized OpenEXR's line buffers (520 MB) before any check.
  std::string wide = ReadFileToString(dir / "good.exr");
  const std::size_t window = wide.find("dataWindow");
  ASSERT_NE(window, std::string::npos);
  const std::size_t box_at = wide.find('\0', wide.find('\0', window) + 1) + 1 + 4;
  const std::int32_t x_max = 8126479;
  std::memcpy(wide.data() + box_at + 8, &x_max, 4);
  WriteText(dir / "wide.exr", wide);
  GB_EXPECT_ERROR(ReadExr(dir / "wide.exr"), (dir / "wide.exr").string(),
                  "implausible data window 8126480x8");
  // A typed attribute whose declared size is not its type's: OpenEXR reads the type's size and
  // takes the rest for the next attribute.
  std::string drift = ReadFileToString(dir / "good.exr");
  const std::uint32_t declared = 20;
  std::memcpy(drift.data() + box_at - 4, &declared, 4);
  WriteText(dir / "drift.exr", drift);
  GB_EXPECT_ERROR(ReadExr(dir / "drift.exr"), (dir / "drift.exr").string(),
                  "'dataWindow' of type box2i is 20 bytes (a box2i is 16)");
  std::string deep = ReadFileToString(dir / "good.exr");
  deep[5] = static_cast<char>(deep[5] | 0x10);  // the multi-part flag, bit 12 of the version field
  WriteText(dir / "multipart.exr", deep);
  GB_EXPECT_ERROR(ReadExr(dir / "multipart.exr"), (dir / "multipart.exr").string(),
                  "multi-part and deep");
}

TEST(ExrReadErrors, UnsupportedChannelLayoutListsChannels) {
  ScratchDir dir("exr");
  const auto path = dir / "rgba.exr";
  ASSERT_TRUE(cv::imwrite(path.string(), cv::Mat(4, 4, CV_32FC4, cv::Scalar(1, 2, 3, 4))));
  GB_EXPECT_ERROR(ReadExr(path), path.string(), "channel", "A, B, G, R");
}

TEST(ExrWriteErrors, UnsupportedTypes) {
  ScratchDir dir("exr");
  GB_EXPECT_ERROR(WriteExr(dir / "u8.exr", cv::Mat(2, 2, CV_8UC1)), "u8.exr", "CV_32FC1");
  GB_EXPECT_ERROR(WriteExr(dir / "f4.exr", cv::Mat(2, 2, CV_32FC4)), "f4.exr");
  GB_EXPECT_ERROR(WriteExr(dir / "empty.exr", cv::Mat()), "empty.exr", "empty");
  EXPECT_FALSE(std::filesystem::exists(dir / "u8.exr"));
}

}  // namespace
}  // namespace glassbench::datasets
