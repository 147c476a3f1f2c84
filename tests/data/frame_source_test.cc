// Readers: every bad-input case names its file and line (or is skipped), image
// folders, globs, videos and the real frames in data/samples/realdata.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "beamguide/common/errors.h"
#include "beamguide/data/csv.h"
#include "beamguide/data/dataset_writer.h"
#include "beamguide/data/frame_source.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::ReadText;
using testing::WriteText;
using testing::MakeSpotFrame;

// a 5-frame dataset with truth
std::string MakeDataset(const std::string& name) {
  const std::string dir = FreshDir(name);
  DatasetManifest m;
  m.width_px = 16;
  m.height_px = 16;
  m.has_truth = true;
  DatasetWriter w(dir, m);
  Rng rng(11);
  for (int i = 0; i < 5; ++i) {
    vision::SpotTruth t;
    w.Append(MakeSpotFrame(16, 16, 7.5, 8.0, 1.2, 800, i, rng, &t), &t);
  }
  w.Finish();
  return dir;
}

// replaces the first occurrence of `from` in a file
void Edit(const fs::path& p, const std::string& from, const std::string& to) {
  std::string t = ReadText(p);
  const auto at = t.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  t.replace(at, from.size(), to);
  WriteText(p, t);
}

// reads the whole source; returns the InputError message or "" if none
std::string ErrorOf(const std::string& path, std::int64_t* frames = nullptr, bool skip = false,
                    std::vector<std::string>* warnings = nullptr) {
  ReadOptions opt;
  opt.skip_bad_frames = skip;
  opt.warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(w);
  };
  try {
    auto src = OpenFrameSource(path, opt);
    const auto all = ReadAll(*src);
    if (frames) *frames = static_cast<std::int64_t>(all.size());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetReader, MissingFrameNamesFileAndLine) {
  const std::string dir = MakeDataset("missing");
  fs::remove(fs::path(dir) / "frames/000002.png");
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("frames.csv line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("000002.png is missing"), std::string::npos) << e;
  std::int64_t n = 0;
  std::vector<std::string> warnings;
  EXPECT_EQ(ErrorOf(dir, &n, true, &warnings), "");
  EXPECT_EQ(n, 4);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("skipped"), std::string::npos);
}

TEST(DatasetReader, CorruptFrame) {
  const std::string dir = MakeDataset("corrupt");
  const fs::path f = fs::path(dir) / "frames/000001.png";
  const std::string png = ReadText(f);
  WriteText(f, png.substr(0, png.size() / 2));  // truncated
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("000001.png (" + dir + "/frames.csv line 3): cannot decode"), std::string::npos) << e;
  std::int64_t n = 0;
  EXPECT_EQ(ErrorOf(dir, &n, true), "");
  EXPECT_EQ(n, 4);
}

// A frame that cannot be opened is said to be so, with the system's reason,
// not called corrupt. Root reads any file, so this can be tested only as a user.
TEST(DatasetReader, UnreadableFrameIsNotCalledCorrupt) {
  const std::string dir = MakeDataset("unreadable");
  const fs::path f = fs::path(dir) / "frames/000002.png";
  fs::permissions(f, fs::perms::none);
  std::FILE* probe = std::fopen(f.c_str(), "rb");
  if (probe) {
    std::fclose(probe);
    fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write);
    GTEST_SKIP() << "running as a user who reads any file (root)";
  }
  const std::string e = ErrorOf(dir);
  fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NE(e.find("000002.png"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open the file (Permission denied)"), std::string::npos) << e;
  EXPECT_EQ(e.find("corrupt"), std::string::npos) << e;
}

// A folder where a frame should be is not a corrupt image either.
TEST(DatasetReader, FolderInPlaceOfAFrame) {
  const std::string dir = MakeDataset("folderframe");
  const fs::path f = fs::path(dir) / "frames/000002.png";
  fs::remove(f);
  fs::create_directory(f);
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("000002.png"), std::string::npos) << e;
  EXPECT_EQ(e.find("corrupt"), std::string::npos) << e;
}

