#include "annotations/exporters.h"

#include <gtest/gtest.h>

namespace ldy::annotations {
namespace {

TEST(Yolo, MatchesTheDarknetConversionAndRoundTrips) {
  const VocBox box{101, 51, 200, 150};
  const YoloBox y = yolo_from_voc(box, 1000, 500);
  // Darknet voc_label.py: x = (xmin + xmax) / 2 - 1, w = xmax - xmin, over the size.
  EXPECT_DOUBLE_EQ(y.cx, (150.5 - 1) / 1000.0);
  EXPECT_DOUBLE_EQ(y.cy, (100.5 - 1) / 500.0);
  EXPECT_DOUBLE_EQ(y.w, 99.0 / 1000.0);
  EXPECT_DOUBLE_EQ(y.h, 99.0 / 500.0);
  VocAnnotation voc;
  voc.width = 1000;
  voc.height = 500;
  voc.objects.push_back({"marker", "Unspecified", false, false, box});
  voc.objects.push_back({"marker", "Unspecified", false, false, VocBox{1, 1, 1000, 500}});
  const auto parsed = parse_yolo_label(yolo_label_text(voc), "label.txt");
  ASSERT_EQ(parsed.size(), 2u);
  for (size_t i = 0; i < parsed.size(); ++i) {
    const VocBox back = voc_from_yolo(parsed[i], 1000, 500);
    EXPECT_EQ(back.xmin, voc.objects[i].box.xmin);
    EXPECT_EQ(back.ymin, voc.objects[i].box.ymin);
    EXPECT_EQ(back.xmax, voc.objects[i].box.xmax);
    EXPECT_EQ(back.ymax, voc.objects[i].box.ymax);
    EXPECT_EQ(parsed[i].class_id, 0);
  }
  EXPECT_THROW(parse_yolo_label("0 0.5 0.5 0.1\n", "bad.txt"), std::runtime_error);
  EXPECT_TRUE(parse_yolo_label("", "negative.txt").empty());
}

TEST(Coco, DocumentHasStandardFieldsAndOurExtrasApart) {
  DatasetImage a;
  a.id = "seq0000_00001";
  a.voc.filename = "seq0000_00001.jpg";
  a.voc.width = 1280;
  a.voc.height = 720;
  a.voc.objects.push_back({"marker", "Unspecified", false, false, VocBox{601, 301, 660, 360}});
  FrameRecord r;
  r.image = "JPEGImages/seq0000_00001.jpg";
  r.center_px = std::array<double, 2>{630.0, 330.0};
  r.direction_deg = 12.0;
  r.visible_fraction = 1.0;
  a.record = &r;
  DatasetImage negative;
  negative.id = "seq0000_00002";
  negative.voc.filename = "seq0000_00002.jpg";
  negative.voc.width = 1280;
  negative.voc.height = 720;
  const nlohmann::json doc = coco_document({&a, &negative});
  ASSERT_EQ(doc["images"].size(), 2u);
  ASSERT_EQ(doc["annotations"].size(), 1u);
  const auto& ann = doc["annotations"][0];
  EXPECT_EQ(ann["image_id"], 1);
  EXPECT_EQ(ann["category_id"], 1);
  EXPECT_EQ(ann["iscrowd"], 0);
  // xywh from VOC's 1-based inclusive box: x = xmin - 1, w = xmax - xmin + 1.
  EXPECT_EQ(ann["bbox"], nlohmann::json({600.0, 300.0, 60.0, 60.0}));
  EXPECT_DOUBLE_EQ(ann["area"].get<double>(), 3600.0);
  EXPECT_EQ(ann["ldy"]["direction_deg"], 12.0);
  EXPECT_EQ(doc["categories"][0]["name"], "marker");
  // Round trip: the VOC box comes back from the COCO box.
  const auto bbox = ann["bbox"].get<std::array<double, 4>>();
  EXPECT_EQ(int(bbox[0]) + 1, 601);
  EXPECT_EQ(int(bbox[0] + bbox[2]), 660);
  // Standard keys only at the top of each annotation, besides "ldy".
  for (const auto& [key, value] : ann.items())
    EXPECT_TRUE(key == "id" || key == "image_id" || key == "category_id" || key == "bbox" ||
                key == "area" || key == "iscrowd" || key == "ldy")
        << key;
}

}  // namespace
}  // namespace ldy::annotations
