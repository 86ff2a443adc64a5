#include "dataset/validate.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "annotations/frame_record.h"
#include "annotations/image_file.h"
#include "annotations/voc.h"
#include "dataset/layout.h"
#include "dataset/voc_dataset.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Appends one defect to the list.
void add(std::vector<Defect>& defects, DefectKind kind, const std::string& where, const std::string& what) {
  defects.push_back({kind, where, what});
}

// A dataset's manifest.json against its ground truth: present, valid JSON,
// and counting the images it has, in all and per sequence.
void check_manifest(const fs::path& path, size_t lines, const std::map<std::string, size_t>& lines_per_sequence,
                    std::vector<Defect>& defects) {
  const std::string where = path.string();
  auto defect = [&](const std::string& what) { add(defects, DefectKind::kBadManifest, where, what); };
  std::ifstream in(path);
  if (!in) return defect("missing (every ldy dataset with groundtruth.jsonl has one)");
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& e) {
    return defect(std::string("not valid JSON: ") + e.what());
  }
  if (!manifest.is_object() || !manifest.contains("images") || !manifest["images"].is_number_unsigned())
    defect("field 'images' is missing or not a count");
  else if (manifest["images"].get<size_t>() != lines)
    defect("field 'images' is " + manifest["images"].dump() + " but groundtruth.jsonl has " +
           std::to_string(lines) + " lines");
  if (!manifest.is_object() || !manifest.contains("sequences") || !manifest["sequences"].is_array())
    return defect("field 'sequences' is missing or not a list");
  for (size_t k = 0; k < manifest["sequences"].size(); ++k) {
    const json& e = manifest["sequences"][k];
    const std::string field = "sequences[" + std::to_string(k) + "]";
    if (!e.is_object() || !e.contains("id") || !e["id"].is_string() || !e.contains("images") ||
        !e["images"].is_number_unsigned()) {
      defect("field '" + field + "' lacks its id or image count");
      continue;
    }
    const std::string id = e["id"].get<std::string>();
    const auto it = lines_per_sequence.find(id);
    const size_t have = it == lines_per_sequence.end() ? 0 : it->second;
    if (e["images"].get<size_t>() != have)
      defect("field '" + field + ".images' is " + e["images"].dump() + " but groundtruth.jsonl has " +
             std::to_string(have) + " lines of sequence " + id);
  }
}

}  // namespace