// A huge cell is quoted by its start and its length: the message stays one short line.
TEST(DatasetReader, HugeCellIsNotEchoedWhole) {
  const std::string dir = MakeDataset("hugecell");
  const fs::path csv = fs::path(dir) / "frames.csv";
  Edit(csv, "\n2,", "\n2" + std::string(5 << 20, 'x') + ",");
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("column 'index' cannot be read ('2xxxx"), std::string::npos) << e.substr(0, 300);
  EXPECT_NE(e.find("(5242881 characters)"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 400u);
}

TEST(DatasetReader, WrongSizeFrame) {
  const std::string dir = MakeDataset("wrongsize");
  cv::imwrite(dir + "/frames/000003.png", cv::Mat(16, 17, CV_16UC1, cv::Scalar(5)));
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("line 5"), std::string::npos) << e;
  EXPECT_NE(e.find("image is 17x16, the manifest says 16x16"), std::string::npos) << e;
  cv::imwrite(dir + "/frames/000003.png", cv::Mat(16, 16, CV_8UC1, cv::Scalar(5)));
  EXPECT_NE(ErrorOf(dir).find("pixel type does not match bit_depth 16"), std::string::npos);
}

// A pixel above what the manifest's bit_depth holds is an error naming the
// frame (a 12-bit camera's frames stored in 16-bit PNG must stay below 4096).
TEST(DatasetReader, PixelAboveTheBitDepthNamesTheFrame) {
  const std::string dir = MakeDataset("bitdepth");
  Edit(fs::path(dir) / "manifest.yaml", "bit_depth: 16", "bit_depth: 12");
  EXPECT_EQ(ErrorOf(dir), "");  // the synthetic frames fit in 12 bits
  cv::Mat frame(16, 16, CV_16UC1, cv::Scalar(100));
  frame.at<std::uint16_t>(3, 4) = 5000;
  cv::imwrite(dir + "/frames/000002.png", frame);
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("000002.png (" + dir + "/frames.csv line 4): pixel value 5000 is above the 4095 that bit_depth 12"),
            std::string::npos)
      << e;
  std::int64_t n = 0;
  EXPECT_EQ(ErrorOf(dir, &n, true), "");
  EXPECT_EQ(n, 4);
}

TEST(DatasetReader, UnparsableRows) {
  const std::string dir = MakeDataset("badrow");
  const fs::path csv = fs::path(dir) / "frames.csv";
  const std::string original = ReadText(csv);
  Edit(csv, "\n2,", "\n2x,");
  std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("frames.csv line 4: column 'index' cannot be read ('2x')"), std::string::npos) << e;
  WriteText(csv, original);
  Edit(csv, "frames/000004.png,", "frames/000004.png,,");
  e = ErrorOf(dir);
  EXPECT_NE(e.find("line 6: expected 14 cells, found 15"), std::string::npos) << e;
  std::int64_t n = 0;
  EXPECT_EQ(ErrorOf(dir, &n, true), "");
  EXPECT_EQ(n, 4);
  WriteText(csv, original);
  Edit(csv, "index,time_s", "idx,time_s");
  EXPECT_NE(ErrorOf(dir).find("line 1: header does not match"), std::string::npos);
}

// sets cell `column` of line `line` (1 = the header) of a CSV file
void SetCell(const fs::path& p, int line, std::size_t column, const std::string& value) {
  std::stringstream in(ReadText(p));
  std::string out;
  int n = 0;
  for (std::string row; std::getline(in, row);) {
    if (++n == line) {
      std::vector<std::string> cells;
      ASSERT_TRUE(SplitCsvLine(row, cells));
      cells.at(column) = value;
      row.clear();
      for (const auto& c : cells) row += (row.empty() ? "" : ",") + c;
    }
    out += row + "\n";
  }
  WriteText(p, out);
}

