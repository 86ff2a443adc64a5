#include "annotations/frame_record.h"

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/test_files.h"

#include "annotations/atomic_file.h"

namespace ldy::annotations {
namespace {

namespace fs = std::filesystem;

using testing::fresh_dir;

TEST(FrameRecord, RoundTripsThroughJsonLines) {
  FrameRecord a;
  a.image = "frame_00001.png";
  a.frame = 1;
  a.time_s = 1.0 / 30;
  a.center_px = std::array<double, 2>{640.25, 360.75};
  a.direction_deg = 67.5;
  a.bbox_px = std::array<double, 4>{600, 320, 680, 400};
  a.visible_fraction = 0.75;
  a.altitude_m = 12.5;
  FrameRecord b;
  b.image = "frame_00002.png";  // a negative: no centre, no box
  const fs::path path = fresh_dir("records") / "gt.jsonl";
  write_records(path.string(), {a, b});
  const auto back = read_records(path.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].image, a.image);
  EXPECT_EQ(back[0].center_px, a.center_px);
  EXPECT_EQ(back[0].direction_deg, a.direction_deg);
  EXPECT_EQ(back[0].bbox_px, a.bbox_px);
  EXPECT_DOUBLE_EQ(back[0].visible_fraction, 0.75);
  EXPECT_EQ(back[0].altitude_m, 12.5);
  EXPECT_FALSE(back[1].center_px.has_value());
  EXPECT_FALSE(back[1].bbox_px.has_value());
}

TEST(FrameRecord, BrokenLineNamesFileLineAndField) {
  const fs::path path = fresh_dir("broken") / "gt.jsonl";
  std::ofstream(path) << "{\"image\": \"a.png\"}\n\n{\"image\": \"b.png\", \"center_px\": [1]}\n";
  try {
    read_records(path.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string() + ":3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("center_px"), std::string::npos) << msg;
  }
  std::ofstream(path) << "{\"image\": \"a.png\"\n";
  EXPECT_THROW(read_records(path.string()), std::runtime_error);
  std::ofstream(path) << "{\"frame\": 3}\n";
  EXPECT_THROW(read_records(path.string()), std::runtime_error);
}

TEST(FrameRecord, AnglesOutOfRangeAndInfinitiesNameTheLineAndField) {
  const fs::path path = fresh_dir("angles") / "pred.jsonl";
  auto error_of = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      read_records(path.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // eval used to take 1e300 as a 0 deg error, and 1e309 (infinity) as a number.
  std::string e = error_of("{\"image\": \"a.png\", \"direction_deg\": 10}\n{\"image\": \"b.png\", \"direction_deg\": 1e300}\n");
  EXPECT_NE(e.find(path.string() + ":2: field 'direction_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find("not an angle"), std::string::npos) << e;
  // 1e309 overflows the parser (nlohmann's out_of_range, which used to
  // escape without the file and line).
  e = error_of("{\"image\": \"a.png\"}\n{\"image\": \"b.png\", \"center_px\": [1e309, 2]}\n");
  EXPECT_NE(e.find(path.string() + ":2: not valid JSON"), std::string::npos) << e;
  EXPECT_NE(e.find("1e309"), std::string::npos) << e;
  EXPECT_EQ(error_of("{\"image\": \"a.png\", \"direction_deg\": -179.5}\n{\"image\": \"b.png\", \"direction_deg\": 359.9}\n"), "");
}

TEST(AtomicFile, WriteBytesReportsAFileSizeLimitAndLeavesNothing) {
  const fs::path dir = fresh_dir("bytes");
  const std::string data(300000, 'x');
  write_bytes_atomically((dir / "ok.bin").string(), data.data(), data.size());
  EXPECT_EQ(fs::file_size(dir / "ok.bin"), data.size());
  // A 100 KB file size limit (as `ulimit -f 100`), the signal ignored: the
  // write fails with EFBIG, which must be an error naming the file.
  struct rlimit old_limit;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limit = old_limit;
  limit.rlim_cur = 100 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string message;
  try {
    write_bytes_atomically((dir / "big.bin").string(), data.data(), data.size());
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(message.find((dir / "big.bin").string() + ": write failed"), std::string::npos) << message;
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir / "big.bin"));
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "ok.bin");
}

TEST(AtomicFile, FailedWriteLeavesNothing) {
  const fs::path dir = fresh_dir("atomic");
  const fs::path target = dir / "out.txt";
  EXPECT_THROW(write_atomically(target.string(),
                                [](const std::string& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw std::runtime_error("disk full");
                                }),
               std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  write_text_atomically(target.string(), "whole\n");
  std::ifstream in(target);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "whole");
  EXPECT_THROW(write_text_atomically((dir / "no_such_dir" / "x.txt").string(), "x"), std::runtime_error);
}

TEST(AtomicFile, RenameOntoAFolderSaysWhyAndLeavesNothing) {
  // `ldy track --out DIR` once said "cannot rename temporary file into place: Success".
  const fs::path dir = fresh_dir("atomic_onto_folder");
  fs::create_directories(dir / "results.jsonl" / "inside");
  try {
    write_text_atomically((dir / "results.jsonl").string(), "x\n");
    ADD_FAILURE() << "wrote over a folder";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("results.jsonl: cannot rename temporary file into place: Is a directory"), std::string::npos)
        << what;
  }
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "results.jsonl");
}

}  // namespace
}  // namespace ldy::annotations
