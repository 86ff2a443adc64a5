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
  const auto parsed = parse_yolo_label(yolo_label_text(voc, false), "label.txt");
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

DatasetImage image_with_marker(const std::string& id, const FrameRecord* record) {
  DatasetImage a;
  a.id = id;
  a.voc.filename = id + ".jpg";
  a.voc.width = 1280;
  a.voc.height = 720;
  a.voc.objects.push_back({"marker", "Unspecified", false, false, VocBox{601, 301, 660, 360}});
  a.record = record;
  return a;
}

TEST(Yolo, DifficultObjectsAreDroppedAsTheReadersConvertersDoUnlessKept) {
  VocAnnotation voc;
  voc.width = 1000;
  voc.height = 500;
  voc.objects.push_back({"marker", "Unspecified", false, true, VocBox{101, 51, 105, 55}});
  voc.objects.push_back({"marker", "Unspecified", false, false, VocBox{201, 51, 300, 150}});
  const auto kept = parse_yolo_label(yolo_label_text(voc, true), "kept.txt");
  const auto dropped = parse_yolo_label(yolo_label_text(voc, false), "dropped.txt");
  ASSERT_EQ(kept.size(), 2u);
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_DOUBLE_EQ(dropped[0].cx, kept[1].cx);
}

TEST(Coco, DocumentHasStandardFieldsExactBoxesAndOurExtrasApart) {
  FrameRecord r;
  r.image = "JPEGImages/seq0000_00001.jpg";
  r.center_px = std::array<double, 2>{630.0, 330.0};
  r.direction_deg = 12.0;
  r.bbox_px = std::array<double, 4>{600.12, 299.87, 659.49, 359.25};  // continuous, pixel centres
  r.visible_fraction = 1.0;
  DatasetImage a = image_with_marker("seq0000_00001", &r);
  DatasetImage negative;
  negative.id = "seq0000_00002";
  negative.voc.filename = "seq0000_00002.jpg";
  negative.voc.width = 1280;
  negative.voc.height = 720;
  DatasetImage b = image_with_marker("seq0000_00003", &r);
  std::vector<DatasetImage*> all = {&a, &negative, &b};
  assign_coco_ids(all);
  // A split file with the second and third image keeps their ids.
  const nlohmann::json doc = coco_document({&negative, &b});
  ASSERT_EQ(doc["images"].size(), 2u);
  EXPECT_EQ(doc["images"][0]["id"], 2);
  EXPECT_EQ(doc["images"][1]["id"], 3);
  ASSERT_EQ(doc["annotations"].size(), 1u);
  const auto& ann = doc["annotations"][0];
  EXPECT_EQ(ann["id"], 2);  // the first image's object took id 1
  EXPECT_EQ(ann["image_id"], 3);
  EXPECT_EQ(ann["category_id"], 1);
  EXPECT_EQ(ann["iscrowd"], 0);
  // The exact box, moved from pixel centres to COCO's corner origin, not rounded.
  const auto bbox = ann["bbox"].get<std::array<double, 4>>();
  EXPECT_DOUBLE_EQ(bbox[0], 600.62);
  EXPECT_DOUBLE_EQ(bbox[1], 300.37);
  EXPECT_DOUBLE_EQ(bbox[2], 659.49 - 600.12);
  EXPECT_DOUBLE_EQ(bbox[3], 359.25 - 299.87);
  EXPECT_DOUBLE_EQ(ann["area"].get<double>(), bbox[2] * bbox[3]);
  const auto polygon = ann["segmentation"][0].get<std::vector<double>>();
  ASSERT_EQ(polygon.size(), 8u);
  EXPECT_DOUBLE_EQ(polygon[0], bbox[0]);
  EXPECT_DOUBLE_EQ(polygon[4], bbox[0] + bbox[2]);
  EXPECT_DOUBLE_EQ(polygon[5], bbox[1] + bbox[3]);
  EXPECT_EQ(ann["ldy"]["direction_deg"], 12.0);
  EXPECT_EQ(ann["ldy"]["exact_box"], true);
  EXPECT_EQ(doc["categories"][0]["name"], "marker");
  // Standard keys only at the top of each annotation, besides "ldy".
  for (const auto& [key, value] : ann.items())
    EXPECT_TRUE(key == "id" || key == "image_id" || key == "category_id" || key == "bbox" || key == "area" ||
                key == "segmentation" || key == "iscrowd" || key == "ldy")
        << key;
}

TEST(Coco, ForeignDatasetBoxesComeFromVocAsDetectronConvertsThem) {
  DatasetImage a = image_with_marker("img1", nullptr);
  std::vector<DatasetImage*> all = {&a};
  assign_coco_ids(all);
  const nlohmann::json doc = coco_document({&a});
  // xywh from VOC's 1-based inclusive box: x = xmin - 1, w = xmax - xmin + 1.
  EXPECT_EQ(doc["annotations"][0]["bbox"], nlohmann::json({600.0, 300.0, 60.0, 60.0}));
  EXPECT_DOUBLE_EQ(doc["annotations"][0]["area"].get<double>(), 3600.0);
  EXPECT_EQ(doc["annotations"][0]["ldy"]["exact_box"], false);
}

TEST(Coco, AnImageWithoutIdsIsALogicError) {
  DatasetImage a = image_with_marker("img1", nullptr);
  EXPECT_THROW(coco_document({&a}), std::logic_error);
}

}  // namespace
}  // namespace ldy::annotations
