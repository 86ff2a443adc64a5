#include "dataset/reader_rules.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "annotations/exporters.h"
#include "annotations/voc.h"
#include "dataset/convert.h"
#include "dataset/voc_dataset.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class Defects {
 public:
  void add(const std::string& where, const std::string& what) { list_.push_back({DefectKind::kReaderRule, where, what}); }
  std::vector<Defect> take() { return std::move(list_); }

 private:
  std::vector<Defect> list_;
};

// torchvision 0.14 VOCDetection: root/VOCdevkit/VOC<year>/ holds this folder;
// it reads ImageSets/Main/<image_set>.txt (train, val, trainval; test for
// 2007) and opens JPEGImages/<id>.jpg and Annotations/<id>.xml for each line.
void check_voc(const fs::path& dir, Defects& defects) {
  const fs::path main = dir / "ImageSets" / "Main";
  std::map<std::string, std::set<std::string>> members;
  for (const char* set : {"train", "val", "trainval", "test"}) {
    const fs::path list = main / (std::string(set) + ".txt");
    if (!fs::is_regular_file(list)) {
      defects.add(list.string(), std::string("missing: VOCDetection(image_set='") + set + "') raises FileNotFoundError");
      continue;
    }
    for (const auto& [id, line] : read_id_list(list.string())) {
      members[set].insert(id);
      const std::string where = list.string() + ":" + std::to_string(line);
      const fs::path image = dir / "JPEGImages" / (id + ".jpg");
      if (!fs::is_regular_file(image))
        defects.add(where, "'" + id + "': VOCDetection opens " + image.string() + ", which does not exist" +
                               (fs::exists(dir / "JPEGImages" / (id + ".png")) ? " (the image is a PNG)" : ""));
      const fs::path xml = dir / "Annotations" / (id + ".xml");
      if (!fs::is_regular_file(xml)) {
        defects.add(where, "'" + id + "': " + xml.string() + " does not exist");
        continue;
      }
      if (std::string(set) != "train" && std::string(set) != "test") continue;  // each file parsed once
      try {
        const annotations::VocAnnotation a = annotations::read_voc(xml.string());
        if (a.filename != id + ".jpg") defects.add(xml.string(), "filename '" + a.filename + "' is not '" + id + ".jpg'");
        for (const auto& o : a.objects) {
          const auto& b = o.box;
          if (b.xmin < 1 || b.ymin < 1 || b.xmax > a.width || b.ymax > a.height || b.xmin > b.xmax || b.ymin > b.ymax)
            defects.add(xml.string(), "object '" + o.name + "': bndbox is not an ordered box inside the image");
        }
      } catch (const std::exception& e) {
        defects.add(xml.string(), e.what());
      }
    }
  }
  std::set<std::string> train_val = members["train"];
  train_val.insert(members["val"].begin(), members["val"].end());
  if (fs::is_regular_file(main / "trainval.txt") && train_val != members["trainval"])
    defects.add((main / "trainval.txt").string(), "is not the union of train.txt and val.txt");
}

bool finite_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

double polygon_area(const std::vector<double>& xy) {
  double twice = 0.0;
  const size_t n = xy.size() / 2;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    twice += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
  }
  return std::abs(twice) / 2.0;
}