ValidationReport validate(const std::string& dir_text) {
  const fs::path dir(dir_text);
  ValidationReport report;
  std::vector<Defect>& defects = report.defects;
  for (const char* folder : {"JPEGImages", "Annotations"})
    if (!fs::is_directory(dir / folder)) add(defects, DefectKind::kMissingFolder, (dir / folder).string(), "missing folder");
  std::map<std::string, fs::path> images, annotations_by_id;
  if (defects.empty()) {
    for (const auto& e : fs::directory_iterator(dir / "JPEGImages"))
      if (e.is_regular_file()) images[e.path().stem().string()] = e.path();
    for (const auto& e : fs::directory_iterator(dir / "Annotations"))
      if (e.is_regular_file() && e.path().extension() == ".xml") annotations_by_id[e.path().stem().string()] = e.path();
  }
  report.images = images.size();
  report.annotations = annotations_by_id.size();
  for (const auto& [id, path] : images)
    if (!annotations_by_id.count(id))
      add(defects, DefectKind::kImageWithoutAnnotation, path.string(), "image has no annotation");
  std::map<std::string, annotations::VocAnnotation> vocs;
  for (const auto& [id, path] : annotations_by_id) {
    if (!images.count(id)) add(defects, DefectKind::kAnnotationWithoutImage, path.string(), "annotation has no image");
    annotations::VocAnnotation a;
    try {
      a = annotations::read_voc(path.string());
    } catch (const std::exception& e) {
      add(defects, DefectKind::kBadAnnotation, "", e.what());  // the message names file, line and field
      continue;
    }
    vocs[id] = a;
    if (images.count(id)) {
      const std::string image = images[id].string();
      auto input = OIIO::ImageInput::open(image);
      if (!input) {
        add(defects, DefectKind::kBadImage, image, "unreadable image");
      } else if (const auto why = annotations::image_truncation(image)) {
        add(defects, DefectKind::kBadImage, image, *why);
      } else if (input->spec().width != a.width || input->spec().height != a.height) {
        add(defects, DefectKind::kSizeMismatch, path.string(),
                    "size " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but the image is " +
                        std::to_string(input->spec().width) + "x" + std::to_string(input->spec().height));
      }
    }
    for (const auto& o : a.objects) {
      ++report.objects_per_class[o.name];
      const auto& b = o.box;
      const std::string box = "[" + std::to_string(b.xmin) + ", " + std::to_string(b.ymin) + ", " +
                              std::to_string(b.xmax) + ", " + std::to_string(b.ymax) + "]";
      if (b.xmin > b.xmax || b.ymin > b.ymax)
        add(defects, DefectKind::kBadBox, path.string(),
                    "object '" + o.name + "' box " + box + " has " + (b.xmin > b.xmax ? "xmin > xmax" : "ymin > ymax"));
      else if (b.xmin < 1 || b.ymin < 1 || b.xmax > a.width || b.ymax > a.height)
        add(defects, DefectKind::kBadBox, path.string(),
                    "object '" + o.name + "' box " + box + " is not inside the " + std::to_string(a.width) + "x" +
                        std::to_string(a.height) + " image");
    }
  }
  // Split lists name existing images.
  std::map<std::string, std::set<std::string>> list_members;
  if (fs::is_directory(dir / "ImageSets" / "Main")) {
    for (const auto& e : fs::directory_iterator(dir / "ImageSets" / "Main")) {
      if (e.path().extension() != ".txt") continue;
      for (const auto& [id, n] : read_id_list(e.path().string())) {
        list_members[e.path().stem().string()].insert(id);
        if (!images.count(id) || !annotations_by_id.count(id))
          add(defects, DefectKind::kBadListEntry, e.path().string() + ":" + std::to_string(n),
                      "'" + id + "' has no image or annotation");
      }
    }
  } else {
    add(defects, DefectKind::kMissingFolder, (dir / "ImageSets" / "Main").string(), "missing folder");
  }
  // Our ground truth, where present: centres inside boxes, sequences not split.
  if (fs::exists(dir / "groundtruth.jsonl")) {
    std::vector<annotations::FrameRecord> records;
    try {
      records = annotations::read_records((dir / "groundtruth.jsonl").string());
    } catch (const std::exception& e) {
      add(defects, DefectKind::kBadGroundTruth, "", e.what());  // the message names file, line and field
    }
    std::map<std::string, std::string> sequence_of;
    std::map<std::string, size_t> line_of;  // image id -> its line, 1-based
    std::map<std::string, size_t> lines_per_sequence;
    for (size_t i = 0; i < records.size(); ++i) {
      const auto& r = records[i];
      const std::string id = image_id(r.image);
      const std::string where = (dir / "groundtruth.jsonl").string() + ":" + std::to_string(i + 1);
      if (!images.count(id)) add(defects, DefectKind::kBadGroundTruth, where, "'" + r.image + "' is not in JPEGImages");
      if (line_of.count(id))
        add(defects, DefectKind::kBadGroundTruth, where,
                    "'" + r.image + "' is also on line " + std::to_string(line_of[id]));
      else
        line_of[id] = i + 1;
      ++lines_per_sequence[r.sequence.value_or("")];
      // The annotation holds what the ground truth gives: one marker, or none.
      if (vocs.count(id)) {
        const size_t expected = annotations::voc_from_record(r, "").objects.size();
        if (vocs[id].objects.size() != expected)
          add(defects, DefectKind::kBadGroundTruth, annotations_by_id[id].string(),
                      std::to_string(vocs[id].objects.size()) + " objects, but " + where + " gives " +
                          std::to_string(expected));
      }
      if (r.sequence) sequence_of[id] = *r.sequence;
      if (r.conditions.is_object())
        ++report.images_per_condition[r.conditions.value("time_of_day", "?") + "-" +
                                      r.conditions.value("distance", "?")];
      if (r.center_px && r.bbox_px) {
        const auto& c = *r.center_px;
        const auto& b = *r.bbox_px;
        if (r.visible_fraction >= 1.0 && (c[0] < b[0] || c[0] > b[2] || c[1] < b[1] || c[1] > b[3]))
          add(defects, DefectKind::kBadGroundTruth, where,
                      "center_px (" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ") lies outside bbox_px");
      }
    }
    if (!records.empty())
      for (const auto& [id, path] : images)
        if (!line_of.count(id))
          add(defects, DefectKind::kBadGroundTruth, path.string(), "image has no line in groundtruth.jsonl");
    check_manifest(dir / "manifest.json", records.size(), lines_per_sequence, defects);
    for (const auto& [a, b] : {std::pair<const char*, const char*>{"train", "test"}, {"train", "val"},
                               {"val", "test"}, {"fold1_train", "fold1_test"}, {"fold2_train", "fold2_test"}}) {
      std::set<std::string> seqs_a;
      for (const auto& id : list_members[a])
        if (sequence_of.count(id)) seqs_a.insert(sequence_of[id]);
      std::set<std::string> leaked;
      for (const auto& id : list_members[b])
        if (sequence_of.count(id) && seqs_a.count(sequence_of[id])) leaked.insert(sequence_of[id]);
      for (const auto& s : leaked)
        add(defects, DefectKind::kSequenceInTwoSplits, "", "sequence " + s + " is in both " + a + " and " + b);
    }
  }
  for (const auto& [name, members] : list_members) report.images_per_list[name] = members.size();
  return report;
}

}  // namespace ldy::dataset
