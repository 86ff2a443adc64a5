#include "annotations/exporters.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ldy::annotations {

YoloBox yolo_from_voc(const VocBox& b, int width, int height) {
  YoloBox y;
  y.cx = ((b.xmin + b.xmax) / 2.0 - 1.0) / width;
  y.cy = ((b.ymin + b.ymax) / 2.0 - 1.0) / height;
  y.w = double(b.xmax - b.xmin) / width;
  y.h = double(b.ymax - b.ymin) / height;
  return y;
}

VocBox voc_from_yolo(const YoloBox& y, int width, int height) {
  const double cx = (y.cx * width) + 1.0, cy = (y.cy * height) + 1.0;
  const double w = y.w * width, h = y.h * height;
  VocBox b;
  b.xmin = int(std::lround(cx - w / 2));
  b.xmax = int(std::lround(cx + w / 2));
  b.ymin = int(std::lround(cy - h / 2));
  b.ymax = int(std::lround(cy + h / 2));
  return b;
}

std::string yolo_label_text(const VocAnnotation& voc, bool keep_difficult) {
  std::string out;
  char line[128];
  for (const VocObject& o : voc.objects) {
    if (o.difficult && !keep_difficult) continue;
    const YoloBox y = yolo_from_voc(o.box, voc.width, voc.height);
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.6f %.6f\n", y.class_id, y.cx, y.cy, y.w, y.h);
    out += line;
  }
  return out;
}

std::vector<YoloBox> parse_yolo_label(const std::string& text, const std::string& where) {
  std::vector<YoloBox> boxes;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    YoloBox b;
    std::string extra;
    if (!(fields >> b.class_id >> b.cx >> b.cy >> b.w >> b.h) || (fields >> extra))
      throw std::runtime_error(where + ":" + std::to_string(n) + ": expected 'class cx cy w h'");
    boxes.push_back(b);
  }
  return boxes;
}

std::array<double, 4> coco_bbox_from_voc(const VocBox& b) {
  return {double(b.xmin - 1), double(b.ymin - 1), double(b.xmax - b.xmin + 1),
          double(b.ymax - b.ymin + 1)};
}

std::array<double, 4> coco_bbox_from_continuous(const std::array<double, 4>& b) {
  return {b[0] + 0.5, b[1] + 0.5, b[2] - b[0], b[3] - b[1]};
}

void assign_coco_ids(std::vector<DatasetImage*>& images) {
  int annotation_id = 1;
  for (size_t i = 0; i < images.size(); ++i) {
    images[i]->coco_image_id = int(i) + 1;
    images[i]->coco_first_annotation_id = annotation_id;
    annotation_id += int(images[i]->voc.objects.size());
  }
}

nlohmann::json coco_document(const std::vector<const DatasetImage*>& images) {
  using nlohmann::json;
  json doc;
  doc["info"] = {{"description", "ldy synthetic landing-marker dataset"}, {"version", "1"}};
  doc["licenses"] = json::array();
  doc["categories"] = json::array({{{"id", 1}, {"name", "marker"}, {"supercategory", "landing"}}});
  json image_list = json::array(), annotation_list = json::array();
  for (const DatasetImage* image : images) {
    const DatasetImage& im = *image;
    if (im.coco_image_id <= 0) throw std::logic_error("coco_document: " + im.id + " has no COCO id");
    json entry = {{"id", im.coco_image_id}, {"file_name", im.voc.filename}, {"width", im.voc.width},
                  {"height", im.voc.height}};
    if (im.record) {
      json extra;
      if (im.record->altitude_m) extra["altitude_m"] = *im.record->altitude_m;
      if (im.record->sequence) extra["sequence"] = *im.record->sequence;
      if (!im.record->conditions.is_null()) extra["conditions"] = im.record->conditions;
      entry["ldy"] = extra;
    }
    image_list.push_back(entry);
    int annotation_id = im.coco_first_annotation_id;
    for (const VocObject& o : im.voc.objects) {
      // Our datasets have one object, the marker, whose exact box is the record's.
      const bool exact = im.record && im.record->bbox_px && im.voc.objects.size() == 1;
      const auto bbox = exact ? coco_bbox_from_continuous(*im.record->bbox_px) : coco_bbox_from_voc(o.box);
      const double x0 = bbox[0], y0 = bbox[1], x1 = bbox[0] + bbox[2], y1 = bbox[1] + bbox[3];
      json a = {{"id", annotation_id++},
                {"image_id", im.coco_image_id},
                {"category_id", 1},
                {"bbox", bbox},
                {"area", bbox[2] * bbox[3]},
                {"segmentation", json::array({json::array({x0, y0, x1, y0, x1, y1, x0, y1})})},
                {"iscrowd", 0}};
      json extra = {{"truncated", o.truncated}, {"difficult", o.difficult}, {"exact_box", exact}};
      if (im.record) {
        if (im.record->center_px) extra["center_px"] = *im.record->center_px;  // ldy's pixel convention
        if (im.record->direction_deg) extra["direction_deg"] = *im.record->direction_deg;
        extra["visible_fraction"] = im.record->visible_fraction;
      }
      a["ldy"] = extra;
      annotation_list.push_back(a);
    }
  }
  doc["images"] = image_list;
  doc["annotations"] = annotation_list;
  return doc;
}

}  // namespace ldy::annotations