// The COCO API's index (pycocotools COCO.createIndex) and the rules its
// evaluator and torchvision's detection references rely on; ids must also
// agree across every instances file of the folder.
void check_coco(const fs::path& dir, Defects& defects) {
  const fs::path annotations_dir = dir / "annotations";
  std::vector<fs::path> files;
  if (fs::is_directory(annotations_dir))
    for (const auto& e : fs::directory_iterator(annotations_dir))
      if (e.path().extension() == ".json" && e.path().filename().string().rfind("instances_", 0) == 0)
        files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    defects.add(annotations_dir.string(), "no instances_*.json");
    return;
  }
  std::map<int64_t, std::string> name_of_image;
  std::map<std::string, int64_t> id_of_name;
  std::map<int64_t, int64_t> image_of_annotation;
  for (const fs::path& file : files) {
    const std::string where = file.string();
    json doc;
    try {
      std::ifstream in(file);
      doc = json::parse(in);
    } catch (const std::exception& e) {
      defects.add(where, std::string("not valid JSON: ") + e.what());
      continue;
    }
    for (const char* key : {"images", "annotations", "categories"})
      if (!doc.contains(key) || !doc[key].is_array()) defects.add(where, std::string("'") + key + "' is not a list");
    if (!doc.value("images", json()).is_array() || !doc.value("annotations", json()).is_array() ||
        !doc.value("categories", json()).is_array())
      continue;
    std::set<int64_t> categories;
    for (const auto& c : doc["categories"])
      if (c.contains("id") && c["id"].is_number_integer()) categories.insert(c["id"].get<int64_t>());
    std::map<int64_t, std::pair<double, double>> size_of;
    for (size_t i = 0; i < doc["images"].size(); ++i) {
      const json& im = doc["images"][i];
      const std::string at = where + ": images[" + std::to_string(i) + "]";
      if (!im.contains("id") || !im["id"].is_number_integer() || !im.contains("file_name") ||
          !im["file_name"].is_string() || !im.contains("width") || !im.contains("height")) {
        defects.add(at, "needs an integer 'id', a 'file_name', 'width' and 'height'");
        continue;
      }
      const int64_t id = im["id"].get<int64_t>();
      const std::string name = im["file_name"].get<std::string>();
      if (size_of.count(id)) defects.add(at, "id " + std::to_string(id) + " appears twice in this file");
      size_of[id] = {im["width"].get<double>(), im["height"].get<double>()};
      if (name_of_image.count(id) && name_of_image[id] != name)
        defects.add(at, "id " + std::to_string(id) + " is '" + name + "' here but '" + name_of_image[id] +
                            "' in another file of the folder");
      if (id_of_name.count(name) && id_of_name[name] != id)
        defects.add(at, "'" + name + "' has id " + std::to_string(id) + " here but " +
                            std::to_string(id_of_name[name]) + " in another file of the folder");
      name_of_image[id] = name;
      id_of_name[name] = id;
      if (!fs::is_regular_file(dir / "images" / name))
        defects.add(at, "CocoDetection(root=images/) opens " + (dir / "images" / name).string() + ", which does not exist");
    }
    std::set<int64_t> annotation_ids;
    for (size_t i = 0; i < doc["annotations"].size(); ++i) {
      const json& a = doc["annotations"][i];
      const std::string at = where + ": annotations[" + std::to_string(i) + "]";
      if (!a.contains("id") || !a["id"].is_number_integer() || !a.contains("image_id") ||
          !a["image_id"].is_number_integer()) {
        defects.add(at, "needs integer 'id' and 'image_id'");
        continue;
      }
      const int64_t id = a["id"].get<int64_t>(), image = a["image_id"].get<int64_t>();
      if (!annotation_ids.insert(id).second) defects.add(at, "id " + std::to_string(id) + " appears twice in this file");
      if (image_of_annotation.count(id) && image_of_annotation[id] != image)
        defects.add(at, "id " + std::to_string(id) + " belongs to image " + std::to_string(image) + " here but to " +
                            std::to_string(image_of_annotation[id]) + " in another file of the folder");
      image_of_annotation[id] = image;
      if (!size_of.count(image)) defects.add(at, "image_id " + std::to_string(image) + " is not in 'images'");
      if (!a.contains("category_id") || !a["category_id"].is_number_integer() ||
          !categories.count(a["category_id"].get<int64_t>()))
        defects.add(at, "category_id is not one of 'categories'");
      if (!a.contains("iscrowd") || !(a["iscrowd"] == 0 || a["iscrowd"] == 1)) defects.add(at, "iscrowd must be 0 or 1");
      const json bbox = a.value("bbox", json());
      if (!bbox.is_array() || bbox.size() != 4 || !std::all_of(bbox.begin(), bbox.end(), finite_number)) {
        defects.add(at, "bbox must be 4 finite numbers [x, y, w, h]");
        continue;
      }
      const double x = bbox[0], y = bbox[1], w = bbox[2], h = bbox[3];
      if (w <= 0 || h <= 0) defects.add(at, "bbox width and height must be positive");
      if (size_of.count(image)) {
        const auto [iw, ih] = size_of[image];
        const double eps = 1e-6;
        if (x < -eps || y < -eps || x + w > iw + eps || y + h > ih + eps)
          defects.add(at, "bbox lies outside its " + std::to_string(int(iw)) + "x" + std::to_string(int(ih)) + " image");
      }
      const json seg = a.value("segmentation", json());
      double seg_area = -1;
      if (seg.is_array()) {
        seg_area = 0;
        bool ok = !seg.empty();
        for (const auto& poly : seg) {
          if (!poly.is_array() || poly.size() < 6 || poly.size() % 2 ||
              !std::all_of(poly.begin(), poly.end(), finite_number)) {
            ok = false;
            break;
          }
          seg_area += polygon_area(poly.get<std::vector<double>>());
        }
        if (!ok) defects.add(at, "segmentation must be a list of polygons of at least 3 points");
      } else if (!seg.is_object()) {
        defects.add(at, "segmentation is missing (the COCO format lists it for every annotation)");
      }
      if (!finite_number(a.value("area", json()))) {
        defects.add(at, "area must be a finite number");
      } else {
        const double area = a["area"].get<double>();
        const double expected = seg_area > 0 ? seg_area : w * h;
        if (std::abs(area - expected) > 1e-6 * std::max(1.0, expected))
          defects.add(at, "area " + std::to_string(area) + " is not the segmentation's area " + std::to_string(expected));
      }
    }
  }
}

