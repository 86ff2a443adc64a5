#include "training/voc_dataset.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "annotations/voc.h"

namespace ldy::training {

namespace fs = std::filesystem;

std::vector<LabeledImage> load_voc_split(const std::string& dataset_dir, const std::string& split) {
  const fs::path dir(dataset_dir);
  const fs::path list = dir / "ImageSets" / "Main" / (split + ".txt");
  std::ifstream in(list);
  if (!in) throw std::runtime_error(list.string() + ": cannot read the split list");
  std::vector<LabeledImage> images;
  std::set<std::string> other_classes;
  std::string line;
  int line_number = 0;
  bool any_marker = false;
  while (std::getline(in, line)) {
    ++line_number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    // VOC's per-class lists carry a second column (1 / -1); the id comes first.
    const std::string id = line.substr(0, line.find(' '));
    const fs::path annotation_path = dir / "Annotations" / (id + ".xml");
    if (!fs::exists(annotation_path))
      throw std::runtime_error(list.string() + ":" + std::to_string(line_number) + ": image id '" + id +
                               "' has no annotation " + annotation_path.string());
    const annotations::VocAnnotation voc = annotations::read_voc(annotation_path.string());
    LabeledImage image;
    image.id = id;
    image.width = voc.width;
    image.height = voc.height;
    const std::string filename = voc.filename.empty() ? id + ".jpg" : voc.filename;
    image.image_path = (dir / "JPEGImages" / filename).string();
    if (!fs::exists(image.image_path))
      throw std::runtime_error(annotation_path.string() + ": field 'filename': image " + image.image_path +
                               " not found");
    for (const annotations::VocObject& object : voc.objects) {
      if (object.name != "marker") {
        other_classes.insert(object.name);
        continue;
      }
      any_marker = true;
      image.boxes.push_back({object.box.xmin - 1.5, object.box.ymin - 1.5, object.box.xmax - 0.5,
                             object.box.ymax - 0.5});
    }
    images.push_back(std::move(image));
  }
  if (images.empty()) throw std::runtime_error(list.string() + ": the '" + split + "' split is empty");
  if (!any_marker) {
    std::string classes;
    for (const std::string& name : other_classes) classes += (classes.empty() ? "" : ", ") + name;
    throw std::runtime_error(list.string() + ": no image of the '" + split +
                             "' split has an object of class 'marker'" +
                             (classes.empty() ? std::string() : " (classes found: " + classes + ")"));
  }
  return images;
}

}  // namespace ldy::training
