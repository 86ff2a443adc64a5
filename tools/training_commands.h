// The commands that run in ldy-train, the program that links libtorch: their
// names and one-line descriptions, shared by both programs' --help. This
// header needs no libtorch.
#pragma once

#include <cstring>

namespace ldy::tools {

struct CommandInfo {
  const char* name;
  const char* description;
};

inline constexpr CommandInfo kTrainingCommands[] = {
    {"train", "Train lightDenseYOLO (libtorch, CPU) with checkpoints, --resume and --time-budget"},
    {"anchors", "Print k-means anchors for a dataset and curriculum, beside YOLO v2's priors"},
    {"export", "Write a trained run as ONNX (opset 11-13) for OpenCV DNN"},
};

inline const char* training_command_description(const char* name) {
  for (const CommandInfo& command : kTrainingCommands)
    if (std::strcmp(name, command.name) == 0) return command.description;
  return nullptr;
}

inline bool is_training_command(const char* name) { return training_command_description(name) != nullptr; }

}  // namespace ldy::tools
