// A defect found in a dataset folder: what kind, where (a file, or
// file:line), and what is wrong. `ldy validate` and `ldy validate --for`
// print them; tests compare their kinds.
#pragma once

#include <string>

namespace ldy::dataset {

enum class DefectKind {
  kMissingFolder,       // JPEGImages/, Annotations/ or ImageSets/Main/ absent
  kImageWithoutAnnotation,
  kAnnotationWithoutImage,
  kBadAnnotation,       // a VOC file that does not parse
  kBadImage,            // unreadable or truncated
  kSizeMismatch,        // the annotation's size is not the image's
  kBadBox,              // inverted, or outside the image
  kBadListEntry,        // a split list names an image that is not there
  kBadGroundTruth,      // groundtruth.jsonl unreadable, or disagreeing with the images or annotations
  kBadManifest,         // manifest.json absent, broken, or counting other images
  kSequenceInTwoSplits, // one sequence's frames on both sides of a split
  kReaderRule,          // a rule of a format's own readers (check_for_reader)
};

struct Defect {
  DefectKind kind;
  std::string where;  // file, or file:line; empty where the text names its place itself
  std::string what;
  // "where: what", or what alone.
  std::string text() const { return where.empty() ? what : where + ": " + what; }
};

}  // namespace ldy::dataset