bool is_image_file(const fs::path& p) {
  static const std::set<std::string> kExtensions = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return kExtensions.count(ext) > 0;
}

void check_label_file(const fs::path& label, int classes, Defects& defects) {
  std::ifstream in(label);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = label.string() + ":" + std::to_string(n);
    std::vector<annotations::YoloBox> boxes;
    try {
      boxes = annotations::parse_yolo_label(line, label.string() + ":" + std::to_string(n));
    } catch (const std::exception& e) {
      defects.add(where, "expected 'class cx cy w h' with an integer class");
      continue;
    }
    for (const auto& b : boxes) {
      if (b.class_id < 0 || b.class_id >= classes)
        defects.add(where, "class " + std::to_string(b.class_id) + " is not in 0.." + std::to_string(classes - 1));
      for (double x : {b.cx, b.cy, b.w, b.h})
        if (!std::isfinite(x) || x < 0.0 || x > 1.0) defects.add(where, "a normalised value lies outside [0, 1]");
      if (b.w <= 0 || b.h <= 0) defects.add(where, "width and height must be positive");
    }
  }
}

// Ultralytics' data.yaml (its `path` and split entries: folders of images or
// list files) and, if present, Darknet's obj.data with the list files it names.
void check_yolo(const fs::path& dir, Defects& defects) {
  const fs::path yaml_path = dir / "data.yaml";
  YAML::Node data;
  try {
    data = YAML::LoadFile(yaml_path.string());
  } catch (const std::exception& e) {
    defects.add(yaml_path.string(), std::string("cannot be read: ") + e.what());
    return;
  }
  int classes = 0;
  if (data["names"] && (data["names"].IsMap() || data["names"].IsSequence())) classes = int(data["names"].size());
  if (data["nc"] && data["nc"].as<int>(-1) != classes)
    defects.add(yaml_path.string(), "nc does not match the number of names");
  if (classes == 0) defects.add(yaml_path.string(), "'names' is missing or empty");
  fs::path root = dir;
  if (data["path"]) {
    if (data["path"].IsScalar()) root = fs::path(data["path"].Scalar());
    else defects.add(yaml_path.string(), "'path' must be a folder name");
  }
  std::error_code ec;
  if (!fs::is_directory(root, ec)) defects.add(yaml_path.string(), "path '" + root.string() + "' is not a folder");
  std::set<std::string> checked_labels;
  auto check_image = [&](const fs::path& image, const std::string& where) {
    const std::string label = ultralytics_label_path(image.string());
    std::error_code ec;
    if (!fs::is_regular_file(label, ec)) {
      defects.add(where, "Ultralytics looks for " + label + ", which does not exist (it would train on the image "
                         "as one without objects)");
    } else if (checked_labels.insert(label).second) {
      check_label_file(label, std::max(classes, 1), defects);
    }
  };
  for (const char* split : {"train", "val", "test"}) {
    const YAML::Node node = data[split];
    if (!node) {
      if (std::string(split) != "test") defects.add(yaml_path.string(), std::string("'") + split + "' is missing");
      continue;
    }
    // Ultralytics takes one folder or list file, or a list of them.
    std::vector<std::string> entries;
    if (node.IsScalar()) entries.push_back(node.Scalar());
    else if (node.IsSequence())
      for (const YAML::Node& item : node)
        if (item.IsScalar()) entries.push_back(item.Scalar());
    if (entries.empty() || (node.IsSequence() && entries.size() != node.size())) {
      defects.add(yaml_path.string(), std::string("'") + split + "' must be a path or a list of paths");
      continue;
    }
    for (const std::string& name : entries) {
      const fs::path entry = root / name;
      std::error_code ec;
      if (fs::is_directory(entry, ec)) {
        if (entry.string().find("/images") == std::string::npos)
          defects.add(yaml_path.string(), std::string(split) + ": " + entry.string() + " has no '/images/' to swap for '/labels/'");
        for (fs::directory_iterator it(entry, ec), end; !ec && it != end; it.increment(ec))
          if (it->is_regular_file(ec) && is_image_file(it->path())) check_image(it->path(), it->path().string());
        if (ec) defects.add(yaml_path.string(), std::string(split) + ": " + entry.string() + ": " + ec.message());
      } else if (fs::is_regular_file(entry, ec)) {
        for (const auto& [line, number] : read_id_list(entry.string())) {
          const fs::path image = line.rfind("./", 0) == 0 ? entry.parent_path() / line.substr(2) : fs::path(line);
          const std::string where = entry.string() + ":" + std::to_string(number);
          if (!fs::is_regular_file(image, ec)) defects.add(where, image.string() + " does not exist");
          else check_image(image, where);
        }
      } else {
        defects.add(yaml_path.string(), std::string(split) + ": " + entry.string() + " does not exist" +
                                            (ec ? " (" + ec.message() + ")" : ""));
      }
    }
  }
  const fs::path obj_data = dir / "obj.data";
  if (!fs::is_regular_file(obj_data)) return;
  std::ifstream in(obj_data);
  std::string line;
  while (std::getline(in, line)) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key != "train" && key != "valid") continue;
    if (!fs::is_regular_file(value)) {
      defects.add(obj_data.string(), key + " = " + value + " does not exist");
      continue;
    }
    for (const auto& [image, number] : read_id_list(value)) {
      const std::string where = value + ":" + std::to_string(number);
      for (const auto& [reader, label] : {std::pair<std::string, std::string>{"Darknet", darknet_label_path(image)},
                                          {"AlexeyAB's Darknet", alexeyab_darknet_label_path(image)}})
        if (!fs::is_regular_file(label)) defects.add(where, reader + " looks for " + label + ", which does not exist");
    }
  }
}

}  // namespace

std::vector<Defect> check_for_reader(const std::string& dir, Reader reader) {
  Defects defects;
  if (!fs::is_directory(dir)) {
    defects.add(dir, "not a folder");
    return defects.take();
  }
  // A file the checks could not get through (an unreadable entry, a value of
  // an unexpected type) is a defect of the folder, not a crash.
  try {
    switch (reader) {
      case Reader::kVoc: check_voc(dir, defects); break;
      case Reader::kCoco: check_coco(dir, defects); break;
      case Reader::kYolo: check_yolo(dir, defects); break;
    }
  } catch (const std::exception& e) {
    defects.add(dir, std::string("could not be checked to the end: ") + e.what());
  }
  return defects.take();
}

}  // namespace ldy::dataset
