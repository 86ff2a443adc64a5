#include "annotations/voc.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <pugixml.hpp>

#include "annotations/atomic_file.h"

namespace ldy::annotations {

namespace {

// 1-based line of a byte offset in a file, for error messages.
int line_of(const std::string& path, ptrdiff_t offset) {
  std::ifstream in(path, std::ios::binary);
  int line = 1;
  char c;
  for (ptrdiff_t i = 0; i < offset && in.get(c); ++i)
    if (c == '\n') ++line;
  return line;
}

[[noreturn]] void fail(const std::string& path, const pugi::xml_node& node, const std::string& field,
                       const std::string& what) {
  const ptrdiff_t offset = node ? node.offset_debug() : 0;
  throw std::runtime_error(path + ":" + std::to_string(line_of(path, offset)) + ": " + field + ": " + what);
}

pugi::xml_node require(const std::string& path, const pugi::xml_node& parent, const char* name,
                       const std::string& field) {
  pugi::xml_node n = parent.child(name);
  if (!n) fail(path, parent, field, "missing");
  return n;
}

int integer(const std::string& path, const pugi::xml_node& parent, const char* name,
            const std::string& field) {
  const pugi::xml_node n = require(path, parent, name, field);
  const std::string text = n.text().as_string();
  // VOC files in the wild sometimes hold "123.0": accept whole numbers only.
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || v != std::floor(v) || std::abs(v) > 1e9)
    fail(path, n, field, "expected an integer, got '" + text + "'");
  return int(v);
}

bool flag(const std::string& path, const pugi::xml_node& parent, const char* name,
          const std::string& field, bool fallback) {
  const pugi::xml_node n = parent.child(name);
  if (!n) return fallback;
  const std::string text = n.text().as_string();
  if (text == "0") return false;
  if (text == "1") return true;
  fail(path, n, field, "expected 0 or 1, got '" + text + "'");
}

}  // namespace

void write_voc(const std::string& path, const VocAnnotation& a) {
  pugi::xml_document doc;
  pugi::xml_node root = doc.append_child("annotation");
  root.append_child("folder").text() = a.folder.c_str();
  root.append_child("filename").text() = a.filename.c_str();
  pugi::xml_node source = root.append_child("source");
  source.append_child("database").text() = a.database.c_str();
  source.append_child("annotation").text() = a.annotation.c_str();
  source.append_child("image").text() = a.image_source.c_str();
  pugi::xml_node size = root.append_child("size");
  size.append_child("width").text() = a.width;
  size.append_child("height").text() = a.height;
  size.append_child("depth").text() = a.depth;
  root.append_child("segmented").text() = a.segmented ? 1 : 0;
  for (const VocObject& o : a.objects) {
    pugi::xml_node obj = root.append_child("object");
    obj.append_child("name").text() = o.name.c_str();
    obj.append_child("pose").text() = o.pose.c_str();
    obj.append_child("truncated").text() = o.truncated ? 1 : 0;
    obj.append_child("difficult").text() = o.difficult ? 1 : 0;
    pugi::xml_node box = obj.append_child("bndbox");
    box.append_child("xmin").text() = o.box.xmin;
    box.append_child("ymin").text() = o.box.ymin;
    box.append_child("xmax").text() = o.box.xmax;
    box.append_child("ymax").text() = o.box.ymax;
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  write_text_atomically(path, out.str());
}

VocAnnotation read_voc(const std::string& path) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(path.c_str());
  if (!parsed) {
    if (parsed.status == pugi::status_file_not_found || parsed.status == pugi::status_io_error)
      throw std::runtime_error(path + ": cannot read");
    throw std::runtime_error(path + ":" + std::to_string(line_of(path, parsed.offset)) +
                             ": not well-formed XML: " + parsed.description());
  }
  const pugi::xml_node root = doc.child("annotation");
  if (!root) throw std::runtime_error(path + ":1: annotation: missing root element <annotation>");
  VocAnnotation a;
  a.folder = root.child("folder").text().as_string();
  a.filename = require(path, root, "filename", "annotation.filename").text().as_string();
  if (a.filename.empty()) fail(path, root.child("filename"), "annotation.filename", "empty");
  const pugi::xml_node source = root.child("source");
  a.database = source.child("database").text().as_string();
  a.annotation = source.child("annotation").text().as_string();
  a.image_source = source.child("image").text().as_string();
  const pugi::xml_node size = require(path, root, "size", "annotation.size");
  a.width = integer(path, size, "width", "size.width");
  a.height = integer(path, size, "height", "size.height");
  a.depth = size.child("depth") ? integer(path, size, "depth", "size.depth") : 3;
  if (a.width <= 0 || a.height <= 0) fail(path, size, "size", "width and height must be positive");
  a.segmented = flag(path, root, "segmented", "annotation.segmented", false);
  for (pugi::xml_node obj = root.child("object"); obj; obj = obj.next_sibling("object")) {
    VocObject o;
    o.name = require(path, obj, "name", "object.name").text().as_string();
    o.pose = obj.child("pose").text().as_string("Unspecified");
    o.truncated = flag(path, obj, "truncated", "object.truncated", false);
    o.difficult = flag(path, obj, "difficult", "object.difficult", false);
    const pugi::xml_node box = require(path, obj, "bndbox", "object.bndbox");
    o.box.xmin = integer(path, box, "xmin", "bndbox.xmin");
    o.box.ymin = integer(path, box, "ymin", "bndbox.ymin");
    o.box.xmax = integer(path, box, "xmax", "bndbox.xmax");
    o.box.ymax = integer(path, box, "ymax", "bndbox.ymax");
    a.objects.push_back(o);
  }
  return a;
}

VocBox voc_box_from_continuous(const std::array<double, 4>& b, int width, int height) {
  // Pixel i (0-based) covers [i - 0.5, i + 0.5): the box's first pixel is the
  // one containing xmin, its last the one containing xmax; then 1-based.
  VocBox v;
  v.xmin = std::clamp(int(std::floor(b[0] + 0.5)) + 1, 1, width);
  v.ymin = std::clamp(int(std::floor(b[1] + 0.5)) + 1, 1, height);
  v.xmax = std::clamp(int(std::ceil(b[2] - 0.5)) + 1, v.xmin, width);
  v.ymax = std::clamp(int(std::ceil(b[3] - 0.5)) + 1, v.ymin, height);
  return v;
}

VocAnnotation voc_from_record(const FrameRecord& r, const std::string& folder) {
  VocAnnotation a;
  a.folder = folder;
  a.filename = r.image;
  a.width = r.image_width.value_or(0);
  a.height = r.image_height.value_or(0);
  if (!r.bbox_px || r.visible_fraction <= 0.0) return a;  // a negative: no object
  VocObject o;
  o.box = voc_box_from_continuous(*r.bbox_px, a.width, a.height);
  o.truncated = r.bbox_unclipped_px && *r.bbox_unclipped_px != *r.bbox_px;
  const double box_px = std::min((*r.bbox_px)[2] - (*r.bbox_px)[0], (*r.bbox_px)[3] - (*r.bbox_px)[1]);
  o.difficult = box_px < kDifficultMinBoxPx || r.visible_fraction < kDifficultMinVisibleFraction;
  a.objects.push_back(o);
  return a;
}

}  // namespace ldy::annotations
