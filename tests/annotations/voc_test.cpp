#include "annotations/voc.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/test_files.h"

namespace ldy::annotations {
namespace {

namespace fs = std::filesystem;

using testing::fresh_dir;

std::string run(const std::string& command) {
  std::array<char, 512> buffer;
  std::string out;
  std::unique_ptr<FILE, decltype(&pclose)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  while (fgets(buffer.data(), int(buffer.size()), pipe.get())) out += buffer.data();
  return out;
}

VocAnnotation sample() {
  VocAnnotation a;
  a.folder = "JPEGImages";
  a.filename = "seq0001_00042.jpg";
  a.width = 1280;
  a.height = 720;
  VocObject o;
  o.box = {600, 321, 655, 377};
  o.truncated = true;
  a.objects.push_back(o);
  VocObject small;
  small.box = {10, 20, 14, 23};
  small.difficult = true;
  a.objects.push_back(small);
  return a;
}

TEST(Voc, RoundTripsThroughPugixml) {
  const fs::path path = fresh_dir("voc") / "a.xml";
  const VocAnnotation a = sample();
  write_voc(path.string(), a);
  const VocAnnotation b = read_voc(path.string());
  EXPECT_EQ(b.filename, a.filename);
  EXPECT_EQ(b.width, 1280);
  EXPECT_EQ(b.height, 720);
  EXPECT_EQ(b.depth, 3);
  ASSERT_EQ(b.objects.size(), 2u);
  EXPECT_EQ(b.objects[0].name, "marker");
  EXPECT_TRUE(b.objects[0].truncated);
  EXPECT_FALSE(b.objects[0].difficult);
  EXPECT_EQ(b.objects[0].box.xmin, 600);
  EXPECT_EQ(b.objects[0].box.ymax, 377);
  EXPECT_TRUE(b.objects[1].difficult);
}

// An independent reader, written the way torchvision's VOCDetection reads VOC
// (Python's xml.etree), must see the same boxes.
TEST(Voc, IndependentPythonReaderSeesTheSameBoxes) {
  const fs::path path = fresh_dir("voc_python") / "a.xml";
  write_voc(path.string(), sample());
  const std::string out =
      run("python3 " + std::string(LDY_SOURCE_DIR) + "/tests/annotations/read_voc.py " + path.string());
  EXPECT_EQ(out,
            "seq0001_00042.jpg 1280 720 3\n"
            "marker 1 0 600 321 655 377\n"
            "marker 0 1 10 20 14 23\n");
}

TEST(Voc, ContinuousBoxesBecomeOneBasedInclusivePixels) {
  // A box covering exactly pixels 10..19 (0-based) in continuous coordinates
  // spans [9.5, 19.5]; VOC calls those pixels 11..20.
  const VocBox b = voc_box_from_continuous({9.5, 4.5, 19.5, 7.5}, 100, 50);
  EXPECT_EQ(b.xmin, 11);
  EXPECT_EQ(b.xmax, 20);
  EXPECT_EQ(b.ymin, 6);
  EXPECT_EQ(b.ymax, 8);
  // Clipped to the image: the whole image is 1..W.
  const VocBox full = voc_box_from_continuous({-0.5, -0.5, 99.5, 49.5}, 100, 50);
  EXPECT_EQ(full.xmin, 1);
  EXPECT_EQ(full.xmax, 100);
  EXPECT_EQ(full.ymax, 50);
}

FrameRecord record_with_box(std::array<double, 4> box, double visible) {
  FrameRecord r;
  r.image = "x.jpg";
  r.image_width = 1280;
  r.image_height = 720;
  r.bbox_px = box;
  r.bbox_unclipped_px = box;
  r.visible_fraction = visible;
  return r;
}

TEST(Voc, NegativesTruncationAndDifficult) {
  FrameRecord negative;
  negative.image = "n.jpg";
  negative.image_width = 1280;
  negative.image_height = 720;
  EXPECT_TRUE(voc_from_record(negative, "JPEGImages").objects.empty());

  const auto plain = voc_from_record(record_with_box({600, 300, 660, 360}, 1.0), "JPEGImages");
  ASSERT_EQ(plain.objects.size(), 1u);
  EXPECT_FALSE(plain.objects[0].truncated);
  EXPECT_FALSE(plain.objects[0].difficult);

  FrameRecord cut = record_with_box({1250, 300, 1279.5, 360}, 0.6);
  cut.bbox_unclipped_px = std::array<double, 4>{1250, 300, 1310, 360};
  const auto truncated = voc_from_record(cut, "JPEGImages");
  EXPECT_TRUE(truncated.objects[0].truncated);
  EXPECT_EQ(truncated.objects[0].box.xmax, 1280);

  EXPECT_TRUE(voc_from_record(record_with_box({600, 300, 606, 306}, 1.0), "J").objects[0].difficult);  // 6 px
  EXPECT_TRUE(voc_from_record(record_with_box({600, 300, 660, 360}, 0.3), "J").objects[0].difficult);  // hidden
}

TEST(Voc, BadFilesNameFileLineAndField) {
  const fs::path dir = fresh_dir("voc_bad");
  auto error_of = [&](const std::string& text) {
    const fs::path p = dir / "bad.xml";
    std::ofstream(p) << text;
    try {
      read_voc(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = "<annotation>\n<filename>a.jpg</filename>\n<size><width>10</width><height>10</height></size>\n";
  EXPECT_NE(error_of(head + "<object>\n<name>marker</name>\n<bndbox><xmin>1</xmin><ymin>1</ymin><xmax>x</xmax><ymax>4</ymax></bndbox>\n</object>\n</annotation>").find("bndbox.xmax"),
            std::string::npos);
  EXPECT_NE(error_of(head + "<object>\n<name>marker</name>\n</object>\n</annotation>").find(":4: object.bndbox"),
            std::string::npos);
  EXPECT_NE(error_of("<annotation>\n<filename>a.jpg</filename>\n<size>\n</annotation>").find("not well-formed"),
            std::string::npos);
  EXPECT_NE(error_of("<notvoc/>").find("annotation"), std::string::npos);
  EXPECT_THROW(read_voc((dir / "missing.xml").string()), std::runtime_error);
}

}  // namespace
}  // namespace ldy::annotations
