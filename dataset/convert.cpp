#include "dataset/convert.h"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "annotations/atomic_file.h"
#include "annotations/exporters.h"
#include "dataset/refused_request.h"
#include "dataset/voc_dataset.h"

namespace ldy::dataset {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string replace_first(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string with_txt_extension(const std::string& path) {
  const size_t dot = path.rfind('.');
  const size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ".txt";
  return path.substr(0, dot) + ".txt";
}

// A second name for a file: a hard link, or a copy where there are none.
void link_or_copy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  annotations::copy_file_atomically(from.string(), to.string());
}

void make_dirs(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw std::runtime_error(p.string() + ": cannot create folder: " + ec.message());
}

void write_yolo(const VocDataset& d, const fs::path& out, const fs::path& final_out, bool keep_difficult) {
  std::string data_yaml = "# Ultralytics data file (ldy convert --to yolo)\npath: " + final_out.string() + "\n";
  for (const char* split : {"train", "val", "test"}) {
    make_dirs(out / "images" / split);
    make_dirs(out / "labels" / split);
    std::string list;
    const auto it = d.splits.find(split);
    if (it != d.splits.end()) {
      for (const std::string& id : it->second) {
        const auto& im = d.images.at(id);
        const fs::path image = out / "images" / split / im.voc.filename;
        const fs::path label = out / "labels" / split / (id + ".txt");
        link_or_copy(d.image_path(id), image);
        annotations::write_text_atomically(label.string(), annotations::yolo_label_text(im.voc, keep_difficult));
        // AlexeyAB's Darknet looks beside the image: the same file, a second name.
        link_or_copy(label, out / "images" / split / (id + ".txt"));
        list += (final_out / "images" / split / im.voc.filename).string() + "\n";
      }
    }
    annotations::write_text_atomically((out / (std::string(split) + ".txt")).string(), list);
    data_yaml += std::string(split) + ": images/" + split + "\n";
  }
  data_yaml += "nc: 1\nnames:\n  0: marker\n";
  annotations::write_text_atomically((out / "data.yaml").string(), data_yaml);
  annotations::write_text_atomically((out / "obj.names").string(), "marker\n");
  annotations::write_text_atomically(
      (out / "obj.data").string(),
      "classes = 1\ntrain = " + (final_out / "train.txt").string() + "\nvalid = " + (final_out / "val.txt").string() +
          "\nnames = " + (final_out / "obj.names").string() + "\nbackup = backup/\n");
}

void write_coco(VocDataset& d, const fs::path& out) {
  std::vector<annotations::DatasetImage*> ordered;  // the dataset's sorted ids: one numbering for every file
  for (auto& [id, im] : d.images) ordered.push_back(&im);
  annotations::assign_coco_ids(ordered);
  make_dirs(out / "images");
  make_dirs(out / "annotations");
  for (const auto* im : ordered) link_or_copy(d.image_path(im->id), out / "images" / im->voc.filename);
  auto write = [&](const std::string& name, const std::vector<const annotations::DatasetImage*>& list) {
    annotations::write_text_atomically((out / "annotations" / ("instances_" + name + ".json")).string(),
                                       annotations::coco_document(list).dump() + "\n");
  };
  write("all", {ordered.begin(), ordered.end()});
  std::vector<const annotations::DatasetImage*> trainval;
  for (const std::string name : {"train", "val", "test"}) {  // every split file, empty ones too
    std::vector<const annotations::DatasetImage*> list;
    const auto it = d.splits.find(name);
    if (it != d.splits.end())
      for (const auto& id : it->second) list.push_back(&d.images.at(id));
    write(name, list);
    if (name == "train" || name == "val") trainval.insert(trainval.end(), list.begin(), list.end());
  }
  write("trainval", trainval);
}

}  // namespace

std::string ultralytics_label_path(const std::string& image_path) {
  const std::string sa = "/images/", sb = "/labels/";
  const size_t at = image_path.rfind(sa);
  std::string p = image_path;
  if (at != std::string::npos) p.replace(at, sa.size(), sb);
  return with_txt_extension(p);
}

std::string darknet_label_path(const std::string& image_path) {
  std::string p = replace_first(image_path, "images", "labels");
  p = replace_first(p, "JPEGImages", "labels");
  p = replace_first(p, "raw", "labels");
  for (const char* ext : {".jpg", ".png", ".JPG", ".JPEG"}) p = replace_first(p, ext, ".txt");
  return p;
}

std::string alexeyab_darknet_label_path(const std::string& image_path) {
  return with_txt_extension(replace_first(image_path, "/JPEGImages/", "/labels/"));
}

void convert(const ConvertOptions& o) {
  VocDataset d = read_voc_dataset(o.dataset_dir);  // checked before anything is written
  const fs::path out = fs::absolute(o.out_dir).lexically_normal();
  std::error_code ec;
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out, ec)))
    throw RefusedRequest(out.string() + ": output folder is not empty");
  const fs::path tmp = out.parent_path() / ("." + out.filename().string() + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  make_dirs(tmp);
  try {
    if (o.format == ExportFormat::kYolo)
      write_yolo(d, tmp, out, o.keep_difficult);
    else
      write_coco(d, tmp);
    if (fs::exists(out)) fs::remove(out);
    fs::rename(tmp, out);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace ldy::dataset