TEST(DatasetReader, NonFiniteTimeOrTruthNamesLineAndColumn) {
  const std::string dir = MakeDataset("nonfinite");
  const fs::path csv = fs::path(dir) / "frames.csv";
  const std::string original = ReadText(csv);
  const std::vector<std::tuple<std::size_t, std::string, std::string>> cases = {
      {1, "time_s", "nan"}, {6, "u_px", "nan"}, {7, "v_px", "-nan"}, {10, "signal_e", "inf"}, {13, "incidence_rad", "-inf"}};
  for (const auto& [column, name, value] : cases) {
    SCOPED_TRACE(name);
    WriteText(csv, original);
    SetCell(csv, 4, column, value);
    const std::string e = ErrorOf(dir);
    EXPECT_NE(e.find(dir + "/frames.csv line 4: column '" + name + "' is not a finite number ('" + value + "')"),
              std::string::npos) << e;
    std::int64_t n = 0;
    std::vector<std::string> warnings;
    EXPECT_EQ(ErrorOf(dir, &n, true, &warnings), "");
    EXPECT_EQ(n, 4);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("is not a finite number ('" + value + "') (skipped)"), std::string::npos) << warnings[0];
  }
}

TEST(DatasetReader, PathsOutsideTheFolder) {
  const std::string dir = MakeDataset("escape");
  const fs::path csv = fs::path(dir) / "frames.csv";
  const std::string original = ReadText(csv);
  fs::copy_file(fs::path(dir) / "frames/000000.png", fs::path(dir).parent_path() / "outside.png",
                fs::copy_options::overwrite_existing);
  for (const std::string& bad : {std::string("../outside.png"), std::string("frames/../../outside.png"),
                                 (fs::path(dir).parent_path() / "outside.png").string()}) {
    WriteText(csv, original);
    Edit(csv, "frames/000001.png", bad);
    const std::string e = ErrorOf(dir);
    EXPECT_NE(e.find("line 3: file '" + bad + "' points outside the dataset folder"), std::string::npos) << e;
  }
  // a symbolic link that leaves the folder
  WriteText(csv, original);
  fs::create_symlink(fs::path(dir).parent_path() / "outside.png", fs::path(dir) / "frames/link.png");
  Edit(csv, "frames/000001.png", "frames/link.png");
  EXPECT_NE(ErrorOf(dir).find("points outside"), std::string::npos);
}

TEST(DatasetReader, FrameCountMustMatchACompleteManifest) {
  const std::string dir = MakeDataset("count");
  Edit(fs::path(dir) / "manifest.yaml", "frame_count: 5", "frame_count: 6");
  const std::string e = ErrorOf(dir);
  EXPECT_NE(e.find("frame_count is 6 but"), std::string::npos) << e;
  EXPECT_NE(e.find("has 5 rows"), std::string::npos) << e;
}

TEST(DatasetReader, MissingCsvOrManifest) {
  std::string dir = MakeDataset("nocsv");
  fs::remove(fs::path(dir) / "frames.csv");
  EXPECT_NE(ErrorOf(dir).find("frames.csv: missing"), std::string::npos);
  dir = MakeDataset("nomanifest");
  fs::remove(fs::path(dir) / "manifest.yaml");
  EXPECT_NE(ErrorOf(dir).find("no manifest.yaml"), std::string::npos);
  EXPECT_NE(ErrorOf(dir + "/nothing_here").find("no such file or folder"), std::string::npos);
}

