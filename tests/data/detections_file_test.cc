// The detections-file reader: replay's columns read back, frames matched by
// index or file, and every bad file an InputError naming the file and line
// (or, for a frame without a row, the documented rule: not found).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "beamguide/common/errors.h"
#include "beamguide/data/detections_file.h"
#include "tests/data/test_frames.h"

namespace beamguide::data {
namespace {

using testing::FreshDir;
using testing::WriteText;

// three dataset frames, indices 10, 11, 12, as a raw dataset names them
std::vector<FrameRecord> Frames() {
  std::vector<FrameRecord> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[i].frame.index = 10 + i;
    frames[i].file = "frames.raw#" + std::to_string(i);
  }
  return frames;
}

const std::string kHeader = "frame,file,found,u_px,v_px,sigma_u_px,sigma_v_px,signal,status\n";

// writes `text` as a detections file and returns its path
std::string File(const std::string& name, const std::string& text) {
  const std::string path = FreshDir("detections_" + name) + "/mine.csv";
  WriteText(path, text);
  return path;
}

// the message of the InputError reading `text` throws ("" if none)
std::string ErrorOf(const std::string& name, const std::string& text) {
  const std::string path = File(name, text);
  try {
    ReadDetections(path, Frames());
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;  // names the file
    return what;
  }
  return "";
}

TEST(DetectionsFile, ReadsReplaysColumnsByFrame) {
  const std::string path = File("replay", kHeader +
                                              "12,frames.raw#2,1,30.5,20.25,0.1,0.2,900,found\n"
                                              "10,frames.raw#0,0,nan,nan,0,0,nan,no_spot\r\n"
                                              "11,,1,31,21,,,,found\n");
  const Detections d = ReadDetections(path, Frames());
  EXPECT_EQ(d.key, "frame");
  EXPECT_EQ(d.rows, 3);
  EXPECT_TRUE(d.missing.empty());
  ASSERT_EQ(d.answers.size(), 3u);
  EXPECT_FALSE(d.answers[0].found());
  EXPECT_TRUE(d.answers[1].found());
  EXPECT_EQ(d.answers[1].u_px, 31.0);
  EXPECT_TRUE(d.answers[2].found());
  EXPECT_EQ(d.answers[2].u_px, 30.5);
  EXPECT_EQ(d.answers[2].v_px, 20.25);
  EXPECT_DOUBLE_EQ(d.answers[2].cov_vv_px2, 0.04);
  EXPECT_EQ(d.answers[2].signal, 900.0);
}

TEST(DetectionsFile, MatchesByFileWithoutAFrameColumnAndReadsACovariance) {
  const std::string path = File("by_file", "file,found,u_px,v_px,cov_uu_px2,cov_uv_px2,cov_vv_px2\n"
                                           "frames.raw#1,1,5,6,0.5,0.1,0.25\n");
  const Detections d = ReadDetections(path, Frames());
  EXPECT_EQ(d.key, "file");
  EXPECT_TRUE(d.answers[1].found());
  EXPECT_EQ(d.answers[1].cov_uv_px2, 0.1);
  EXPECT_EQ(d.answers[1].cov_vv_px2, 0.25);
}

TEST(DetectionsFile, SkipsTheByteOrderMarkOfASpreadsheetExport) {
  const Detections d = ReadDetections(File("bom", "\xEF\xBB\xBF" "frame,found,u_px,v_px\r\n11,1,31,21\r\n"), Frames());
  EXPECT_EQ(d.key, "frame");
  EXPECT_TRUE(d.answers[1].found());
}

TEST(DetectionsFile, AFrameWithoutARowIsNotFoundAndListed) {
  const Detections d = ReadDetections(File("missing", kHeader + "11,,1,31,21,,,,found\n"), Frames());
  EXPECT_EQ(d.missing, (std::vector<std::int64_t>{10, 12}));
  EXPECT_FALSE(d.answers[0].found());
  EXPECT_FALSE(d.answers[2].found());
  EXPECT_TRUE(d.answers[1].found());
}

TEST(DetectionsFile, AFrameGivenTwiceNamesBothLines) {
  const std::string e = ErrorOf("duplicate", kHeader + "11,,1,31,21,,,,\n10,,0,,,,,,\n11,,1,31,21,,,,\n");
  EXPECT_NE(e.find("line 4: frame 11 (frames.raw#1) is given twice (first on line 2)"), std::string::npos) << e;
}

TEST(DetectionsFile, AFrameNotInTheDatasetIsAnError) {
  const std::string e = ErrorOf("unknown_frame", kHeader + "10,,0,,,,,,\n13,,1,31,21,,,,\n");
  EXPECT_NE(e.find("line 3: frame 13 is not in the dataset"), std::string::npos) << e;
}

TEST(DetectionsFile, AFileNotInTheDatasetIsAnError) {
  const std::string e = ErrorOf("unknown_file", "file,found,u_px,v_px\nframes.raw#7,1,3,4\n");
  EXPECT_NE(e.find("line 2: file 'frames.raw#7' is not a frame of the dataset"), std::string::npos) << e;
}

TEST(DetectionsFile, AFileCellNamingAnotherFrameIsAnError) {
  const std::string e = ErrorOf("file_mismatch", kHeader + "10,frames.raw#1,0,,,,,,\n");
  EXPECT_NE(e.find("line 2: frame 10 is 'frames.raw#0' in the dataset, not 'frames.raw#1'"), std::string::npos) << e;
}

TEST(DetectionsFile, ANanCentreOnAFoundFrameIsAnError) {
  const std::string e = ErrorOf("nan", kHeader + "10,,1,nan,21,,,,\n");
  EXPECT_NE(e.find("line 2: u_px is nan on a found frame"), std::string::npos) << e;
}

TEST(DetectionsFile, AnEmptyCentreOnAFoundFrameIsAnError) {
  const std::string e = ErrorOf("empty_centre", kHeader + "10,,1,3,,,,,\n");
  EXPECT_NE(e.find("line 2: v_px is empty on a found frame"), std::string::npos) << e;
}

TEST(DetectionsFile, AnUnparsableCellIsAnError) {
  const std::string e = ErrorOf("unparsable", kHeader + "10,,0,,,,,,\n11,,1,31.5px,21,,,,\n");
  EXPECT_NE(e.find("line 3: u_px '31.5px' is not a number"), std::string::npos) << e;
  const std::string flag = ErrorOf("bad_flag", kHeader + "10,,yes,1,2,,,,\n");
  EXPECT_NE(flag.find("line 2: found 'yes' is not 0 or 1"), std::string::npos) << flag;
  const std::string index = ErrorOf("bad_index", kHeader + "ten,,0,,,,,,\n");
  EXPECT_NE(index.find("line 2: frame 'ten' is not an integer"), std::string::npos) << index;
}

TEST(DetectionsFile, AnUnknownColumnIsAnErrorListingTheColumns) {
  const std::string e = ErrorOf("unknown_column", "frame,found,u_pix,v_px\n10,0,,\n");
  EXPECT_NE(e.find("line 1: unknown column 'u_pix' (the columns are frame, file, found, u_px"), std::string::npos)
      << e;
}

TEST(DetectionsFile, AMissingRequiredColumnIsAnError) {
  EXPECT_NE(ErrorOf("no_v", "frame,found,u_px\n10,0,1\n").find("line 1: no column 'v_px'"), std::string::npos);
  EXPECT_NE(ErrorOf("no_key", "found,u_px,v_px\n0,1,2\n").find("line 1: no column 'frame' or 'file'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("twice", "frame,found,u_px,v_px,u_px\n").find("line 1: column 'u_px' appears twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("empty", "").find("empty file"), std::string::npos);
}

TEST(DetectionsFile, ARowWithTheWrongNumberOfCellsIsAnError) {
  const std::string e = ErrorOf("cells", kHeader + "10,,0,,,,,,\n11,,1,31,21\n");
  EXPECT_NE(e.find("line 3: 5 cells, the header has 9"), std::string::npos) << e;
}

}  // namespace
}  // namespace beamguide::data
