#include "dataset/voc_dataset.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include "annotations/voc.h"

namespace ldy::dataset {

namespace fs = std::filesystem;

std::string VocDataset::image_path(const std::string& id) const {
  return (fs::path(dir) / "JPEGImages" / images.at(id).voc.filename).string();
}

namespace {

void check_boxes(const std::string& path, const annotations::VocAnnotation& a) {
  for (const auto& o : a.objects) {
    const auto& b = o.box;
    const std::string box = "[" + std::to_string(b.xmin) + ", " + std::to_string(b.ymin) + ", " +
                            std::to_string(b.xmax) + ", " + std::to_string(b.ymax) + "]";
    if (b.xmin > b.xmax || b.ymin > b.ymax)
      throw std::runtime_error(path + ": object '" + o.name + "' bndbox " + box + " has min > max");
    if (b.xmin < 1 || b.ymin < 1 || b.xmax > a.width || b.ymax > a.height)
      throw std::runtime_error(path + ": object '" + o.name + "' bndbox " + box + " is not inside the " +
                               std::to_string(a.width) + "x" + std::to_string(a.height) + " image");
    if (o.name != "marker") throw std::runtime_error(path + ": object name '" + o.name + "' is not 'marker'");
  }
}

void check_image(const std::string& xml_path, const std::string& image_path, const annotations::VocAnnotation& a) {
  if (!fs::is_regular_file(image_path))
    throw std::runtime_error(xml_path + ": filename '" + a.filename + "': " + image_path + " does not exist");
  auto input = OIIO::ImageInput::open(image_path);
  if (!input) throw std::runtime_error(image_path + ": unreadable image: " + OIIO::geterror());
  if (input->spec().width != a.width || input->spec().height != a.height)
    throw std::runtime_error(xml_path + ": size " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                             " but " + image_path + " is " + std::to_string(input->spec().width) + "x" +
                             std::to_string(input->spec().height));
}

}  // namespace

std::vector<std::pair<std::string, int>> read_id_list(const std::string& path) {
  std::vector<std::pair<std::string, int>> ids;
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string id = line.substr(0, line.find_first_of(" \t\r"));
    if (!id.empty()) ids.emplace_back(id, n);
  }
  return ids;
}

VocDataset read_voc_dataset(const std::string& dir_text) {
  VocDataset d;
  d.dir = dir_text;
  const fs::path dir(dir_text);
  if (!fs::is_directory(dir / "Annotations"))
    throw std::runtime_error((dir / "Annotations").string() + ": missing folder");
  if (fs::exists(dir / "groundtruth.jsonl"))
    for (auto& r : annotations::read_records((dir / "groundtruth.jsonl").string()))
      d.records[fs::path(r.image).stem().string()] = r;
  for (const auto& e : fs::directory_iterator(dir / "Annotations")) {
    if (e.path().extension() != ".xml") continue;
    annotations::DatasetImage im;
    im.id = e.path().stem().string();
    im.voc = annotations::read_voc(e.path().string());
    check_boxes(e.path().string(), im.voc);
    check_image(e.path().string(), (dir / "JPEGImages" / im.voc.filename).string(), im.voc);
    d.images[im.id] = im;
  }
  if (d.images.empty()) throw std::runtime_error((dir / "Annotations").string() + ": no annotations");
  for (auto& [id, im] : d.images) {
    auto it = d.records.find(id);
    im.record = it == d.records.end() ? nullptr : &it->second;
  }
  for (const char* name : {"train", "val", "test"}) {
    const fs::path list = dir / "ImageSets" / "Main" / (std::string(name) + ".txt");
    for (const auto& [id, n] : read_id_list(list.string())) {
      if (!d.images.count(id))
        throw std::runtime_error(list.string() + ":" + std::to_string(n) + ": '" + id + "' has no annotation");
      d.splits[name].push_back(id);
    }
  }
  if (d.splits.empty())
    throw std::runtime_error((dir / "ImageSets" / "Main").string() + ": no train.txt, val.txt or test.txt");
  return d;
}

}  // namespace ldy::dataset