TEST(ImageFolder, MixedFormatsInNaturalOrder) {
  const std::string dir = FreshDir("folder");
  cv::Mat a(10, 12, CV_16UC1, cv::Scalar(1000));
  cv::imwrite(dir + "/f_10.png", a);
  cv::imwrite(dir + "/f_2.tif", a);
  cv::imwrite(dir + "/f_1.pgm", a);
  WriteText(dir + "/notes.txt", "not an image");
  auto src = OpenFrameSource(dir);
  EXPECT_EQ(src->info().kind, "images");
  EXPECT_EQ(src->info().manifest.width_px, 12);
  EXPECT_EQ(src->info().manifest.bit_depth, 16);
  const auto all = ReadAll(*src);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(fs::path(all[0].file).filename(), "f_1.pgm");
  EXPECT_EQ(fs::path(all[1].file).filename(), "f_2.tif");
  EXPECT_EQ(fs::path(all[2].file).filename(), "f_10.png");
  for (const auto& r : all) EXPECT_EQ(cv::norm(r.frame.image, a, cv::NORM_INF), 0.0);
  // 8-bit BMP in a 16-bit folder, wrong size, corrupt: each named
  cv::imwrite(dir + "/f_11.bmp", cv::Mat(10, 12, CV_8UC1, cv::Scalar(3)));
  EXPECT_NE(ErrorOf(dir).find("f_11.bmp: bit depth differs"), std::string::npos);
  cv::imwrite(dir + "/f_11.bmp", cv::Mat(11, 12, CV_8UC1, cv::Scalar(3)));
  EXPECT_NE(ErrorOf(dir).find("f_11.bmp: image is 12x11, the first frame was 12x10"), std::string::npos);
  WriteText(dir + "/f_11.bmp", "BM garbage");
  EXPECT_NE(ErrorOf(dir).find("f_11.bmp: cannot decode"), std::string::npos);
  std::int64_t n = 0;
  EXPECT_EQ(ErrorOf(dir, &n, true), "");
  EXPECT_EQ(n, 3);
  // a glob picks a subset
  fs::remove(dir + "/f_11.bmp");
  auto glob = OpenFrameSource(dir + "/f_1*");
  const auto picked = ReadAll(*glob);
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_EQ(fs::path(picked[1].file).filename(), "f_10.png");
  EXPECT_NE(ErrorOf(dir + "/zz*.png").find("no file matches"), std::string::npos);
  EXPECT_NE(ErrorOf(FreshDir("empty")).find("holds no images"), std::string::npos);
}

TEST(ImageFolder, NaturalLess) {
  EXPECT_TRUE(NaturalLess("z_2p0mm.png", "z_10p0mm.png"));
  EXPECT_TRUE(NaturalLess("z_0p5mm.png", "z_1p0mm.png"));
  EXPECT_FALSE(NaturalLess("z_10p0mm.png", "z_9p5mm.png"));
  EXPECT_TRUE(NaturalLess("a", "b"));
}

TEST(Video, ReadsFramesAsGrey) {
  const std::string dir = FreshDir("video");
  const std::string path = dir + "/clip.avi";
  {
    cv::VideoWriter vw(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(64, 48), true);
    ASSERT_TRUE(vw.isOpened());
    for (int i = 0; i < 6; ++i) vw.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(20 * i, 20 * i, 20 * i)));
  }
  auto src = OpenFrameSource(path);
  EXPECT_EQ(src->info().kind, "video");
  const auto all = ReadAll(*src);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[3].frame.image.type(), CV_8UC1);
  EXPECT_EQ(all[3].frame.image.cols, 64);
  EXPECT_NEAR(all[3].frame.image.at<std::uint8_t>(10, 10), 60, 3);
  // frame k was shown at k / fps (25 fps): no frame shares the time of the one before it
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(all[k].frame.index, static_cast<std::int64_t>(k));
    EXPECT_NEAR(all[k].frame.time_s, static_cast<double>(k) / 25.0, 1e-6) << "frame " << k;
  }
  WriteText(dir + "/broken.avi", "not a video");
  EXPECT_NE(ErrorOf(dir + "/broken.avi").find("cannot open as a video"), std::string::npos);
}

TEST(RealData, FokuspokusFolderAsShipped) {
  auto src = OpenFrameSource(std::string(BEAMGUIDE_SAMPLES_DIR) + "/realdata/fokuspokus-real1");
  const auto all = ReadAll(*src);
  ASSERT_EQ(all.size(), 25u);  // z = 0 .. 12 mm in 0.5 mm steps
  EXPECT_EQ(all[0].frame.image.cols, 260);
  EXPECT_EQ(all[0].frame.image.rows, 180);
  EXPECT_EQ(all[0].frame.bit_depth, 8);
  EXPECT_EQ(fs::path(all[2].file).filename(), "z_1p0mm.png");
  EXPECT_EQ(fs::path(all.back().file).filename(), "z_12p0mm.png");
}

}  // namespace
}  // namespace beamguide::data
